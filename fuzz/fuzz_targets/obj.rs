//! OBJ text → `parse_obj`. The body is [`proctex_fuzz::obj`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| proctex_fuzz::obj(data));
