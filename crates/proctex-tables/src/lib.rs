//! # proctex-tables — the tables layer
//!
//! Rasters and everything that reads or writes them: colour spaces, image encoding. Tables
//! never see noise.
//!
//! - [`table`]: the [`Table`] raster and its texel conventions;
//! - [`wrap`]: repeat, clamp and mirror, per axis;
//! - [`sample`]: nearest, bilinear, Catmull-Rom and B-spline lookups with derivatives;
//! - [`bspline`]: the B-spline prefilter that makes the cubic B-spline interpolate;
//! - [`mipmap`]: the pyramid and its footprint lookups (trilinear, [`ewa`]);
//! - [`load`]: PNG / JPEG / EXR files into linear float tables;
//! - [`mod@write`]: PNG / EXR encoding with atomic replacement;
//! - [`color_space`]: sRGB transfer functions;
//! - [`anim`]: animated GIF, APNG and numbered PNG frame sequences, written atomically.
//!
//! ```
//! use proctex_tables::{Interpolation, Table, TableSampler, WrapMode};
//! let t = Table::from_uv_fn(8, 4, 1, |u, v, out| out[0] = u + v).unwrap();
//! let s = TableSampler::new(t, Interpolation::CatmullRom, WrapMode::CLAMP);
//! let d = s.eval_with_derivatives(0.5, 0.5);
//! assert!((d.value[0] - 1.0).abs() < 1e-5 && (d.du[0] - 1.0).abs() < 1e-4);
//! ```

// Kernels index several per-axis arrays in lock step; range loops say that best.
#![allow(clippy::needless_range_loop)]

pub mod anim;
pub mod bspline;
pub mod color_space;
pub mod ewa;
pub mod ktx2;
pub mod load;
pub mod mipmap;
pub mod png_data;
pub mod sample;
pub mod table;
pub mod wrap;
pub mod write;

pub use color_space::ColorSpace;
pub use mipmap::{Footprint, MipFilter, MipMap};
pub use sample::{Interpolation, Sample, TableSampler};
pub use table::{Table, TableError};
pub use wrap::{Wrap, WrapMode};
