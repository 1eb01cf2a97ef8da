//! A `proctex sample` stdin line → `parse_point_line` → a preset's compiled program. The body is [`proctex_fuzz::sample_line`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| proctex_fuzz::sample_line(data));
