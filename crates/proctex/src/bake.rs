//! Baking a graph into a material set that a game engine imports: colour, height, normal,
//! the Phong parameters and the metallic-roughness maps, each as its own image file in one
//! folder, and on request a glTF 2.0 asset that wires them into a material
//! ([`crate::gltf`]) and KTX 2.0 textures with their mip chains
//! ([`proctex_tables::ktx2`]).
//!
//! Which output plays which role comes from the document's `[material]` table, else from
//! the outputs' names ([`proctex_graph::material`]).
//!
//! | file | role | encoding |
//! | --- | --- | --- |
//! | `albedo.png` | `base_color` (output `color`, else the first colour output) | 8-bit sRGB RGB |
//! | `height.png` / `height.exr` | `height` (scalar) | 16-bit linear grey: the output's range mapped to `[0, 1]`; EXR: the raw values |
//! | `normal.png` | the height | 8-bit linear RGB tangent-space normal, OpenGL (`+Y`) or DirectX (`−Y`) |
//! | `kd.png`, `ks.png` | `kd`, `ks` | 8-bit linear grey, raw values clamped to `[0, 1]` |
//! | `h.png` | `h` (the Phong exponent) | 16-bit linear grey, `h / H_MAX` with [`H_MAX`] `= 1024` |
//! | `roughness.png` | `roughness`, else derived from `h` (below) | 8-bit linear grey, perceptual roughness `r` |
//! | `metallic.png` | `metallic` | 8-bit linear grey |
//! | `occlusion.png` | `occlusion`, and/or computed from the height ([`BakeOptions::ao`]) | 8-bit linear grey |
//! | `emissive.png` | `emissive` (colour) | 8-bit sRGB RGB |
//! | `clearcoat.png`, `transmission.png` | `clearcoat`, `transmission` | 8-bit linear grey |
//! | `orm.png` | packed: R occlusion (default 1), G roughness (default 1), B metallic (default 0) | 8-bit linear RGB |
//! | `material.gltf` + `material.bin` | every map above that glTF reads | glTF 2.0 JSON, images by file name |
//! | `material.glb` | the same | glTF 2.0 binary, images embedded |
//! | `albedo.ktx2`, `normal.ktx2`, `orm.ktx2`, `emissive.ktx2`, … | the maps glTF reads | KTX 2.0, RGBA8 (sRGB for colour, UNORM for data), full mip chain |
//!
//! `orm.png` is written with [`BakeOptions::orm`], and always for glTF or KTX2; its channels
//! are the separately baked maps' codes exactly (the same values, quantised the same way).
//! A map whose role no output plays is skipped and listed in [`BakeReport::skipped`]; a
//! graph with none of these outputs is an error.
//!
//! **Normal map.** The height surface is `(u, v, S·ĥ)` over the unit tile, with `ĥ ∈ [0, 1]`
//! the display-mapped height and `S` the strength (the full height range measured in tile
//! widths, default 0.05), so the map does not change with the bake size: in texel units the
//! strength of [`proctex_textures::normal_map`] is `s = S·N`. Differences wrap (repeat) in a
//! tileable bake and clamp otherwise. glTF requires the OpenGL convention.
//!
//! **Ambient occlusion** ([`BakeOptions::ao`]): the horizon-based occlusion of the same
//! height surface ([`proctex_textures::ambient_occlusion`]: cosine-weighted, about the flat
//! normal), over [`AO_DIRECTIONS`] azimuths with [`AO_STEPS`] steps out to [`AO_RADIUS`] tile
//! widths, wrapping like the normal map. With an `occlusion` output as well, the two
//! multiply.
//!
//! **Roughness from the Phong exponent.** Walter, Marschner, Li, Torrance 2007,
//! "Microfacet models for refraction through rough surfaces" (EGSR), §5.2: the Phong exponent
//! `h` and the Beckmann width `α` match when `h = 2·α⁻² − 2`, i.e. `α = √(2 / (h + 2))`.
//! glTF 2.0 (and Unreal, Unity) store the *perceptual* roughness `r` with `α = r²`, so
//! `roughness.png` and the G channel of `orm.png` hold `r = √α = (2 / (h + 2))^¼` (`h = 0`
//! → 1, `h = 98` → 0.376, `h = 1000` → 0.211). Negative `h` is clamped to 0. A `roughness`
//! output is taken as `r` itself.
//!
//! **Atomic set.** Every output is rendered and every file encoded into memory before
//! anything touches the disk; then each file is written (atomically) into a hidden staging
//! folder inside `DIR` and, once all are complete, renamed into `DIR`. A failure at any step
//! removes the staging folder, any file this bake already moved, and `DIR` itself (with any
//! parent folders) when this bake created it; `DIR` is created, with its parents, when
//! missing.

use std::path::{Path, PathBuf};

use proctex_graph::render::{to_display, Raster};
use proctex_graph::{Budget, CompileOptions, CompiledOutput, Document, Graph, Role};
use proctex_tables::color_space::ColorSpace;
use proctex_tables::write::{encode_exr, encode_png, write_image, Depth, RasterRef, WriteOptions};
use proctex_tables::{ktx2, Table, Wrap, WrapMode};
use proctex_textures::ambient_occlusion::{ambient_occlusion, AoOptions};
use proctex_textures::normal_map::{height_to_normal_map, NormalMapConvention, NormalMapOptions};

use crate::gltf::{self, Mesh, PreviewMesh, Slot};
use crate::output::{check_size, render_output, Error, RenderOptions};

/// The shininess that `h.png`'s white stands for: `h.png` stores `h / H_MAX`.
pub const H_MAX: f32 = 1024.0;

/// The default strength `S` (height range in tile widths).
pub const DEFAULT_STRENGTH: f32 = 0.05;

/// Ambient occlusion: the search radius in tile widths.
pub const AO_RADIUS: f32 = 0.05;
/// Ambient occlusion: azimuths searched per texel.
pub const AO_DIRECTIONS: usize = 16;
/// Ambient occlusion: the most steps per azimuth (fewer when the radius spans fewer
/// texels: one step per texel).
pub const AO_STEPS: usize = 16;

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
    /// [`CompileOptions::tileable`] (periodic lattice noise over the unit square), the
    /// normal map's differences wrap around the tile edges, and glTF samplers repeat.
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
    /// Compute ambient occlusion from the height field (see the module doc).
    pub ao: bool,
    /// Write the packed `orm.png` (implied by `gltf`, `glb` and `ktx2`).
    pub orm: bool,
    /// Write `material.gltf` and `material.bin`.
    pub gltf: bool,
    /// Write `material.glb`.
    pub glb: bool,
    /// Write KTX 2.0 textures of the maps glTF reads.
    pub ktx2: bool,
    /// The glTF preview mesh.
    pub mesh: PreviewMesh,
    /// Filter every map's pixels over their footprint ([`RenderOptions::footprint`]): maps
    /// baked small keep no detail finer than a texel.
    pub footprint: bool,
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
            ao: false,
            orm: false,
            gltf: false,
            glb: false,
            ktx2: false,
            mesh: PreviewMesh::Sphere,
            footprint: false,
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

/// A rendered map, before encoding.
struct Map {
    name: String,
    source: String,
    raster: Raster,
    depth: Depth,
    space: ColorSpace,
    /// The glTF slots it fills (empty: not part of the material).
    slots: Vec<Slot>,
}

/// A file ready to be written.
enum Content {
    Bytes(Vec<u8>),
    Image(Raster, WriteOptions),
}

struct File {
    name: String,
    source: String,
    content: Content,
}

fn output_for(graph: &Graph, role: Role) -> Result<Option<&CompiledOutput>, Error> {
    let Some(o) = graph.role(role) else {
        return Ok(None);
    };
    if role != Role::BaseColor && o.program.channels() != role.value_type().channels() as usize {
        return Err(Error::Size(format!(
            "output '{}' has {} channels; a {} map needs a {} output",
            o.name,
            o.program.channels(),
            role.key(),
            role.value_type().name()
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

fn clamp01(mut r: Raster) -> Raster {
    r.data
        .iter_mut()
        .for_each(|v| *v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) });
    r
}

fn table_of(r: &Raster) -> Result<Table, Error> {
    Table::new(r.width, r.height, r.channels, r.data.clone())
        .map_err(|e| Error::Size(e.to_string()))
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
/// [`Error::Size`] for a bad size, an output of the wrong kind, a DirectX normal map with
/// glTF, or ambient occlusion without a height; [`Error::Threads`]; [`Error::Write`] when a
/// file or the folder cannot be written; nothing is left behind.
pub fn bake(
    graph: &Graph,
    dir: &Path,
    opts: &BakeOptions,
    progress: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<BakeReport, Error> {
    check_options(opts)?;
    if dir.exists() && !dir.is_dir() {
        return Err(Error::Size(format!(
            "'{}' exists and is not a folder",
            dir.display()
        )));
    }
    let mut report = BakeReport::default();
    let maps = render_maps(graph, opts, progress, &mut report)?;
    let name = dir
        .file_name()
        .and_then(|s| s.to_str())
        .filter(|s| !s.is_empty())
        .unwrap_or("proctex");
    let files = encode_files(name, &maps, opts)?;
    report.written = write_set(dir, &files)?;
    Ok(report)
}

/// The files of the material set of `graph` (see the module doc), in memory: `(file
/// name, bytes)` in the order [`bake`] writes them. Nothing touches the disk (an EXR height
/// is encoded in memory too); `name` names the glTF material. The maps skipped are added
/// to `skipped`.
///
/// # Errors
/// As [`bake`], without the folder errors.
pub fn bake_in_memory(
    graph: &Graph,
    name: &str,
    opts: &BakeOptions,
    progress: &(dyn Fn(&str, usize, usize) + Sync),
    skipped: &mut Vec<(String, String)>,
) -> Result<Vec<(String, Vec<u8>)>, Error> {
    check_options(opts)?;
    let mut report = BakeReport::default();
    let maps = render_maps(graph, opts, progress, &mut report)?;
    skipped.extend(report.skipped);
    encode_files(name, &maps, opts)?
        .into_iter()
        .map(|f| {
            let bytes = match f.content {
                Content::Bytes(b) => b,
                Content::Image(r, _) => {
                    let mut c = std::io::Cursor::new(Vec::new());
                    let rr = RasterRef {
                        width: r.width,
                        height: r.height,
                        channels: r.channels,
                        data: &r.data,
                    };
                    encode_exr(&mut c, rr).map_err(|message| {
                        Error::Write(proctex_tables::write::WriteError::Encode {
                            path: f.name.clone().into(),
                            message,
                        })
                    })?;
                    c.into_inner()
                }
            };
            Ok((f.name, bytes))
        })
        .collect()
}

/// Refuses a bad size or strength, and a DirectX normal map with glTF.
fn check_options(opts: &BakeOptions) -> Result<(), Error> {
    let n = opts.size;
    check_size(n, n, 3, Depth::Sixteen)?;
    if !(opts.strength.is_finite()) {
        return Err(Error::Size(format!(
            "strength {} is not a finite number",
            opts.strength
        )));
    }
    if (opts.gltf || opts.glb) && opts.normal == NormalMapConvention::DirectX {
        return Err(Error::Size(
            "glTF requires an OpenGL (+Y) normal map; bake it with the OpenGL convention".into(),
        ));
    }
    Ok(())
}

/// Renders every map of the set (the options already checked).
fn render_maps(
    graph: &Graph,
    opts: &BakeOptions,
    progress: &(dyn Fn(&str, usize, usize) + Sync),
    report: &mut BakeReport,
) -> Result<Vec<Map>, Error> {
    let n = opts.size;
    let gltf_wanted = opts.gltf || opts.glb;
    let ropts = RenderOptions {
        width: n,
        height: n,
        threads: opts.threads,
        footprint: opts.footprint,
        ..RenderOptions::default()
    };
    let render =
        |o: &CompiledOutput, map: &str| render_output(o, &ropts, &|d, t| progress(map, d, t));
    let wrap = if opts.tileable {
        WrapMode::REPEAT
    } else {
        WrapMode::both(Wrap::Clamp)
    };

    let mut maps = Vec::new();
    let mut skip = |name: &str, why: &str| report.skipped.push((name.into(), why.into()));
    let scalar_map = |name: &str, o: &CompiledOutput, raster: Raster, slots: Vec<Slot>| Map {
        name: name.into(),
        source: format!("output '{}'", o.name),
        raster,
        depth: Depth::Eight,
        space: ColorSpace::Linear,
        slots,
    };

    // Albedo.
    match output_for(graph, Role::BaseColor)? {
        Some(o) => maps.push(Map {
            name: "albedo.png".into(),
            source: format!("output '{}'", o.name),
            raster: to_rgb(to_display(o, render(o, "albedo")?)),
            depth: Depth::Eight,
            space: ColorSpace::Srgb,
            slots: vec![Slot::BaseColor],
        }),
        None => skip("albedo.png", "no output 'color' and no colour output"),
    }

    // Height, normal and ambient occlusion.
    let mut computed_ao = None;
    match output_for(graph, Role::Height)? {
        Some(o) => {
            let raw = render(o, "height")?;
            let shown = to_display(o, raw.clone());
            let table = table_of(&shown)?;
            let nopts = NormalMapOptions {
                strength: opts.strength * n as f32,
                convention: opts.normal,
                wrap,
                channel: 0,
            };
            let normal = height_to_normal_map(&table, &nopts);
            if opts.ao {
                progress("occlusion", 0, 1);
                let aopts = AoOptions {
                    strength: opts.strength * n as f32,
                    radius: AO_RADIUS * n as f32,
                    directions: AO_DIRECTIONS,
                    steps: AO_STEPS.min(((AO_RADIUS * n as f32) as usize).max(1)),
                    wrap,
                };
                computed_ao = Some((o.name.clone(), raster_of(ambient_occlusion(&table, &aopts))));
                progress("occlusion", 1, 1);
            }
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
                slots: Vec::new(),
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
                slots: vec![Slot::Normal],
            });
        }
        None if opts.ao => {
            return Err(Error::Size(
                "ambient occlusion is computed from the height field, and no output plays the \
                 height role (name an output 'height' or bind it in [material])"
                    .into(),
            ))
        }
        None => {
            skip("height.png", "no output 'height'");
            skip("normal.png", "no output 'height'");
        }
    }

    // Phong weights.
    for (role, file) in [(Role::Kd, "kd.png"), (Role::Ks, "ks.png")] {
        match output_for(graph, role)? {
            Some(o) => {
                let r = render(o, role.key())?;
                maps.push(scalar_map(file, o, r, Vec::new()));
            }
            None => skip(file, &format!("no output '{}'", role.key())),
        }
    }

    // Shininess and roughness.
    let direct = output_for(graph, Role::Roughness)?;
    let mut roughness = None;
    match output_for(graph, Role::H)? {
        Some(o) => {
            let raw = render(o, "h")?;
            let mut h = raw.clone();
            h.data.iter_mut().for_each(|v| *v /= H_MAX);
            maps.push(Map {
                name: "h.png".into(),
                source: format!("output '{}' (h / {H_MAX})", o.name),
                raster: h,
                depth: Depth::Sixteen,
                space: ColorSpace::Linear,
                slots: Vec::new(),
            });
            if direct.is_none() {
                let mut r = raw;
                r.data
                    .iter_mut()
                    .for_each(|v| *v = roughness_from_shininess(*v));
                roughness = Some((format!("output '{}' ((2 / (h + 2))^1/4)", o.name), r));
            }
        }
        None => skip("h.png", "no output 'h'"),
    }
    if let Some(o) = direct {
        roughness = Some((
            format!("output '{}'", o.name),
            clamp01(render(o, "roughness")?),
        ));
    }

    // Metallic and occlusion.
    let metallic = match output_for(graph, Role::Metallic)? {
        Some(o) => Some((
            format!("output '{}'", o.name),
            clamp01(render(o, "metallic")?),
        )),
        None => None,
    };
    let mut occlusion = match output_for(graph, Role::Occlusion)? {
        Some(o) => Some((
            format!("output '{}'", o.name),
            clamp01(render(o, "occlusion")?),
        )),
        None => None,
    };
    if let Some((height, ao)) = computed_ao {
        occlusion = Some(match occlusion {
            Some((src, mut r)) => {
                r.data.iter_mut().zip(&ao.data).for_each(|(v, a)| *v *= a);
                (format!("{src} × ambient occlusion of output '{height}'"), r)
            }
            None => (format!("ambient occlusion of output '{height}'"), ao),
        });
    }
    for (file, value) in [
        ("roughness.png", &roughness),
        ("metallic.png", &metallic),
        ("occlusion.png", &occlusion),
    ] {
        match value {
            Some((source, r)) => maps.push(Map {
                name: file.into(),
                source: source.clone(),
                raster: r.clone(),
                depth: Depth::Eight,
                space: ColorSpace::Linear,
                slots: Vec::new(),
            }),
            None => skip(file, &format!("no output '{}'", &file[..file.len() - 4])),
        }
    }

    // Emission and the glTF extension layers.
    match output_for(graph, Role::Emissive)? {
        Some(o) => maps.push(Map {
            name: "emissive.png".into(),
            source: format!("output '{}'", o.name),
            raster: to_display(o, render(o, "emissive")?),
            depth: Depth::Eight,
            space: ColorSpace::Srgb,
            slots: vec![Slot::Emissive],
        }),
        None => skip("emissive.png", "no output 'emissive'"),
    }
    for (role, file, slot) in [
        (Role::Clearcoat, "clearcoat.png", Slot::Clearcoat),
        (Role::Transmission, "transmission.png", Slot::Transmission),
    ] {
        match output_for(graph, role)? {
            Some(o) => {
                let r = clamp01(render(o, role.key())?);
                maps.push(scalar_map(file, o, r, vec![slot]));
            }
            None => skip(file, &format!("no output '{}'", role.key())),
        }
    }

    if maps.is_empty() {
        return Err(Error::Size(format!(
            "the graph has none of the outputs a bake uses ({})",
            Role::valid_keys()
        )));
    }

    // The packed occlusion-roughness-metallic map.
    if opts.orm || gltf_wanted || opts.ktx2 {
        let channel = |v: &Option<(String, Raster)>, k: usize, default: f32| {
            v.as_ref().map_or(default, |(_, r)| r.data[k])
        };
        let data = (0..n * n)
            .flat_map(|k| {
                [
                    channel(&occlusion, k, 1.0),
                    channel(&roughness, k, 1.0),
                    channel(&metallic, k, 0.0),
                ]
            })
            .collect();
        let mut slots = vec![Slot::MetallicRoughness];
        if occlusion.is_some() {
            slots.push(Slot::Occlusion);
        }
        maps.push(Map {
            name: "orm.png".into(),
            source: "packed: R occlusion, G roughness, B metallic".into(),
            raster: Raster {
                width: n,
                height: n,
                channels: 3,
                data,
            },
            depth: Depth::Eight,
            space: ColorSpace::Linear,
            slots,
        });
    }

    Ok(maps)
}

/// Encodes every map (PNG in memory, EXR later) and adds the glTF and KTX2 files.
fn encode_files(name: &str, maps: &[Map], opts: &BakeOptions) -> Result<Vec<File>, Error> {
    let mut files = Vec::new();
    let mut images = Vec::new();
    for m in maps {
        let wopts = WriteOptions {
            depth: m.depth,
            space: m.space,
        };
        let content = if m.name.ends_with(".png") {
            let mut bytes = Vec::new();
            let r = RasterRef {
                width: m.raster.width,
                height: m.raster.height,
                channels: m.raster.channels,
                data: &m.raster.data,
            };
            encode_png(&mut bytes, r, m.depth, m.space).map_err(|message| {
                Error::Write(proctex_tables::write::WriteError::Encode {
                    path: m.name.clone().into(),
                    message,
                })
            })?;
            if !m.slots.is_empty() {
                images.push(gltf::Image {
                    file: m.name.clone(),
                    bytes: bytes.clone(),
                    slots: m.slots.clone(),
                });
            }
            Content::Bytes(bytes)
        } else {
            Content::Image(
                Raster {
                    data: m.raster.data.clone(),
                    ..m.raster
                },
                wopts,
            )
        };
        files.push(File {
            name: m.name.clone(),
            source: m.source.clone(),
            content,
        });
        if opts.ktx2 && !m.slots.is_empty() {
            let table = table_of(&m.raster)?;
            let levels = ktx2::mip_chain(&table, m.space)?;
            let name = m.name.replace(".png", ".ktx2");
            files.push(File {
                source: format!("{}, {} mip levels", m.name, levels.len()),
                content: Content::Bytes(ktx2::encode(&levels, m.space)?),
                name,
            });
        }
    }
    let material = gltf::Material {
        name: name.to_string(),
        images,
        repeat: opts.tileable,
    };
    let mesh = Mesh::preview(opts.mesh);
    let mesh_name = match opts.mesh {
        PreviewMesh::Sphere => "sphere",
        PreviewMesh::Plane => "plane",
    };
    if opts.gltf {
        let (text, bin) = gltf::gltf(&material, &mesh, "material.bin");
        files.push(File {
            name: "material.gltf".into(),
            source: format!("glTF 2.0 material on a {mesh_name}"),
            content: Content::Bytes(text.into_bytes()),
        });
        files.push(File {
            name: "material.bin".into(),
            source: "the preview mesh".into(),
            content: Content::Bytes(bin),
        });
    }
    if opts.glb {
        files.push(File {
            name: "material.glb".into(),
            source: format!("glTF 2.0 binary, material on a {mesh_name}, images embedded"),
            content: Content::Bytes(gltf::glb(&material, &mesh)),
        });
    }
    Ok(files)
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

/// Writes every file into a staging folder inside `dir`, then moves them into `dir`.
fn write_set(dir: &Path, files: &[File]) -> Result<Vec<BakedFile>, Error> {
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
    for f in files {
        let path = stage.join(&f.name);
        let result = match &f.content {
            Content::Bytes(b) => std::fs::write(&path, b).map_err(|e| io_error(&path, e)),
            Content::Image(r, opts) => {
                let r = RasterRef {
                    width: r.width,
                    height: r.height,
                    channels: r.channels,
                    data: &r.data,
                };
                write_image(&path, r, *opts).map_err(Error::from)
            }
        };
        if let Err(e) = result {
            return Err(fail(e, &[]));
        }
    }
    let mut moved = Vec::new();
    let mut written = Vec::new();
    for m in files {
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
