//! Writes `fuzz/graph.dict` from the node registry, one seed document per node type (every
//! parameter at its default or at its range's ends) into the graph corpora, and the binary
//! image seeds of `table_image`. Run from `fuzz/`:
//!
//! ```text
//! cargo run --example seeds
//! ```

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::Path;

use proctex_graph::registry::{self, DefaultValue, InputType, ParamKind};

fn main() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR"));
    write_dict(&fuzz.join("graph.dict"));
    write_node_documents(&fuzz.join("corpus"));
    write_images(&fuzz.join("corpus/table_image"));
    println!("wrote graph.dict, node documents and image seeds");
}

/// A libFuzzer dictionary entry: the value in double quotes with `"`, `\` and
/// non-printable bytes escaped as `\xNN`.
fn entry(v: &str) -> String {
    let mut s = String::from("\"");
    for b in v.bytes() {
        match b {
            b'"' | b'\\' => write!(s, "\\x{b:02X}").unwrap(),
            0x20..=0x7e => s.push(b as char),
            _ => write!(s, "\\x{b:02X}").unwrap(),
        }
    }
    s.push('"');
    s
}

fn write_dict(path: &Path) {
    let mut words: BTreeSet<String> = BTreeSet::new();
    // Structure of the format (TOML and JSON spellings).
    for w in [
        "format",
        "seed",
        "description",
        "nodes",
        "outputs",
        "type",
        "ref",
        "node",
        "range",
        "proctex/1",
        "=",
        "\"",
        "'",
        "{",
        "}",
        "[",
        "]",
        ",",
        ":",
        ".",
        "\n",
        "true",
        "false",
        "nan",
        "inf",
        "-inf",
        "1e30",
        "-1e30",
        "1e-30",
        "0x7fffffff",
        "18446744073709551615",
        "#",
        "\"\"\"",
        "'''",
        "[[",
        "]]",
        "{ ref = \"",
        "\" }",
        "format = \"proctex/1\"\n",
        "seed = ",
        "[nodes.",
        "[outputs.",
        "type = \"",
        "node = \"",
        "range = [",
        "\"type\":",
        "\"nodes\":",
        "\"outputs\":",
        "\"ref\":",
        "\"node\":",
        "\"format\": \"proctex/1\"",
        "{\"",
        "\":",
        "null",
        "#rrggbb",
        "#102030",
        "at",
        "color",
        "{ at = ",
        ", color = ",
    ] {
        words.insert(w.to_string());
    }
    for spec in registry::all() {
        words.insert(spec.name.to_string());
        words.insert(format!("type = \"{}\"", spec.name));
        words.insert(format!("\"{}\"", spec.name));
        for p in spec.params {
            words.insert(p.name.to_string());
            words.insert(format!("{} = ", p.name));
            words.insert(format!("\"{}\":", p.name));
            if let ParamKind::Choice(choices) = p.kind {
                for c in choices {
                    words.insert(format!("\"{c}\""));
                }
            }
            match p.kind {
                ParamKind::Number { min, max } => {
                    words.insert(num(min));
                    words.insert(num(max));
                }
                ParamKind::Integer { min, max } => {
                    words.insert(min.to_string());
                    words.insert(max.to_string());
                }
                _ => {}
            }
        }
    }
    let mut out = String::from(
        "# libFuzzer dictionary of the proctex graph format, generated from the node registry\n\
         # by `cargo run --example seeds` (fuzz/examples/seeds.rs). Do not edit by hand.\n",
    );
    for (i, w) in words.iter().enumerate() {
        writeln!(out, "w{i}={}", entry(w)).unwrap();
    }
    std::fs::write(path, out).unwrap();
}

fn num(v: f64) -> String {
    if v == f64::MAX {
        "inf".into()
    } else if v == f64::MIN {
        "-inf".into()
    } else if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.1}")
    } else {
        format!("{v:e}")
    }
}

/// The TOML text of a parameter's value: its default, else a value in range.
fn value(kind: &ParamKind, default: &DefaultValue, extreme: bool) -> Option<String> {
    Some(match (kind, default) {
        (ParamKind::Input(t), _) => match t {
            InputType::Color => "{ type = \"color_ramp\", input = { type = \"perlin\" } }".into(),
            _ => "{ type = \"perlin\", frequency = 3.0 }".into(),
        },
        (ParamKind::Number { max, .. }, _) if extreme => num(*max),
        (ParamKind::Integer { max, .. }, _) if extreme => max.to_string(),
        (_, DefaultValue::Number(v)) => num(*v),
        (_, DefaultValue::Integer(v)) => v.to_string(),
        (_, DefaultValue::Bool(b)) => b.to_string(),
        (_, DefaultValue::Choice(c)) => format!("\"{c}\""),
        (_, DefaultValue::Vector(v)) => format!(
            "[{}]",
            v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
        ),
        (ParamKind::Number { min, max }, _) => num(min.max(-1.0).min(*max).max(*min)),
        (ParamKind::Integer { min, max }, _) => (*min).max(1).min(*max).to_string(),
        (ParamKind::Bool, _) => "true".into(),
        (ParamKind::Choice(c), _) => format!("\"{}\"", c.first()?),
        (ParamKind::Vector { len, min, max, .. }, _) => {
            let x = num(0.5f64.clamp(*min, *max));
            format!("[{}]", vec![x; *len].join(", "))
        }
        (ParamKind::VectorList, _) => "[[0.5, 1.0, 1.5], [2, 3, 4, 5]]".into(),
        (ParamKind::Stops, _) => {
            "[{ at = 0.0, color = \"#102030\" }, { at = 1, color = [0.5, 0.25, 1e-3] }]".into()
        }
        (ParamKind::Text, _) => "\"/nonexistent/proctex-fuzz.png\"".into(),
    })
}

fn write_node_documents(corpus: &Path) {
    for dir in ["graph_toml", "graph_json"] {
        std::fs::create_dir_all(corpus.join(dir)).unwrap();
    }
    for spec in registry::all() {
        for extreme in [false, true] {
            let mut text = String::from("format = \"proctex/1\"\nseed = 3\n\n[nodes.n]\n");
            writeln!(text, "type = \"{}\"", spec.name).unwrap();
            for p in spec.params {
                let required = p.default == DefaultValue::Required;
                let input = matches!(p.kind, ParamKind::Input(_));
                if required || input || !matches!(p.default, DefaultValue::Absent) || extreme {
                    if let Some(v) = value(&p.kind, &p.default, extreme) {
                        writeln!(text, "{} = {v}", p.name).unwrap();
                    }
                }
            }
            text.push_str("\n[outputs.out]\nnode = \"n\"\n");
            let tag = if extreme { "max" } else { "default" };
            let name = format!("node_{}_{tag}", spec.name);
            std::fs::write(
                corpus.join("graph_toml").join(format!("{name}.toml")),
                &text,
            )
            .unwrap();
            // The JSON seed of the same document, through the library's own reader.
            if !extreme {
                if let Ok(doc) = proctex_graph::parse(&text, None) {
                    let json = toml_to_json(&doc.to_toml());
                    std::fs::write(corpus.join("graph_json").join(format!("{name}.json")), json)
                        .unwrap();
                }
            }
        }
    }
}

fn toml_to_json(text: &str) -> String {
    let v: toml::Value = toml::from_str(text).unwrap();
    serde_json::to_string_pretty(&v).unwrap()
}

fn png(w: u32, h: u32, color: png::ColorType, depth: png::BitDepth, data: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut enc = png::Encoder::new(&mut bytes, w, h);
    enc.set_color(color);
    enc.set_depth(depth);
    enc.write_header().unwrap().write_image_data(data).unwrap();
    bytes
}

/// Overwrites the IHDR width and height of a PNG (and its CRC).
fn png_declaring(mut bytes: Vec<u8>, w: u32, h: u32) -> Vec<u8> {
    bytes[16..20].copy_from_slice(&w.to_be_bytes());
    bytes[20..24].copy_from_slice(&h.to_be_bytes());
    let crc = crc32(&bytes[12..29]);
    bytes[29..33].copy_from_slice(&crc.to_be_bytes());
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

fn write_images(dir: &Path) {
    use png::{BitDepth as D, ColorType as C};
    std::fs::create_dir_all(dir).unwrap();
    // Every file gets a leading option byte (the target's colour-space choice).
    let put = |name: &str, opt: u8, bytes: &[u8]| {
        let mut v = vec![opt];
        v.extend_from_slice(bytes);
        std::fs::write(dir.join(name), v).unwrap();
    };
    let ramp: Vec<u8> = (0..=255u8).collect();
    put("png_rgb8.png", 0, &png(4, 4, C::Rgb, D::Eight, &ramp[..48]));
    put(
        "png_rgba8.png",
        1,
        &png(4, 4, C::Rgba, D::Eight, &ramp[..64]),
    );
    put(
        "png_grey8.png",
        2,
        &png(4, 4, C::Grayscale, D::Eight, &ramp[..16]),
    );
    put(
        "png_greya8.png",
        0,
        &png(4, 2, C::GrayscaleAlpha, D::Eight, &ramp[..16]),
    );
    put(
        "png_grey16.png",
        0,
        &png(4, 4, C::Grayscale, D::Sixteen, &ramp[..32]),
    );
    put(
        "png_rgb16.png",
        1,
        &png(2, 2, C::Rgb, D::Sixteen, &ramp[..24]),
    );
    put(
        "png_rgba16.png",
        2,
        &png(2, 2, C::Rgba, D::Sixteen, &ramp[..32]),
    );
    put(
        "png_grey1.png",
        0,
        &png(8, 2, C::Grayscale, D::One, &[0b1010_0101, 0xf0]),
    );
    let small = png(4, 4, C::Rgb, D::Eight, &ramp[..48]);
    put("png_truncated.png", 0, &small[..40]);
    put("png_header_only.png", 0, &small[..33]);
    put(
        "png_60000x60000.png",
        0,
        &png_declaring(small.clone(), 60_000, 60_000),
    );
    put(
        "png_1x2000000000.png",
        0,
        &png_declaring(small.clone(), 1, 2_000_000_000),
    );
    put("png_0x4.png", 0, &png_declaring(small, 0, 4));
    put("empty.bin", 0, b"");

    // JPEG, EXR and others through the image crate's encoders.
    let rgb = image::RgbImage::from_fn(8, 8, |x, y| {
        image::Rgb([(x * 32) as u8, (y * 32) as u8, 77])
    });
    let mut jpeg = Vec::new();
    image::DynamicImage::ImageRgb8(rgb.clone())
        .write_to(
            &mut std::io::Cursor::new(&mut jpeg),
            image::ImageFormat::Jpeg,
        )
        .unwrap();
    put("jpeg_rgb.jpg", 0, &jpeg);
    put("jpeg_truncated.jpg", 0, &jpeg[..jpeg.len() / 2]);
    // The SOF0 frame header's height and width (big-endian u16s after precision).
    let mut big = jpeg.clone();
    if let Some(i) = big.windows(2).position(|w| w == [0xff, 0xc0]) {
        big[i + 5..i + 7].copy_from_slice(&60_000u16.to_be_bytes());
        big[i + 7..i + 9].copy_from_slice(&60_000u16.to_be_bytes());
    }
    put("jpeg_60000x60000.jpg", 0, &big);
    let grey = image::GrayImage::from_fn(8, 8, |x, y| image::Luma([(x * y * 4) as u8]));
    let mut jpeg_grey = Vec::new();
    image::DynamicImage::ImageLuma8(grey)
        .write_to(
            &mut std::io::Cursor::new(&mut jpeg_grey),
            image::ImageFormat::Jpeg,
        )
        .unwrap();
    put("jpeg_grey.jpg", 1, &jpeg_grey);
    let rgbf =
        image::Rgb32FImage::from_fn(4, 4, |x, y| image::Rgb([x as f32, y as f32 * 0.5, -1.0]));
    let mut exr_rgb = Vec::new();
    image::DynamicImage::ImageRgb32F(rgbf)
        .write_to(
            &mut std::io::Cursor::new(&mut exr_rgb),
            image::ImageFormat::OpenExr,
        )
        .unwrap();
    put("exr_rgb.exr", 0, &exr_rgb);
    put("exr_truncated.exr", 0, &exr_rgb[..exr_rgb.len().min(60)]);
    put(
        "exr_magic_only.exr",
        0,
        &[0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0],
    );

    // The writer's grey EXR (`Y`, and `Y` + `A`) through proctex-tables.
    let t = proctex_tables::Table::new(3, 2, 1, vec![0.0, 0.5, 1.0, -2.0, 1e30, f32::NAN]).unwrap();
    let tmp = std::env::temp_dir().join(format!("proctex-fuzz-seed-{}.exr", std::process::id()));
    if proctex_tables::write::write_exr(&tmp, t.as_raster()).is_ok() {
        let bytes = std::fs::read(&tmp).unwrap();
        put("exr_grey.exr", 0, &bytes);
        put("exr_grey_truncated.exr", 0, &bytes[..bytes.len() * 2 / 3]);
        // The dataWindow box (4 × i32 after the attribute name, type and size) set to
        // 0..=59999 on both axes.
        let mut big = bytes.clone();
        let key = b"dataWindow\0box2i\0";
        if let Some(i) = big.windows(key.len()).position(|w| w == key) {
            let at = i + key.len() + 4;
            for (k, v) in [0i32, 0, 59_999, 59_999].iter().enumerate() {
                big[at + 4 * k..at + 4 * k + 4].copy_from_slice(&v.to_le_bytes());
            }
        }
        put("exr_grey_60000x60000.exr", 0, &big);
        let _ = std::fs::remove_file(&tmp);
    }
    let ya =
        proctex_tables::Table::new(2, 2, 2, vec![0.1, 1.0, 0.2, 0.5, 0.3, 0.0, 0.4, 1.0]).unwrap();
    let tmp = std::env::temp_dir().join(format!("proctex-fuzz-seed-ya-{}.exr", std::process::id()));
    if proctex_tables::write::write_exr(&tmp, ya.as_raster()).is_ok() {
        put("exr_grey_alpha.exr", 0, &std::fs::read(&tmp).unwrap());
        let _ = std::fs::remove_file(&tmp);
    }
}
