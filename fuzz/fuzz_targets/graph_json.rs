//! JSON document text → parse → validate → compile → evaluate. The body is [`proctex_fuzz::graph_json`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| proctex_fuzz::graph_json(data));
