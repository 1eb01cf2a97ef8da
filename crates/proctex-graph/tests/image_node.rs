//! The `image` node: a file loaded into a table and sampled at (u, v) = (x, y).

use proctex_graph::{load, ErrorKind, Graph, GraphError};
use proctex_tables::write::{write_image, Depth, WriteOptions};
use proctex_tables::{ColorSpace, Table};
use std::path::PathBuf;

/// A unique scratch path under the system temporary directory (removed by the test).
fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("proctex-image-node-{}-{name}", std::process::id()))
}

/// Writes `t` as a 16-bit linear PNG (what the node reads back exactly).
fn write_linear16(path: &std::path::Path, t: &Table) {
    write_image(
        path,
        t.as_raster(),
        WriteOptions {
            depth: Depth::Sixteen,
            space: ColorSpace::Linear,
        },
    )
    .unwrap();
}

/// The error of loading or compiling `text`.
fn err(text: &str) -> GraphError {
    match load(text, None) {
        Ok(doc) => Graph::compile(&doc).expect_err("document should be rejected"),
        Err(e) => e,
    }
}

fn doc(path: &str, extra: &str) -> String {
    format!(
        "format = \"proctex/1\"\nseed = 1\n[nodes.img]\ntype = \"image\"\npath = {path:?}\n{extra}\n\
         [outputs.color]\nnode = \"img\"\n"
    )
}

#[test]
fn image_node_samples_the_file() {
    let path = scratch("grey.png");
    // 2×2 grey, 16-bit linear: bottom row 0.0, 0.25; top row 0.5, 1.0 (texel j from the bottom).
    let t = Table::from_texels(2, 2, 1, |i, j, o| o[0] = [[0.0, 0.25], [0.5, 1.0]][j][i]).unwrap();
    write_linear16(&path, &t);
    let text = doc(
        path.to_str().unwrap(),
        "interpolation = \"nearest\"\nwrap = \"clamp\"",
    );
    let graph = Graph::compile(&load(&text, None).unwrap()).unwrap();
    let prog = &graph.output(None).unwrap().program;
    assert_eq!(prog.channels(), 3);
    for (x, y, want) in [
        (0.25, 0.25, 0.0),
        (0.75, 0.25, 0.25),
        (0.25, 0.75, 0.5),
        (0.75, 0.75, 1.0),
        (5.0, -3.0, 0.25),
    ] {
        let v = prog.eval_point([x, y, 0.0, 0.0]);
        assert!(
            v.iter().all(|c| (c - want).abs() < 1e-4),
            "({x},{y}): {v:?} vs {want}"
        );
    }
    // Bilinear with repeat at the centre of the table: the mean of the four texels.
    let text = doc(
        path.to_str().unwrap(),
        "interpolation = \"bilinear\"\nwrap_u = \"repeat\"\nwrap_v = \"mirror\"",
    );
    let graph = Graph::compile(&load(&text, None).unwrap()).unwrap();
    let v = graph
        .output(None)
        .unwrap()
        .program
        .eval_point([0.5, 0.5, 0.0, 0.0]);
    assert!((v[0] - 0.4375).abs() < 1e-4, "{v:?}");
    std::fs::remove_file(&path).ok();
}

#[test]
fn image_node_errors() {
    let missing = scratch("missing.png");
    let e = err(&doc(missing.to_str().unwrap(), ""));
    assert_eq!(
        (e.kind, e.key.as_deref()),
        (ErrorKind::InvalidValue, Some("path"))
    );
    assert!(e.to_string().contains("missing.png"), "{e}");
    let e = err(&doc("x.png", "interpolation = \"cubic\""));
    assert_eq!(
        (e.kind, e.key.as_deref()),
        (ErrorKind::InvalidValue, Some("interpolation"))
    );
    let text =
        "format = \"proctex/1\"\n[nodes.img]\ntype = \"image\"\n[outputs.color]\nnode = \"img\"\n";
    assert_eq!(err(text).kind, ErrorKind::MissingKey);
    let text = "format = \"proctex/1\"\n[nodes.img]\ntype = \"image\"\npath = 3\n[outputs.color]\nnode = \"img\"\n";
    assert_eq!(err(text).kind, ErrorKind::TypeMismatch);
}

#[test]
fn rendering_at_the_file_resolution_reproduces_the_file() {
    // The renderer's pixel (i, j) (j from the top) samples x = (i + ½)/W, y = 1 − (j + ½)/H
    // (ARCHITECTURE.md); those are the table's texel centres, so every interpolating mode
    // gives the file back.
    let path = scratch("colour.exr");
    let (w, h) = (5usize, 3usize);
    let t = Table::from_texels(w, h, 3, |i, j, o| {
        for (c, v) in o.iter_mut().enumerate() {
            *v = ((i * 3 + j * 7 + c) % 5) as f32 / 4.0;
        }
    })
    .unwrap();
    write_linear16(&path, &t);
    for interp in ["nearest", "bilinear", "catmull_rom", "bspline"] {
        let text = doc(
            path.to_str().unwrap(),
            &format!("interpolation = \"{interp}\""),
        );
        let graph = Graph::compile(&load(&text, None).unwrap()).unwrap();
        let prog = &graph.output(None).unwrap().program;
        for j in 0..h {
            for i in 0..w {
                let x = (i as f32 + 0.5) / w as f32;
                let y = 1.0 - (j as f32 + 0.5) / h as f32;
                let v = prog.eval_point([x, y, 0.0, 0.0]);
                let want = t.pixel(i, j);
                for c in 0..3 {
                    assert!(
                        (v[c] - want[c]).abs() < 1e-4,
                        "{interp} pixel ({i},{j}) c{c}: {} vs {}",
                        v[c],
                        want[c]
                    );
                }
            }
        }
    }
    std::fs::remove_file(&path).ok();
}

#[test]
fn image_node_under_a_footprint_reads_the_mip_map() {
    use proctex_fields::Points;
    use proctex_graph::program::Footprint;
    let path = scratch("checker.png");
    // A 16×16 checker of 1-texel squares, 0 and 1: its mean is 1/2.
    let t = Table::from_texels(16, 16, 1, |i, j, o| o[0] = ((i + j) % 2) as f32).unwrap();
    write_linear16(&path, &t);
    let text = doc(path.to_str().unwrap(), "interpolation = \"nearest\"");
    let graph = Graph::compile(&load(&text, None).unwrap()).unwrap();
    let prog = &graph.output(None).unwrap().program;
    let n = 64;
    let xs: Vec<f32> = (0..n).map(|k| (k as f32 + 0.3) / n as f32).collect();
    let ys: Vec<f32> = (0..n).map(|k| ((k * 7) % n) as f32 / n as f32).collect();
    let zs = vec![0.0; n];
    let pts = Points::new(&xs, &ys, &zs, &zs);
    let run = |fp| {
        let mut out = vec![0.0; n * 3];
        prog.eval_block_with(pts, fp, &mut prog.scratch(), &mut out);
        out
    };
    let point = run(Footprint::Zero);
    assert!(point.iter().all(|v| *v == 0.0 || *v == 1.0));
    // Under a texel (1/16): the node's own interpolation, the same values.
    assert_eq!(point, run(Footprint::Uniform(0.5 / 16.0)));
    // A footprint of the whole table reads its last level, the mean.
    for v in run(Footprint::Uniform(1.0)) {
        assert!((v - 0.5).abs() < 1e-4, "{v}");
    }
    std::fs::remove_file(&path).ok();
}
