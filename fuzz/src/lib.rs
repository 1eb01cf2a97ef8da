//! The bodies of the proctex fuzz targets, one function per target taking the raw input.
//!
//! Each `fuzz_targets/*.rs` is one line that hands libFuzzer's input to its function here;
//! the main test suite replays the committed corpus through the same functions
//! ([`TARGETS`]), so the code a fuzzer runs is the code the tests run.

use std::path::Path;
use std::sync::OnceLock;

use proctex_graph::error::Source;
use proctex_graph::{document, source, Budget, CompileOptions, Document, FileAccess, Graph};
use proctex_tables::color_space::ColorSpace;
use proctex_tables::load::{load_table_from_memory, LoadOptions};

/// A target's body: it runs one input.
pub type Body = fn(&[u8]);

/// Every target: its name (the folder of its corpus) and its body.
pub const TARGETS: [(&str, Body); 6] = [
    ("graph_toml", graph_toml),
    ("graph_json", graph_json),
    ("table_image", table_image),
    ("obj", obj),
    ("scene", scene),
    ("sample_line", sample_line),
];

/// TOML document text → parse → validate → compile → evaluate.
pub fn graph_toml(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        graph(text, Format::Toml);
    }
}

/// JSON document text → parse → validate → compile → evaluate; the sniffing entry point
/// must not panic on it either.
pub fn graph_json(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        graph(text, Format::Json);
        let _ = proctex_graph::load(text, None);
    }
}

/// Image bytes → `load_table_from_memory` → a few samples. The first byte picks the
/// colour-space option; the rest is the file.
pub fn table_image(data: &[u8]) {
    let (opt, bytes) = match data.split_first() {
        Some((b, rest)) => (*b, rest),
        None => (0, data),
    };
    let color_space = match opt % 3 {
        0 => None,
        1 => Some(ColorSpace::Srgb),
        _ => Some(ColorSpace::Linear),
    };
    match load_table_from_memory(bytes, LoadOptions { color_space }) {
        Ok(table) => sample_table(&table),
        Err(e) => {
            let _ = e.to_string();
        }
    }
}

/// OBJ text → `parse_obj`.
pub fn obj(data: &[u8]) {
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
}

/// Scene-file text → `parse_scene` (mesh paths resolve under a folder that does not exist).
pub fn scene(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Err(e) = proctex_render::scene_file::parse_scene(
            text,
            Path::new("/nonexistent/proctex-fuzz"),
            &|_| None,
        ) {
            let _ = e.to_string();
        }
    }
}

/// The compiled `marble` preset, built once.
fn marble() -> &'static proctex_graph::program::Program {
    static GRAPH: OnceLock<Graph> = OnceLock::new();
    let graph = GRAPH.get_or_init(|| {
        let marble = proctex::presets::PRESETS
            .iter()
            .find(|p| p.name == "marble")
            .expect("the marble preset");
        let doc = proctex_graph::load(marble.text, Some("marble")).expect("marble loads");
        Graph::compile(&doc).expect("marble compiles")
    });
    &graph.output(None).expect("an output").program
}

/// Lines of `proctex sample` stdin → `parse_point_line` → the compiled `marble` preset, line
/// by line as the CLI reads them (`BufRead::lines`).
pub fn sample_line(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for line in text.lines() {
        match proctex::sample::parse_point_line(line) {
            Ok(Some(p)) => {
                let v = marble().eval_point(p);
                assert_eq!(v.len(), marble().channels());
            }
            Ok(None) => assert!(line.trim().is_empty()),
            Err(e) => assert!(e.starts_with("expected 2 to 4 numbers"), "{e}"),
        }
    }
}

/// Points every compiled output is evaluated at: the origin, negative, huge, tiny and
/// mixed coordinates (all finite).
pub const AWKWARD_POINTS: [[f32; 4]; 8] = [
    [0.0, 0.0, 0.0, 0.0],
    [0.3, 0.6, 0.1, 0.5],
    [-1.5, -0.25, -3.0, -1.0],
    [1e30, 1e30, 1e30, 1e30],
    [-1e30, 1e30, -1e30, 0.0],
    [1e-30, -1e-30, 1e-38, 1e-45],
    [16_777_216.0, -16_777_217.0, 8_388_607.5, 1.0],
    [f32::MAX, f32::MIN, f32::MIN_POSITIVE, -0.0],
];

/// The input format a graph target forces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// TOML text.
    Toml,
    /// JSON text.
    Json,
}

/// The compile options of the graph targets: the default per-sample budget, and a setup
/// budget of 10⁸ (the `skin` preset's simulation is 4.9·10⁷): a simulation the default
/// budget admits may take seconds, minutes under AddressSanitizer, which libFuzzer would
/// report as a hang although it is bounded work.
pub const FUZZ_OPTIONS: CompileOptions = CompileOptions {
    tileable: false,
    loop_time: None,
    budget: Budget {
        sample_cost: Budget::DEFAULT.sample_cost,
        setup_cost: 1.0e8,
    },
    files: FileAccess::Denied,
};

/// Parses `text` as `format`, validates and compiles it, evaluates every output at
/// [`AWKWARD_POINTS`] (one at a time and as one block) and checks that the TOML the
/// document writes parses back. Every `Err` is fine; panics are the bugs.
pub fn graph(text: &str, format: Format) {
    let src = Source {
        name: Some("fuzz".to_string()),
        text: text.to_string(),
    };
    let raw = match format {
        Format::Toml => source::parse_toml(&src),
        Format::Json => source::parse_json(&src),
    };
    let Ok(raw) = raw else { return };
    let Ok(doc) = document::from_raw(src, &raw) else {
        return;
    };
    let graph = match Graph::compile_with(&doc, &FUZZ_OPTIONS) {
        Ok(g) => g,
        Err(e) => {
            // Error messages must render without panicking.
            let _ = e.to_string();
            return;
        }
    };
    roundtrip(&doc);
    evaluate(&graph);
}

/// The document's own TOML parses back to a document that compiles.
fn roundtrip(doc: &Document) {
    let toml = doc.to_toml();
    match proctex_graph::load(&toml, Some("roundtrip")) {
        Ok(again) => {
            assert_eq!(
                again.to_toml(),
                toml,
                "to_toml is not a fixed point after one round trip"
            );
        }
        Err(e) => panic!("a document that compiles writes TOML that does not load: {e}\n{toml}"),
    }
}

/// Evaluates every output of `graph` at [`AWKWARD_POINTS`].
pub fn evaluate(graph: &Graph) {
    let xs: Vec<f32> = AWKWARD_POINTS.iter().map(|p| p[0]).collect();
    let ys: Vec<f32> = AWKWARD_POINTS.iter().map(|p| p[1]).collect();
    let zs: Vec<f32> = AWKWARD_POINTS.iter().map(|p| p[2]).collect();
    let ts: Vec<f32> = AWKWARD_POINTS.iter().map(|p| p[3]).collect();
    for out in graph.outputs() {
        let program = &out.program;
        for p in AWKWARD_POINTS {
            let v = program.eval_point(p);
            assert_eq!(v.len(), program.channels());
        }
        let mut scratch = program.scratch();
        let mut values = vec![0.0f32; xs.len() * program.channels()];
        program.eval_block(
            proctex_fields::Points::new(&xs, &ys, &zs, &ts),
            &mut scratch,
            &mut values,
        );
    }
}

/// Samples a loaded table with every interpolation and wrap mode at a few `(u, v)`,
/// including out-of-range, huge and tiny coordinates.
pub fn sample_table(table: &proctex_tables::Table) {
    use proctex_tables::{Interpolation, TableSampler, WrapMode};
    let _ = table.mean();
    let _ = table.texel4(table.width() - 1, table.height() - 1);
    const UV: [[f32; 2]; 6] = [
        [0.0, 0.0],
        [0.5, 0.5],
        [1.0, 1.0],
        [-0.3, 1.7],
        [1e30, -1e30],
        [1e-30, 1e-45],
    ];
    let small = table.width() * table.height() <= 1 << 16;
    for interp in [
        Interpolation::Nearest,
        Interpolation::Bilinear,
        Interpolation::CatmullRom,
        Interpolation::BSpline,
    ] {
        // The B-spline prefilter touches every texel; keep it to small tables for speed.
        if interp == Interpolation::BSpline && !small {
            continue;
        }
        for wrap in [WrapMode::REPEAT, WrapMode::CLAMP, WrapMode::MIRROR] {
            let sampler = TableSampler::new(table.clone(), interp, wrap);
            for [u, v] in UV {
                let _ = sampler.eval(u, v);
            }
        }
    }
}
