//! Image bytes → `load_table_from_memory` → a few samples. The body is [`proctex_fuzz::table_image`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| proctex_fuzz::table_image(data));
