//! `proctex bake` and `proctex resample`, run as a user runs them, plus the library checks
//! behind them (tileable seams, roughness formula, resampling identities).

mod common;
use common::{assert_clean_failure, decode, files_in, proctex, stderr, Png};

use std::path::Path;
use std::process::Output;

use proctex::graph::render::render_with;
use proctex::textures::render::RenderSpec;

fn encode_grey(path: &Path, w: u32, h: u32, bytes: &[u8]) {
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(png::BitDepth::Eight);
    let mut wr = enc.write_header().unwrap();
    wr.write_image_data(bytes).unwrap();
}

fn bake(args: &[&str]) -> Output {
    let mut all = vec!["bake"];
    all.extend_from_slice(args);
    all.push("--quiet");
    let o = proctex(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

const SET: [&str; 7] = [
    "albedo.png",
    "h.png",
    "height.png",
    "kd.png",
    "ks.png",
    "normal.png",
    "roughness.png",
];

#[test]
fn bake_writes_every_map_with_its_size_and_depth() {
    let tmp = tempfile::tempdir().unwrap();
    // A folder two levels down that does not exist yet: created.
    let dir = tmp.path().join("out/pebbles");
    bake(&["pebbles", "-o", dir.to_str().unwrap(), "--size", "24"]);
    assert_eq!(files_in(&dir), SET, "exactly the set, no staging left");
    use png::{BitDepth as B, ColorType as C};
    let expect = [
        ("albedo.png", B::Eight, C::Rgb),
        ("height.png", B::Sixteen, C::Grayscale),
        ("normal.png", B::Eight, C::Rgb),
        ("kd.png", B::Eight, C::Grayscale),
        ("ks.png", B::Eight, C::Grayscale),
        ("h.png", B::Sixteen, C::Grayscale),
        ("roughness.png", B::Eight, C::Grayscale),
    ];
    for (name, depth, color) in expect {
        let p = decode(&dir.join(name));
        assert_eq!((p.width, p.height), (24, 24), "{name}");
        assert_eq!((p.depth, p.color), (depth, color), "{name}");
        let first = p.bytes[0];
        assert!(p.bytes.iter().any(|&b| b != first), "{name} is flat");
    }
    // kd = 0.45 + 0.35·height stays inside [0.45, 0.8].
    let kd = decode(&dir.join("kd.png"));
    assert!(
        kd.bytes.iter().all(|&b| (114..=205).contains(&b)),
        "kd out of its range"
    );
    // roughness = (2/(h+2))^¼ with h = 8 + 60·height ∈ [8, 68]: r ∈ [0.4111, 0.6687].
    let r = decode(&dir.join("roughness.png"));
    assert!(r.bytes.iter().all(|&b| (105..=171).contains(&b)));
    // Printed report lists every file.
    let o = proctex(&[
        "bake",
        "checker",
        "-o",
        dir.join("c").to_str().unwrap(),
        "--size",
        "8",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("albedo.png (output 'color')"), "{text}");
    assert!(text.contains("skipped height.png"), "{text}");
    assert_eq!(files_in(&dir.join("c")), ["albedo.png"]);
}

#[test]
fn height_exr_on_request() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    bake(&[
        "pebbles",
        "-o",
        d.to_str().unwrap(),
        "--size",
        "8",
        "--height-format",
        "exr",
    ]);
    assert!(d.join("height.exr").is_file());
    assert!(!d.join("height.png").exists());
    // An OpenEXR file (magic 0x762f3101) holding 8·8 floats at least.
    let bytes = std::fs::read(d.join("height.exr")).unwrap();
    assert_eq!(&bytes[..4], &[0x76, 0x2f, 0x31, 0x01]);
    assert!(bytes.len() > 8 * 8 * 4);
}

#[test]
fn directx_normal_map_is_opengl_with_green_inverted() {
    let tmp = tempfile::tempdir().unwrap();
    let (gl, dx) = (tmp.path().join("gl"), tmp.path().join("dx"));
    for (d, conv) in [(&gl, "opengl"), (&dx, "directx")] {
        let d = d.to_str().unwrap();
        bake(&[
            "pebbles",
            "-o",
            d,
            "--size",
            "32",
            "--normal",
            conv,
            "--strength",
            "0.1",
        ]);
    }
    let a = decode(&gl.join("normal.png")).bytes;
    let b = decode(&dx.join("normal.png")).bytes;
    assert_eq!(a.len(), b.len());
    let mut tilted = 0;
    for (p, q) in a.chunks_exact(3).zip(b.chunks_exact(3)) {
        assert_eq!((p[0], p[2]), (q[0], q[2]), "red and blue agree");
        // Codes round half up: OpenGL g = ⌊255(½ + a) + ½⌋, DirectX g' = ⌊255(½ − a) + ½⌋
        // with a = n_y/2, so g + g' = 255 except when 255·a is a whole number (the flat
        // n_y = 0 texels), where both are 128.
        let sum = p[1] as u32 + q[1] as u32;
        assert!(
            sum == 255 || (sum == 256 && p[1] == 128),
            "{} {}",
            p[1],
            q[1]
        );
        if p[1] != 128 {
            tilted += 1;
        }
    }
    assert!(tilted > a.len() / 6, "the map has slopes to compare");
}

/// Renders output `name` of pebbles over the window `w`, 32×32 (dyadic points, exact in f32),
/// compiled tileable or not.
fn pebbles_window(name: &str, w: [f32; 4], tileable: bool) -> Vec<f32> {
    pebbles_window_with(name, w, tileable, false)
}

/// [`pebbles_window`], filtered over the pixel footprint when `filtered`.
fn pebbles_window_with(name: &str, w: [f32; 4], tileable: bool, filtered: bool) -> Vec<f32> {
    let doc = proctex::presets::find("pebbles")
        .unwrap()
        .document()
        .unwrap();
    let g = proctex::Graph::compile_with(
        &doc,
        &proctex::graph::CompileOptions {
            tileable,
            ..Default::default()
        },
    )
    .unwrap();
    let out = g.output(Some(name)).unwrap();
    let spec = RenderSpec {
        window: w,
        ..RenderSpec::new(32, 32, out.program.channels())
    };
    render_with(out, &spec, filtered, &|_, _| {}).data
}

#[test]
fn pebbles_tiles_bit_for_bit() {
    for name in ["color", "height", "kd", "ks", "h"] {
        let base = pebbles_window(name, [0.0, 0.0, 1.0, 1.0], true);
        // The periodic continuation: the next tile right, up, and diagonally.
        for w in [
            [1.0, 0.0, 2.0, 1.0],
            [0.0, 1.0, 1.0, 2.0],
            [-1.0, -1.0, 0.0, 0.0],
        ] {
            let next = pebbles_window(name, w, true);
            assert!(
                base.iter()
                    .zip(&next)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "{name} differs over the window {w:?}"
            );
        }
    }
    // And across the seam the height has no jump: the wrap difference is no bigger than the
    // largest difference between neighbouring columns inside the tile.
    let h = pebbles_window("height", [0.0, 0.0, 1.0, 1.0], true);
    let (mut inner, mut wrap) = (0f32, 0f32);
    for y in 0..32 {
        for x in 0..31 {
            inner = inner.max((h[y * 32 + x + 1] - h[y * 32 + x]).abs());
        }
        wrap = wrap.max((h[y * 32] - h[y * 32 + 31]).abs());
    }
    assert!(wrap <= inner, "seam {wrap} > interior {inner}");
    // Without the option the same graph does not repeat: the test can see a seam.
    let plain = pebbles_window("height", [0.0, 0.0, 1.0, 1.0], false);
    let next = pebbles_window("height", [1.0, 0.0, 2.0, 1.0], false);
    assert_ne!(plain, next);
}

#[test]
fn baked_tileable_height_matches_its_periodic_continuation() {
    // The baked 16-bit height equals a render of the next tile over, code for code.
    let tmp = tempfile::tempdir().unwrap();
    bake(&[
        "pebbles",
        "-o",
        tmp.path().to_str().unwrap(),
        "--size",
        "32",
        "--tileable",
    ]);
    let got = decode(&tmp.path().join("height.png")).bytes;
    let next = pebbles_window("height", [1.0, 1.0, 2.0, 2.0], true);
    let codes: Vec<u8> = next
        .iter()
        .flat_map(|&v| ((v.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16).to_be_bytes())
        .collect();
    assert_eq!(got, codes);
}

#[test]
fn a_filtered_tileable_bake_is_the_filtered_render_and_still_tiles() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = |k: &str| tmp.path().join(k).to_str().unwrap().to_string();
    for (k, extra) in [("point", None), ("filtered", Some("--footprint"))] {
        let d = dir(k);
        let mut args = vec!["pebbles", "-o", &d, "--size", "32", "--tileable"];
        args.extend(extra);
        bake(&args);
    }
    let got = decode(&tmp.path().join("filtered/height.png")).bytes;
    // The next tile over, filtered: the same codes, so the filtered set tiles too.
    let next = pebbles_window_with("height", [1.0, 1.0, 2.0, 2.0], true, true);
    let codes: Vec<u8> = next
        .iter()
        .flat_map(|&v| ((v.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16).to_be_bytes())
        .collect();
    assert_eq!(got, codes);
    assert_ne!(got, decode(&tmp.path().join("point/height.png")).bytes);
}

#[test]
fn untileable_graph_is_refused_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("m");
    let o = proctex(&[
        "bake",
        "marble",
        "-o",
        d.to_str().unwrap(),
        "--tileable",
        "-q",
    ]);
    assert_clean_failure(&o, "tileable");
    assert!(stderr(&o).contains("strata"), "{}", stderr(&o));
    assert!(!d.exists());
}

/// The normal at texel column `x` (row `y`, top first) of a decoded 16-bit height, with the
/// left/right neighbours read through `wrap` (true) or clamped.
fn predicted_normal(h: &[f64], n: usize, x: usize, y: usize, s: f64, wrap: bool) -> [f64; 3] {
    let at = |x: i64, y: i64| {
        let f = |c: i64| {
            if wrap {
                c.rem_euclid(n as i64) as usize
            } else {
                c.clamp(0, n as i64 - 1) as usize
            }
        };
        h[f(y) * n + f(x)]
    };
    let (xi, yi) = (x as i64, y as i64);
    let dx = 0.5 * (at(xi + 1, yi) - at(xi - 1, yi));
    // v (and j) grow upwards: the row above is y − 1.
    let dy = 0.5 * (at(xi, yi - 1) - at(xi, yi + 1));
    let v = [-s * dx, -s * dy, 1.0];
    let l = (v[0] * v[0] + v[1] * v[1] + 1.0).sqrt();
    [v[0] / l, v[1] / l, v[2] / l]
}

#[test]
fn tileable_normal_map_wraps_and_plain_one_clamps() {
    let n = 32;
    let strength = 0.1;
    let tmp = tempfile::tempdir().unwrap();
    for tileable in [true, false] {
        let d = tmp.path().join(if tileable { "t" } else { "p" });
        let ds = d.to_str().unwrap();
        let s = strength.to_string();
        let mut args = vec![
            "pebbles",
            "-o",
            ds,
            "--size",
            "32",
            "--strength",
            s.as_str(),
        ];
        if tileable {
            args.push("--tileable");
        }
        bake(&args);
        let hp = decode(&d.join("height.png"));
        let h: Vec<f64> = hp
            .bytes
            .chunks_exact(2)
            .map(|b| u16::from_be_bytes([b[0], b[1]]) as f64 / 65535.0)
            .collect();
        let nm = decode(&d.join("normal.png")).bytes;
        let s_texel = strength * n as f64;
        let (mut err_wrap, mut err_clamp) = (0f64, 0f64);
        for y in 0..n {
            for x in [0, n - 1] {
                let code = &nm[(y * n + x) * 3..][..3];
                let got: Vec<f64> = code.iter().map(|&c| c as f64 / 255.0 * 2.0 - 1.0).collect();
                for (wrap, err) in [(true, &mut err_wrap), (false, &mut err_clamp)] {
                    let p = predicted_normal(&h, n, x, y, s_texel, wrap);
                    for k in 0..3 {
                        *err = err.max((got[k] - p[k]).abs());
                    }
                }
            }
        }
        // One 8-bit code is 2/255 ≈ 0.0078 in n.
        if tileable {
            assert!(err_wrap < 0.005, "tileable edge normals: {err_wrap}");
            assert!(err_clamp > 0.05, "the wrap must matter at this strength");
        } else {
            assert!(err_clamp < 0.005, "plain edge normals: {err_clamp}");
        }
    }
}

#[test]
fn failed_bakes_leave_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    // Unknown preset: the folder is not created.
    let d = tmp.path().join("new");
    let o = proctex(&["bake", "nope", "-o", d.to_str().unwrap(), "--quiet"]);
    assert_clean_failure(&o, "no preset or file named 'nope'");
    assert!(!d.exists());
    // A target that is a file.
    let f = tmp.path().join("file");
    std::fs::write(&f, b"x").unwrap();
    let o = proctex(&["bake", "pebbles", "-o", f.to_str().unwrap(), "--size", "8"]);
    assert_clean_failure(&o, "not a folder");
    // A failure on the last file (a folder stands where h.png goes): every file already
    // moved is taken back and the staging folder removed.
    let d = tmp.path().join("busy");
    std::fs::create_dir_all(d.join("h.png")).unwrap();
    let o = proctex(&[
        "bake",
        "pebbles",
        "-o",
        d.to_str().unwrap(),
        "--size",
        "8",
        "-q",
    ]);
    assert_clean_failure(&o, "h.png");
    assert_eq!(files_in(&d), ["h.png"]);
    // A graph output of the wrong kind is refused before anything is written.
    let g = tmp.path().join("bad.toml");
    std::fs::write(
        &g,
        "format = \"proctex/1\"\ndescription = \"x\"\n[nodes.c]\ntype = \"mix\"\na = \"#000000\"\n\
         b = \"#ffffff\"\nt = 0.5\n[outputs.height]\nnode = \"c\"\n",
    )
    .unwrap();
    let d = tmp.path().join("bad");
    let o = proctex(&["bake", g.to_str().unwrap(), "-o", d.to_str().unwrap(), "-q"]);
    assert_clean_failure(&o, "scalar");
    assert!(!d.exists());
}

#[test]
fn roughness_follows_walter_et_al() {
    use proctex::bake::roughness_from_shininess as r;
    // α = √(2/(h+2)), r = √α.
    assert_eq!(r(0.0), 1.0);
    assert!((r(98.0) - 0.02f32.sqrt().sqrt()).abs() < 1e-6);
    assert!((r(1000.0) - 0.2114).abs() < 1e-4);
    assert_eq!(r(-5.0), 1.0);
    assert_eq!(r(f32::NAN), 1.0);
    // Phong ↔ Beckmann: h = 2/α² − 2.
    for h in [1.0f32, 10.0, 100.0, 500.0] {
        let a = r(h) * r(h);
        assert!((2.0 / (a * a) - 2.0 - h).abs() / h < 1e-4);
    }
}

const TINY: [u8; 12] = [0, 255, 40, 200, 17, 128, 90, 230, 255, 3, 64, 180];

fn tiny(dir: &Path) -> std::path::PathBuf {
    let p = dir.join("tiny.png");
    encode_grey(&p, 4, 3, &TINY);
    p
}

fn resample(input: &Path, out: &Path, size: &str, filter: &str) -> Png {
    let o = proctex(&[
        "resample",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        size,
        "--filter",
        filter,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    decode(out)
}

#[test]
fn nearest_at_2x_reproduces_texel_blocks() {
    let tmp = tempfile::tempdir().unwrap();
    let p = resample(
        &tiny(tmp.path()),
        &tmp.path().join("n.png"),
        "8x6",
        "nearest",
    );
    assert_eq!(
        (p.width, p.height, p.color),
        (8, 6, png::ColorType::Grayscale)
    );
    for y in 0..6 {
        for x in 0..8 {
            assert_eq!(p.bytes[y * 8 + x], TINY[(y / 2) * 4 + x / 2], "({x}, {y})");
        }
    }
}

#[test]
fn cubic_and_bilinear_reproduce_texels_at_texel_centres() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tiny(tmp.path());
    for filter in ["bilinear", "catmull-rom", "bspline"] {
        // At 3× output (3i + 1, 3j + 1) sits on input centre (i, j).
        let p = resample(&input, &tmp.path().join("c.png"), "12x9", filter);
        for j in 0..3 {
            for i in 0..4 {
                assert_eq!(
                    p.bytes[(3 * j + 1) * 12 + 3 * i + 1],
                    TINY[j * 4 + i],
                    "{filter}"
                );
            }
        }
        // And in between they interpolate: not a copy of nearest.
        let nearest: Vec<u8> = (0..9 * 12)
            .map(|k| TINY[(k / 12 / 3) * 4 + (k % 12) / 3])
            .collect();
        assert_ne!(p.bytes, nearest, "{filter}");
    }
    // Without the prefilter the B-spline would smooth: the prefilter is what interpolates.
    let t = proctex::tables::Table::new(4, 3, 1, TINY.iter().map(|&b| b as f32 / 255.0).collect())
        .unwrap();
    let s = proctex::tables::TableSampler::without_prefilter(
        t,
        proctex::tables::Interpolation::BSpline,
        proctex::tables::WrapMode::CLAMP,
    );
    let [u, v] = proctex::tables::Table::texel_center(1, 1, 4, 3);
    assert!((s.eval(u, v)[0] * 255.0 - 17.0).abs() > 1.0);
}

#[test]
fn resample_errors_are_one_line_and_leave_no_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o.png");
    let o = proctex(&[
        "resample",
        "missing.png",
        "-o",
        out.to_str().unwrap(),
        "--size",
        "4",
    ]);
    assert_clean_failure(&o, "missing.png");
    let junk = tmp.path().join("junk.png");
    std::fs::write(&junk, b"not an image").unwrap();
    let o = proctex(&[
        "resample",
        junk.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "4",
    ]);
    assert_clean_failure(&o, "junk.png");
    let input = tiny(tmp.path());
    let o = proctex(&[
        "resample",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "0x4",
    ]);
    assert_clean_failure(&o, "zero side");
    let o = proctex(&[
        "resample",
        input.to_str().unwrap(),
        "-o",
        tmp.path().join("o.jpg").to_str().unwrap(),
        "--size",
        "4",
    ]);
    assert_clean_failure(&o, "unsupported extension");
    assert_eq!(files_in(tmp.path()), ["junk.png", "tiny.png"]);
}
