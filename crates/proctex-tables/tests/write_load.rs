//! Tables written with the writers load back with the expected values: the conventions of
//! [`Table`] (top row first, linear values) and of the files agree end to end.

use proctex_tables::load::{load_table, LoadOptions};
use proctex_tables::write::{write_image, Depth, WriteOptions};
use proctex_tables::{ColorSpace, Table};

fn ramp(w: usize, h: usize, ch: usize) -> Table {
    Table::from_texels(w, h, ch, |i, j, o| {
        for (c, v) in o.iter_mut().enumerate() {
            *v = ((i * 7 + j * 13 + c * 5) % 23) as f32 / 22.0;
        }
    })
    .unwrap()
}

/// `t` written as a PNG of `depth` and `space`, and loaded back with the default options.
fn png_round_trip(t: &Table, depth: Depth, space: ColorSpace) -> Table {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.png");
    write_image(&path, t.as_raster(), WriteOptions { depth, space }).unwrap();
    load_table(&path, LoadOptions::default()).unwrap()
}

#[test]
fn sixteen_bit_height_png_round_trips() {
    let t = ramp(7, 5, 1);
    let back = png_round_trip(&t, Depth::Sixteen, ColorSpace::Linear);
    assert_eq!((back.width(), back.height(), back.channels()), (7, 5, 1));
    for (a, b) in t.data().iter().zip(back.data()) {
        assert!((a - b).abs() <= 0.5 / 65535.0 + 1e-7, "{a} vs {b}");
    }
}

#[test]
fn eight_bit_srgb_colour_png_round_trips_in_linear() {
    let t = ramp(4, 6, 3);
    let back = png_round_trip(&t, Depth::Eight, ColorSpace::Srgb);
    assert_eq!((back.width(), back.height(), back.channels()), (4, 6, 3));
    for j in 0..6 {
        for i in 0..4 {
            for c in 0..3 {
                let (a, b) = (t.texel(i, j)[c], back.texel(i, j)[c]);
                // Half an 8-bit step in sRGB is at most ~0.0045 in linear near 1.
                assert!((a - b).abs() < 5e-3, "texel ({i},{j}) c{c}: {a} vs {b}");
            }
        }
    }
}

#[test]
fn exr_round_trips_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("data.exr");
    let t = ramp(5, 3, 3).map(|v| v * 8.0 - 2.0);
    write_image(
        &path,
        t.as_raster(),
        WriteOptions {
            depth: Depth::Sixteen,
            space: ColorSpace::Linear,
        },
    )
    .unwrap();
    let back = load_table(&path, LoadOptions::default()).unwrap();
    assert_eq!((back.width(), back.height()), (5, 3));
    for j in 0..3 {
        for i in 0..5 {
            assert_eq!(&back.texel(i, j)[..3], t.texel(i, j), "texel ({i},{j})");
        }
    }
}

#[test]
fn grey_exr_written_by_the_writer_loads_back_exactly() {
    use proctex_tables::load::{load_table, LoadOptions};
    use proctex_tables::write::{write_exr, RasterRef};
    let dir = tempfile::tempdir().unwrap();
    for channels in [1usize, 2] {
        let (w, h) = (5usize, 3usize);
        let data: Vec<f32> = (0..w * h * channels)
            .map(|i| i as f32 * 0.37 - 2.0)
            .collect();
        let path = dir.path().join(format!("g{channels}.exr"));
        write_exr(
            &path,
            RasterRef {
                width: w,
                height: h,
                channels,
                data: &data,
            },
        )
        .unwrap();
        let t = load_table(&path, LoadOptions::default()).unwrap();
        assert_eq!((t.width(), t.height(), t.channels()), (w, h, channels));
        // Top row first in the file, as in memory: pixel (x, y) from the top.
        for y in 0..h {
            for x in 0..w {
                for c in 0..channels {
                    assert_eq!(
                        t.pixel(x, y)[c],
                        data[(y * w + x) * channels + c],
                        "({x}, {y}, {c})"
                    );
                }
            }
        }
    }
}

/// The encoder compresses tiles in parallel; the file must not depend on which finishes
/// first: it declares increasing order (so the encoder sorts the tiles) and a 512² image
/// (64 tiles) encodes to the same bytes every time.
#[test]
fn exr_bytes_do_not_depend_on_tile_completion_order() {
    use proctex_tables::write::encode_exr;
    use std::io::Cursor;
    let t = Table::from_texels(512, 512, 1, |i, j, o| {
        o[0] = (((i * 2654435761usize) ^ (j * 40503)) % 1000) as f32 / 999.0;
    })
    .unwrap();
    let encode = || {
        let mut c = Cursor::new(Vec::new());
        encode_exr(&mut c, t.as_raster()).unwrap();
        c.into_inner()
    };
    let first = encode();
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(&first), false).unwrap();
    assert_eq!(
        meta.headers[0].line_order,
        exr::meta::attribute::LineOrder::Increasing
    );
    for run in 0..8 {
        assert!(encode() == first, "encoding {run} differs from the first");
    }
    // In a one-thread pool the crate compresses on the caller's thread: the same bytes.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    assert!(one.install(encode) == first, "one thread differs");
}
