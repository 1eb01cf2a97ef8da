//! Resampling a table to a new size through one of the interpolation kernels (nearest, bilinear, Catmull & Rom 1974, the prefiltered cubic B-spline of Unser 1999).
//!
//! Output texel `(k, l)` of a `W' × H'` result is the input table's interpolant evaluated at
//! the output texel's centre `uv = ((k + ½)/W', (l + ½)/H')` (the texel convention of
//! `docs/tables.md`; `[0, 1]²` spans both tables edge to edge). Consequences, all tested:
//!
//! - nearest at an integer factor `n` reproduces each input texel as an exact `n × n` block;
//! - every interpolating kernel (bilinear, Catmull-Rom, prefiltered B-spline) returns the
//!   input texel wherever an output centre falls on an input centre (odd factors `n`:
//!   output `n·i + (n−1)/2`);
//! - magnification shows the kernel: blocks, C0 ramps, C1 and C2 cubics.
//!
//! Minification through this function point-samples the interpolant (no prefiltering); use
//! a [`proctex_tables::MipMap`] to minify without aliasing.

use std::fmt;

use proctex_tables::{Interpolation, Table, TableError, TableSampler, WrapMode};

/// Why a resample failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ResampleError {
    /// The requested size has a zero side or is too large.
    Size(String),
}

impl fmt::Display for ResampleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ResampleError::Size(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for ResampleError {}

impl From<TableError> for ResampleError {
    fn from(e: TableError) -> Self {
        ResampleError::Size(e.to_string())
    }
}

/// Resamples `table` to `width × height` with `interpolation`, reading past the edges through
/// `wrap`. The B-spline is prefiltered, so it interpolates the texels.
///
/// ```
/// use proctex::resample::resample;
/// use proctex::tables::{Interpolation, Table, WrapMode};
/// let t = Table::new(2, 1, 1, vec![0.0, 1.0]).unwrap();
/// let big = resample(&t, 4, 2, Interpolation::Nearest, WrapMode::CLAMP).unwrap();
/// assert_eq!(&big.data()[..4], &[0.0, 0.0, 1.0, 1.0]);
/// ```
pub fn resample(
    table: &Table,
    width: usize,
    height: usize,
    interpolation: Interpolation,
    wrap: WrapMode,
) -> Result<Table, ResampleError> {
    if width == 0 || height == 0 {
        return Err(ResampleError::Size(format!(
            "size {width}x{height} has a zero side"
        )));
    }
    let channels = table.channels();
    crate::output::check_size(
        width,
        height,
        channels,
        proctex_tables::write::Depth::Sixteen,
    )
    .map_err(|e| ResampleError::Size(e.to_string()))?;
    let sampler = TableSampler::new(table.clone(), interpolation, wrap);
    let out = Table::from_uv_fn(width, height, channels, |u, v, texel| {
        let s = sampler.eval(u, v);
        texel.copy_from_slice(&s[..channels]);
    })?;
    Ok(out)
}
