//! TOML document text → parse → validate → compile → evaluate. The body is [`proctex_fuzz::graph_toml`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| proctex_fuzz::graph_toml(data));
