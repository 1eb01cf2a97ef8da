//! The command-line tool, run as a user runs it.

mod common;
use common::{assert_clean_failure, decode, files_in, proctex, stderr};

use std::process::Output;
use std::time::Instant;

fn proctex_stdin(args: &[&str], input: &[u8]) -> Output {
    common::proctex_with_stdin(args, input, None)
}

#[test]
fn renders_a_valid_png_of_the_requested_size() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("marble.png");
    let o = proctex(&[
        "render",
        "marble",
        "-o",
        out.to_str().unwrap(),
        "--size",
        "64x40",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let common::Png {
        width: w,
        height: h,
        depth,
        color,
        bytes,
    } = decode(&out);
    assert_eq!(
        (w, h, depth, color),
        (64, 40, png::BitDepth::Eight, png::ColorType::Rgb)
    );
    // Marble is mostly light stone with darker veins: bright mean, some dark pixels.
    let mean = bytes.iter().map(|b| f64::from(*b)).sum::<f64>() / bytes.len() as f64;
    assert!(mean > 150.0, "mean {mean}");
    assert!(bytes.iter().any(|b| *b < 140), "no vein");
    assert_eq!(files_in(dir.path()), vec!["marble.png"]);
}

#[test]
fn sixteen_bit_png_and_exr() {
    let dir = tempfile::tempdir().unwrap();
    let png16 = dir.path().join("d.png");
    let o = proctex(&[
        "render",
        "clouds",
        "--output",
        "density",
        "-o",
        png16.to_str().unwrap(),
        "--size",
        "16",
        "--depth",
        "16",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let common::Png {
        width: w,
        height: h,
        depth,
        color,
        ..
    } = decode(&png16);
    assert_eq!(
        (w, h, depth, color),
        (16, 16, png::BitDepth::Sixteen, png::ColorType::Grayscale)
    );
    let exr = dir.path().join("c.exr");
    let o = proctex(&[
        "render",
        "clouds",
        "-o",
        exr.to_str().unwrap(),
        "--size",
        "16",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&exr).unwrap();
    assert_eq!(
        &bytes[..4],
        &[0x76, 0x2f, 0x31, 0x01],
        "OpenEXR magic number"
    );
}

#[test]
fn presets_are_listed_and_shown() {
    let o = proctex(&["presets"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    for name in ["marble", "wood", "clouds", "checker"] {
        assert!(
            text.lines()
                .any(|l| l.starts_with(name) && l.len() > name.len() + 5),
            "{name}: {text}"
        );
    }
    let o = proctex(&["show", "marble"]);
    assert!(String::from_utf8(o.stdout)
        .unwrap()
        .contains("format = \"proctex/1\""));
}

#[test]
fn shown_preset_piped_to_render_gives_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    let b = dir.path().join("b.png");
    let shown = proctex(&["show", "marble"]).stdout;
    let o = proctex(&[
        "render",
        "marble",
        "-o",
        a.to_str().unwrap(),
        "--size",
        "48",
    ]);
    assert!(o.status.success());
    let o = proctex_stdin(
        &["render", "-", "-o", b.to_str().unwrap(), "--size", "48"],
        &shown,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

/// The file's bytes, not only its pixels: the EXR writer compresses its 64² tiles in
/// parallel (20 tiles here) and must still write them in one order.
#[test]
fn thread_count_does_not_change_the_bytes() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["png", "exr"] {
        let a = dir.path().join(format!("a.{ext}"));
        let b = dir.path().join(format!("b.{ext}"));
        for (path, threads) in [(&a, "1"), (&b, "2")] {
            let o = proctex(&[
                "render",
                "marble",
                "-o",
                path.to_str().unwrap(),
                "--size",
                "320x256",
                "--threads",
                threads,
            ]);
            assert!(o.status.success(), "{}", stderr(&o));
        }
        assert!(
            std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
            "{ext}: one and two threads wrote different bytes"
        );
    }
}

#[test]
fn failures_are_one_line_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A folder that does not exist.
    let missing = d.join("nope").join("x.png");
    assert_clean_failure(
        &proctex(&["render", "marble", "-o", missing.to_str().unwrap()]),
        "does not exist",
    );
    // An unknown preset.
    let out = d.join("x.png");
    assert_clean_failure(
        &proctex(&["render", "marbel", "-o", out.to_str().unwrap()]),
        "no preset or file named 'marbel'",
    );
    // An invalid file, over an existing image: the image survives untouched.
    std::fs::write(&out, b"precious").unwrap();
    let bad = d.join("bad.toml");
    std::fs::write(&bad, "format = \"proctex/1\"\n[nodes.n]\ntype = \"perlin\"\nfrequency = -1\n[outputs.c]\nnode = \"n\"\n").unwrap();
    let o = proctex(&["render", bad.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_clean_failure(
        &o,
        "bad.toml:4:13: node 'n', key 'frequency': value -1 is out of range",
    );
    assert_eq!(std::fs::read(&out).unwrap(), b"precious");
    // An unsupported extension.
    assert_clean_failure(
        &proctex(&["render", "marble", "-o", d.join("x.bmp").to_str().unwrap()]),
        "unsupported extension",
    );
    assert_eq!(
        files_in(d),
        vec!["bad.toml", "x.png"],
        "a temporary file was left behind"
    );
}

#[test]
fn huge_sizes_fail_fast_with_the_memory_needed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big.png");
    let start = Instant::now();
    let o = proctex(&[
        "render",
        "marble",
        "-o",
        out.to_str().unwrap(),
        "--size",
        "100000x100000",
    ]);
    assert_clean_failure(&o, "would need 139.7 GiB of memory; the limit is 8.0 GiB");
    assert!(start.elapsed().as_secs_f64() < 5.0);
    assert_clean_failure(
        &proctex(&[
            "render",
            "marble",
            "-o",
            out.to_str().unwrap(),
            "--size",
            "0x10",
        ]),
        "zero side",
    );
    assert!(!out.exists());
}

#[test]
fn sample_prints_round_tripping_values() {
    let o = proctex_stdin(&["sample", "marble"], b"0.25 0.5\n0.5 0.5 0 0\n\n1 2 3\n");
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3);
    // Each value parses back to exactly the library's f32.
    let doc = proctex::parse(proctex::presets::find("marble").unwrap().text, None).unwrap();
    let g = proctex::Graph::compile(&doc).unwrap();
    let p = &g.output(None).unwrap().program;
    for (line, q) in lines.iter().zip([
        [0.25, 0.5, 0.0, 0.0],
        [0.5, 0.5, 0.0, 0.0],
        [1.0, 2.0, 3.0, 0.0],
    ]) {
        let got: Vec<f32> = line
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        let want = p.eval_point(q);
        assert_eq!(
            got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            want.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
    assert_clean_failure(
        &proctex_stdin(&["sample", "marble"], b"0.1 zebra\n"),
        "stdin line 1",
    );
    assert_clean_failure(
        &proctex_stdin(&["sample", "marble", "--output", "nope"], b"0 0\n"),
        "no output named 'nope' (valid: color)",
    );
}

#[test]
fn validate_and_nodes() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("g.toml");
    std::fs::write(&f, proctex::presets::find("wood").unwrap().text).unwrap();
    let o = proctex(&["validate", f.to_str().unwrap()]);
    assert!(o.status.success());
    assert!(String::from_utf8(o.stdout).unwrap().starts_with("ok: "));
    std::fs::write(
        &f,
        "format = \"proctex/1\"\n[nodes.a]\ntype = \"noise\"\n[outputs.c]\nnode = \"a\"\n",
    )
    .unwrap();
    assert_clean_failure(
        &proctex(&["validate", f.to_str().unwrap()]),
        "unknown node type 'noise' (valid: perlin, value",
    );
    let o = proctex(&["nodes"]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.lines().count() >= 18);
    let o = proctex(&["nodes", "fractal"]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("octaves")
            && text.contains("integer in [1, 24]")
            && text.contains("lacunarity")
    );
    assert_clean_failure(&proctex(&["nodes", "fractl"]), "unknown node type 'fractl'");
}

/// A chain `n0 → n1 → … → n{len−1}` of `abs` nodes ending in a Perlin noise.
fn chain_document(len: usize) -> String {
    let mut s = String::from("format = \"proctex/1\"\n\n[outputs.out]\nnode = \"n0\"\n");
    for i in 0..len - 1 {
        s.push_str(&format!(
            "\n[nodes.n{i}]\ntype = \"{}\"\nsource = {{ ref = \"n{}\" }}\n",
            if i % 2 == 0 { "abs" } else { "fractal" },
            i + 1
        ));
    }
    s.push_str(&format!("\n[nodes.n{}]\ntype = \"perlin\"\n", len - 1));
    s
}

#[test]
fn a_chain_twenty_thousand_deep_fails_cleanly_in_validate_and_render() {
    let dir = tempfile::tempdir().unwrap();
    let doc = dir.path().join("deep.toml");
    std::fs::write(&doc, chain_document(20_001)).unwrap();
    let doc = doc.to_str().unwrap();
    let o = proctex(&["validate", doc]);
    assert_eq!(o.status.code(), Some(4), "a limit: {}", stderr(&o));
    assert_clean_failure(&o, "node 'n0': its inputs nest 20001 nodes deep");
    assert_clean_failure(&o, "the limit is 256");
    let out = dir.path().join("deep.png");
    let o = proctex(&["render", doc, "-o", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert_clean_failure(&o, "nodes deep");
    assert_eq!(files_in(dir.path()), vec!["deep.toml"]);
}

#[test]
fn work_over_the_budget_is_refused_and_the_budget_flag_raises_it() {
    let dir = tempfile::tempdir().unwrap();
    let doc = dir.path().join("triple.toml");
    let mut text = String::from("format = \"proctex/1\"\n\n[outputs.out]\nnode = \"f0\"\n");
    for (i, src) in ["f1", "f2", "base"].iter().enumerate() {
        text.push_str(&format!(
            "\n[nodes.f{i}]\ntype = \"fractal\"\noctaves = 24\nsource = {{ ref = \"{src}\" }}\n"
        ));
    }
    text.push_str("\n[nodes.base]\ntype = \"perlin\"\n");
    std::fs::write(&doc, text).unwrap();
    let doc = doc.to_str().unwrap();
    let out = dir.path().join("t.png");
    let out = out.to_str().unwrap();
    let o = proctex(&["render", doc, "-o", out, "--size", "8", "--quiet"]);
    assert_clean_failure(&o, "an estimated 43 273 units (the budget is 4 096)");
    assert_clean_failure(&o, "--budget N multiplies the limits by N");
    assert_eq!(files_in(dir.path()), vec!["triple.toml"]);
    let o = proctex(&[
        "render", doc, "-o", out, "--size", "8", "--quiet", "--budget", "16",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = proctex(&["validate", doc, "--budget", "0"]);
    assert_eq!(o.status.code(), Some(2), "a usage error: {}", stderr(&o));
}

#[test]
fn a_preview_with_millions_of_samples_per_pixel_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.png");
    let o = proctex(&[
        "preview",
        "marble",
        "-o",
        out.to_str().unwrap(),
        "--size",
        "64",
        "--spp",
        "1000000",
        "--quiet",
    ]);
    assert_clean_failure(&o, "the preview would trace 4096000000 camera samples");
    assert_clean_failure(&o, "the limit is 67108864");
    assert!(files_in(dir.path()).is_empty());
}

/// The exit status of a failure names its class: 1 bad input, 2 usage, 3 I/O, 4 a limit.
#[test]
fn exit_statuses_name_the_class_of_a_failure() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let out = out.to_str().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "format = \"proctex/1\"\n[nodes.a]\ntype = \"perlinn\"\n[outputs.o]\nnode = \"a\"\n",
    )
    .unwrap();
    let bad = bad.to_str().unwrap();
    let missing_folder = dir.path().join("no/such/folder/x.png");
    let cases: [(&[&str], i32, &str); 6] = [
        (
            &["render", "marble", "--frobnicate"],
            2,
            "unexpected argument",
        ),
        (
            &["render", bad, "-o", out],
            1,
            "unknown node type 'perlinn'",
        ),
        (&["validate", bad], 1, "unknown node type 'perlinn'"),
        (
            &["render", "marble", "-o", missing_folder.to_str().unwrap()],
            3,
            "does not exist",
        ),
        (
            &["render", "marble", "-o", out, "--size", "100000x100000"],
            4,
            "of memory; the limit is",
        ),
        (&["render", "marble", "-o", "x.webp"], 1, "webp"),
    ];
    for (args, status, needle) in cases {
        let o = proctex(args);
        assert_eq!(o.status.code(), Some(status), "{args:?}: {}", stderr(&o));
        if status == 2 {
            assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        } else {
            assert_clean_failure(&o, needle);
        }
    }
    assert_eq!(files_in(dir.path()), vec!["bad.toml"]);
}

/// `--size` reads `N` and `WxH` in every command that has it; the square-only ones say so.
#[test]
fn every_size_flag_reads_n_and_wxh() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let sim = p("rd.png");
    let o = proctex(&[
        "simulate", "rd", "--size", "24x16", "--steps", "10", "-o", &sim, "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let png = decode(std::path::Path::new(&sim));
    assert_eq!((png.width, png.height), (24, 16));
    for size in ["16", "16x16"] {
        let folder = p(&format!("maps{size}"));
        let o = proctex(&["bake", "marble", "-o", &folder, "--size", size, "--quiet"]);
        assert!(o.status.success(), "{size}: {}", stderr(&o));
        let png = decode(&std::path::Path::new(&folder).join("albedo.png"));
        assert_eq!((png.width, png.height), (16, 16));
        let o = proctex(&["analyze", "clouds", "--size", size]);
        assert!(o.status.success(), "{size}: {}", stderr(&o));
    }
    let o = proctex(&["bake", "marble", "-o", &p("m"), "--size", "16x8"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("square images (N or NxN)"),
        "{}",
        stderr(&o)
    );
}

/// One seed type: the same range and message in every command.
#[test]
fn every_seed_flag_has_one_type() {
    for args in [
        &["render", "marble", "-o", "x.png"][..],
        &["simulate", "rd", "-o", "x.png"],
        &["caustics", "-o", "x.png"],
        &["bake", "marble", "-o", "maps"],
    ] {
        for seed in ["-1", "9223372036854775808", "seven"] {
            let flag = format!("--seed={seed}");
            let mut a = args.to_vec();
            a.push(&flag);
            let o = proctex(&a);
            assert_eq!(o.status.code(), Some(2), "{a:?}");
            assert!(
                stderr(&o).contains("expected an integer from 0 to 9223372036854775807"),
                "{a:?}: {}",
                stderr(&o)
            );
        }
    }
}

/// Shell completions and the manual page come from the same argument definitions.
#[test]
fn completions_and_the_man_page_list_every_command() {
    let o = proctex(&["completions", "bash"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bash = String::from_utf8(o.stdout).unwrap();
    assert!(bash.contains("complete -F"), "not a bash completion script");
    for cmd in ["render", "bake", "serve", "zarr-verify", "completions"] {
        assert!(
            bash.contains(cmd),
            "{cmd} missing from the bash completions"
        );
    }
    let o = proctex(&["completions", "fish"]);
    assert!(o.status.success() && !o.stdout.is_empty());
    let o = proctex(&["completions", "tcsh"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "an unknown shell is a usage error"
    );
    let o = proctex(&["man"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let man = String::from_utf8(o.stdout).unwrap();
    assert!(
        man.starts_with(".ie") || man.contains(".TH proctex"),
        "{}",
        &man[..200]
    );
    assert!(man.contains("render") && man.contains("budget"));
    let o = proctex(&["schema"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let schema: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(schema, proctex::graph::schema::schema());
    let text = schema.to_string();
    for spec in proctex::graph::registry::all() {
        assert!(
            text.contains(&format!("\"{}\"", spec.name)),
            "{} missing",
            spec.name
        );
    }
}

/// An animation path with an extension that is no animation format is an error, not a
/// folder; a path without one is a folder of frames.
#[test]
fn an_animation_with_an_unknown_extension_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let webp = dir.path().join("x.webp");
    let o = proctex(&[
        "animate",
        "marble",
        "-o",
        webp.to_str().unwrap(),
        "--frames",
        "2",
        "--size",
        "8",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_clean_failure(&o, "an animation is written as .gif, .png or .apng");
    assert!(files_in(dir.path()).is_empty());
    let frames = dir.path().join("frames");
    let o = proctex(&[
        "animate",
        "marble",
        "-o",
        frames.to_str().unwrap(),
        "--frames",
        "2",
        "--size",
        "8",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(files_in(&frames), vec!["frame_0000.png", "frame_0001.png"]);
}
