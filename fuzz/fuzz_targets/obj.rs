//! OBJ text → `parse_obj`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        match proctex_render::obj::parse_obj(text) {
            Ok(mesh) => {
                let _ = mesh.triangle_count();
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
});
