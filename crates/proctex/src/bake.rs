//! Baking a graph into a material set that a game engine imports: colour, height, normal
//! and the Phong parameters of SPEC §1, each as its own image file in one folder.
//!
//! | file | from | encoding |
//! | --- | --- | --- |
//! | `albedo.png` | output `color`, else the first colour output | 8-bit sRGB RGB |
//! | `height.png` / `height.exr` | output `height` (scalar) | 16-bit linear grey: the output's range mapped to `[0, 1]`; EXR: the raw values |
//! | `normal.png` | the height | 8-bit linear RGB tangent-space normal, OpenGL (`+Y`) or DirectX (`−Y`) |
//! | `kd.png`, `ks.png` | outputs `kd`, `ks` (scalars) | 8-bit linear grey, raw values clamped to `[0, 1]` |
//! | `h.png` | output `h` (scalar, the Phong exponent) | 16-bit linear grey, `h / H_MAX` with [`H_MAX`] `= 1024` |
//! | `roughness.png` | output `h` | 8-bit linear grey, perceptual roughness `r` (below) |
//!
//! A map whose output the graph lacks is skipped and listed in [`BakeReport::skipped`]; a
//! graph with none of these outputs is an error.
//!
//! **Normal map.** The height surface is `(u, v, S·ĥ)` over the unit tile, with `ĥ ∈ [0, 1]`
//! the display-mapped height and `S` the strength (the full height range measured in tile
//! widths, default 0.05), so the map does not change with the bake size: in texel units the
//! strength of [`proctex_textures::normal_map`] is `s = S·N`. Differences wrap (repeat) in a
//! tileable bake and clamp otherwise.
//!
//! **Roughness from the Phong exponent.** Walter, Marschner, Li, Torrance 2007,
//! "Microfacet models for refraction through rough surfaces" (EGSR), §5.2: the Phong exponent
//! `h` and the Beckmann width `α` match when `h = 2·α⁻² − 2`, i.e. `α = √(2 / (h + 2))`.
//! Engines (glTF 2.0, Unreal, Unity) store the *perceptual* roughness `r` with `α = r²`, so
//! `roughness.png` holds `r = √α = (2 / (h + 2))^¼` (`h = 0` → 1, `h = 98` → 0.376,
//! `h = 1000` → 0.211). Negative `h` is clamped to 0.
//!
//! **Atomic set.** Every output is rendered into memory before anything touches the disk;
//! then each file is written (atomically) into a hidden staging folder inside `DIR` and, once
//! all are complete, renamed into `DIR`. A failure at any step removes the staging folder,
//! any file this bake already moved, and `DIR` itself (with any parent folders) when this
//! bake created it; `DIR` is created, with its parents, when missing.

use std::path::{Path, PathBuf};

use proctex_graph::render::{to_display, Raster};
use proctex_graph::{Budget, CompileOptions, CompiledOutput, Document, Graph};
use proctex_tables::color_space::ColorSpace;
use proctex_tables::write::{write_image, Depth, RasterRef, WriteOptions};
use proctex_tables::{Table, Wrap, WrapMode};
use proctex_textures::normal_map::{height_to_normal_map, NormalMapConvention, NormalMapOptions};

use crate::output::{check_size, render_output, Error, RenderOptions};

/// The shininess that `h.png`'s white stands for: `h.png` stores `h / H_MAX`.
pub const H_MAX: f32 = 1024.0;

/// The default strength `S` (height range in tile widths).
pub const DEFAULT_STRENGTH: f32 = 0.05;

/// The file format of the height map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum HeightFormat {
    /// `height.png`, 16-bit linear.
    #[default]
    Png16,
    /// `height.exr`, 32-bit float, raw values.
    Exr,
}

/// How to bake.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BakeOptions {
    /// Side of every map in pixels.
    pub size: usize,
    /// Bake a tileable set: [`bake_document`] compiles the graph with
    /// [`CompileOptions::tileable`] (periodic lattice noise over the unit square), and the
    /// normal map's differences wrap around the tile edges.
    pub tileable: bool,
    /// Green-channel convention of the normal map.
    pub normal: NormalMapConvention,
    /// Strength `S` of the normal map (height range in tile widths).
    pub strength: f32,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// The height map's format.
    pub height_format: HeightFormat,
    /// The work limits of the compile ([`proctex_graph::limits`]).
    pub budget: Budget,
}

impl Default for BakeOptions {
    fn default() -> Self {
        BakeOptions {
            size: 512,
            tileable: false,
            normal: NormalMapConvention::OpenGl,
            strength: DEFAULT_STRENGTH,
            threads: None,
            height_format: HeightFormat::Png16,
            budget: Budget::DEFAULT,
        }
    }
}

/// One file a bake wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BakedFile {
    /// Its path (inside the bake folder).
    pub path: PathBuf,
    /// Where it came from, in words (e.g. "output 'color'").
    pub source: String,
}

/// What a bake did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BakeReport {
    /// The files written, in order.
    pub written: Vec<BakedFile>,
    /// The maps skipped: (file name, reason).
    pub skipped: Vec<(String, String)>,
}

/// The perceptual roughness `r = (2 / (h + 2))^¼` for a Phong exponent `h` (see the module
/// doc; Walter et al. 2007). `h < 0` and NaN count as 0.
#[must_use]
pub fn roughness_from_shininess(h: f32) -> f32 {
    let h = if h.is_nan() { 0.0 } else { h.max(0.0) } as f64;
    (2.0 / (h + 2.0)).sqrt().sqrt() as f32
}

/// A map ready to be written.
struct Map {
    name: String,
    source: String,
    raster: Raster,
    depth: Depth,
    space: ColorSpace,
}

fn scalar<'g>(graph: &'g Graph, name: &str) -> Result<Option<&'g CompiledOutput>, Error> {
    let Some(o) = graph.outputs().iter().find(|o| o.name == name) else {
        return Ok(None);
    };
    if o.program.channels() != 1 {
        return Err(Error::Size(format!(
            "output '{name}' has {} channels; a {name} map needs a scalar output",
            o.program.channels()
        )));
    }
    Ok(Some(o))
}

fn raster_of(table: Table) -> Raster {
    Raster {
        width: table.width(),
        height: table.height(),
        channels: table.channels(),
        data: table.into_data(),
    }
}

fn to_rgb(r: Raster) -> Raster {
    if r.channels == 3 {
        return r;
    }
    let data = r.data.iter().flat_map(|&v| [v, v, v]).collect();
    Raster {
        channels: 3,
        data,
        ..r
    }
}

/// Compiles `doc` (tileable when [`BakeOptions::tileable`] is set) and bakes it with
/// [`bake`].
///
/// # Errors
/// [`Error::Graph`] when the document does not compile (a node that cannot tile is named),
/// and the errors of [`bake`].
pub fn bake_document(
    doc: &Document,
    dir: &Path,
    opts: &BakeOptions,
    progress: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<BakeReport, Error> {
    let graph = Graph::compile_with(
        doc,
        &CompileOptions {
            tileable: opts.tileable,
            budget: opts.budget,
            ..Default::default()
        },
    )?;
    bake(&graph, dir, opts, progress)
}

/// Renders and writes the material set of an already compiled `graph` into `dir` (see the
/// module doc). For a tileable set, compile `graph` with [`CompileOptions::tileable`] (or
/// call [`bake_document`]); [`BakeOptions::tileable`] here only makes the normal map wrap.
/// `progress(map, done, total)` reports tiles per map.
///
/// # Errors
/// [`Error::Size`] for a bad size or an output of the wrong kind, [`Error::Threads`],
/// [`Error::Write`] when a file or the folder cannot be written; nothing is left behind.
pub fn bake(
    graph: &Graph,
    dir: &Path,
    opts: &BakeOptions,
    progress: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<BakeReport, Error> {
    let n = opts.size;
    check_size(n, n, 3, Depth::Sixteen)?;
    if !(opts.strength.is_finite()) {
        return Err(Error::Size(format!(
            "strength {} is not a finite number",
            opts.strength
        )));
    }
    if dir.exists() && !dir.is_dir() {
        return Err(Error::Size(format!(
            "'{}' exists and is not a folder",
            dir.display()
        )));
    }
    let ropts = RenderOptions {
        width: n,
        height: n,
        threads: opts.threads,
        ..RenderOptions::default()
    };
    let render =
        |o: &CompiledOutput, map: &str| render_output(o, &ropts, &|d, t| progress(map, d, t));

    let mut maps = Vec::new();
    let mut report = BakeReport::default();
    let mut skip = |name: &str, why: &str| report.skipped.push((name.into(), why.into()));

    // Albedo.
    let color = graph
        .outputs()
        .iter()
        .find(|o| o.name == "color")
        .or_else(|| graph.outputs().iter().find(|o| o.program.channels() == 3));
    match color {
        Some(o) => {
            let raster = to_rgb(to_display(o, render(o, "albedo")?));
            maps.push(Map {
                name: "albedo.png".into(),
                source: format!("output '{}'", o.name),
                raster,
                depth: Depth::Eight,
                space: ColorSpace::Srgb,
            });
        }
        None => skip("albedo.png", "no output 'color' and no colour output"),
    }

    // Height and normal.
    match scalar(graph, "height")? {
        Some(o) => {
            let raw = render(o, "height")?;
            let shown = to_display(o, raw.clone());
            let table =
                Table::new(n, n, 1, shown.data.clone()).map_err(|e| Error::Size(e.to_string()))?;
            let wrap = if opts.tileable {
                WrapMode::REPEAT
            } else {
                WrapMode::both(Wrap::Clamp)
            };
            let nopts = NormalMapOptions {
                strength: opts.strength * n as f32,
                convention: opts.normal,
                wrap,
                channel: 0,
            };
            let normal = height_to_normal_map(&table, &nopts);
            let (name, raster) = match opts.height_format {
                HeightFormat::Png16 => ("height.png", shown),
                HeightFormat::Exr => ("height.exr", raw),
            };
            maps.push(Map {
                name: name.into(),
                source: format!("output '{}'", o.name),
                raster,
                depth: Depth::Sixteen,
                space: ColorSpace::Linear,
            });
            let conv = match opts.normal {
                NormalMapConvention::OpenGl => "OpenGL",
                NormalMapConvention::DirectX => "DirectX",
            };
            maps.push(Map {
                name: "normal.png".into(),
                source: format!("output '{}' ({conv}, strength {})", o.name, opts.strength),
                raster: raster_of(normal),
                depth: Depth::Eight,
                space: ColorSpace::Linear,
            });
        }
        None => {
            skip("height.png", "no output 'height'");
            skip("normal.png", "no output 'height'");
        }
    }

    // Phong weights.
    for key in ["kd", "ks"] {
        let file = format!("{key}.png");
        match scalar(graph, key)? {
            Some(o) => maps.push(Map {
                name: file,
                source: format!("output '{key}'"),
                raster: render(o, key)?,
                depth: Depth::Eight,
                space: ColorSpace::Linear,
            }),
            None => skip(&file, &format!("no output '{key}'")),
        }
    }

    // Shininess and roughness.
    match scalar(graph, "h")? {
        Some(o) => {
            let raw = render(o, "h")?;
            let mut h = raw.clone();
            h.data.iter_mut().for_each(|v| *v /= H_MAX);
            let mut r = raw;
            r.data
                .iter_mut()
                .for_each(|v| *v = roughness_from_shininess(*v));
            maps.push(Map {
                name: "h.png".into(),
                source: format!("output 'h' (h / {H_MAX})"),
                raster: h,
                depth: Depth::Sixteen,
                space: ColorSpace::Linear,
            });
            maps.push(Map {
                name: "roughness.png".into(),
                source: "output 'h' ((2 / (h + 2))^1/4)".into(),
                raster: r,
                depth: Depth::Eight,
                space: ColorSpace::Linear,
            });
        }
        None => {
            skip("h.png", "no output 'h'");
            skip("roughness.png", "no output 'h'");
        }
    }

    if maps.is_empty() {
        return Err(Error::Size(
            "the graph has none of the outputs a bake uses (color, height, kd, ks, h)".into(),
        ));
    }
    report.written = write_set(dir, &maps)?;
    Ok(report)
}

fn io_error(path: &Path, e: std::io::Error) -> Error {
    Error::Write(proctex_tables::write::WriteError::Io {
        path: path.to_path_buf(),
        source: e,
    })
}

/// Creates `dir` and its missing parents; returns the folders created, deepest last.
fn create_dirs(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut missing = Vec::new();
    let mut p = Some(dir);
    while let Some(d) = p {
        if d.as_os_str().is_empty() || d.exists() {
            break;
        }
        missing.push(d.to_path_buf());
        p = d.parent();
    }
    missing.reverse();
    let mut created = Vec::new();
    for d in missing {
        if let Err(e) = std::fs::create_dir(&d) {
            remove_dirs(&created);
            return Err(io_error(&d, e));
        }
        created.push(d);
    }
    Ok(created)
}

fn remove_dirs(created: &[PathBuf]) {
    for d in created.iter().rev() {
        let _ = std::fs::remove_dir(d);
    }
}

/// Writes every map into a staging folder inside `dir`, then moves them into `dir`.
fn write_set(dir: &Path, maps: &[Map]) -> Result<Vec<BakedFile>, Error> {
    let created = create_dirs(dir)?;
    let stage = (0..100u32)
        .map(|k| dir.join(format!(".proctex-bake-{}-{k}", std::process::id())))
        .find(|p| std::fs::create_dir(p).is_ok());
    let Some(stage) = stage else {
        remove_dirs(&created);
        return Err(io_error(
            dir,
            std::io::Error::other("cannot create a staging folder"),
        ));
    };
    let fail = |e: Error, moved: &[PathBuf]| {
        for m in moved {
            let _ = std::fs::remove_file(m);
        }
        let _ = std::fs::remove_dir_all(&stage);
        remove_dirs(&created);
        e
    };
    for m in maps {
        let r = RasterRef {
            width: m.raster.width,
            height: m.raster.height,
            channels: m.raster.channels,
            data: &m.raster.data,
        };
        let opts = WriteOptions {
            depth: m.depth,
            space: m.space,
        };
        if let Err(e) = write_image(&stage.join(&m.name), r, opts) {
            return Err(fail(e.into(), &[]));
        }
    }
    let mut moved = Vec::new();
    let mut written = Vec::new();
    for m in maps {
        let target = dir.join(&m.name);
        if let Err(e) = std::fs::rename(stage.join(&m.name), &target) {
            return Err(fail(io_error(&target, e), &moved));
        }
        moved.push(target.clone());
        written.push(BakedFile {
            path: target,
            source: m.source.clone(),
        });
    }
    let _ = std::fs::remove_dir(&stage);
    Ok(written)
}
