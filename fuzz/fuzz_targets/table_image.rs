//! Image bytes → `load_table_from_memory` → a few samples.
#![no_main]

use libfuzzer_sys::fuzz_target;
use proctex_tables::color_space::ColorSpace;
use proctex_tables::load::{load_table_from_memory, LoadOptions};

fuzz_target!(|data: &[u8]| {
    // The first byte picks the colour-space option; the rest is the file.
    let (opt, bytes) = match data.split_first() {
        Some((b, rest)) => (*b, rest),
        None => (0, data),
    };
    let color_space = match opt % 3 {
        0 => None,
        1 => Some(ColorSpace::Srgb),
        _ => Some(ColorSpace::Linear),
    };
    match load_table_from_memory(bytes, LoadOptions { color_space }) {
        Ok(table) => proctex_fuzz::sample_table(&table),
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
