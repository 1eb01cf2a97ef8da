//! # proctex — procedural textures
//!
//! A procedural texture engine: deterministic noise (white, value, Perlin, simplex, Fourier,
//! sparse convolution, Gabor, Worley), fractal sums, patterns and materials, table textures with
//! mip-mapping, mappings, bump and normal maps, reaction-diffusion and a small ray tracer to
//! see a texture on an object — as a library, the `proctex` command-line tool and a
//! declarative texture-graph format. The same graph, seed and size give the same bytes on any
//! number of threads, at any instruction-set level, on any machine.
//!
//! This crate is the facade: it re-exports the layers and adds the front ends' library side.
//!
//! | module | holds |
//! | --- | --- |
//! | [`fields`] | lane types, hashing, the noise kernels, fractal sums, patterns, distance fields |
//! | [`tables`] | rasters, colour spaces, image files (PNG, EXR, KTX 2.0), mip-maps |
//! | [`textures`] | colour ramps, tiled rendering, mappings, bump and normal maps, reaction-diffusion |
//! | [`graph`] | the texture-graph format: parse, validate, compile, evaluate; the node registry |
//! | [`render`] | the preview ray tracer and the caustics demo |
//! | [`output`] | rendering a graph output to PNG, EXR or memory, whole or by region |
//! | [`bake`], [`gltf`] | material sets for engines: maps, ORM, glTF 2.0 / GLB, KTX 2.0 |
//! | [`preview`], [`material`] | a graph as a material on the ray-traced preview objects |
//! | [`analyze`], [`gallery`], [`resample`], [`sample`], [`animate`] | the other CLI commands' library side |
//! | [`presets`] | the embedded preset documents |
//!
//! The `serve` feature adds `serve` (the playground's HTTP server) and the `zarr` feature
//! `zarr` (Zarr v3 stores filled shard by shard); both are on by default with `cli`. A
//! library user depends on `proctex` with `default-features = false`.
//!
//! ## A field from the library, and the same texture from a document
//!
//! ```
//! use proctex::fields::{fractal::{Fractal, FractalParams}, perlin::Perlin};
//! use proctex::{Field, Points};
//!
//! // A library field: five octaves of the seed-form Perlin noise.
//! let noise = Fractal::new(Perlin::new(7, 3).with_frequency(4.0), FractalParams::fbm(5));
//! let xs = [0.1, 0.2, 0.3, 0.4];
//! let zeros = [0.0; 4];
//! let mut out = [0.0; 4];
//! noise.eval_block(Points::new(&xs, &xs, &zeros, &zeros), &mut out); // batch first
//! assert_eq!(out[2], noise.eval(0.3, 0.3, 0.0, 0.0));                 // same bits per point
//!
//! // The same kind of texture from a graph document.
//! let doc = proctex::parse(proctex::presets::find("marble").unwrap().text, None).unwrap();
//! let graph = proctex::Graph::compile(&doc).unwrap();
//! let rgb = graph.output(Some("color")).unwrap().program.eval_point([0.5, 0.5, 0.0, 0.0]);
//! assert_eq!(rgb.len(), 3);
//! ```
//!
//! ## A document rendered to a file
//!
//! ```no_run
//! use proctex::output::{render_output, write_output, RenderOptions};
//!
//! let doc = proctex::parse(proctex::presets::find("clouds").unwrap().text, None)?;
//! let graph = proctex::Graph::compile(&doc)?;
//! let output = graph.output(None)?; // the first output
//! let opts = RenderOptions { width: 256, height: 256, ..RenderOptions::default() };
//! let raster = render_output(output, &opts, &|_, _| {})?; // raw linear values
//! write_output("clouds.png".as_ref(), output, raster, opts.depth)?; // sRGB PNG, atomically
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The command line, the format, the playground and the Python package are described in the
//! repository's README; the node reference is `proctex nodes TYPE`.
#![allow(clippy::result_large_err)]

pub mod analyze;
pub mod animate;
pub mod bake;
pub mod font;
pub mod gallery;
pub mod gltf;
pub mod material;
pub mod output;
pub mod presets;
pub mod preview;
pub mod resample;
pub mod sample;
#[cfg(feature = "serve")]
pub mod serve;
#[cfg(feature = "zarr")]
pub mod zarr;

pub use proctex_fields as fields;
pub use proctex_graph as graph;
pub use proctex_render as render;
pub use proctex_tables as tables;
pub use proctex_textures as textures;

pub use proctex_fields::{Field, Kernel, Points};
pub use proctex_graph::{parse, Document, Graph, GraphError};
