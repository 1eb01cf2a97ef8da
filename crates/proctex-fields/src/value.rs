//! Value noise: random values on the integer lattice, interpolated.
//!
//! # Formula
//! Each lattice point `c ∈ ℤⁿ` holds `v_c = 2·u(h(c)) − 1`, where `h` is the lattice hash
//! [`crate::hash::lattice`] of the (optionally wrapped, see [`crate::tiling`]) coordinates
//! and `u` maps its top 24 bits to `[0, 1)`; the `v_c` are uniform on `[−1, 1]`. The noise
//! is a separable interpolation of these values:
//!
//! ```text
//! N(x) = Σ_c  Π_a  w(x_a − c_a) · v_c
//! ```
//!
//! over the `2ⁿ` lattice points around `x` for the two-point weights (nearest, linear,
//! cubic Hermite, quintic — see [`Fade`]) and over `4ⁿ` points for the four-point kernels
//! (Catmull-Rom, cubic B-spline — see [`Spline4`]); 2D thus combines 4 or 16 values and 3D
//! 8 or 64. The same code serves every dimension.
//!
//! # Range
//! `[−1, 1]` for the kernels with non-negative weights (nearest, linear, cubic, quintic,
//! B-spline: a convex combination of values in `[−1, 1]`). Catmull-Rom overshoots: per axis
//! `Σ|w| ≤ 1.25`, so `|N| ≤ 1.25ⁿ` ([`ValueNoise::output_range`]). For iid lattice values
//! the variance at a random point is `(1/3)·cⁿ` with `c = ∫₀¹ Σₖ wₖ(f)² df` (e.g. `c = 2/3`
//! for linear interpolation) — the conformance suite checks it.
//!
//! Source: lattice value noise, Perlin 1985 and D. Peachey in Ebert et al., *Texturing and
//! Modeling: A Procedural Approach*, ch. 2; interpolation kernels: Catmull & Rom 1974, Keys 1981.
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `seed` | selects the lattice values | — | any `u32` |
//! | `dims` | dimension (axes x, y, z, t used in order) | — | `1..=4` (clamped) |
//! | `interpolation` | [`ValueInterp`] | `Cubic` | enum |
//! | `frequency` | lattice cells per unit | `1` | finite; `0` gives a constant |
//! | `period` | per-axis period in cells ([`Period`]) | `[0; 4]` | `0` or `1..=2³¹` |
//!
//! # Example
//! ```
//! use proctex_fields::{Field, fade::Fade, value::{ValueInterp, ValueNoise}};
//! let n = ValueNoise::new(3, 2).with_fade(Fade::Quintic).with_frequency(4.0);
//! assert!(n.eval(0.1, 0.2, 0.0, 0.0).abs() <= 1.0);
//! let b = ValueNoise::new(3, 3).with_interp(ValueInterp::BSpline);
//! assert!(b.eval(0.5, 1.5, 2.5, 0.0).abs() <= 1.0);
//! ```
//!
//! # In a graph
//! The `value` node (`proctex nodes value` lists every parameter):
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.noise]
//! type = "value"
//! dimensions = 2
//! frequency = 8
//! interpolation = "catmull_rom"
//!
//! [outputs.value]
//! node = "noise"
//! ```

use crate::fade::{Fade, Spline4};
use crate::field::Kernel;
use crate::gradient::GradientKernel;
use crate::hash::{lattice, mix32, AxisKeys};
use crate::lane::{Real, Uint};
use crate::tiling::Period;

/// Interpolation of lattice values per axis (applied separably).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ValueInterp {
    /// Nearest lattice value (blocky, 1 point per axis in effect).
    Nearest,
    /// Linear (C0, 2 points per axis).
    Linear,
    /// Cubic Hermite / smoothstep `3f² − 2f³` (C1, 2 points per axis).
    Cubic,
    /// Quintic `6f⁵ − 15f⁴ + 10f³` (C2, 2 points per axis).
    Quintic,
    /// Catmull-Rom spline (interpolating, C1, 4 points per axis).
    CatmullRom,
    /// Uniform cubic B-spline (approximating, C2, 4 points per axis).
    BSpline,
}

impl ValueInterp {
    /// The two-point fade of this interpolation, or `None` for the four-point kernels.
    #[must_use]
    pub fn fade(self) -> Option<Fade> {
        match self {
            ValueInterp::Nearest => Some(Fade::Nearest),
            ValueInterp::Linear => Some(Fade::Linear),
            ValueInterp::Cubic => Some(Fade::Cubic),
            ValueInterp::Quintic => Some(Fade::Quintic),
            ValueInterp::CatmullRom | ValueInterp::BSpline => None,
        }
    }
}

impl From<Fade> for ValueInterp {
    fn from(f: Fade) -> Self {
        match f {
            Fade::Nearest => ValueInterp::Nearest,
            Fade::Linear => ValueInterp::Linear,
            Fade::Cubic => ValueInterp::Cubic,
            Fade::Quintic => ValueInterp::Quintic,
        }
    }
}

/// Value noise in 1 to 4 dimensions. See the [module documentation](self).
#[derive(Clone, Copy, Debug)]
pub struct ValueNoise {
    seed: u32,
    dims: usize,
    interp: ValueInterp,
    frequency: f32,
    period: Period,
}

/// Sums `Σ_k Π_a w[a][k_a] · value(k)` over the `Sⁿ` lattice points numbered by their
/// per-axis indices `k ∈ 0..S`; with `GRAD` also the gradient (using the weight slopes
/// `dw`). The value is computed identically with and without `GRAD`.
#[inline(always)]
pub(crate) fn separable_sum<R: Real, const D: usize, const S: usize, const GRAD: bool>(
    w: &[[R; S]; D],
    dw: &[[R; S]; D],
    value: impl Fn([usize; D]) -> R,
) -> (R, [R; D]) {
    let mut sum = R::zero();
    let mut grad = [R::zero(); D];
    let mut n = 1;
    for _ in 0..D {
        n *= S;
    }
    for corner in 0..n {
        let mut k = [0usize; D];
        let mut rest = corner;
        let mut weight = R::one();
        for a in 0..D {
            k[a] = rest % S;
            rest /= S;
            weight = weight * w[a][k[a]];
        }
        let v = value(k);
        sum = sum + weight * v;
        if GRAD {
            for (a, g) in grad.iter_mut().enumerate() {
                let mut d = v;
                for b in 0..D {
                    d = d * if a == b { dw[b][k[b]] } else { w[b][k[b]] };
                }
                *g = *g + d;
            }
        }
    }
    (sum, grad)
}

impl ValueNoise {
    /// Noise of `dims` dimensions (clamped to 1..=4), cubic interpolation, frequency 1.
    #[must_use]
    pub fn new(seed: u32, dims: usize) -> Self {
        ValueNoise {
            seed,
            dims: dims.clamp(1, 4),
            interp: ValueInterp::Cubic,
            frequency: 1.0,
            period: Period::NONE,
        }
    }
    /// Replaces the interpolation by a two-point fade.
    #[must_use]
    pub fn with_fade(mut self, fade: Fade) -> Self {
        self.interp = fade.into();
        self
    }
    /// Replaces the interpolation.
    #[must_use]
    pub fn with_interp(mut self, interp: ValueInterp) -> Self {
        self.interp = interp;
        self
    }
    lattice_parameters!(frequency, period, dims);

    /// The interpolation.
    #[must_use]
    pub fn interp(&self) -> ValueInterp {
        self.interp
    }
    /// Guaranteed output bounds `(lo, hi)`.
    #[must_use]
    pub fn output_range(&self) -> (f32, f32) {
        let b = match self.interp {
            // 1.25ⁿ by products (exact: n ≤ 4).
            ValueInterp::CatmullRom => (0..self.dims).fold(1.0f32, |p, _| p * 1.25),
            _ => 1.0,
        };
        (-b, b)
    }

    /// The lattice value `v_c ∈ [−1, 1)` at integer lattice coordinates (coordinates beyond
    /// `dims` ignored, missing ones taken as 0; wrapped by the period).
    #[must_use]
    pub fn lattice_value<const N: usize>(&self, coords: [i32; N]) -> f32 {
        let c: [u32; 4] = core::array::from_fn(|a| {
            self.period
                .wrap(a, coords.get(a).copied().unwrap_or(0) as u32)
        });
        match self.dims {
            1 => value_at::<f32, 1>(self.seed, [c[0]]),
            2 => value_at::<f32, 2>(self.seed, [c[0], c[1]]),
            3 => value_at::<f32, 3>(self.seed, [c[0], c[1], c[2]]),
            _ => value_at::<f32, 4>(self.seed, c),
        }
    }

    #[inline(always)]
    fn eval_d<R: Real, const D: usize, const GRAD: bool>(&self, p: [R; D]) -> (R, [R; D]) {
        let mut cell = [R::U::splat(0); D];
        let mut f = [R::zero(); D];
        // Axes written out (`axes!`: a loop over them can be vectorised across the axes).
        axes!(a < D, {
            cell[a] = p[a].floor_to_u();
            // The clamp changes no in-range value; it keeps NaN, ±∞ and |x| ≥ 2³¹ finite.
            f[a] = (p[a] - p[a].floor()).clamp(0.0, 1.0);
        });
        match self.interp.fade() {
            Some(fade) => {
                let mut coords = [[R::U::splat(0); 2]; D];
                let mut w = [[R::zero(); 2]; D];
                let mut dw = [[R::zero(); 2]; D];
                for a in 0..D {
                    coords[a] = [
                        self.period.wrap(a, cell[a]),
                        self.period.step(a, cell[a], 1),
                    ];
                    let (w0, w1) = fade.weights(f[a]);
                    w[a] = [w0, w1];
                    if GRAD {
                        let s = fade.slope(f[a]);
                        dw[a] = [-s, s];
                    }
                }
                // The key terms multiplied once per cell ([`AxisKeys`]).
                let keys = AxisKeys::new(self.seed, &coords);
                separable_sum::<R, D, 2, GRAD>(&w, &dw, |k| value_of(mix32(keys.key(k))))
            }
            None => {
                let k = match self.interp {
                    ValueInterp::CatmullRom => Spline4::CatmullRom,
                    _ => Spline4::BSpline,
                };
                let mut coords = [[R::U::splat(0); 4]; D];
                let mut w = [[R::zero(); 4]; D];
                let mut dw = [[R::zero(); 4]; D];
                for a in 0..D {
                    coords[a] =
                        crate::lane::gen_array(|j| self.period.step(a, cell[a], j as i32 - 1));
                    w[a] = k.weights(f[a]);
                    if GRAD {
                        dw[a] = k.slopes(f[a]);
                    }
                }
                let keys = AxisKeys::new(self.seed, &coords);
                separable_sum::<R, D, 4, GRAD>(&w, &dw, |k| value_of(mix32(keys.key(k))))
            }
        }
    }

    #[inline(always)]
    fn eval_any<R: Real, const GRAD: bool>(&self, p: [R; 4]) -> (R, [R; 4]) {
        let s = R::splat(self.frequency);
        let q = crate::lane::map_array(p, |v| v * s);
        dispatch_dims!(self, eval_d, R, GRAD, q, self.frequency)
    }
}

/// The lattice value at (already wrapped) integer coordinates.
#[inline(always)]
fn value_at<R: Real, const D: usize>(seed: u32, c: [R::U; D]) -> R {
    value_of(lattice(seed, c))
}

/// The lattice value of a lattice hash.
#[inline(always)]
fn value_of<R: Real>(h: R::U) -> R {
    h.unit_float() * R::splat(2.0) - R::one()
}

impl Kernel for ValueNoise {
    compiled_here!();
    octave_sum_compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        self.eval_any::<R, false>(p).0
    }
}

impl GradientKernel for ValueNoise {
    gradient_compiled_here!();
    #[inline(always)]
    fn eval_grad_lanes<R: Real>(&self, p: [R; 4]) -> (R, [R; 4]) {
        self.eval_any::<R, true>(p)
    }
}
