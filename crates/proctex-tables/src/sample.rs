//! Interpolated lookups in a table: nearest, bilinear, bicubic Catmull-Rom and cubic
//! B-spline, each with its derivatives `∂/∂u`, `∂/∂v`.
//!
//! # Coordinates
//! A lookup at `(u, v)` works in continuous texel coordinates `x = u·W − ½`, `y = v·H − ½`,
//! in which texel `(i, j)` (`j` from the bottom) is centred at `(i, j)`. With `i₀ = ⌊x⌋` and
//! `t = x − i₀ ∈ [0, 1)`, a separable kernel gives the weights of the texels around `i₀`.
//! Derivatives follow from `∂/∂u = W·∂/∂x` and `∂/∂v = H·∂/∂y`.
//!
//! # Beyond the table
//! Every kernel reads the signal extended by the axis's [`Wrap`]: each tap's index goes
//! through [`Wrap::index`] on its own, so a lookup is the kernel applied to the extended
//! signal, for points inside the table, in the half-texel band along its edges and beyond.
//! - [`Wrap::Repeat`] and [`Wrap::Mirror`]: the tiled or reflected table (periods `n` and
//!   `2n`).
//! - [`Wrap::Clamp`] (clamp-to-edge, as GPUs, OpenImageIO and `scipy.ndimage`'s
//!   `mode="nearest"` do it): every tap reads `s[clamp(i, 0, n − 1)]`. Nearest and bilinear
//!   are then constant beyond the first and last texel centres; Catmull-Rom reaches one
//!   texel further (between the edge centre and the table edge it still bends towards the
//!   inner neighbour) and is constant for `x ≤ −1` and `x ≥ n`. Where the taps all read
//!   the same texel the coordinate is held at the start of that constant run, which gives
//!   the same value and a derivative of exactly 0.
//! - The B-spline reads coefficients ([`crate::bspline`]): those of the extended signal, so
//!   that `f(x) = Σ_k c[k] β³(x − k)` over all integers `k` passes through the extended
//!   texels everywhere. Under clamp they do not stop at the edge: the coefficient table
//!   carries a border of [`bspline::CLAMP_BORDER`] coefficients beyond each end of the axis
//!   and the taps are clamped into that bordered range ([`sample_bordered`]). The spline
//!   approaches the edge value geometrically (within `f32` resolution of it from about 14
//!   texels out) and is exactly constant beyond the border.
//!
//! # Kernels (weights of texels `i₀−1, i₀, i₀+1, i₀+2`)
//! - **Nearest**: the texel containing the point, `i = ⌊u·W⌋`; piecewise constant, derivative 0
//!   (the Wolfenstein 3D look).
//! - **Bilinear** (`i₀, i₀+1`): `(1 − t, t)`; C0.
//! - **Catmull-Rom** (Catmull & Rom 1974; the cubic convolution kernel with `a = −½`, Keys
//!   1981): `((−t³ + 2t² − t)/2, (3t³ − 5t² + 2)/2, (−3t³ + 4t² + t)/2, (t³ − t²)/2)`;
//!   interpolating, C1.
//! - **Cubic B-spline**: `((1 − t)³/6, (3t³ − 6t² + 4)/6, (−3t³ + 3t² + 3t + 1)/6, t³/6)`;
//!   C2 and approximating. It interpolates the table once the table is replaced by its
//!   B-spline coefficients ([`crate::bspline::prefilter`]); [`TableSampler::new`] does that.
//!
//! 2D cubic lookups combine 4 × 4 = 16 texels. Weights and sums are in `f64`.

use crate::bspline;
use crate::table::Table;
use crate::wrap::{Wrap, WrapMode};

/// Interpolation between texels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Nearest texel (no interpolation).
    Nearest,
    /// Bilinear, C0.
    #[default]
    Bilinear,
    /// Bicubic Catmull-Rom, interpolating and C1.
    CatmullRom,
    /// Cubic B-spline, C2; interpolating when the table is prefiltered.
    BSpline,
}

/// A value with its derivatives along `u` and `v` (unused channels 0).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// The interpolated value.
    pub value: [f32; 4],
    /// `∂value/∂u`.
    pub du: [f32; 4],
    /// `∂value/∂v`.
    pub dv: [f32; 4],
}

/// Up to four weights for consecutive texels from `start`, with their derivatives in `t`.
struct Weights {
    start: i64,
    n: usize,
    w: [f64; 4],
    dw: [f64; 4],
}

#[inline]
fn weights(interp: Interpolation, x: f64) -> Weights {
    match interp {
        Interpolation::Nearest => {
            // x = u·W − ½, so ⌊x + ½⌋ = ⌊u·W⌋.
            Weights {
                start: (x + 0.5).floor() as i64,
                n: 1,
                w: [1.0, 0.0, 0.0, 0.0],
                dw: [0.0; 4],
            }
        }
        Interpolation::Bilinear => {
            let i0 = x.floor();
            let t = x - i0;
            Weights {
                start: i0 as i64,
                n: 2,
                w: [1.0 - t, t, 0.0, 0.0],
                dw: [-1.0, 1.0, 0.0, 0.0],
            }
        }
        Interpolation::CatmullRom => {
            let i0 = x.floor();
            let t = x - i0;
            let (t2, t3) = (t * t, t * t * t);
            Weights {
                start: i0 as i64 - 1,
                n: 4,
                w: [
                    0.5 * (-t3 + 2.0 * t2 - t),
                    0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
                    0.5 * (-3.0 * t3 + 4.0 * t2 + t),
                    0.5 * (t3 - t2),
                ],
                dw: [
                    0.5 * (-3.0 * t2 + 4.0 * t - 1.0),
                    0.5 * (9.0 * t2 - 10.0 * t),
                    0.5 * (-9.0 * t2 + 8.0 * t + 1.0),
                    0.5 * (3.0 * t2 - 2.0 * t),
                ],
            }
        }
        Interpolation::BSpline => {
            let i0 = x.floor();
            let t = x - i0;
            let (t2, t3) = (t * t, t * t * t);
            let s = 1.0 - t;
            Weights {
                start: i0 as i64 - 1,
                n: 4,
                w: [
                    s * s * s / 6.0,
                    (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
                    (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
                    t3 / 6.0,
                ],
                dw: [
                    -0.5 * s * s,
                    0.5 * (3.0 * t2 - 4.0 * t),
                    0.5 * (-3.0 * t2 + 2.0 * t + 1.0),
                    0.5 * t2,
                ],
            }
        }
    }
}

/// Maps a non-finite coordinate to 0 so that no lookup reads out of range or yields NaN.
#[inline]
fn finite(x: f64) -> f64 {
    if x.is_finite() {
        // Keep far coordinates in a range where i64 conversion is exact.
        x.clamp(-1.0e15, 1.0e15)
    } else {
        0.0
    }
}

/// For a clamped axis of `n` texels with `b` border texels beyond each end, the texel
/// coordinate held inside the range beyond which every tap of `interp` reads the same
/// (edge) texel, and the factor (0 or 1) that applies to the derivative along that axis.
/// Holding the coordinate there changes no value (the lookup is constant beyond) and makes
/// the derivative exactly 0.
#[inline]
fn clamp_axis(x: f64, wrap: Wrap, interp: Interpolation, n: usize, b: usize) -> (f64, f64) {
    if wrap != Wrap::Clamp {
        return (x, 1.0);
    }
    // Nearest and bilinear read i₀ (and i₀ + 1); the cubics reach one texel further out on
    // each side (i₀ − 1 … i₀ + 2, and at t = 0 only i₀ has a weight).
    let reach = match interp {
        Interpolation::Nearest | Interpolation::Bilinear => 0.0,
        Interpolation::CatmullRom | Interpolation::BSpline => 1.0,
    };
    let lo = -(b as f64) - reach;
    let hi = (n - 1 + b) as f64 + reach;
    if x < lo {
        (lo, 0.0)
    } else if x > hi {
        (hi, 0.0)
    } else {
        (x, 1.0)
    }
}

/// The texel index that texel `i` of an axis of `n` texels reads in a table with `b` border
/// texels beyond each end of the axis: clamped into the bordered range under
/// [`Wrap::Clamp`], wrapped into the table (past the border) otherwise.
#[inline]
fn tap(wrap: Wrap, i: i64, n: usize, b: usize) -> usize {
    match wrap {
        Wrap::Clamp => Wrap::Clamp.index(i + b as i64, n + 2 * b),
        Wrap::Repeat | Wrap::Mirror => wrap.index(i, n) + b,
    }
}

/// Interpolates `table` as stored (no prefilter, no border) at `(u, v)`, with derivatives.
///
/// With [`Interpolation::BSpline`] the table is read as B-spline coefficients, extended
/// beyond the table like texels. [`crate::bspline::prefilter`] turns a table into the
/// coefficients that interpolate it; under [`Wrap::Clamp`] those carry a border and are read
/// with [`sample_bordered`]. [`TableSampler`] does all of that for you.
#[must_use]
pub fn sample_raw(table: &Table, interp: Interpolation, wrap: WrapMode, u: f32, v: f32) -> Sample {
    sample_bordered(table, [0, 0], interp, wrap, u, v)
}

/// Interpolates `table` at `(u, v)` when it carries `border[0]` extra texels left and right
/// of the table and `border[1]` below and above it (the layout of
/// [`crate::bspline::prefilter`]'s output, whose borders are [`crate::bspline::borders`]):
/// the table proper is the `(W − 2·border[0]) × (H − 2·border[1])` texels inside, `u` and
/// `v` span it, and its texel `(i, j)` is stored at `(i + border[0], j + border[1])`. A
/// clamped axis clamps the taps into the whole bordered range; a repeat or mirror axis
/// wraps into the table proper. A border that leaves no texel inside is reduced until one
/// is left.
#[must_use]
pub fn sample_bordered(
    table: &Table,
    border: [usize; 2],
    interp: Interpolation,
    wrap: WrapMode,
    u: f32,
    v: f32,
) -> Sample {
    let (pw, ph, ch) = (table.width(), table.height(), table.channels());
    let bu = border[0].min((pw - 1) / 2);
    let bv = border[1].min((ph - 1) / 2);
    let (w, h) = (pw - 2 * bu, ph - 2 * bv);
    let (x, kx) = clamp_axis(finite(f64::from(u) * w as f64 - 0.5), wrap.u, interp, w, bu);
    let (y, ky) = clamp_axis(finite(f64::from(v) * h as f64 - 0.5), wrap.v, interp, h, bv);
    let wx = weights(interp, x);
    let wy = weights(interp, y);
    let mut val = [0.0f64; 4];
    let mut dx = [0.0f64; 4];
    let mut dy = [0.0f64; 4];
    for b in 0..wy.n {
        let j = tap(wrap.v, wy.start + b as i64, h, bv);
        for a in 0..wx.n {
            let i = tap(wrap.u, wx.start + a as i64, w, bu);
            let texel = table.texel(i, j);
            let (w0, dw0) = (wx.w[a] * wy.w[b], wx.dw[a] * wy.w[b]);
            let dw1 = wx.w[a] * wy.dw[b];
            for c in 0..ch {
                let t = f64::from(texel[c]);
                val[c] += w0 * t;
                dx[c] += dw0 * t;
                dy[c] += dw1 * t;
            }
        }
    }
    Sample {
        value: val.map(|s| s as f32),
        du: dx.map(|s| (s * w as f64 * kx) as f32),
        dv: dy.map(|s| (s * h as f64 * ky) as f32),
    }
}

/// A table ready for interpolated lookups: the interpolation, the wrap mode and, for the
/// B-spline, the prefiltered coefficients.
///
/// ```
/// use proctex_tables::{sample::{Interpolation, TableSampler}, table::Table, wrap::WrapMode};
/// let t = Table::new(4, 3, 1, (0..12).map(|k| (k * k % 7) as f32).collect()).unwrap();
/// let s = TableSampler::new(t.clone(), Interpolation::BSpline, WrapMode::REPEAT);
/// // Interpolating: the value at a texel centre is the texel.
/// let [u, v] = Table::texel_center(2, 1, 4, 3);
/// assert!((s.eval(u, v)[0] - t.texel(2, 1)[0]).abs() < 1e-4);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TableSampler {
    coefficients: Table,
    border: [usize; 2],
    interpolation: Interpolation,
    wrap: WrapMode,
}

impl TableSampler {
    /// A sampler over `table`; for [`Interpolation::BSpline`] the table is prefiltered with
    /// the boundary matching `wrap` so the spline interpolates the texels (and, under
    /// [`Wrap::Clamp`], the edge-extended texels beyond the table).
    #[must_use]
    pub fn new(table: Table, interpolation: Interpolation, wrap: WrapMode) -> Self {
        let (coefficients, border) = if interpolation == Interpolation::BSpline {
            (bspline::prefilter(&table, wrap), bspline::borders(wrap))
        } else {
            (table, [0, 0])
        };
        TableSampler {
            coefficients,
            border,
            interpolation,
            wrap,
        }
    }

    /// A sampler that reads `table` as it is, even for the B-spline (which then smooths the
    /// table instead of interpolating it: an approximating C2 spline).
    #[must_use]
    pub fn without_prefilter(table: Table, interpolation: Interpolation, wrap: WrapMode) -> Self {
        TableSampler {
            coefficients: table,
            border: [0, 0],
            interpolation,
            wrap,
        }
    }

    /// The table the kernels read: the table itself, or the B-spline coefficients after a
    /// prefilter, with their [`TableSampler::border`] on clamped axes.
    #[must_use]
    pub fn coefficients(&self) -> &Table {
        &self.coefficients
    }
    /// The border of [`TableSampler::coefficients`] beyond each end of the table,
    /// `[along u, along v]` (nonzero only for a prefiltered B-spline on clamped axes).
    #[must_use]
    pub fn border(&self) -> [usize; 2] {
        self.border
    }
    /// The interpolation.
    #[must_use]
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }
    /// The wrap mode.
    #[must_use]
    pub fn wrap(&self) -> WrapMode {
        self.wrap
    }
    /// Channels per value.
    #[must_use]
    pub fn channels(&self) -> usize {
        self.coefficients.channels()
    }

    /// The interpolated value at `(u, v)` (unused channels 0).
    #[must_use]
    pub fn eval(&self, u: f32, v: f32) -> [f32; 4] {
        self.eval_with_derivatives(u, v).value
    }

    /// The value and its derivatives `∂/∂u`, `∂/∂v` at `(u, v)`. Nearest gives derivative 0.
    #[must_use]
    pub fn eval_with_derivatives(&self, u: f32, v: f32) -> Sample {
        sample_bordered(
            &self.coefficients,
            self.border,
            self.interpolation,
            self.wrap,
            u,
            v,
        )
    }

    /// Evaluates channel `channel` at the points `(us[k], vs[k])` into `out` (the batch
    /// form; `out.len()` values are written, the shortest of the three slices decides).
    pub fn eval_block(&self, us: &[f32], vs: &[f32], channel: usize, out: &mut [f32]) {
        let c = channel.min(3);
        for ((o, &u), &v) in out.iter_mut().zip(us).zip(vs) {
            *o = self.eval(u, v)[c];
        }
    }
}
