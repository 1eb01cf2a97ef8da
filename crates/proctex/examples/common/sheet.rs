//! Where the examples' picture sheets go and how they are written.

use std::path::{Path, PathBuf};

use proctex::tables::color_space::ColorSpace;
use proctex::tables::write::{write_image, Depth, RasterRef, WriteOptions};

/// The folder given as the first argument, else the repository's `docs/img`.
pub(crate) fn out_dir() -> PathBuf {
    std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/img"))
}

/// Writes `data` (`width × height × channels` linear floats, top row first) as an 8-bit
/// sRGB PNG named `name` in `dir`, and says so.
pub(crate) fn write_sheet(
    dir: &Path,
    name: &str,
    width: usize,
    height: usize,
    channels: usize,
    data: &[f32],
) {
    let path = dir.join(name);
    let r = RasterRef {
        width,
        height,
        channels,
        data,
    };
    let opts = WriteOptions {
        depth: Depth::Eight,
        space: ColorSpace::Srgb,
    };
    write_image(&path, r, opts).unwrap_or_else(|e| panic!("write {name}: {e}"));
    println!("wrote {}", path.display());
}
