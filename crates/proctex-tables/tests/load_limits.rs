//! Images that declare enormous sizes are refused from their headers, before any pixel
//! buffer is allocated (seeds and findings of the `table_image` fuzz target).

use proctex_tables::load::{load_table_from_memory, LoadError, LoadOptions, MAX_SIDE, MAX_TEXELS};

fn png(w: u32, h: u32) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut enc = png::Encoder::new(&mut bytes, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.write_header()
        .unwrap()
        .write_image_data(&vec![9; (w * h * 3) as usize])
        .unwrap();
    bytes
}

fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in data {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// A valid small PNG whose IHDR (with a correct CRC) declares `w × h`.
fn png_declaring(w: u32, h: u32) -> Vec<u8> {
    let mut bytes = png(4, 4);
    bytes[16..20].copy_from_slice(&w.to_be_bytes());
    bytes[20..24].copy_from_slice(&h.to_be_bytes());
    let crc = crc32(&bytes[12..29]);
    bytes[29..33].copy_from_slice(&crc.to_be_bytes());
    bytes
}

fn assert_too_large(bytes: &[u8], w: u64, h: u64) {
    match load_table_from_memory(bytes, LoadOptions::default()) {
        Err(e @ LoadError::TooLarge { .. }) => {
            assert!(
                matches!(e, LoadError::TooLarge { width, height, .. } if (width, height) == (w, h)),
                "{e:?}"
            );
            let msg = e.to_string();
            assert!(
                msg.starts_with("<memory>: image too large: ")
                    && msg.contains(&format!("{w}x{h}"))
                    && msg.contains(&MAX_SIDE.to_string()),
                "{msg}"
            );
        }
        other => panic!("expected TooLarge for {w}x{h}, got {other:?}"),
    }
}

#[test]
fn png_declaring_60000_squared_is_refused() {
    assert_too_large(&png_declaring(60_000, 60_000), 60_000, 60_000);
    // One side over the limit, the area under it.
    assert_too_large(&png_declaring(1, MAX_SIDE + 1), 1, u64::from(MAX_SIDE) + 1);
    // Both sides under the limit, the area over it.
    assert_too_large(
        &png_declaring(MAX_SIDE, MAX_SIDE),
        MAX_SIDE.into(),
        MAX_SIDE.into(),
    );
    assert!(u64::from(MAX_SIDE) * u64::from(MAX_SIDE) > MAX_TEXELS);
}

#[test]
fn images_at_the_limits_still_load() {
    let t = load_table_from_memory(&png(4, 4), LoadOptions::default()).unwrap();
    assert_eq!((t.width(), t.height(), t.channels()), (4, 4, 3));
    // A long thin image within both limits: refused only for its data, which is missing.
    let e =
        load_table_from_memory(&png_declaring(MAX_SIDE, 4), LoadOptions::default()).unwrap_err();
    assert!(matches!(e, LoadError::Decode { .. }), "{e}");
}

#[test]
fn jpeg_declaring_60000_squared_is_refused() {
    let img = image::RgbImage::from_pixel(8, 8, image::Rgb([10, 20, 30]));
    let mut jpeg = Vec::new();
    image::DynamicImage::ImageRgb8(img)
        .write_to(
            &mut std::io::Cursor::new(&mut jpeg),
            image::ImageFormat::Jpeg,
        )
        .unwrap();
    // The baseline frame header (SOF0): marker, length (2), precision (1), height, width.
    let i = jpeg.windows(2).position(|w| w == [0xff, 0xc0]).unwrap();
    jpeg[i + 5..i + 7].copy_from_slice(&60_000u16.to_be_bytes());
    jpeg[i + 7..i + 9].copy_from_slice(&60_000u16.to_be_bytes());
    assert_too_large(&jpeg, 60_000, 60_000);
}

/// The grey (`Y`) EXR the writer makes, with its `dataWindow` set to `0..=max` on both axes.
fn grey_exr_declaring(max: i32) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.exr");
    let t = proctex_tables::Table::new(2, 2, 1, vec![0.0, 0.25, 0.5, 1.0]).unwrap();
    proctex_tables::write::write_exr(&path, t.as_raster()).unwrap();
    let mut bytes = std::fs::read(&path).unwrap();
    let key = b"dataWindow\0box2i\0";
    let at = bytes.windows(key.len()).position(|w| w == key).unwrap() + key.len() + 4;
    for (k, v) in [0, 0, max, max].iter().enumerate() {
        bytes[at + 4 * k..at + 4 * k + 4].copy_from_slice(&v.to_le_bytes());
    }
    bytes
}

#[test]
fn grey_exr_declaring_60000_squared_is_refused() {
    assert_too_large(&grey_exr_declaring(59_999), 60_000, 60_000);
    // The unpatched file still loads through the same path.
    let t = load_table_from_memory(&grey_exr_declaring(1), LoadOptions::default()).unwrap();
    assert_eq!((t.width(), t.height(), t.channels()), (2, 2, 1));
}

#[test]
fn rgb_exr_declaring_60000_squared_is_refused() {
    let img = image::Rgb32FImage::from_pixel(2, 2, image::Rgb([0.5, 1.0, 2.0]));
    let mut bytes = Vec::new();
    image::DynamicImage::ImageRgb32F(img)
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::OpenExr,
        )
        .unwrap();
    let key = b"dataWindow\0box2i\0";
    let at = bytes.windows(key.len()).position(|w| w == key).unwrap() + key.len() + 4;
    for (k, v) in [0i32, 0, 59_999, 59_999].iter().enumerate() {
        bytes[at + 4 * k..at + 4 * k + 4].copy_from_slice(&v.to_le_bytes());
    }
    assert_too_large(&bytes, 60_000, 60_000);
}

#[cfg(unix)]
#[test]
fn devices_are_not_read() {
    // `/dev/zero` never ends: reading it would exhaust memory. A graph's `image` node may
    // name any path, so the loader refuses anything but a regular file.
    let e = proctex_tables::load::load_table("/dev/zero", LoadOptions::default()).unwrap_err();
    assert!(matches!(e, LoadError::Io { .. }), "{e:?}");
    assert!(e.to_string().contains("not a regular file"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let e = proctex_tables::load::load_table(dir.path(), LoadOptions::default()).unwrap_err();
    assert!(matches!(e, LoadError::Io { .. }), "{e:?}");
}
