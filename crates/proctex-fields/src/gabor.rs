//! Gabor noise (Lagae, Lefebvre, Drettakis, Dutré 2009, "Procedural noise using sparse
//! Gabor convolution"): sparse convolution with a Gabor kernel, a band-pass noise with direct
//! control of frequency, orientation and bandwidth, in 2D and 3D.
//!
//! # Formula
//! ```text
//! n(x) = Σ_k w_k · g(x − x_k; ω_k),
//! g(x; ω) = K · e^{−π a² |x|²} · cos(2π F₀ (x·ω) + φ)
//! ```
//!
//! over Poisson impulses `x_k` with weights `w_k` uniform in `[−1, 1]`, in 2D (`x ∈ ℝ²`) or
//! 3D (`x ∈ ℝ³`, [`Gabor::with_dims`]; the paper's solid noise). The Gaussian is
//! truncated where it falls to `ε = 0.05` of its peak, at `r = √(−ln ε / π) / a` (the
//! truncation radius of the paper); space is cut into cells of size `r`, so a point sees the
//! impulses of the 3×3 (3×3×3) cells around it (exact, since the truncated kernel vanishes
//! beyond `r`).
//! In cell units the envelope is `ε^{|δ|²}`, tabulated against `|δ|²` (no square root, no
//! `exp` per impulse); the cosine is a lane-generic polynomial (range reduction to a quarter
//! period, Taylor series to θ¹², error below 1e-8), so both lane widths give the same bits.
//!
//! The power spectrum of one oriented kernel is two Gaussians at `±F₀ω₀`,
//! `|G(f)|² ∝ e^{−2π|f − F₀ω₀|²/a²}`: the noise is band-limited around `F₀`, with a bandwidth
//! set by `a` (smaller `a`: narrower band, larger kernel). [`GaborOrientation::Isotropic`]
//! draws `ω_k` uniformly per impulse — on the circle in 2D, on the sphere in 3D
//! (`z = 2u₁ − 1`, azimuth `2πu₂`) — spreading the energy over the ring (sphere)
//! `|f| = F₀`. A fixed 3D direction is given by two angles
//! ([`GaborOrientation::Spherical`]: azimuth and elevation).
//!
//! # Normalisation and range
//! `K` is chosen so the noise has zero mean and unit variance. By Campbell's theorem
//! `Var = λ_A · E[w²] · ∫g²` with `λ_A = m / r²` impulses per unit area (`m` per cell),
//! `E[w²] = 1/3` and (K = 1)
//! `∫g² = (1/(4a²)) · [(1 − ε²) + cos(2φ) e^{−2πF₀²/a²}]` — the first term is exact for the
//! truncated disc, the second is the untruncated value, wrong by at most `ε²` relative,
//! i.e. 0.25 %. In 3D, `λ_V = m / r³` and
//! `∫g² = ½·∫_{|x|<r} e^{−2πa²|x|²} dx + ½·(2a²)^{−3/2}·cos(2φ)·e^{−2πF₀²/a²}`, the first
//! term by quadrature over the truncated ball (`½·r³·4π∫₀¹ ρ² ε^{2ρ²} dρ`, about 99.3 % of
//! the untruncated `½(2a²)^{−3/2}`), the second untruncated as in 2D.
//! The values are close to Gaussian: about 99.7 % lie in `[−3, 3]`.
//!
//! # Tiling
//! [`Gabor::with_period`] takes whole **units** per axis (Gabor noise has no lattice
//! frequency). A periodic axis of period `P` is cut into `n = ⌊P/r⌋` cells of size
//! `P/n ∈ [r, 2r)` (the 3×3 search stays exact since cells are at least `r`); the cell index
//! is wrapped modulo `n` before it seeds its impulses and offsets are measured from the
//! unwrapped cell, so the impulse set — and the noise — repeats exactly:
//! `n(x + P·eₐ) = n(x)` bit for bit where `x·n/P` and `(x + P)·n/P` are exact (e.g. `P` a
//! power of two and dyadic `x`). The mean impulse count per cell is scaled by the cell's
//! volume relative to `rᴰ`, so the density per unit area (volume), the normalisation and the
//! spectrum are unchanged (a periodic Poisson process of the same intensity). A period
//! shorter than `r` is refused.
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `seed` | hash seed | — | any `u32` |
//! | `frequency` | `F₀`, cycles per unit | — | [0, 1e4] (else error) |
//! | `bandwidth` | `a`, Gaussian width (frequency units) | — | (0, 1e4] (else error) |
//! | `orientation` | fixed angle `ω₀ = (cos θ, sin θ, 0)`, a spherical direction, or isotropic | `Fixed(0)` | any finite angles |
//! | `phase` | `φ` (radians) | 0 | finite |
//! | `density` | mean impulses per cell (`r × r`, `r × r × r`) | 20 (≈ 64 per kernel disc, as in the paper) | (0, 64] (else error) |
//! | `dims` | 2 (x, y) or 3 (x, y, z) | 2 | clamped |
//! | `period` | whole units per repetition along x, y, z | `[0; 4]` | 0, or `r ≤ P ≤ 2²⁴` |
//!
//! t is ignored (z too in 2D).
//!
//! # Example
//! ```
//! use proctex_fields::{Field, gabor::{Gabor, GaborOrientation}};
//! let g = Gabor::new(1, 0.125, 0.05)?.with_orientation(GaborOrientation::Isotropic);
//! let v = g.eval(10.0, 3.0, 0.0, 0.0);
//! assert!(v.abs() < 10.0);
//! # Ok::<(), proctex_fields::sparse_convolution::RangeError>(())
//! ```
//!
//! # In a graph
//! The `gabor` node (`proctex nodes gabor` lists every parameter):
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.noise]
//! type = "gabor"
//! frequency = 8
//! bandwidth = 2
//! orientation = 30
//! density = 20
//!
//! # 3D, isotropic, repeating every 2 units in x and y:
//! # dimensions = 3, isotropic = true, period = [2, 2, 0, 0]
//! # (a fixed 3D direction: orientation = azimuth and elevation, in degrees)
//!
//! [outputs.value]
//! node = "noise"
//! ```

use crate::field::Kernel;
use crate::lane::{Real, Uint};
use crate::sparse_convolution::{
    check_range, for_each_impulse, impulse_word, PoissonCdf, RadialTable, RangeError,
};
use crate::tiling::{Period, TilingError};

/// Envelope level at the truncation radius (Lagae et al. 2009).
pub const TRUNCATION: f64 = 0.05;

/// Orientation of the Gabor kernels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GaborOrientation {
    /// Every kernel along `(cos θ, sin θ, 0)`, `θ` in radians (anisotropic noise).
    Fixed(f32),
    /// Every kernel along `(cos e·cos a, cos e·sin a, sin e)` (azimuth `a` from +x in the
    /// xy plane, elevation `e` towards +z), radians. In 2D the kernel uses the xy part of
    /// this direction as it is (the z = 0 slice of the 3D kernel: frequency `F₀·cos e`).
    Spherical {
        /// Azimuth in radians.
        azimuth: f32,
        /// Elevation in radians.
        elevation: f32,
    },
    /// A uniformly random direction per impulse (isotropic noise).
    Isotropic,
}

/// `cos(2π x)` from lane operations only (same bits for every lane width).
#[inline(always)]
pub(crate) fn cos_2pi<R: Real>(x: R) -> R {
    let t = x - (x + R::splat(0.5)).floor(); // [−0.5, 0.5)
    let a = t.abs();
    let far = R::splat(0.25).lt(a);
    let b = R::select(far, R::splat(0.5) - a, a); // [0, 0.25]
    let th = b * R::splat(core::f32::consts::TAU);
    let z = th * th;
    // Taylor series of cos θ in z = θ², Horner form.
    let c = [
        1.0,
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
    ];
    let mut p = R::splat(c[6]);
    for &k in c[..6].iter().rev() {
        p = p * z + R::splat(k);
    }
    R::select(far, -p, p)
}

/// Gabor noise in 2D or 3D (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Gabor {
    seed: u32,
    dims: usize,
    f0: f32,
    a: f32,
    orientation: GaborOrientation,
    phase: f32,
    density: f32,
    radius: f32,
    dir: [f32; 3],
    scale: f32,
    table: RadialTable,
    cdf: PoissonCdf,
    /// Period per axis in whole units (0 = not periodic).
    period: [u32; 3],
    /// Cells per period per axis (0 = not periodic).
    cells: [u32; 3],
    /// Inverse cell size per axis (cells per unit).
    inv: [f32; 3],
    /// Cell size over the kernel radius per axis (1 when not periodic, else in [1, 2)).
    stretch: [f32; 3],
}

impl Gabor {
    /// 2D noise of frequency `F₀ = frequency` (cycles per unit) and bandwidth `a`,
    /// orientation 0 (along x), phase 0, 20 impulses per cell.
    ///
    /// # Errors
    /// [`RangeError`] when `frequency` is outside [0, 1e4] or `bandwidth` outside (0, 1e4].
    pub fn new(seed: u32, frequency: f32, bandwidth: f32) -> Result<Self, RangeError> {
        let f0 = check_range("frequency", frequency, 0.0, 1e4, false)?;
        let a = check_range("bandwidth", bandwidth, 0.0, 1e4, true)?;
        let radius =
            ((-libm::log(TRUNCATION) / core::f64::consts::PI).sqrt() / f64::from(a)) as f32;
        let mut g = Gabor {
            seed,
            dims: 2,
            f0,
            a,
            orientation: GaborOrientation::Fixed(0.0),
            phase: 0.0,
            density: 20.0,
            radius,
            dir: [1.0, 0.0, 0.0],
            scale: 1.0,
            table: RadialTable::new(|d2| libm::pow(TRUNCATION, d2)),
            cdf: PoissonCdf::new(20.0),
            period: [0; 3],
            cells: [0; 3],
            inv: [1.0 / radius; 3],
            stretch: [1.0; 3],
        };
        g.update_scale();
        Ok(g)
    }

    /// Sets the dimension: 2 (x, y) or 3 (x, y, z); clamped to 2..=3. A period set before
    /// is kept for the axes that remain.
    #[must_use]
    pub fn with_dims(mut self, dims: usize) -> Self {
        self.dims = dims.clamp(2, 3);
        self.set_cells();
        self.cdf = PoissonCdf::new(f64::from(self.cell_density()));
        self.update_scale();
        self
    }

    /// The dimension (2 or 3).
    #[must_use]
    pub fn dims(&self) -> usize {
        self.dims
    }

    /// Sets the orientation (a non-finite angle becomes 0).
    #[must_use]
    pub fn with_orientation(mut self, o: GaborOrientation) -> Self {
        let fin = |v: f32| if v.is_finite() { v } else { 0.0 };
        self.orientation = match o {
            GaborOrientation::Fixed(t) => GaborOrientation::Fixed(fin(t)),
            GaborOrientation::Spherical { azimuth, elevation } => GaborOrientation::Spherical {
                azimuth: fin(azimuth),
                elevation: fin(elevation),
            },
            GaborOrientation::Isotropic => GaborOrientation::Isotropic,
        };
        match self.orientation {
            GaborOrientation::Fixed(t) => self.dir = [libm::cosf(t), libm::sinf(t), 0.0],
            GaborOrientation::Spherical { azimuth, elevation } => {
                let (se, ce) = libm::sincosf(elevation);
                let (sa, ca) = libm::sincosf(azimuth);
                self.dir = [ce * ca, ce * sa, se];
            }
            GaborOrientation::Isotropic => {}
        }
        self.update_scale();
        self
    }

    /// Sets the phase `φ` in radians (a non-finite phase becomes 0).
    #[must_use]
    pub fn with_phase(mut self, phase: f32) -> Self {
        self.phase = if phase.is_finite() { phase } else { 0.0 };
        self.update_scale();
        self
    }

    /// Sets the mean number of impulses per `r × r (× r)` cell.
    ///
    /// # Errors
    /// [`RangeError`] when `density` is not in (0, 64].
    pub fn with_density(mut self, density: f32) -> Result<Self, RangeError> {
        self.density = check_range("density", density, 0.0, 64.0, true)?;
        self.cdf = PoissonCdf::new(f64::from(self.cell_density()));
        self.update_scale();
        Ok(self)
    }

    /// Makes the noise periodic with `period[a]` whole **units** along axis `a` (0 = not
    /// periodic; z only in 3D, t never). Each periodic axis is cut into
    /// `n = ⌊P / r⌋` cells of size `P / n ∈ [r, 2r)`, the cell index is wrapped modulo `n`
    /// before it seeds the impulses, and the impulse count per cell is scaled with the cell
    /// volume, so the impulse density per unit area (volume) and hence the variance and the
    /// spectrum are unchanged (module docs, "Tiling").
    ///
    /// # Errors
    /// [`TilingError::TooLarge`] when a period exceeds 2²⁴ units;
    /// [`TilingError::Unsupported`] when a period is shorter than the kernel radius `r`
    /// (the kernel would reach past the neighbouring cells).
    pub fn with_period(mut self, period: [u32; 4]) -> Result<Self, TilingError> {
        for (axis, &p) in period.iter().take(3).enumerate() {
            if p > 1 << 24 {
                return Err(TilingError::TooLarge {
                    axis,
                    period: p,
                    max: 1 << 24,
                });
            }
            if p != 0 && (p as f32) < self.radius {
                return Err(TilingError::Unsupported(
                    "a period shorter than the Gabor kernel radius 0.98/bandwidth",
                ));
            }
        }
        self.period = [period[0], period[1], period[2]];
        self.set_cells();
        self.cdf = PoissonCdf::new(f64::from(self.cell_density()));
        self.update_scale();
        Ok(self)
    }

    /// The period per axis in units (0 = not periodic).
    #[must_use]
    pub fn period(&self) -> [u32; 4] {
        [self.period[0], self.period[1], self.period[2], 0]
    }

    /// Recomputes the cell grid from the period.
    fn set_cells(&mut self) {
        let r = self.radius;
        for a in 0..3 {
            let p = self.period[a];
            if p == 0 || a >= self.dims {
                self.cells[a] = 0;
                self.inv[a] = 1.0 / r;
                self.stretch[a] = 1.0;
            } else {
                let n = ((f64::from(p) / f64::from(r)).floor() as u32).max(1);
                self.cells[a] = n;
                self.inv[a] = (f64::from(n) / f64::from(p)) as f32;
                self.stretch[a] = (f64::from(p) / f64::from(n) / f64::from(r)) as f32;
            }
        }
    }

    /// Mean impulses per (possibly stretched) cell.
    fn cell_density(&self) -> f32 {
        let mut d = f64::from(self.density);
        for s in self.stretch.iter().take(self.dims) {
            d *= f64::from(*s);
        }
        d as f32
    }

    /// The truncation radius `r` (also the cell size when not periodic), in units.
    #[must_use]
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// The variance of the sum before normalisation (K = 1), from the module-doc formula.
    #[must_use]
    pub fn raw_variance(&self) -> f64 {
        let a = f64::from(self.a);
        let mut f0 = f64::from(self.f0);
        if self.dims == 2 && matches!(self.orientation, GaborOrientation::Spherical { .. }) {
            // The 2D slice of a tilted kernel oscillates at F₀·|ω_xy|.
            f0 *= libm::hypot(f64::from(self.dir[0]), f64::from(self.dir[1]));
        }
        let r = f64::from(self.radius);
        let pi = core::f64::consts::PI;
        let osc = libm::cos(2.0 * f64::from(self.phase)) * libm::exp(-2.0 * pi * f0 * f0 / (a * a));
        if self.dims == 2 {
            let eps2 = TRUNCATION * TRUNCATION;
            let int_g2 = ((1.0 - eps2) + osc) / (4.0 * a * a);
            f64::from(self.density) / (r * r) / 3.0 * int_g2
        } else {
            // ½∫_{|x|<r} e^{−2πa²|x|²} = ½ r³ 4π ∫₀¹ ρ² ε^{2ρ²} dρ (midpoint rule), plus the
            // untruncated oscillating half ½ (2a²)^{−3/2} e^{−2πF₀²/a²} cos 2φ.
            let n = 20_000;
            let mut s = 0.0;
            for i in 0..n {
                let rho = (i as f64 + 0.5) / n as f64;
                s += rho * rho * libm::pow(TRUNCATION, 2.0 * rho * rho);
            }
            let ball = 0.5 * r * r * r * 4.0 * pi * s / n as f64;
            let wave = 0.5 * libm::pow(2.0 * a * a, -1.5) * osc;
            f64::from(self.density) / (r * r * r) / 3.0 * (ball + wave)
        }
    }

    fn update_scale(&mut self) {
        let v = self.raw_variance();
        self.scale = if v > 0.0 && v.is_finite() {
            (1.0 / v.sqrt()) as f32
        } else {
            1.0
        };
    }

    #[inline(always)]
    fn eval_d<R: Real, const D: usize>(&self, p: [R; D]) -> R {
        let mut q = [R::zero(); D];
        for a in 0..D {
            q[a] = p[a] * R::splat(self.inv[a]);
        }
        // Cycles per kernel radius, and the phase in cycles.
        let fr = R::splat(self.f0 * self.radius);
        let ph = R::splat(self.phase / core::f32::consts::TAU);
        let iso = self.orientation == GaborOrientation::Isotropic;
        let period = Period([self.cells[0], self.cells[1], self.cells[2], 0]);
        let mut sum = R::zero();
        for_each_impulse(
            self.seed,
            &self.cdf.cdf,
            1,
            &period,
            q,
            |active, delta, h, k| {
                // δ in units of the kernel radius.
                let mut dr = [R::zero(); D];
                let mut r2 = R::zero();
                for a in 0..D {
                    dr[a] = delta[a] * R::splat(self.stretch[a]);
                    r2 = r2 + dr[a] * dr[a];
                }
                let env = self.table.eval(r2);
                let mut w = [R::zero(); D];
                if iso {
                    // Stream words: 0..D position, D weight, then the direction (2D: word 3;
                    // 3D: words 4 and 5).
                    let u = impulse_word(h, k, if D == 2 { 3 } else { 4 }).unit_float();
                    if D == 2 {
                        w[0] = cos_2pi(u);
                        w[1] = cos_2pi(u - R::splat(0.25));
                    } else {
                        // Uniform on the sphere: z uniform in [−1, 1], azimuth uniform.
                        let z = impulse_word(h, k, 5).unit_float() * R::splat(2.0) - R::one();
                        let s = (R::one() - z * z).max(R::zero()).sqrt();
                        w[0] = s * cos_2pi(u);
                        w[1] = s * cos_2pi(u - R::splat(0.25));
                        w[2] = z;
                    }
                } else {
                    for a in 0..D {
                        w[a] = R::splat(self.dir[a]);
                    }
                }
                // x − x_k = −δ.
                let mut dot = dr[0] * w[0];
                for a in 1..D {
                    dot = dot + dr[a] * w[a];
                }
                let along = -dot;
                let g = env * cos_2pi(fr * along + ph);
                let wt = impulse_word(h, k, D as u32).unit_float() * R::splat(2.0) - R::one();
                let v = sum + wt * g;
                sum = R::select(active, v, sum);
            },
        );
        sum * R::splat(self.scale)
    }
}

impl Kernel for Gabor {
    compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        if self.dims == 2 {
            self.eval_d([p[0], p[1]])
        } else {
            self.eval_d([p[0], p[1], p[2]])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_cosine_is_accurate() {
        for i in -2000..2000 {
            let x = i as f32 * 0.001_37;
            let e = (f64::from(x) * core::f64::consts::TAU).cos();
            assert!((f64::from(cos_2pi(x)) - e).abs() < 2e-6, "{x}");
        }
    }
}
