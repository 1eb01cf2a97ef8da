//! Golden fingerprints: a hash of every preset's render (each output), material preview
//! and bake at small sizes, and of a render of each node type no preset shows, compared with the committed list `tests/fingerprints.txt`.
//! Any machine, instruction-set level or thread count that runs the tests must give the
//! same bits; a change of output shows here as a changed line.
//!
//! A deliberate change of output updates the list in the same commit (with the reason in
//! the message): `PROCTEX_UPDATE_FINGERPRINTS=1 cargo test --release -p proctex --test
//! fingerprints` rewrites it.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use proctex::bake::{bake_document, BakeOptions};
use proctex::material::GraphMaterial;
use proctex::output::{render_output, RenderOptions};
use proctex::presets::PRESETS;
use proctex::preview::{render_preview, PreviewObject, PreviewSettings};

/// FNV-1a, 64 bits, over `bytes`.
fn fnv1a(bytes: impl IntoIterator<Item = u8>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The hash of `values`' bit patterns (little-endian).
fn hash_f32(values: &[f32]) -> u64 {
    fnv1a(values.iter().flat_map(|v| v.to_bits().to_le_bytes()))
}

/// The decoded pixel bytes of a PNG (its encoding may change with the encoder's version;
/// its pixels may not).
fn png_pixels(path: &Path) -> Vec<u8> {
    let file = std::fs::File::open(path).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    buf
}

/// Small documents for the node types no preset uses, each rendered like a preset.
const NODES: &[(&str, &str)] = &[
    ("fourier", "type = \"fourier\"\nsize = 64\nbeta = 1.5"),
    ("fourier3", "type = \"fourier\"\ndimensions = 3\nsize = 16\nspectrum = \"band_pass\"\nf0 = 2.0\nf1 = 6.0\namplitudes = \"rayleigh\""),
    ("gabor", "type = \"gabor\"\nfrequency = 4.0\norientation = 30.0\ndensity = 8.0"),
    ("gabor3", "type = \"gabor\"\ndimensions = 3\nisotropic = true\ndensity = 4.0"),
    ("sparse", "type = \"sparse_convolution\"\nfrequency = 6.0\ndensity = 3.0"),
    ("worley_poisson", "type = \"worley\"\nfrequency = 5.0\npoints = \"poisson\"\ndensity = 2.0\noutput = \"f2_minus_f1\""),
    ("worley_minkowski", "type = \"worley\"\nfrequency = 5.0\nmetric = \"minkowski\"\nexponent = 1.5"),
    ("worley_tetra", "type = \"worley\"\ndimensions = 3\npoints = \"tetrahedral\"\nfrequency = 4.0"),
    ("simplex4", "type = \"simplex\"\ndimensions = 4\nfrequency = 3.0"),
    ("value", "type = \"value\"\nfrequency = 7.0\ninterpolation = \"quintic\""),
    ("white", "type = \"white\"\nfrequency = 9.0"),
    ("perlin_seed", "type = \"perlin\"\nvariant = \"seed\"\nfrequency = 5.0"),
    ("rd_turing", "type = \"reaction_diffusion\"\nmodel = \"turing\"\nsize = 32\nsteps = 300"),
    ("rd_gray_scott", "type = \"reaction_diffusion\"\npreset = \"stripes\"\nsize = 32\nsteps = 300"),
    ("warp", "type = \"warp\"\nsource = { type = \"checker\", frequency = 4.0 }\ndx = { type = \"perlin\", frequency = 3.0 }\ndy = { type = \"value\", frequency = 3.0 }\nstrength = 0.2"),
    ("transform", "type = \"transform\"\nsource = { type = \"stripes_aa\", frequency = 6.0 }\nrotate = [0.0, 0.0, 33.0]\nscale = 1.7"),
];

/// The hash of a 40×24 render of `output` on `threads` threads in `tile`-pixel tiles.
fn render_hash(output: &proctex::graph::CompiledOutput, threads: usize, tile: usize) -> u64 {
    let opts = RenderOptions {
        width: 40,
        height: 24,
        threads: Some(threads),
        tile,
        ..Default::default()
    };
    hash_f32(&render_output(output, &opts, &|_, _| {}).unwrap().data)
}

/// The fingerprint list as this build computes it, one `kind preset item size hash` line
/// each, with renders on `threads` threads in `tile`-pixel tiles.
fn fingerprints(threads: usize, tile: usize) -> String {
    let mut out = String::new();
    for (name, node) in NODES {
        let text =
            format!("format = \"proctex/1\"\nseed = 5\n\n[nodes.n]\n{node}\n\n[outputs.out]\nnode = \"n\"\n");
        let doc = proctex::parse(&text, Some(name)).unwrap();
        let graph = proctex::Graph::compile(&doc).unwrap_or_else(|e| panic!("{e}"));
        let h = render_hash(graph.output(None).unwrap(), threads, tile);
        writeln!(out, "render node:{name} out 40x24 {h:016x}").unwrap();
    }
    let scratch = tempfile::tempdir().unwrap();
    for p in PRESETS {
        let doc = p.document().unwrap();
        let graph = proctex::Graph::compile(&doc).unwrap();
        for o in graph.outputs() {
            let h = render_hash(o, threads, tile);
            writeln!(out, "render {} {} 40x24 {h:016x}", p.name, o.name).unwrap();
        }
        if let Ok(material) = GraphMaterial::new(&graph) {
            let settings = PreviewSettings {
                width: 32,
                height: 32,
                spp: 4,
                threads: Some(threads),
                ..PreviewSettings::default()
            };
            let img = render_preview(&material, &PreviewObject::Sphere, &settings, None).unwrap();
            let h = hash_f32(&img.rgb) ^ hash_f32(&img.coverage).rotate_left(1);
            writeln!(out, "preview {} sphere 32x32 {h:016x}", p.name).unwrap();
        }
        let dir = scratch.path().join(p.name);
        let opts = BakeOptions {
            size: 32,
            threads: Some(threads),
            ..BakeOptions::default()
        };
        let report = bake_document(&doc, &dir, &opts, &|_, _, _| {}).unwrap();
        let mut files: Vec<PathBuf> = report.written.iter().map(|f| f.path.clone()).collect();
        files.sort();
        for f in files {
            let name = f.file_name().unwrap().to_string_lossy().into_owned();
            let h = if name.ends_with(".png") {
                fnv1a(png_pixels(&f))
            } else {
                fnv1a(std::fs::read(&f).unwrap())
            };
            writeln!(out, "bake {} {name} 32x32 {h:016x}", p.name).unwrap();
        }
    }
    out
}

fn committed_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fingerprints.txt")
}

/// Compares with the committed list, naming the lines that differ.
fn check(computed: &str, what: &str) {
    let path = committed_path();
    if std::env::var_os("PROCTEX_UPDATE_FINGERPRINTS").is_some() {
        std::fs::write(&path, computed).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap();
    let diff: Vec<String> = committed
        .lines()
        .zip(computed.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, b)| format!("  committed {a}\n  computed  {b}"))
        .collect();
    assert!(
        diff.is_empty() && committed.lines().count() == computed.lines().count(),
        "{what}: fingerprints differ from tests/fingerprints.txt ({} of {} lines):\n{}\n\
         (a deliberate change: PROCTEX_UPDATE_FINGERPRINTS=1 cargo test --release -p proctex \
         --test fingerprints, and say why in the commit)",
        diff.len(),
        committed.lines().count(),
        diff.join("\n")
    );
}

#[test]
fn fingerprints_match_the_committed_list() {
    let level = std::env::var("PROCTEX_LEVEL").unwrap_or_else(|_| "default".into());
    check(
        &fingerprints(2, 64),
        &format!(
            "level {level} (running {:?})",
            proctex::fields::dispatch::preferred()
        ),
    );
}

#[test]
fn one_thread_and_other_tiles_give_the_same_fingerprints() {
    assert_eq!(fingerprints(1, 16), fingerprints(2, 64));
}

#[test]
fn every_instruction_set_level_gives_the_committed_fingerprints() {
    if std::env::var_os("PROCTEX_LEVEL").is_some()
        || std::env::var_os("PROCTEX_UPDATE_FINGERPRINTS").is_some()
    {
        return;
    }
    // The level is chosen once per process, so each runs in a child test process.
    for level in ["portable", "avx2"] {
        let o = Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "fingerprints_match_the_committed_list"])
            .env("PROCTEX_LEVEL", level)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "PROCTEX_LEVEL={level}:\n{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("1 passed"),
            "PROCTEX_LEVEL={level}: the child ran no test"
        );
    }
}
