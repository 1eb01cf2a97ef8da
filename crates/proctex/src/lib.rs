#![doc = include_str!("../../../README.md")]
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
