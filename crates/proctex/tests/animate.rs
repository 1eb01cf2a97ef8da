//! `proctex animate` and the animation library: frame count, size and timing read back from
//! the written APNG, frame folders, and seamless loops through a periodic time axis.
#![allow(clippy::result_large_err)]

use std::process::Command;

use proctex::animate::{compile, frame_time, render_frames, AnimateOptions};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_proctex"))
}

const DOC: &str = "format = \"proctex/1\"\nseed = 4\n[nodes.n]\ntype = \"fractal\"\nsource = { type = \"perlin\", frequency = 2.0, dimensions = 4 }\noctaves = 3\n[outputs.out]\nnode = \"n\"\n";

#[test]
fn frame_k_is_at_k_over_fps() {
    assert_eq!(frame_time(0, 12.0), 0.0);
    assert_eq!(frame_time(6, 12.0), 0.5);
}

#[test]
fn apng_has_the_frames_size_and_delay() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.png");
    let st = bin()
        .args([
            "animate", "flames", "--frames", "5", "--fps", "10", "--size", "24x16", "--quiet", "-o",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&out).unwrap()));
    let reader = dec.read_info().unwrap();
    let info = reader.info();
    assert_eq!((info.width, info.height), (24, 16));
    let actl = info.animation_control.expect("an APNG");
    assert_eq!(actl.num_frames, 5);
    let fctl = info.frame_control.expect("frame control");
    assert_eq!((fctl.delay_num, fctl.delay_den), (1, 10));
}

#[test]
fn frame_folder_and_gif_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("frames/");
    let st = bin()
        .args([
            "animate", "fog", "--frames", "3", "--size", "8", "--quiet", "-o",
        ])
        .arg(&folder)
        .status()
        .unwrap();
    assert!(st.success());
    assert_eq!(std::fs::read_dir(&folder).unwrap().count(), 3);
    let gif = dir.path().join("a.gif");
    let st = bin()
        .args([
            "animate", "fog", "--frames", "5", "--fps", "10", "--size", "8", "--loop", "--quiet",
            "-o",
        ])
        .arg(&gif)
        .status()
        .unwrap();
    assert!(st.success());
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    assert_eq!(u16::from_le_bytes([bytes[6], bytes[7]]), 8);
}

#[test]
fn looped_field_at_the_period_equals_the_start_bit_exactly() {
    let doc = proctex::parse(DOC, None).unwrap();
    // 24 frames at 12 fps: a 2-unit loop, 4 lattice cells of t at frequency 2.
    let period = 2.0;
    let g = compile(&doc, Some(period)).unwrap();
    let prog = &g.output(None).unwrap().program;
    let plain = compile(&doc, None).unwrap();
    let plain = &plain.output(None).unwrap().program;
    let mut moved = false;
    for i in 0..50 {
        let (x, y) = (i as f32 * 0.0371, 1.0 - i as f32 * 0.017);
        let a = prog.eval_point([x, y, 0.0, 0.0])[0];
        let b = prog.eval_point([x, y, 0.0, period])[0];
        assert_eq!(a.to_bits(), b.to_bits(), "at ({x}, {y})");
        moved |= prog.eval_point([x, y, 0.0, 0.5])[0] != a;
        moved |= plain.eval_point([x, y, 0.0, period])[0] != a;
    }
    assert!(moved, "the field changes over time");
    // Through the renderer: the frame after the last equals the first.
    let opts = AnimateOptions {
        width: 12,
        height: 12,
        frames: 25,
        fps: 12.0,
        loop_period: Some(period),
        ..AnimateOptions::default()
    };
    let frames = render_frames(&doc, &opts, &|_, _| {}).unwrap();
    assert_eq!(frames[0], frames[24]);
    assert_ne!(frames[0], frames[6]);
}

#[test]
fn a_loop_that_is_not_whole_cells_is_refused() {
    let doc = proctex::parse(DOC, None).unwrap();
    let err = compile(&doc, Some(0.3)).unwrap_err();
    assert!(err.to_string().contains("loop"), "{err}");
}

#[test]
fn simulate_writes_and_refuses_unstable_steps() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rd.png");
    let st = bin()
        .args([
            "simulate", "rd", "--size", "16", "--steps", "20", "--quiet", "-o",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    assert!(out.is_file());
    let bad = dir.path().join("bad.png");
    let o = bin()
        .args([
            "simulate", "rd", "--size", "16", "--steps", "5", "--dt", "50", "--quiet", "-o",
        ])
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(msg.contains("stability bound"), "{msg}");
    assert_eq!(msg.trim().lines().count(), 1, "{msg}");
    assert!(!bad.exists());
}

#[test]
fn footprint_frames_are_filtered() {
    // 16 px over [0, 1]: the clouds' finer octaves are past a pixel's Nyquist limit.
    let doc = proctex::presets::find("clouds")
        .unwrap()
        .document()
        .unwrap();
    let opts = AnimateOptions {
        width: 16,
        height: 16,
        frames: 2,
        ..AnimateOptions::default()
    };
    let point = render_frames(&doc, &opts, &|_, _| {}).unwrap();
    let filtered = render_frames(
        &doc,
        &AnimateOptions {
            footprint: true,
            ..opts.clone()
        },
        &|_, _| {},
    )
    .unwrap();
    let rough = |f: &[u8]| -> f64 {
        f.windows(4)
            .map(|w| (f64::from(w[3]) - f64::from(w[0])).powi(2))
            .sum::<f64>()
    };
    for (p, f) in point.iter().zip(&filtered) {
        assert!(rough(f) < rough(p), "filtered frames are smoother");
    }
}
