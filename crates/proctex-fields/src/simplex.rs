//! Simplex noise (Perlin 2001), in 2, 3 and 4 dimensions.
//!
//! # Formula
//! Space is tiled by simplices: skewing `x' = x + F·(Σxₐ)·1` with `F = (√(n+1) − 1)/n` maps
//! the simplex grid onto the integer lattice; the cell `i = ⌊x'⌋` and the ordering of the
//! offset's components select the `n + 1` vertices `vₖ` (unskewed with
//! `G = (1 − 1/√(n+1))/n`) of the simplex that holds `x`. Each vertex carries a gradient
//! `gₖ` from the lattice hash of its integer coordinates and contributes a radially
//! attenuated linear ramp:
//!
//! ```text
//! N(x) = S · Σ_{k=0..n} max(0, r² − |dₖ|²)⁴ · (gₖ·dₖ),   dₖ = x − vₖ,  r² = 1/2
//! ```
//!
//! `r² = 1/2` keeps every vertex's support inside the simplices that share it, so the noise
//! is C2-continuous everywhere (the 0.6 used by some implementations leaves small jumps).
//! Gradients: 2D the 8 directions `(±1, ±1), (±1, 0), (0, ±1)`; 3D the 12 cube edges
//! `(±1, ±1, 0)…`; 4D the 32 vectors with one zero and three `±1` components (the
//! hypercube's edge midpoints). Source:
//! K. Perlin, "Noise hardware", SIGGRAPH 2001 course notes; the skew constants and the
//! vertex ranking as described by S. Gustavson, "Simplex noise demystified" (2005).
//!
//! # Range and scale
//! The scale `S` ([`SIMPLEX_SCALE`]: 2D 70.0 (Gustavson's), 3D 76.0, 4D 62.0) was set by measurement
//! (the largest `|N|` found by gradient ascent from the best of 10⁶ random points: 0.998,
//! 0.989, 0.988 for 2D–4D) so that the output lies in about
//! `[−1, 1]`; the guaranteed bound ([`Simplex::output_range`]) is
//! `S·(n+1)·|g|max·max_d (r² − d²)⁴·d = S·(n+1)·|g|max·(8r²/9)⁴·r/3`. Mean 0; the
//! variance `S²·(tr M/n)·√(n+1)·∫(r² − |y|²)₊⁸|y|² dy` is 0.217, 0.151, 0.063 for 2D–4D
//! (standard deviations 0.47, 0.39, 0.25; checked by the conformance suite). The noise is 0 at
//! every simplex vertex (the unskewed integer lattice, e.g. the origin).
//!
//! # Tiling
//! **3D.** With `F₃ = 1/3`, translating `x` by `P` along axis `a` moves the skewed
//! coordinates by `Lₐ = P·eₐ + (P/3)·(1, 1, 1)` (x: `(4P/3, P/3, P/3)`), a lattice vector
//! exactly when `3 | P`; its unskewed image is `P·eₐ` (`G₃ = 1/6`). So the 3D lattice is
//! periodic along each axis with any period that is a multiple of 3, and
//! [`Simplex::with_period`] wraps every simplex corner before hashing it. For a corner `n`
//! (skewed integers) with `S = Σₐ nₐ`, its unskewed position is `v = n − (S/6)·1`; in
//! integers `wₐ = 6vₐ = 6nₐ − S`. Reduce `w'ₐ = wₐ mod 6Pₐ` on each periodic axis (the
//! unique representative of `v` in `[0, P)`) and skew back:
//!
//! ```text
//! n'ₐ = (3·w'ₐ + Σ_b w'_b) / 18
//! ```
//!
//! (an exact division: `n' = n − Σₐ kₐ·Lₐ` with `kₐ = (wₐ − w'ₐ)/(6Pₐ)`; computed as an exact
//! division by 9 with `9⁻¹ mod 2³²`, then a halving). Corners that differ by a period vector
//! get the same representative and hence the same gradient, while the offsets `dₖ` are still
//! measured from the unwrapped corner. The input is first reduced to `[0, P)` per periodic
//! axis (`q − ⌊q/P⌋·P`, corrected into range), so `N(x + P/frequency·eₐ) = N(x)` holds bit for
//! bit wherever `x·frequency`, the shifted point and their reductions are exact (e.g. dyadic
//! points; tested). Periods up to [`MAX_PERIOD`] = 2²⁴ cells.
//!
//! **2D.** The 2D skew `F₂ = (√3 − 1)/2` is irrational: a translation along an axis is
//! never a lattice vector, so the 2D simplex lattice has no axis periods at all. A periodic
//! 2D noise (`with_period` on a 2D `Simplex`) is therefore the `z = 0` slice of the periodic
//! 3D noise, with the 3D gradients and scale: a different field from the plain 2D noise, with
//! its own statistics — mean 0, variance measured 0.15 on the slice (standard deviation
//! 0.39, like 3D, against 0.217 / 0.47 for plain 2D; checked by `tests/conformance.rs`), and
//! the 3D output bound. z is ignored in this mode.
//!
//! **4D.** `F₄ = (√5 − 1)/4` is irrational as well: no axis periods; `with_period` refuses
//! ([`TilingError::Unsupported`]).
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `seed` | selects the gradients | — | any `u32` |
//! | `dims` | dimension | — | `2..=4` (clamped) |
//! | `frequency` | lattice cells per unit | `1` | finite |
//! | `period` | cells per repetition along x, y, z | `[0; 4]` | 0 or a multiple of 3 up to 2²⁴; 2D/3D only |
//!
//! # Example
//! ```
//! use proctex_fields::{Field, simplex::Simplex};
//! let n = Simplex::new(4, 3).with_frequency(2.0);
//! assert_eq!(n.eval(0.0, 0.0, 0.0, 0.0), 0.0);
//! assert!(n.eval(0.3, 0.1, 0.7, 0.0).abs() <= 1.0);
//! ```
//!
//! # In a graph
//! The `simplex` node (`proctex nodes simplex` lists every parameter):
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.noise]
//! type = "simplex"
//! dimensions = 3
//! frequency = 6
//! period = [6, 6, 0, 0]   # multiples of 3 cells: repeats every unit in x and y
//!
//! [outputs.value]
//! node = "noise"
//! ```

use crate::field::{Kernel, KernelVisitor, Points};
use crate::gradient::{grad_block, GradientKernel};
use crate::hash::{lattice, AxisKeys};
use crate::hypercube;
use crate::lane::{Real, Uint};
use crate::tiling::TilingError;

/// Output scale `S` for 2D, 3D and 4D (index `n − 2`).
pub const SIMPLEX_SCALE: [f32; 3] = [70.0, 76.0, 62.0];

/// Squared support radius `r²`.
const R2: f32 = 0.5;

/// Skew `F` and unskew `G` factors for 2D, 3D, 4D (from `(√(n+1) − 1)/n` and
/// `(1 − 1/√(n+1))/n`, evaluated in f64).
const SKEW: [(f32, f32); 3] = [
    (
        0.366_025_403_784_438_6_f64 as f32,
        0.211_324_865_405_187_1_f64 as f32,
    ),
    (1.0 / 3.0, 1.0 / 6.0),
    (
        0.309_016_994_374_947_4_f64 as f32,
        0.138_196_601_125_010_5_f64 as f32,
    ),
];

/// 2D gradients, indexed by the top 3 hash bits (the kernel selects them without the
/// table, [`Simplex::grad`]; a test checks both agree).
#[cfg(test)]
const GRAD2: [[f32; 8]; 2] = [
    [1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 0.0, 0.0],
    [1.0, 1.0, -1.0, -1.0, 0.0, 0.0, 1.0, -1.0],
];

/// `GRAD2[·][h >> 29] · d` without forming the gradient: the first term is `d₀` for
/// `i = h >> 29 < 6`, else `d₁`, signed by bit 0 of `i`; the second is `d₁` for `i < 4`,
/// else `+0`, signed by bit 1. The sign flips are float selects on bits 29 and 30 of `h`,
/// not those bits shifted into the sign bit: `mix32` ends in a multiply (its last
/// xorshift drops out of `(y ⊕ y>>16) << 2 = y << 2` under the mask), and LLVM turns a
/// shifted product into a second multiply (two extra `vpmulld` per corner; see
/// `improved::grad_dot`). Negation flips the sign bit, so the bits are those of the xor.
///
/// Summed as `(0 + first) + second`, the same bits as the component form
/// `(0 + g₀d₀) + g₁d₁` with `gₐ ∈ {0, ±1}` and finite `d`: a product `±1·dₐ` is `±dₐ`
/// exactly, a product `0·dₐ` is `±0` and changes no sum that starts from `+0`, and for
/// `i ∈ {6, 7}` the `±d₁` term simply moves to the first place.
#[inline(always)]
fn grad_dot2<R: Real>(h: R::U, d: [R; 2]) -> R {
    let sign = R::U::splat(0x8000_0000);
    // i ≥ 6: the top two bits of h set; i < 4: the top bit clear.
    let top2 = R::U::splat(0xc000_0000);
    let first = R::select((h & top2).eq(top2), d[1], d[0]);
    let second = R::select((h & sign).eq(R::U::splat(0)), d[1], R::zero());
    let first = first.negated_where(h, 1 << 29);
    let second = second.negated_where(h, 1 << 30);
    (R::zero() + first) + second
}

/// 3D gradients: the 12 cube edges (entries 12..16 unused).
const GRAD3: [[f32; 16]; 3] = [
    [
        1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        1.0, 1.0, -1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        0.0, 0.0, 0.0, 0.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0, -1.0, -1.0, 0.0, 0.0, 0.0, 0.0,
    ],
];

/// The index `i ∈ 0..12` of a 3D corner's gradient in [`GRAD3`]: a multiply-shift
/// reduction of hash bits 16–31.
#[inline(always)]
fn grad3_index<U: Uint>(h: U) -> U {
    ((h >> 16).wmul(U::splat(12))) >> 16
}

/// `GRAD3[·][i] · d` without forming the gradient, for `i = grad3_index(h)`: the 12 cube
/// edges are `(±1, ±1, 0)` for `i < 4`, `(±1, 0, ±1)` for `4 ≤ i < 8`, `(0, ±1, ±1)` for
/// `8 ≤ i < 12`, bit 0 of `i` signing the first non-zero component and bit 1 the second.
/// So the first term is `d₀` for `i < 8` (bit 3 clear), else `d₁`; the second `d₁` for
/// `i < 4` (bits 2 and 3 clear), else `d₂`.
///
/// Summed as `(0 + first) + second`, the same bits as the component form
/// `((0 + g₀d₀) + g₁d₁) + g₂d₂` with `gₐ ∈ {0, ±1}` and finite `d` (as for [`grad_dot2`]: a
/// partial sum that starts from `+0` is never `−0`, so a `±0` product changes nothing, and
/// `±1·dₐ` is `±dₐ` exactly). Selects instead of three table reads: below the AVX-512
/// level a 16-entry table read is a gather, and LLVM splits each 8-lane gather into eight
/// scalar loads and inserts.
#[inline(always)]
fn grad_dot3<R: Real>(i: R::U, d: [R; 3]) -> R {
    let zero = R::U::splat(0);
    let first = R::select((i & R::U::splat(8)).eq(zero), d[0], d[1]);
    let second = R::select((i & R::U::splat(12)).eq(zero), d[1], d[2]);
    let first = first.negated_where(i, 1);
    let second = second.negated_where(i, 2);
    (R::zero() + first) + second
}

/// `GRAD3[a][i]` by selects ([`grad_dot3`] names the layout): `±1` by bit 0 on the first
/// non-zero component, by bit 1 on the second, 0 on the third.
#[inline(always)]
fn grad3_component<R: Real>(i: R::U, a: usize) -> R {
    let zero = R::U::splat(0);
    let low = (i & R::U::splat(12)).eq(zero); // i < 4
    let high = (i & R::U::splat(8)).eq(R::U::splat(8)); // i ≥ 8
    let s0 = R::one().negated_where(i, 1);
    let s1 = R::one().negated_where(i, 2);
    match a {
        0 => R::select(high, R::zero(), s0),
        1 => R::select(low, s1, R::select(high, s0, R::zero())),
        _ => R::select(low, R::zero(), s1),
    }
}

/// The steps of the `D + 1` simplex corners: `steps[k][a]` is set when corner `k` lies one
/// cell up along axis `a`, that is when `x0[a]` ranks among the `D − k` largest components
/// (ties to the later axis; Gustavson's ranking). With `wins` the comparisons that axis `a`
/// wins against each other axis, that is "at least `D − k` of the `D − 1` wins": none for
/// corner 0, every axis for corner `D`, all wins for corner 1, any win for corner `D − 1`,
/// and for 4D's middle corner two of three. Mask logic on the `D(D − 1)/2` comparisons;
/// the constant rows fold away.
#[inline(always)]
fn corner_steps<R: Real, const D: usize>(x0: &[R; D]) -> [[R::M; D]; 5] {
    let never = R::zero().lt(R::zero());
    let always = R::zero().le(R::zero());
    // less[a][b] (b > a): x0[b] < x0[a], a win of a over b; its complement is b's win.
    let mut less = [[never; D]; D];
    axes!(a < D, {
        axes!(b < D, {
            if b > a {
                less[a][b] = x0[b].lt(x0[a]);
            }
        });
    });
    let mut steps = [[never; D]; 5];
    axes!(a < D, {
        let mut wins = [never; 3];
        let mut n = 0;
        axes!(b < D, {
            if b != a {
                wins[n] = if b > a { less[a][b] } else { !less[b][a] };
                n += 1;
            }
        });
        let all = wins[..n].iter().fold(always, |m, &w| m & w);
        let any = wins[..n].iter().fold(never, |m, &w| m | w);
        written_out!(k < D + 1, [0 1 2 3 4], {
            steps[k][a] = match D - k {
                0 => always,
                need if need == n => all,
                need if need > n => never,
                1 => any,
                // 4D, corner 2: two wins of three.
                _ => (wins[0] & wins[1]) | (wins[2] & (wins[0] | wins[1])),
            };
        });
    });
    steps
}

/// Simplex noise in 2 to 4 dimensions. See the [module documentation](self).
#[derive(Clone, Copy, Debug)]
pub struct Simplex {
    seed: u32,
    dims: usize,
    frequency: f32,
    /// Periods along x, y, z in lattice cells (multiples of 3; 0 = not periodic).
    period: [u32; 3],
}

/// Largest supported period (the corner wrap works in 32-bit integers on `6·P`).
pub const MAX_PERIOD: u32 = 1 << 24;

/// `9⁻¹ mod 2³²`: exact division by 9 of a multiple of 9 in wrapping arithmetic.
const INV9: u32 = 0x38e3_8e39;

impl Simplex {
    /// Noise of `dims` dimensions (clamped to 2..=4), frequency 1.
    #[must_use]
    pub fn new(seed: u32, dims: usize) -> Self {
        Simplex {
            seed,
            dims: dims.clamp(2, 4),
            frequency: 1.0,
            period: [0; 3],
        }
    }

    /// Makes the noise periodic with `period[a]` lattice cells along axis `a` (x, y, z;
    /// 0 = not periodic; t must be 0). The 3D lattice repeats along an axis after any
    /// multiple of 3 cells; 2D noise with a period is the z = 0 slice of the periodic 3D
    /// noise (z is then ignored; module docs, "Tiling").
    ///
    /// # Errors
    /// [`TilingError::NotMultiple`] for a period that is not a multiple of 3,
    /// [`TilingError::TooLarge`] above [`MAX_PERIOD`], and [`TilingError::Unsupported`] for
    /// 4D noise or a period along t.
    pub fn with_period(mut self, period: [u32; 4]) -> Result<Self, TilingError> {
        if period == [0; 4] {
            self.period = [0; 3];
            return Ok(self);
        }
        if self.dims == 4 || period[3] != 0 {
            return Err(TilingError::Unsupported(
                "4D simplex noise has no axis periods: its skew F4 = (√5 − 1)/4 is irrational",
            ));
        }
        let axes = if self.dims == 2 { 2 } else { 3 };
        let mut out = [0; 3];
        for (axis, &p) in period.iter().enumerate().take(axes) {
            if !p.is_multiple_of(3) {
                return Err(TilingError::NotMultiple {
                    axis,
                    period: p,
                    multiple: 3,
                });
            }
            if p > MAX_PERIOD {
                return Err(TilingError::TooLarge {
                    axis,
                    period: p,
                    max: MAX_PERIOD,
                });
            }
            out[axis] = p;
        }
        self.period = out;
        Ok(self)
    }

    /// The period per axis in cells (0 = not periodic).
    #[must_use]
    pub fn period(&self) -> [u32; 4] {
        [self.period[0], self.period[1], self.period[2], 0]
    }

    /// True when a period is set.
    #[must_use]
    pub fn is_periodic(&self) -> bool {
        self.period != [0; 3]
    }

    /// Reduces a periodic axis coordinate to `[0, P)` (exactly `q − k·P`, so `q` and
    /// `q + P` give the same bits when both reductions are exact).
    #[inline(always)]
    fn reduce<R: Real>(q: R, p: u32) -> R {
        if p == 0 {
            return q;
        }
        let pf = R::splat(p as f32);
        let k = (q * R::splat(1.0 / p as f32)).floor();
        let r = q - k * pf;
        let r = R::select(r.lt(R::zero()), r + pf, r);
        R::select(r.lt(pf), r, r - pf)
    }

    /// The skewed 3D corner `n` wrapped to its representative: the corner's unskewed
    /// position `v = n − (Σn/6)·1` reduced modulo the periods, skewed back (module docs).
    #[inline(always)]
    fn wrap_corner<U: Uint, const D: usize>(&self, n: [U; D]) -> [U; D] {
        let mut sum = n[0];
        axes!(a < D, {
            if a > 0 {
                sum = sum.wadd(n[a]);
            }
        });
        // w = 6·v = 6n − Σn, reduced modulo 6P on the periodic axes.
        let mut w = [U::splat(0); D];
        let mut wsum = U::splat(0);
        axes!(a < D, {
            let x = n[a].wmul(U::splat(6)).wsub(sum);
            w[a] = match self.period[a] {
                0 => x,
                p => crate::tiling::rem_lanes(x, 6 * p),
            };
            wsum = wsum.wadd(w[a]);
        });
        // n' = (3w + Σw)/18: exact division by 9 (multiply by 9⁻¹), then a sign-keeping
        // halving of the even quotient.
        let mut out = [U::splat(0); D];
        axes!(a < D, {
            let y = w[a].wmul(U::splat(3)).wadd(wsum).wmul(U::splat(INV9));
            out[a] = (y >> 1) | (y & U::splat(0x8000_0000));
        });
        out
    }
    lattice_parameters!(frequency, dims);

    /// Guaranteed output bounds (see the module documentation).
    #[must_use]
    pub fn output_range(&self) -> (f32, f32) {
        // The periodic 2D mode is a slice of 3D noise.
        let dims = if self.is_periodic() { 3 } else { self.dims };
        let n = dims as f32;
        let gmax = if dims == 4 {
            3.0f32.sqrt()
        } else {
            2.0f32.sqrt()
        };
        // (8r²/9)⁴ as two squarings: plain IEEE products, the same on every platform.
        let t2 = (8.0 * R2 / 9.0) * (8.0 * R2 / 9.0);
        let b = SIMPLEX_SCALE[dims - 2] * (n + 1.0) * gmax * (t2 * t2) * (R2.sqrt() / 3.0);
        (-b, b)
    }

    /// The gradient component `a` for hash `h`.
    #[inline(always)]
    fn grad<R: Real, const D: usize>(h: R::U, a: usize) -> R {
        match D {
            2 => {
                // GRAD2[a][h >> 29] by selects instead of a gather (same values, so the
                // same bits; a 16-lane gather costs more than the whole selection):
                // x: ±1 by bit 0 for i < 6, else 0; y: ±1 by bit 1 for i < 4, 0 for
                // i ∈ {4, 5}, ±1 by bit 0 for i ∈ {6, 7}.
                let i = h >> 29;
                let six = (i & R::U::splat(6)).eq(R::U::splat(6));
                if a == 0 {
                    R::select(six, R::zero(), R::one().negated_where(i, 1))
                } else {
                    let low = (i & R::U::splat(4)).eq(R::U::splat(0));
                    R::select(
                        low,
                        R::one().negated_where(i, 2),
                        R::select(six, R::one().negated_where(i, 1), R::zero()),
                    )
                }
            }
            3 => {
                let i = grad3_index(h);
                // One `vpermps` at the AVX-512 level; selects elsewhere, where a table
                // read is a gather.
                if R::TABLE16 {
                    R::lookup16(&GRAD3[a], i)
                } else {
                    grad3_component::<R>(i, a)
                }
            }
            _ => hypercube::grad4_component::<R>(h >> 27, a),
        }
    }

    #[inline(always)]
    fn eval_d<R: Real, const D: usize, const GRAD: bool, const PER: bool>(
        &self,
        p: [R; D],
    ) -> (R, [R; D]) {
        let mut p = p;
        // Axes are stepped through with `axes!` (written out), not a loop, and the corner
        // loop holds a `black_box(())`: see `axes!` (macros.rs) for what LLVM's loop
        // vectoriser does to such loops otherwise.
        if PER {
            axes!(a < D, p[a] = Self::reduce(p[a], self.period[a]));
        }
        let (fs, gs) = SKEW[D - 2];
        let mut sum = R::zero();
        axes!(a < D, sum = sum + p[a]);
        let s = sum * R::splat(fs);
        let mut cell = [R::U::splat(0); D];
        let mut fl = [R::zero(); D];
        let mut isum = R::zero();
        axes!(a < D, {
            let q = p[a] + s;
            fl[a] = q.floor();
            cell[a] = q.floor_to_u();
            isum = isum + fl[a];
        });
        let t = isum * R::splat(gs);
        let mut x0 = [R::zero(); D];
        axes!(a < D, {
            // In a simplex cell x0ₐ ∈ [−G(n−1), 1]: the clamp changes no in-range value and keeps
            // NaN, ±∞ and huge coordinates finite.
            x0[a] = (p[a] - (fl[a] - t)).clamp(-1.0, 1.0);
        });
        let steps = corner_steps::<R, D>(&x0);
        let mut value = R::zero();
        let mut grad = [R::zero(); D];
        let keys = AxisKeys::<R::U, D, 2>::consecutive(self.seed, cell);
        // The D + 1 corners written out (`k` a constant in each copy): as a loop (with a
        // `black_box(())` against the loop vectoriser, see `axes!`) LLVM kept it rolled,
        // with `k` converted to float and the step masks recomputed at run time.
        written_out!(k < D + 1, [0 1 2 3 4], {
            let mut c = cell;
            let mut d = [R::zero(); D];
            let step = steps[k];
            let kg = R::splat(k as f32 * gs);
            axes!(a < D, {
                c[a] = R::U::select(step[a], cell[a].wadd(R::U::splat(1)), cell[a]);
                d[a] = x0[a] - R::select(step[a], R::one(), R::zero()) + kg;
            });
            let mut r2 = R::zero();
            axes!(a < D, r2 = r2 + d[a] * d[a]);
            let w = (R::splat(R2) - r2).max(R::zero());
            let w2 = w * w;
            let w4 = w2 * w2;
            let h = if PER {
                lattice(self.seed, self.wrap_corner(c))
            } else {
                keys.lattice_stepped(step)
            };
            let mut dot = R::zero();
            let mut g = [R::zero(); D];
            // The dot product without the gradient where selects beat table reads
            // (2D and 4D always, 3D below the AVX-512 level); the same bits as the sum
            // below.
            let selected = D != 3 || !R::TABLE16;
            match D {
                2 => dot = grad_dot2(h, [d[0], d[1]]),
                3 if selected => dot = grad_dot3(grad3_index(h), [d[0], d[1], d[D - 1]]),
                4 => dot = hypercube::grad_dot4(h >> 27, [d[0], d[1], d[2], d[D - 1]]),
                _ => {}
            }
            axes!(a < D, {
                if GRAD || !selected {
                    g[a] = Self::grad::<R, D>(h, a);
                }
                if !selected {
                    dot = dot + g[a] * d[a];
                }
            });
            value = value + w4 * dot;
            if GRAD {
                // ∂/∂x [w⁴ (g·d)] = w⁴ g − 8 w³ (g·d) d.
                let c3 = R::splat(8.0) * w2 * w * dot;
                axes!(a < D, grad[a] = grad[a] + w4 * g[a] - c3 * d[a]);
            }
        });
        let sc = R::splat(SIMPLEX_SCALE[D - 2]);
        if GRAD {
            for g in &mut grad {
                *g = *g * sc;
            }
        }
        (value * sc, grad)
    }

    /// Which specialisation runs: 0 = 2D, 1 = periodic 2D (the z = 0 slice of periodic
    /// 3D), 2 = 3D, 3 = periodic 3D, 4 = 4D.
    fn case(&self) -> u8 {
        match (self.dims, self.is_periodic()) {
            (2, false) => 0,
            (2, true) => 1,
            (3, false) => 2,
            (3, true) => 3,
            _ => 4,
        }
    }

    #[inline(always)]
    fn eval_case<R: Real, const GRAD: bool, const CASE: u8>(&self, p: [R; 4]) -> (R, [R; 4]) {
        let s = R::splat(self.frequency);
        let q = crate::lane::map_array(p, |v| v * s);
        let fr = self.frequency;
        match CASE {
            0 => {
                let (v, g) = self.eval_d::<R, 2, GRAD, false>([q[0], q[1]]);
                (v, crate::gradient::scale_grad(g, fr))
            }
            1 => {
                // The z = 0 slice of the periodic 3D noise.
                let (v, g) = self.eval_d::<R, 3, GRAD, true>([q[0], q[1], R::zero()]);
                (v, crate::gradient::scale_grad([g[0], g[1]], fr))
            }
            2 => {
                let (v, g) = self.eval_d::<R, 3, GRAD, false>([q[0], q[1], q[2]]);
                (v, crate::gradient::scale_grad(g, fr))
            }
            3 => {
                let (v, g) = self.eval_d::<R, 3, GRAD, true>([q[0], q[1], q[2]]);
                (v, crate::gradient::scale_grad(g, fr))
            }
            _ => {
                let (v, g) = self.eval_d::<R, 4, GRAD, false>(q);
                (v, crate::gradient::scale_grad(g, fr))
            }
        }
    }

    #[inline(always)]
    fn eval_any<R: Real, const GRAD: bool>(&self, p: [R; 4]) -> (R, [R; 4]) {
        match self.case() {
            0 => self.eval_case::<R, GRAD, 0>(p),
            1 => self.eval_case::<R, GRAD, 1>(p),
            2 => self.eval_case::<R, GRAD, 2>(p),
            3 => self.eval_case::<R, GRAD, 3>(p),
            _ => self.eval_case::<R, GRAD, 4>(p),
        }
    }
}

impl Kernel for Simplex {
    compiled_here!();
    // The non-periodic 2D and 3D sums fused; the periodic and 4D cases (the largest
    // kernels, rarely summed) octave by octave, through the compiled kernels.
    octave_sum_compiled_here!(|k, sum, level, p, out| {
        let v = crate::fractal::Over::block(sum, level, p, out);
        match k.case() {
            0 => v.visit(&Spec::<0>(k)),
            2 => v.visit(&Spec::<2>(k)),
            _ => crate::fractal::octave_by_octave(k, v),
        }
    });
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        self.eval_any::<R, false>(p).0
    }
    /// One specialised kernel per case, picked once per block (see [`KernelVisitor`]).
    fn specialised<V: KernelVisitor>(&self, v: V) -> V::Output {
        match self.case() {
            0 => v.visit(&Spec::<0>(self)),
            1 => v.visit(&Spec::<1>(self)),
            2 => v.visit(&Spec::<2>(self)),
            3 => v.visit(&Spec::<3>(self)),
            _ => v.visit(&Spec::<4>(self)),
        }
    }
}

/// The value kernel of one case ([`Simplex::eval_case`]).
struct Spec<'a, const CASE: u8>(&'a Simplex);

impl<const CASE: u8> Kernel for Spec<'_, CASE> {
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        self.0.eval_case::<R, false, CASE>(p).0
    }
}

impl<const CASE: u8> GradientKernel for Spec<'_, CASE> {
    #[inline(always)]
    fn eval_grad_lanes<R: Real>(&self, p: [R; 4]) -> (R, [R; 4]) {
        self.0.eval_case::<R, true, CASE>(p)
    }
}

impl GradientKernel for Simplex {
    #[inline(never)]
    fn eval_grad(&self, p: [f32; 4]) -> (f32, [f32; 4]) {
        self.eval_grad_lanes(p)
    }
    /// One block loop per case, as for the values: the five cases' gradients in one loop
    /// body made a function whose optimisation took a third of the crate's build time.
    #[inline(never)]
    fn eval_grad_block(&self, p: Points<'_>, value: &mut [f32], grad: [&mut [f32]; 4]) {
        match self.case() {
            0 => grad_block(&Spec::<0>(self), p, value, grad),
            1 => grad_block(&Spec::<1>(self), p, value, grad),
            2 => grad_block(&Spec::<2>(self), p, value, grad),
            3 => grad_block(&Spec::<3>(self), p, value, grad),
            _ => grad_block(&Spec::<4>(self), p, value, grad),
        }
    }
    #[inline(always)]
    fn eval_grad_lanes<R: Real>(&self, p: [R; 4]) -> (R, [R; 4]) {
        self.eval_any::<R, true>(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_without_gradient_equals_the_component_form() {
        let ds = [0.0f32, -0.0, 0.25, -0.375, 1.0, -1.0, 1e-30, -0.7];
        for i in 0..8u32 {
            let h = (i << 29) | 0x0abc_def1;
            for &d0 in &ds {
                for &d1 in &ds {
                    let g = [GRAD2[0][i as usize], GRAD2[1][i as usize]];
                    let reference = (0.0 + g[0] * d0) + g[1] * d1;
                    assert_eq!(
                        grad_dot2::<f32>(h, [d0, d1]).to_bits(),
                        reference.to_bits(),
                        "index {i}, d = ({d0}, {d1})"
                    );
                }
            }
        }
    }

    #[test]
    fn selected_3d_gradients_and_dot_equal_the_table() {
        let ds = [0.0f32, -0.0, 0.25, -0.375, 1.0, -1.0, 1e-30, -0.7];
        for i in 0..12u32 {
            let g = [
                GRAD3[0][i as usize],
                GRAD3[1][i as usize],
                GRAD3[2][i as usize],
            ];
            for a in 0..3 {
                assert_eq!(
                    grad3_component::<f32>(i, a).to_bits(),
                    g[a].to_bits(),
                    "index {i}, axis {a}"
                );
            }
            for &d0 in &ds {
                for &d1 in &ds {
                    for &d2 in &ds {
                        let reference = ((0.0 + g[0] * d0) + g[1] * d1) + g[2] * d2;
                        assert_eq!(
                            grad_dot3::<f32>(i, [d0, d1, d2]).to_bits(),
                            reference.to_bits(),
                            "index {i}, d = ({d0}, {d1}, {d2})"
                        );
                    }
                }
            }
        }
        // Every hash reaches an index below 12.
        assert_eq!(grad3_index(u32::MAX), 11);
    }

    /// The steps by rank, as counted: `rank[a]` = the number of axes `a` beats.
    fn steps_by_rank<const D: usize>(x0: [f32; D]) -> Vec<[bool; D]> {
        let mut rank = [0usize; D];
        for a in 0..D {
            for b in a + 1..D {
                if x0[b] < x0[a] {
                    rank[a] += 1;
                } else {
                    rank[b] += 1;
                }
            }
        }
        (0..=D).map(|k| rank.map(|r| r >= D - k)).collect()
    }

    fn check_steps<const D: usize>(x0: [f32; D]) {
        let steps = corner_steps::<f32, D>(&x0);
        for (k, want) in steps_by_rank(x0).into_iter().enumerate() {
            assert_eq!(steps[k], want, "corner {k} of {x0:?}");
        }
    }

    #[test]
    fn corner_steps_follow_the_ranking() {
        // Every ordering of distinct values and every pattern of ties.
        let values = [0.0f32, 0.25, 0.5, 0.75];
        for a in values {
            for b in values {
                check_steps([a, b]);
                for c in values {
                    check_steps([a, b, c]);
                    for d in values {
                        check_steps([a, b, c, d]);
                    }
                }
            }
        }
    }

    #[test]
    fn selected_2d_gradients_equal_the_table() {
        for i in 0..8u32 {
            for low in [0, 0x1234_5678 >> 3, (1 << 29) - 1] {
                let h = (i << 29) | low;
                for a in 0..2 {
                    assert_eq!(
                        Simplex::grad::<f32, 2>(h, a).to_bits(),
                        GRAD2[a][i as usize].to_bits(),
                        "index {i}, axis {a}"
                    );
                }
            }
        }
    }
}
