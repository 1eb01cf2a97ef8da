//! Perlin gradient noise in its 1985 form: a gradient and a value at every lattice point.
//!
//! # Formula
//! Each lattice point `xᵢ` (integer coordinates) holds a random unit direction `g` — drawn
//! by rejection sampling inside the unit ball, then normalised — and a random value `d`
//! uniform in `[−1, 1]`. With the support value `d' = d − g·xᵢ` the point contributes the
//! linear function `K(x) = d' + g·x = d + g·(x − xᵢ)`, weighted by `Π_axes w(x − xᵢ)` with
//! `w(t) = 2|t|³ − 3t² + 1` for `|t| < 1` and 0 otherwise. Only the `2ⁿ` lattice points
//! around `x` count:
//!
//! ```text
//! N(x) = Σ_{i ∈ corners} Π_a w(x_a − x_{i,a}) · (d_i + g_i·(x − x_i))
//! ```
//!
//! At a lattice point every other corner's weight vanishes, so `N(xᵢ) = dᵢ` exactly. The
//! weights sum to one, hence `|N| ≤ 1 + √n`.
//! Source: K. Perlin, "An image synthesizer", SIGGRAPH 1985; the weight and support-value
//! form follow that paper.
//!
//! The gradients and values live in 256-entry tables built per seed with [`SplitMix`];
//! lattice points index them through the coordinate hash [`crate::hash::lattice`] of the
//! (optionally wrapped, [`crate::tiling`]) coordinates. The values are stratified —
//! `d_k = −1 + 2(k + u_k)/256` with jitter `u_k ∈ [0, 1)`, in shuffled order — so the
//! table's moments are those of the uniform law (mean 0, variance 1/3) to within `2⁻¹⁶`.
//!
//! # Range
//! Guaranteed `|N| ≤ 1 + √n` ([`Perlin::output_range`]); the standard deviation is about
//! 0.41 (cubic weight, 3D) and values beyond ±1.3 are rare. For a random point the
//! variance is `σ_d²·Aⁿ + B·Aⁿ⁻¹` with `A = ∫₀¹ (1−s)² + s² df` and
//! `B = ∫₀¹ (1−s)²f² + s²(1−f)² df` (`s` the rising weight), from independent values and
//! unit gradients (`E[(g·o)²] = |o|²/n`); the conformance suite checks it.
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `seed` | selects the tables and the hash | — | any `u32` |
//! | `dims` | dimension | — | `1..=4` (clamped) |
//! | `fade` | weight `w` ([`Fade`]; Perlin 1985's is `Cubic`, `Quintic` for C2) | `Cubic` | enum |
//! | `frequency` | lattice cells per unit | `1` | finite |
//! | `period` | per-axis period in cells ([`crate::tiling::Period`]) | `[0; 4]` | `0` or `1..=2³¹` |
//!
//! # Example
//! ```
//! use proctex_fields::{Field, perlin::Perlin};
//! let n = Perlin::new(7, 3);
//! let v = n.eval(0.3, 0.7, 0.0, 0.0);
//! assert!(v.abs() < 3.0);
//! // At a lattice point the noise equals the lattice value.
//! assert_eq!(n.eval(2.0, -1.0, 5.0, 0.0), n.lattice_value([2, -1, 5]));
//! // Tileable: period 4 along x.
//! let t = Perlin::new(7, 2).with_period([4, 0, 0, 0]);
//! assert_eq!(t.eval(0.375, 0.5, 0.0, 0.0), t.eval(4.375, 0.5, 0.0, 0.0));
//! ```
//!
//! # In a graph
//! The `perlin` node (`proctex nodes perlin` lists every parameter):
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.noise]
//! type = "perlin"
//! variant = "seed"
//! fade = "cubic"
//! frequency = 4
//!
//! [outputs.value]
//! node = "noise"
//! ```

use crate::columns::Columns;
use crate::fade::Fade;
use crate::field::Kernel;
use crate::gradient::GradientKernel;
use crate::hash::{lattice, mix32, AxisKeys, SplitMix};
use crate::lane::{Real, Uint};
use crate::tiling::Period;
use crate::white::shuffled;

/// Number of entries of each per-seed table (a power of two).
pub const TABLE_SIZE: usize = 256;

/// Seed-form Perlin gradient noise in 1 to 4 dimensions. See the [module documentation](self).
#[derive(Clone, Debug)]
pub struct Perlin {
    seed: u32,
    dims: usize,
    fade: Fade,
    frequency: f32,
    period: Period,
    /// Lattice values `d`.
    value: Vec<f32>,
    /// Gradient components, one table per axis.
    grad: [Vec<f32>; 4],
}

impl Perlin {
    /// Noise of `dims` dimensions (clamped to 1..=4) with the cubic weight and frequency 1.
    #[must_use]
    pub fn new(seed: u32, dims: usize) -> Self {
        let dims = dims.clamp(1, 4);
        let mut rng = SplitMix::new(u64::from(seed) ^ 0x5045_524c_494e_0001);
        let mut grad: [Vec<f32>; 4] = Default::default();
        for _ in 0..TABLE_SIZE {
            // Rejection sampling: a point uniform in the unit ball, then normalised.
            let g = loop {
                let mut c = [0.0f32; 4];
                for v in c.iter_mut().take(dims) {
                    *v = rng.range(-1.0, 1.0);
                }
                let r2: f32 = c.iter().map(|v| v * v).sum();
                if r2 > 1e-4 && r2 <= 1.0 {
                    let r = r2.sqrt();
                    break c.map(|v| v / r);
                }
            };
            for (a, table) in grad.iter_mut().enumerate() {
                table.push(g[a]);
            }
        }
        let order = shuffled(&mut rng, TABLE_SIZE);
        let value = order
            .iter()
            .map(|&k| -1.0 + 2.0 * ((k as f32 + rng.next_f32()) / TABLE_SIZE as f32))
            .collect();
        Perlin {
            seed,
            dims,
            fade: Fade::Cubic,
            frequency: 1.0,
            period: Period::NONE,
            value,
            grad,
        }
    }

    /// Replaces the weight function (Perlin 1985's cubic by default).
    #[must_use]
    pub fn with_fade(mut self, fade: Fade) -> Self {
        self.fade = fade;
        self
    }

    lattice_parameters!(frequency, period, dims);

    /// Guaranteed output bounds `±(1 + √n)`.
    #[must_use]
    pub fn output_range(&self) -> (f32, f32) {
        let b = 1.0 + (self.dims as f32).sqrt();
        (-b, b)
    }

    /// The value `d` stored at a lattice point (coordinates beyond `dims` ignored, missing
    /// ones taken as 0; wrapped by the period).
    #[must_use]
    pub fn lattice_value<const N: usize>(&self, coords: [i32; N]) -> f32 {
        let c: [u32; 4] = core::array::from_fn(|a| {
            self.period
                .wrap(a, coords.get(a).copied().unwrap_or(0) as u32)
        });
        let h = match self.dims {
            1 => lattice::<u32, 1>(self.seed, [c[0]]),
            2 => lattice::<u32, 2>(self.seed, [c[0], c[1]]),
            3 => lattice::<u32, 3>(self.seed, [c[0], c[1], c[2]]),
            _ => lattice::<u32, 4>(self.seed, c),
        };
        f32::gather(&self.value, h)
    }

    /// The corner entries of a vector across a few x cells of a row ([`Columns`]), each
    /// corner of each column hashed once on scalars: entry `4c` is corner `c`'s value,
    /// `4c + 1 + a` its gradient's component `a`. `None` where the lanes do not lie so.
    #[inline(always)]
    fn column_entries<R: Real, const D: usize>(&self, cell: &[[R::U; 2]; D]) -> Option<[R; 32]> {
        let columns = Columns::<R, D>::of(cell)?;
        Some(columns.pick::<32>(&self.period, |cells| {
            let mut e = [0.0f32; 32];
            for c in 0..1usize << D {
                let mut coords = [0u32; D];
                for a in 0..D {
                    coords[a] = cells[a][c >> a & 1];
                }
                let h = lattice::<u32, D>(self.seed, coords);
                e[4 * c] = f32::gather(&self.value, h);
                for a in 0..D {
                    e[4 * c + 1 + a] = f32::gather(&self.grad[a], h);
                }
            }
            e
        }))
    }

    #[inline(always)]
    fn eval_d<R: Real, const D: usize, const GRAD: bool>(&self, p: [R; D]) -> (R, [R; D]) {
        let mut cell = [[R::U::splat(0); 2]; D];
        let mut f = [R::zero(); D];
        let mut w = [(R::zero(), R::zero()); D];
        let mut sl = [R::zero(); D];
        // Axes are stepped through with `axes!` (written out), not loops: see `axes!`
        // (macros.rs) for what LLVM's loop vectoriser does to such loops otherwise.
        axes!(a < D, {
            let fl = p[a].floor();
            let c = p[a].floor_to_u();
            cell[a] = [self.period.wrap(a, c), self.period.step(a, c, 1)];
            // The clamp changes no in-range value; it keeps NaN, ±∞ and |x| ≥ 2³¹ finite.
            f[a] = (p[a] - fl).clamp(0.0, 1.0);
            w[a] = self.fade.weights(f[a]);
            if GRAD {
                sl[a] = self.fade.slope(f[a]);
            }
        });
        // Where every lane lies in the same cell (most vectors of a block: neighbouring
        // points), each corner is hashed once on scalars and its table entries broadcast —
        // the same values without the lane-wise hashes and table reads.
        let mut one_cell = R::LANES > 1;
        axes!(a < D, one_cell = one_cell && cell[a][0].is_uniform());
        // Across a few x cells of a row, each column's entries computed once.
        let columns = if one_cell {
            None
        } else {
            self.column_entries::<R, D>(&cell)
        };
        let mut sum = R::zero();
        let mut grad = [R::zero(); D];
        // The key terms, multiplied once per cell ([`AxisKeys`]).
        let keys = AxisKeys::<R::U, D, 2>::new(self.seed, &cell);
        // Up to 3D the corners written out, as in improved Perlin — except 3D at 16 lanes:
        // there the written-out corners (32 lane-wise table reads of 16 scalar loads each)
        // ran 2.6× slower than the loop on scattered points (AVX-512 EPYC).
        macro_rules! corner {
            ($corner:expr) => {{
                let corner: usize = $corner;
                let mut coords = [R::U::splat(0); D];
                let mut weight = R::one();
                let mut off = f;
                axes!(a < D, {
                    if corner >> a & 1 == 1 {
                        coords[a] = cell[a][1];
                        weight = weight * w[a].1;
                        off[a] = f[a] - R::one();
                    } else {
                        coords[a] = cell[a][0];
                        weight = weight * w[a].0;
                    }
                });
                let mut g = [R::zero(); D];
                let mut k;
                if one_cell {
                    let mut c0 = [0u32; D];
                    axes!(a < D, c0[a] = coords[a].lane(0));
                    let h = lattice::<u32, D>(self.seed, c0);
                    k = R::splat(f32::gather(&self.value, h));
                    axes!(a < D, g[a] = R::splat(f32::gather(&self.grad[a], h)));
                } else if let Some(e) = &columns {
                    k = e[4 * corner];
                    axes!(a < D, g[a] = e[4 * corner + 1 + a]);
                } else {
                    let h = mix32(keys.corner(corner));
                    k = R::gather(&self.value, h);
                    axes!(a < D, g[a] = R::gather(&self.grad[a], h));
                }
                axes!(a < D, k = k + g[a] * off[a]);
                sum = sum + weight * k;
                if GRAD {
                    axes!(a < D, {
                        // ∂W/∂x_a: the slope of axis a times the other axes' weights.
                        let mut dw = if corner >> a & 1 == 1 { sl[a] } else { -sl[a] };
                        axes!(b < D, {
                            if b != a {
                                dw = dw * if corner >> b & 1 == 1 { w[b].1 } else { w[b].0 };
                            }
                        });
                        grad[a] = grad[a] + dw * k + weight * g[a];
                    });
                }
            }};
        }
        if D <= 2 || (D == 3 && R::LANES < 16) {
            written_out!(c < (1 << D), [0 1 2 3 4 5 6 7], corner!(c));
        } else {
            for c in 0..(1usize << D) {
                corner!(c);
            }
        }
        (sum, grad)
    }

    #[inline(always)]
    fn eval_any<R: Real, const GRAD: bool>(&self, p: [R; 4]) -> (R, [R; 4]) {
        let s = R::splat(self.frequency);
        dispatch_dims!(
            self,
            eval_d,
            R,
            GRAD,
            crate::lane::map_array(p, |v| v * s),
            self.frequency
        )
    }
}

impl Kernel for Perlin {
    compiled_here!();
    octave_sum_compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        self.eval_any::<R, false>(p).0
    }
}

impl GradientKernel for Perlin {
    gradient_compiled_here!();
    #[inline(always)]
    fn eval_grad_lanes<R: Real>(&self, p: [R; 4]) -> (R, [R; 4]) {
        self.eval_any::<R, true>(p)
    }
}
