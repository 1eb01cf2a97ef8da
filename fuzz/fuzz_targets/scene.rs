//! Scene-file text → `parse_scene`. The body is [`proctex_fuzz::scene`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| proctex_fuzz::scene(data));
