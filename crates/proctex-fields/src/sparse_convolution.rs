//! Sparse convolution noise (Lewis 1989): Poisson impulses convolved with a radial kernel.
//!
//! # Formula
//! Impulses at the points `x_k` of a Poisson process of density `λ` (impulses per cell),
//! with independent amplitudes `a_k` uniform in `[−1, 1]`, are convolved with a radial
//! filter `h` of support radius 1:
//!
//! ```text
//! n(x) = Σ_k a_k · h(|x − x_k|)
//! ```
//!
//! Space is cut into unit cells (the filter radius; `frequency` scales the domain first).
//! Each cell draws its own impulses from a counter-based generator seeded by the lattice hash
//! of the cell: the impulse count is Poisson with mean `λ` (inverse-CDF of one uniform), the
//! positions are uniform in the cell and the amplitudes uniform in `[−1, 1]`. A point only
//! sees the impulses of its own and the neighbouring cells (2D: 3×3, 3D: 3×3×3), which is
//! exact because `h` vanishes beyond radius 1. `h` is tabulated against `r²` (257 samples,
//! linear interpolation), so no square root is taken per impulse.
//!
//! # Moments (Campbell's theorem for Poisson shot noise)
//! `E[n] = λ·E[a]·∫h = 0` and
//!
//! ```text
//! Var[n] = λ · σ_a² · ∫_{ℝᴰ} h(|x|)² dx,      σ_a² = E[a²] = 1/3,
//! ```
//!
//! with `∫h² = 2π∫₀¹ h(r)² r dr` in 2D and `4π∫₀¹ h(r)² r² dr` in 3D. [`SparseConvolution::variance`]
//! returns this value (integrated from the same table the kernel reads);
//! [`SparseConvolution::normalized`] divides the output by its square root, giving zero mean
//! and unit variance. The power spectrum is `λ σ_a² |H(f)|²`, with `H` the Fourier transform
//! of `h`. At low densities (2, 3) the impulses show; from about 10 per cell the result cannot
//! be told from lattice noise (Lewis, "Algorithms for solid noise synthesis", SIGGRAPH 1989).
//!
//! # Output range
//! Unbounded in principle (a sum of Poisson-many terms); the count per cell is truncated
//! where the Poisson tail falls below 1e-7, so `|n| ≤ 3ᴰ · k_max · max|h|`. In practice the
//! distribution is close to a centred Gaussian of the variance above (raw), or of variance 1
//! (normalized): about 99.7 % of values lie within ±3σ.
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `seed` | hash seed | — | any `u32` |
//! | `dims` | dimension | — | 2 or 3 (clamped) |
//! | `density` | mean impulses per cell `λ` | — | (0, 32] (else error) |
//! | `kernel` | radial filter `h` | [`SparseKernel::Quartic`] | see enum |
//! | `frequency` | domain scale; the filter radius is `1/frequency` | 1 | finite, > 0 |
//! | `normalized` | divide by `√Var` | false | bool |
//! | `period` | cells per repetition along x, y, z ([`crate::tiling::Period`]) | `[0; 4]` | 0 = not periodic |
//!
//! # Tiling
//! With a period `P` (in cells), the cell index is wrapped modulo `P` before it seeds the
//! cell's impulses, while impulse offsets are measured from the unwrapped cell: the impulse
//! process itself is periodic, so `n(x + P/frequency·eₐ) = n(x)` bit for bit wherever
//! `x·frequency` and `(x + P/frequency)·frequency` are exact. A periodic Poisson process
//! of the same density, the moments and spectrum above are unchanged.
//!
//! Source: J. P. Lewis, "Algorithms for solid noise synthesis", SIGGRAPH 1989.
//!
//! # Example
//! ```
//! use proctex_fields::{Field, sparse_convolution::{SparseConvolution, SparseKernel}};
//! let n = SparseConvolution::new(5, 2, 6.0)?.with_kernel(SparseKernel::Cosine).normalized();
//! let v = n.eval(0.25, 1.5, 0.0, 0.0);
//! assert!(v.is_finite());
//! # Ok::<(), proctex_fields::sparse_convolution::RangeError>(())
//! ```
//!
//! # In a graph
//! The `sparse_convolution` node (`proctex nodes sparse_convolution` lists every parameter):
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.noise]
//! type = "sparse_convolution"
//! dimensions = 2
//! frequency = 8
//! density = 10
//! kernel = "quartic"
//!
//! [outputs.value]
//! node = "noise"
//! ```

use crate::field::Kernel;
use crate::hash::{lattice, mix32};
use crate::lane::{Mask, Real, Uint};
use crate::tiling::Period;

/// A parameter outside its valid range (shared by the noise constructors of this family).
#[derive(Clone, Debug, PartialEq)]
pub struct RangeError {
    /// Parameter name.
    pub name: &'static str,
    /// Smallest valid value.
    pub min: f64,
    /// Largest valid value.
    pub max: f64,
    /// The value given.
    pub value: f64,
}

impl core::fmt::Display for RangeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "parameter `{}` = {} is outside its valid range [{}, {}]",
            self.name, self.value, self.min, self.max
        )
    }
}

impl std::error::Error for RangeError {}

/// Checks `min <= value <= max` (and finiteness), or `min < value` when `open_min`.
pub(crate) fn check_range(
    name: &'static str,
    value: f32,
    min: f32,
    max: f32,
    open_min: bool,
) -> Result<f32, RangeError> {
    let low_ok = if open_min { value > min } else { value >= min };
    if value.is_finite() && low_ok && value <= max {
        Ok(value)
    } else {
        Err(RangeError {
            name,
            min: f64::from(min),
            max: f64::from(max),
            value: f64::from(value),
        })
    }
}

// ---------------------------------------------------------------------------------------
// Shared impulse machinery (also used by Worley's Poisson mode and by Gabor noise).

/// Largest impulse count per cell that is ever generated.
pub(crate) const MAX_IMPULSES: usize = 96;

/// Cumulative Poisson probabilities: impulse `k` of a cell exists iff `u ≥ cdf[k]`
/// (`cdf[k] = P(N ≤ k)`), where `u` is the cell's count uniform. Truncated where the tail
/// `1 − cdf` drops below 1e-7 (or at [`MAX_IMPULSES`]).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PoissonCdf {
    pub(crate) cdf: Vec<f32>,
}

impl PoissonCdf {
    /// The table for mean `mean` (> 0; callers validate).
    pub(crate) fn new(mean: f64) -> Self {
        let mut cdf = Vec::new();
        let mut pk = libm::exp(-mean);
        let mut acc = pk;
        for k in 0..MAX_IMPULSES {
            cdf.push(acc.min(1.0) as f32);
            if 1.0 - acc < 1e-7 {
                break;
            }
            pk *= mean / (k as f64 + 1.0);
            acc += pk;
        }
        PoissonCdf { cdf }
    }
}

/// The `i`-th random word of the counter-based stream of a cell whose hash is `h`.
#[inline(always)]
pub(crate) fn stream<U: Uint>(h: U, i: u32) -> U {
    mix32(h ^ U::splat(i.wrapping_add(1).wrapping_mul(0x9e37_79b9)))
}

/// Number of stream words reserved per impulse (position axes, amplitude, extras).
pub(crate) const WORDS_PER_IMPULSE: u32 = 8;

/// The stream word `c` of impulse `k`.
#[inline(always)]
pub(crate) fn impulse_word<U: Uint>(h: U, k: usize, c: u32) -> U {
    stream(h, 1 + k as u32 * WORDS_PER_IMPULSE + c)
}

/// Visits every impulse of the `(2·radius + 1)ᴰ` cells around the point `p` (in cell units).
///
/// `visit(active, delta, h, k)` receives the lane mask of lanes where the impulse exists,
/// the impulse position minus `p`, the cell hash and the impulse index (its stream words are
/// `impulse_word(h, k, c)`, with `c < D` taken by the position). The visitor must leave
/// inactive lanes unchanged (use `select`); the loop stops once no lane has impulse `k`, so
/// one lane and eight lanes give the same bits.
///
/// The cell index is wrapped by `period` before it is hashed (the impulses of cell `c` and
/// `c + P` are the same), while `delta` is measured from the unwrapped cell, so the visited
/// impulse set is exactly periodic.
#[inline(always)]
pub(crate) fn for_each_impulse<R: Real, const D: usize>(
    seed: u32,
    cdf: &[f32],
    radius: i32,
    period: &Period,
    p: [R; D],
    mut visit: impl FnMut(R::M, [R; D], R::U, usize),
) {
    let mut cell = [R::U::splat(0); D];
    let mut f = [R::zero(); D];
    // Axes written out (`axes!`: a loop over them can be vectorised across the axes).
    axes!(a < D, {
        cell[a] = p[a].floor_to_u();
        f[a] = p[a] - p[a].floor();
    });
    let side = (2 * radius + 1) as usize;
    let total = side.pow(D as u32);
    for idx in 0..total {
        let mut off = [0i32; D];
        let mut rest = idx;
        for o in off.iter_mut() {
            *o = (rest % side) as i32 - radius;
            rest /= side;
        }
        let mut c = cell;
        for a in 0..D {
            c[a] = c[a].wadd(R::U::splat(off[a] as u32));
        }
        let h = lattice(seed, period.wrap_cell(c));
        let u = stream(h, 0).unit_float();
        for (k, &threshold) in cdf.iter().enumerate() {
            let active = R::splat(threshold).le(u);
            if !active.any() {
                break;
            }
            let mut delta = [R::zero(); D];
            axes!(a < D, {
                let r = impulse_word(h, k, a as u32).unit_float();
                delta[a] = (R::splat(off[a] as f32) + r) - f[a];
            });
            visit(active, delta, h, k);
        }
    }
}

/// Number of intervals of a [`RadialTable`] over `r² ∈ [0, 1]`.
pub(crate) const TABLE_STEPS: usize = 256;

/// A function of `r²` on `[0, 1]`, tabulated at `TABLE_STEPS + 1` points and read with
/// linear interpolation; zero from `r² = 1` on (the table is padded with zeros to a power of
/// two so the gather's index mask never wraps into live entries).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RadialTable {
    t: Vec<f32>,
}

impl RadialTable {
    /// Tabulates `g(r²)` for `r² = i / TABLE_STEPS`, `i = 0..=TABLE_STEPS`; `g(1)` is forced
    /// to zero so the support ends at radius 1.
    pub(crate) fn new(g: impl Fn(f64) -> f64) -> Self {
        let mut t = vec![0.0f32; 2 * TABLE_STEPS];
        for (i, v) in t.iter_mut().enumerate().take(TABLE_STEPS) {
            *v = g(i as f64 / TABLE_STEPS as f64) as f32;
        }
        RadialTable { t }
    }

    /// Interpolated value at `r2` (`≥ 1` or NaN gives 0).
    #[inline(always)]
    pub(crate) fn eval<R: Real>(&self, r2: R) -> R {
        let x = r2.max(R::zero()).min(R::one()) * R::splat(TABLE_STEPS as f32);
        let i = x.floor_to_u();
        let fr = x - x.floor();
        let a = R::gather(&self.t, i);
        let b = R::gather(&self.t, i.wadd(R::U::splat(1)));
        a + (b - a) * fr
    }

    /// The same interpolation in `f64`, for quadrature.
    pub(crate) fn eval_f64(&self, r2: f64) -> f64 {
        let x = r2.clamp(0.0, 1.0) * TABLE_STEPS as f64;
        let i = (x.floor() as usize).min(TABLE_STEPS);
        let fr = x - i as f64;
        let a = f64::from(self.t[i]);
        let b = f64::from(self.t[i + 1]);
        a + (b - a) * fr
    }

    /// `∫_{ℝᴰ} g(|x|²)^2 dx` over the unit ball (`dims` 2 or 3), by the midpoint rule in `r`.
    pub(crate) fn integral_of_square(&self, dims: usize) -> f64 {
        let n = 20_000;
        let mut s = 0.0;
        for i in 0..n {
            let r = (i as f64 + 0.5) / n as f64;
            let v = self.eval_f64(r * r);
            let shell = if dims == 2 {
                2.0 * core::f64::consts::PI * r
            } else {
                4.0 * core::f64::consts::PI * r * r
            };
            s += v * v * shell;
        }
        s / n as f64
    }
}

// ---------------------------------------------------------------------------------------

/// The radial filter `h(r)` of sparse convolution noise, support radius 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SparseKernel {
    /// Quartic bump `h(r) = (1 − r²)²` (C1 at the rim; a polynomial in `r²`).
    Quartic,
    /// Raised cosine (Hann) `h(r) = (1 + cos πr) / 2` (C1).
    Cosine,
    /// Gaussian windowed by the raised cosine:
    /// `h(r) = e^{−r²/(2σ²)} · (1 + cos πr) / 2`; `sigma` in (0, 10] (clamped), 0.35 is a
    /// good default.
    GaussianWindowed {
        /// Standard deviation of the Gaussian, in filter radii.
        sigma: f32,
    },
}

impl SparseKernel {
    /// `h` as a function of `r²` (for tabulation and analysis).
    #[must_use]
    pub fn of_r2(self, r2: f64) -> f64 {
        let r2 = r2.clamp(0.0, 1.0);
        let hann = || 0.5 * (1.0 + libm::cos(core::f64::consts::PI * r2.sqrt()));
        match self {
            SparseKernel::Quartic => (1.0 - r2) * (1.0 - r2),
            SparseKernel::Cosine => hann(),
            SparseKernel::GaussianWindowed { sigma } => {
                let s = f64::from(sigma).clamp(1e-3, 10.0);
                libm::exp(-r2 / (2.0 * s * s)) * hann()
            }
        }
    }
}

/// Lewis's sparse convolution noise in 2D or 3D (see the module docs for the formula).
#[derive(Clone, Debug, PartialEq)]
pub struct SparseConvolution {
    seed: u32,
    dims: usize,
    density: f32,
    kernel: SparseKernel,
    frequency: f32,
    normalize: bool,
    scale: f32,
    table: RadialTable,
    cdf: PoissonCdf,
    period: Period,
}

impl SparseConvolution {
    /// Noise of `dims` dimensions (clamped to 2..=3) with `density` impulses per cell on
    /// average (valid: (0, 32]), the quartic kernel, frequency 1, not normalised.
    ///
    /// # Errors
    /// [`RangeError`] when `density` is not in (0, 32].
    pub fn new(seed: u32, dims: usize, density: f32) -> Result<Self, RangeError> {
        let density = check_range("density", density, 0.0, 32.0, true)?;
        let kernel = SparseKernel::Quartic;
        Ok(SparseConvolution {
            seed,
            dims: dims.clamp(2, 3),
            density,
            kernel,
            frequency: 1.0,
            normalize: false,
            scale: 1.0,
            table: RadialTable::new(|r2| kernel.of_r2(r2)),
            cdf: PoissonCdf::new(f64::from(density)),
            period: Period::NONE,
        })
    }

    lattice_parameters!(frequency, period);

    /// Replaces the radial kernel (keeps the normalisation choice).
    #[must_use]
    pub fn with_kernel(mut self, kernel: SparseKernel) -> Self {
        self.kernel = kernel;
        self.table = RadialTable::new(|r2| kernel.of_r2(r2));
        self.scale = 1.0;
        if self.normalize {
            self.normalized()
        } else {
            self
        }
    }

    /// Divides the output by `√Var`, giving zero mean and unit variance.
    #[must_use]
    pub fn normalized(mut self) -> Self {
        let v = self.variance();
        self.normalize = true;
        self.scale = if v > 0.0 {
            (1.0 / v.sqrt()) as f32
        } else {
            1.0
        };
        self
    }

    /// The theoretical variance of the raw (unnormalised) noise,
    /// `λ · (1/3) · ∫ h²` (Campbell's theorem), from the tabulated kernel.
    #[must_use]
    pub fn variance(&self) -> f64 {
        f64::from(self.density) / 3.0 * self.table.integral_of_square(self.dims)
    }

    /// The kernel `h` as the noise reads it (tabulated), at radius `r`.
    #[must_use]
    pub fn kernel_at(&self, r: f64) -> f64 {
        if r >= 1.0 {
            0.0
        } else {
            self.table.eval_f64(r * r)
        }
    }

    /// Mean impulses per cell.
    #[must_use]
    pub fn density(&self) -> f32 {
        self.density
    }

    #[inline(always)]
    fn eval_d<R: Real, const D: usize>(&self, p: [R; D]) -> R {
        let mut sum = R::zero();
        for_each_impulse(
            self.seed,
            &self.cdf.cdf,
            1,
            &self.period,
            p,
            |active, delta, h, k| {
                let mut r2 = R::zero();
                for d in delta {
                    r2 = r2 + d * d;
                }
                let amp = impulse_word(h, k, D as u32).unit_float() * R::splat(2.0) - R::one();
                let v = sum + amp * self.table.eval(r2);
                sum = R::select(active, v, sum);
            },
        );
        sum * R::splat(self.scale)
    }
}

impl Kernel for SparseConvolution {
    compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        let s = R::splat(self.frequency);
        if self.dims == 2 {
            self.eval_d([p[0] * s, p[1] * s])
        } else {
            self.eval_d([p[0] * s, p[1] * s, p[2] * s])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poisson_table_matches_its_mean() {
        // Σ_k P(N > k) = E[N]; the truncated table must reproduce the mean to ~1e-5.
        for mean in [0.5, 2.0, 3.0, 6.0, 10.0, 32.0] {
            let t = PoissonCdf::new(mean);
            let m: f64 = t.cdf.iter().map(|&c| 1.0 - f64::from(c)).sum();
            assert!((m - mean).abs() < 1e-4 * mean.max(1.0), "{mean}: {m}");
        }
    }
}
