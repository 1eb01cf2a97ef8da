//! Antialiased regular patterns: checkerboards, stripes, stars, dots, bricks and tiles,
//! gradients — each evaluated with a footprint.
//!
//! Every pattern here implements [`FilteredPattern`]: its value at a point *averaged over a
//! box footprint* of side `width` (the sample's filter width in texture units, as a mapping
//! reports it). With `width = 0` the value is the exact point value. A pattern with a closed
//! form of its box filter uses it; the others average `k²` (or `k³` in 3D) sub-samples
//! spread over the footprint by a fixed low-discrepancy sequence — deterministic, so the
//! same point and width always give the same bits.
//!
//! # The filtered checkerboard
//! The 1D square wave `c(t) = ⌊t⌋ mod 2` has the running integral
//!
//! ```text
//! I(t) = ∫₀ᵗ c = ⌊t/2⌋ + max(0, t − 2⌊t/2⌋ − 1)
//! ```
//!
//! (a staircase with linear ramps — the "bump integral"), so its box filter of half-width
//! `h` is `c̄(t) = (I(t + h) − I(t − h)) / 2h`, exact. The 2D board is `c(x) ⊕ c(y)`; because
//! xor of 0/1 values is the multilinear `a + b − 2ab` and the box filter is separable, the
//! filtered board is exactly `c̄x + c̄y − 2 c̄x c̄y`; in 3D,
//! `a + b + c − 2(ab + bc + ca) + 4abc`. Source: Pharr, Jakob and Humphreys, *Physically
//! Based Rendering* (pbrt), 3rd ed. §10.5.1 and 4th ed. §10.5 ("closed-form box-filtered
//! checkerboard"); Ebert et al., *Texturing and Modeling*, ch. 2 (antialiased stripes by
//! integrating the pulse train). As the footprint grows the value tends to 1/2:
//! `|c̄ − ½| ≤ 1/(4h)` per axis.
//!
//! The same integral with a duty cycle `δ`, `I(t) = ⌊t⌋ δ + min(frac t, δ)`, filters
//! [`FilteredStripes`] and the joints of [`Bricks`] when the rows are not offset (tiles).
//!
//! # Example
//! ```
//! use proctex_fields::patterns::{FilteredChecker, FilteredPattern};
//! let board = FilteredChecker { frequency: 1.0, dims: 2 };
//! assert_eq!(board.eval_filtered([1.5f32, 0.5, 0.0, 0.0], 0.0), 1.0);
//! // A footprint of many squares averages to grey.
//! let far = board.eval_filtered([1.3f32, 0.7, 0.0, 0.0], 40.0);
//! assert!((far - 0.5).abs() < 1e-3);
//! ```

use crate::field::{Kernel, Points};
use crate::lane::{F32x8, Real, WIDTH};

/// A pattern averaged over a square (cubic in 3D) box footprint.
pub trait FilteredPattern: Send + Sync {
    /// Mean of the pattern over the box of side `width` (texture units) centred on
    /// `p = [x, y, z, t]`; the point value when `width = 0`.
    fn eval_filtered<R: Real>(&self, p: [R; 4], width: R) -> R;
}

/// A [`FilteredPattern`] with one fixed footprint width, usable wherever a [`Kernel`] (and so
/// a [`crate::Field`]) is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Filtered<P> {
    /// The pattern.
    pub pattern: P,
    /// Footprint width in texture units.
    pub width: f32,
}

impl<P: FilteredPattern> Kernel for Filtered<P> {
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        self.pattern.eval_filtered(p, R::splat(self.width))
    }
}

/// Evaluates `pattern` over a block with a footprint width per point, [`WIDTH`] lanes at a
/// time (the tail padded by repeating its last point, as [`crate::run_kernel`] does), so
/// the batch gives the same bits as [`FilteredPattern::eval_filtered`] on `f32`.
///
/// # Panics
/// When `widths` or `out` differ in length from the block (a programming error).
pub fn run_filtered<P: FilteredPattern + ?Sized>(
    pattern: &P,
    p: Points<'_>,
    widths: &[f32],
    out: &mut [f32],
) {
    let n = p.len();
    assert!(widths.len() == n && out.len() == n, "block lengths differ");
    let mut i = 0;
    while i + WIDTH <= n {
        let lanes = [
            F32x8::load(&p.x[i..]),
            F32x8::load(&p.y[i..]),
            F32x8::load(&p.z[i..]),
            F32x8::load(&p.t[i..]),
        ];
        pattern
            .eval_filtered(lanes, F32x8::load(&widths[i..]))
            .store(&mut out[i..]);
        i += WIDTH;
    }
    if i < n {
        let rest = n - i;
        let pad = |s: &[f32]| F32x8::from_fn(|l| s[i + l.min(rest - 1)]);
        let v = pattern.eval_filtered([pad(p.x), pad(p.y), pad(p.z), pad(p.t)], pad(widths));
        out[i..].copy_from_slice(&v.0[..rest]);
    }
}

// ---------------------------------------------------------------------------------------
// Closed-form 1D filters.

/// Below this half-width (in pattern units) the point value is returned.
const TINY: f32 = 1e-6;

/// Box filter of the pulse train `q(t) = [frac(t) < duty]` over `[t − h, t + h]`.
#[inline(always)]
fn box_pulse<R: Real>(t: R, h: R, duty: R) -> R {
    let integral = |x: R| {
        let fl = x.floor();
        fl * duty + (x - fl).min(duty)
    };
    let point = R::select((t - t.floor()).lt(duty), R::one(), R::zero());
    let tiny = h.lt(R::splat(TINY));
    let hs = R::select(tiny, R::one(), h);
    let filtered = ((integral(t + hs) - integral(t - hs)) / (hs + hs)).clamp(0.0, 1.0);
    R::select(tiny, point, filtered)
}

/// Box filter of `c(t) = ⌊t⌋ mod 2` over `[t − h, t + h]`.
#[inline(always)]
fn box_square<R: Real>(t: R, h: R) -> R {
    // c(t) = 1 − q(t/2) with duty 1/2.
    R::one() - box_pulse(t * R::splat(0.5), h * R::splat(0.5), R::splat(0.5))
}

/// Box filter of `clamp(t, 0, 1)` over `[t − h, t + h]`, from its integral
/// `C(t) = 0 (t < 0), t²/2 (0 ≤ t ≤ 1), t − 1/2 (t > 1)`.
#[inline(always)]
fn box_ramp<R: Real>(t: R, h: R) -> R {
    let integral = |x: R| {
        let c = x.clamp(0.0, 1.0);
        c * c * R::splat(0.5) + (x - R::one()).max(R::zero())
    };
    let tiny = h.lt(R::splat(TINY));
    let hs = R::select(tiny, R::one(), h);
    let filtered = ((integral(t + hs) - integral(t - hs)) / (hs + hs)).clamp(0.0, 1.0);
    R::select(tiny, t.clamp(0.0, 1.0), filtered)
}

/// Mean of `f` over `N = k^dims` sub-samples of the box of side `width` centred on `p`;
/// `dims` is 2 (x, y) or 3 (x, y, z). The offsets are the first `N` points of Roberts'
/// additive-recurrence low-discrepancy sequence (`Rd`: `xᵢ = frac(½ + i·αⱼ)`, `αⱼ = φ_d^−j`
/// with `φ₂ = 1.3247…` the plastic number, `φ₃ = 1.2207…`; M. Roberts, "The unreasonable
/// effectiveness of quasirandom sequences", 2018): as evenly spread as a `k × k` grid, but
/// without a grid's regular rows, which would alias against a periodic pattern. They are
/// fixed, so the result is deterministic; their centroid is moved onto `p`, so a linear
/// function is filtered exactly. A zero width gives `f(p)` exactly.
#[inline(always)]
fn supersample<R: Real>(p: [R; 4], width: R, k: usize, dims: usize, f: impl Fn([R; 3]) -> R) -> R {
    let k = k.clamp(1, 16);
    let point = f([p[0], p[1], p[2]]);
    let (n, alpha) = if dims >= 3 {
        let g = 1.220_744_1_f64;
        (k * k * k, [1.0 / g, 1.0 / (g * g), 1.0 / (g * g * g)])
    } else {
        let g = 1.324_717_957_244_746_f64;
        (k * k, [1.0 / g, 1.0 / (g * g), 0.0])
    };
    let frac_off = |i: usize, a: f64| {
        let v = 0.5 + i as f64 * a;
        v - v.floor() - 0.5
    };
    // Centre the point set on the footprint so a linear function is filtered exactly.
    let mut centroid = [0.0f64; 3];
    for i in 0..n {
        for (c, &a) in centroid.iter_mut().zip(&alpha) {
            *c += frac_off(i, a) / n as f64;
        }
    }
    let mut sum = R::zero();
    for i in 0..n {
        let o = |j: usize| width * R::splat((frac_off(i, alpha[j]) - centroid[j]) as f32);
        let z = if dims >= 3 { p[2] + o(2) } else { p[2] };
        sum = sum + f([p[0] + o(0), p[1] + o(1), z]);
    }
    let mean = sum * R::splat(1.0 / n as f32);
    R::select(width.lt(R::splat(TINY)), point, mean)
}

// ---------------------------------------------------------------------------------------
// Patterns.

/// Checkerboard `(⌊f x⌋ + ⌊f y⌋ [+ ⌊f z⌋]) mod 2` (values 0 and 1, the same board as
/// [`crate::pattern::Checker`]), box-filtered in closed form (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilteredChecker {
    /// Squares per unit length.
    pub frequency: f32,
    /// 2 (ignores z) or 3.
    pub dims: usize,
}

impl FilteredPattern for FilteredChecker {
    #[inline(always)]
    fn eval_filtered<R: Real>(&self, p: [R; 4], width: R) -> R {
        let f = R::splat(self.frequency);
        let h = width.abs() * f * R::splat(0.5);
        let a = box_square(p[0] * f, h);
        let b = box_square(p[1] * f, h);
        let two = R::splat(2.0);
        let ab = a + b - two * a * b;
        if self.dims >= 3 {
            let c = box_square(p[2] * f, h);
            ab + c - two * ab * c
        } else {
            ab
        }
    }
}

/// Square-profile stripes across the unit direction `dir`: `[frac(f · p·dir) < duty]`,
/// box-filtered in closed form along the direction (the footprint's extent along `dir` is
/// taken as `width`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilteredStripes {
    /// Stripes per unit length.
    pub frequency: f32,
    /// Direction the stripes vary along (normalised on use; x when zero).
    pub dir: [f32; 3],
    /// Fraction of each period that is 1.
    pub duty: f32,
}

fn normalised(d: [f32; 3]) -> [f32; 3] {
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if l > 0.0 && l.is_finite() {
        [d[0] / l, d[1] / l, d[2] / l]
    } else {
        [1.0, 0.0, 0.0]
    }
}

impl FilteredPattern for FilteredStripes {
    #[inline(always)]
    fn eval_filtered<R: Real>(&self, p: [R; 4], width: R) -> R {
        let d = normalised(self.dir);
        let f = R::splat(self.frequency);
        let t = (p[0] * R::splat(d[0]) + p[1] * R::splat(d[1]) + p[2] * R::splat(d[2])) * f;
        box_pulse(
            t,
            width.abs() * f * R::splat(0.5),
            R::splat(self.duty.clamp(0.0, 1.0)),
        )
    }
}

/// Stars with `points` tips, one per cell of side `1/frequency`, centred in the cell with a
/// tip pointing to +y. In the cell's polar coordinates `(r, θ)` (θ from +y, radii in cell
/// units) the star is `r ≤ ρ(θ)` with
///
/// ```text
/// ρ(θ) = size · (1 − s + s q²),   q = (1 + cos(n θ)) / 2
/// ```
///
/// so the tips reach `size` and the valleys between them `size (1 − s)`: sharpness
/// `s = 0` is a disc, `s → 1` thin spikes. `cos(nθ)` is the Chebyshev polynomial
/// `Tₙ(cos θ)`, so no trigonometric function is evaluated. Value 1 inside, 0 outside;
/// filtered by supersampling.
///
/// ```
/// use proctex_fields::patterns::{FilteredPattern, Star};
/// let star = Star { frequency: 1.0, points: 5, size: 0.45, sharpness: 0.6, samples: 4 };
/// assert_eq!(star.eval_filtered([0.5f32, 0.9, 0.0, 0.0], 0.0), 1.0); // in the top tip
/// assert_eq!(star.eval_filtered([0.5f32, 0.2, 0.0, 0.0], 0.0), 0.0); // a valley below
/// let grey = star.eval_filtered([0.5f32, 0.9, 0.0, 0.0], 0.2); // the tip's edge, filtered
/// assert!(grey > 0.0 && grey < 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Star {
    /// Cells per unit length.
    pub frequency: f32,
    /// Number of tips `n` (at least 2; at most 64).
    pub points: u32,
    /// Outer radius in cell units (0.5 touches the cell edge).
    pub size: f32,
    /// Sharpness `s` in `[0, 1]`.
    pub sharpness: f32,
    /// Sub-samples per axis when the footprint is not zero.
    pub samples: usize,
}

impl Star {
    #[inline(always)]
    fn point<R: Real>(&self, q: [R; 3]) -> R {
        let f = R::splat(self.frequency);
        let (x, y) = (q[0] * f, q[1] * f);
        let half = R::splat(0.5);
        let fx = x - x.floor() - half;
        let fy = y - y.floor() - half;
        let r2 = fx * fx + fy * fy;
        let r = r2.sqrt();
        let c = fy / R::select(r.lt(R::splat(1e-12)), R::one(), r);
        // Chebyshev recurrence T_{k+1} = 2c T_k − T_{k−1}.
        let (mut t0, mut t1) = (R::one(), c);
        for _ in 1..self.points.clamp(2, 64) {
            let t2 = R::splat(2.0) * c * t1 - t0;
            t0 = t1;
            t1 = t2;
        }
        let qv = (R::one() + t1) * half;
        let s = R::splat(self.sharpness.clamp(0.0, 1.0));
        let rho = R::splat(self.size) * (R::one() - s + s * qv * qv);
        R::select(r.le(rho), R::one(), R::zero())
    }
}

impl FilteredPattern for Star {
    #[inline(always)]
    fn eval_filtered<R: Real>(&self, p: [R; 4], width: R) -> R {
        supersample(p, width.abs(), self.samples, 2, |q| self.point(q))
    }
}

/// Round dots of radius `radius` (cell units) at the centres of cells of side
/// `1/frequency`; with `stagger = 0.5` every other row is shifted by half a cell (a
/// hexagonal-like packing). Value 1 inside, 0 outside; filtered by supersampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dots {
    /// Cells per unit length.
    pub frequency: f32,
    /// Dot radius in cell units (0.5 touches the cell edge).
    pub radius: f32,
    /// Shift of odd rows, in cells.
    pub stagger: f32,
    /// Sub-samples per axis when the footprint is not zero.
    pub samples: usize,
}

impl Dots {
    #[inline(always)]
    fn point<R: Real>(&self, q: [R; 3]) -> R {
        let f = R::splat(self.frequency);
        let y = q[1] * f;
        let row = y.floor();
        let odd = row - (row * R::splat(0.5)).floor() * R::splat(2.0);
        let x = q[0] * f - odd * R::splat(self.stagger);
        let half = R::splat(0.5);
        let fx = x - x.floor() - half;
        let fy = y - row - half;
        let rr = R::splat(self.radius * self.radius);
        R::select((fx * fx + fy * fy).le(rr), R::one(), R::zero())
    }
}

impl FilteredPattern for Dots {
    #[inline(always)]
    fn eval_filtered<R: Real>(&self, p: [R; 4], width: R) -> R {
        supersample(p, width.abs(), self.samples, 2, |q| self.point(q))
    }
}

/// Bricks (and tiles) in the xy plane: bricks of `brick_width × brick_height` separated by
/// mortar joints of width `mortar`, each row shifted by `offset` brick widths from the row
/// below (0.5: running bond; 0: tiles on a grid). The joints sit at the low edge of each
/// brick cell: a point is mortar when `frac(x') · W < m` or `frac(y/H) · H < m`, with
/// `x' = x/W − ⌊y/H⌋ · offset`. Value 1 on a brick, 0 in mortar.
///
/// With `offset = 0` the pattern is the product of two pulse trains and its box filter is
/// the product of their closed forms; otherwise it is supersampled.
///
/// ```
/// use proctex_fields::patterns::{Bricks, FilteredPattern};
/// let wall = Bricks { brick_width: 2.0, brick_height: 1.0, mortar: 0.1, offset: 0.5, samples: 4 };
/// assert_eq!(wall.eval_filtered([1.0f32, 0.5, 0.0, 0.0], 0.0), 1.0); // a brick
/// assert_eq!(wall.eval_filtered([0.05f32, 0.5, 0.0, 0.0], 0.0), 0.0); // a joint
/// assert_eq!(wall.eval_filtered([0.05f32, 1.5, 0.0, 0.0], 0.0), 1.0); // next row is offset
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bricks {
    /// Brick cell width `W` (texture units, joint included).
    pub brick_width: f32,
    /// Brick cell height `H`.
    pub brick_height: f32,
    /// Joint width `m`.
    pub mortar: f32,
    /// Row offset in brick widths.
    pub offset: f32,
    /// Sub-samples per axis when supersampling.
    pub samples: usize,
}

impl Bricks {
    fn fractions(&self) -> (f32, f32) {
        let w = self.brick_width.abs().max(f32::MIN_POSITIVE);
        let h = self.brick_height.abs().max(f32::MIN_POSITIVE);
        (
            (self.mortar / w).clamp(0.0, 1.0),
            (self.mortar / h).clamp(0.0, 1.0),
        )
    }

    #[inline(always)]
    fn point<R: Real>(&self, q: [R; 3]) -> R {
        let (mx, my) = self.fractions();
        let y = q[1] / R::splat(self.brick_height);
        let row = y.floor();
        let x = q[0] / R::splat(self.brick_width) - row * R::splat(self.offset);
        let jx = (x - x.floor()).lt(R::splat(mx));
        let jy = (y - row).lt(R::splat(my));
        R::select(jx | jy, R::zero(), R::one())
    }
}

impl FilteredPattern for Bricks {
    #[inline(always)]
    fn eval_filtered<R: Real>(&self, p: [R; 4], width: R) -> R {
        if self.offset == 0.0 {
            let (mx, my) = self.fractions();
            let h = width.abs() * R::splat(0.5);
            let bx = R::one()
                - box_pulse(
                    p[0] / R::splat(self.brick_width),
                    h / R::splat(self.brick_width),
                    R::splat(mx),
                );
            let by = R::one()
                - box_pulse(
                    p[1] / R::splat(self.brick_height),
                    h / R::splat(self.brick_height),
                    R::splat(my),
                );
            bx * by
        } else {
            supersample(p, width.abs(), self.samples, 2, |q| self.point(q))
        }
    }
}

/// Linear gradient `clamp((p − origin)·dir / length, 0, 1)`, box-filtered in closed form
/// along the direction from the integral of the clamp,
/// `C(t) = 0 (t < 0), t²/2 (0 ≤ t ≤ 1), t − 1/2 (t > 1)`: the mean over `[t − h, t + h]` is
/// `(C(t + h) − C(t − h)) / 2h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearGradient {
    /// Where the gradient is 0.
    pub origin: [f32; 3],
    /// Direction of increase (normalised on use).
    pub dir: [f32; 3],
    /// Distance over which it rises from 0 to 1.
    pub length: f32,
}

impl FilteredPattern for LinearGradient {
    #[inline(always)]
    fn eval_filtered<R: Real>(&self, p: [R; 4], width: R) -> R {
        let d = normalised(self.dir);
        let inv = R::splat(1.0 / self.length.abs().max(f32::MIN_POSITIVE));
        let mut s = R::zero();
        for a in 0..3 {
            s = s + (p[a] - R::splat(self.origin[a])) * R::splat(d[a]);
        }
        box_ramp(s * inv, width.abs() * inv * R::splat(0.5))
    }
}

/// Radial gradient in the xy plane, `clamp(|p.xy − centre| / radius, 0, 1)`: 0 at the
/// centre, 1 from the rim on. Filtered by supersampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadialGradient {
    /// Centre (x, y).
    pub centre: [f32; 2],
    /// Radius at which it reaches 1.
    pub radius: f32,
    /// Sub-samples per axis.
    pub samples: usize,
}

impl FilteredPattern for RadialGradient {
    #[inline(always)]
    fn eval_filtered<R: Real>(&self, p: [R; 4], width: R) -> R {
        let inv = R::splat(1.0 / self.radius.abs().max(f32::MIN_POSITIVE));
        let f = |q: [R; 3]| {
            let dx = q[0] - R::splat(self.centre[0]);
            let dy = q[1] - R::splat(self.centre[1]);
            ((dx * dx + dy * dy).sqrt() * inv).clamp(0.0, 1.0)
        };
        supersample(p, width.abs(), self.samples, 2, f)
    }
}

/// Spherical (solid) gradient `clamp(|p − centre| / radius, 0, 1)` in 3D. Filtered by
/// supersampling over the footprint cube.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphericalGradient {
    /// Centre.
    pub centre: [f32; 3],
    /// Radius at which it reaches 1.
    pub radius: f32,
    /// Sub-samples per axis (the cube takes `samples³`).
    pub samples: usize,
}

impl FilteredPattern for SphericalGradient {
    #[inline(always)]
    fn eval_filtered<R: Real>(&self, p: [R; 4], width: R) -> R {
        let inv = R::splat(1.0 / self.radius.abs().max(f32::MIN_POSITIVE));
        let f = |q: [R; 3]| {
            let dx = q[0] - R::splat(self.centre[0]);
            let dy = q[1] - R::splat(self.centre[1]);
            let dz = q[2] - R::splat(self.centre[2]);
            ((dx * dx + dy * dy + dz * dz).sqrt() * inv).clamp(0.0, 1.0)
        };
        supersample(p, width.abs(), self.samples, 3, f)
    }
}
