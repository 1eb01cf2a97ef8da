//! Scene-file text → `parse_scene` (mesh paths resolve under a folder that does not exist).
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Err(e) = proctex_render::scene_file::parse_scene(
            text,
            Path::new("/nonexistent/proctex-fuzz"),
            &|_| None,
        ) {
            let _ = e.to_string();
        }
    }
});
