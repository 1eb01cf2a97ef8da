//! # proctex-fields — the fields layer
//!
//! Pure functions of (point, seed, parameters): noise kernels, fractal sums, patterns and
//! distance fields. Nothing here sees a surface, a table or a file.
//!
//! - [`lane`]: the lane types every kernel is written over (one source, one or many lanes);
//! - [`field`]: the batch contract ([`Field`], [`Kernel`], [`Points`]);
//! - [`hash`]: lattice hashing and seed derivation;
//! - [`fade`]: interpolation weights;
//! - [`white`], [`value`], [`perlin`] (seed form), [`improved`] (Perlin 2002), [`simplex`]:
//!   lattice noises; [`tiling`]: integer periods for all but simplex; [`gradient`]:
//!   analytic derivatives; [`fractal`]: fBm, turbulence, ridged and hybrid multifractals;
//! - [`pattern`]: checkerboard and stripes; [`distance`]: plane and axis distances;
//! - [`worley`]: cellular noise; [`sparse_convolution`]: Lewis's sparse convolution noise;
//!   [`gabor`]: Gabor noise; [`fourier`]: Fourier (spectral) synthesis; [`warp`]: domain
//!   warps; [`analysis`]: statistics and spectra of sample grids;
//! - [`patterns`]: antialiased (footprint-filtered) checkerboards, stripes, stars, dots,
//!   bricks, tiles and gradients.
//!
//! Numerical conventions of the lattice noises: a cell offset is exact while the scaled
//! coordinate satisfies `|f·x| < 2²⁴`; NaN, ±∞ and larger coordinates never panic and give
//! some finite value (the cell offset is clamped to its valid interval), which is
//! unspecified beyond that.
//!
//! ```
//! use proctex_fields::{Field, Points, perlin::Perlin};
//! let noise = Perlin::new(42, 2).with_frequency(4.0);
//! let xs = [0.1, 0.2, 0.3];
//! let zeros = [0.0; 3];
//! let mut out = [0.0; 3];
//! noise.eval_block(Points::new(&xs, &xs, &zeros, &zeros), &mut out);
//! assert_eq!(out[1], noise.eval(0.2, 0.2, 0.0, 0.0));
//! ```

// Kernels index several per-axis arrays with one axis counter (`for a in 0..D`), which
// reads more plainly than zipped iterators and is the style of every lattice kernel here.
#![allow(clippy::needless_range_loop)]

pub mod dispatch;
#[macro_use]
mod macros;

mod columns;
pub mod distance;
pub mod fade;
pub mod field;
pub mod fractal;
pub mod gradient;
pub mod hash;
mod hypercube;
pub mod improved;
pub mod lane;
pub mod pattern;
pub mod patterns;
pub mod perlin;
pub mod simplex;
pub mod tiling;
pub mod value;
pub mod white;

pub mod analysis;
pub mod fourier;
pub mod gabor;
pub mod sparse_convolution;
pub mod warp;
pub mod worley;

pub use field::{
    point_through_block, run_kernel, run_kernel_at, run_lanes_at, BlockAt, Field, Kernel,
    KernelVisitor, LanesAt, PointBuf, Points,
};
pub use gradient::GradientKernel;
