//! Fourier synthesis: periodic noise built in the frequency domain with a prescribed radial
//! power spectrum — the tightest control of the spectrum (Lewis 1989; Saupe in Peitgen & Saupe, *The Science of Fractal Images*, 1988, ch. 2).
//!
//! # Formula
//! For a grid of `W × H (× D)` samples, every frequency `k = (u, v, w)` (signed, in cycles
//! per image along each axis, `f = |k|`) gets the coefficient
//!
//! ```text
//! X(k) = A(k) · e^{iφ(k)},   A(k) = √P(f),   X(−k) = conj X(k),   X(0) = 0,
//! ```
//!
//! and the image is the inverse DFT `x(n) = Σ_k X(k) e^{2πi k·n/N}`, real because of the
//! Hermitian symmetry `X(−k) = conj X(k)`. The phase `φ(k)` is uniform in `[0, 2π)`, hashed
//! from the seed and the canonical member of the pair `{k, −k}`; self-conjugate frequencies
//! (the Nyquist corners) get a real coefficient `±A`. With [`Amplitudes::Rayleigh`] the
//! modulus is also random, `A(k)·√(−ln u)` (`u` uniform), so `X` is complex Gaussian with
//! `E|X|² = P`: a stationary Gaussian random field. The default [`Amplitudes::Fixed`] keeps
//! `|X| = A`, so the periodogram equals `P` exactly (up to the normalisation).
//!
//! Spectra ([`Spectrum`]): power law `P(f) = f^{−β}` (`β = 0` white, 1 pink, 2 brown;
//! `f ≥ 1`), or band-pass `P(f) = 1` for `f0 ≤ f ≤ f1`, 0 elsewhere.
//!
//! # Normalisation and range
//! The result is shifted and scaled to sample mean exactly 0 and sample variance exactly 1
//! (population variance over the grid, up to `f32` rounding). The values are close to
//! Gaussian: about 99.7 % in `[−3, 3]`; the exact min and max are those of the grid.
//! The image tiles seamlessly (it is periodic by construction).
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `seed` | phase seed | — | any `u32` |
//! | `spectrum` | radial power spectrum | — | β in [−4, 8]; `0 ≤ f0 ≤ f1`, band non-empty |
//! | `amplitudes` | fixed or Rayleigh moduli | `Fixed` | enum |
//! | `width`, `height`, `depth` | grid size | — | powers of two, ≥ 2; ≤ 4096 (2D), ≤ 256 (3D) |
//!
//! Source: the spectral synthesis of Saupe in Peitgen & Saupe, *The Science of Fractal
//! Images* (1988), ch. 2 ("Fourier filtering"); Ebert et al., *Texturing and Modeling*.
//!
//! # Example
//! ```
//! use proctex_fields::{Field, fourier::{FourierSynth, Spectrum, PeriodicGrid}};
//! let img = FourierSynth::new(7, Spectrum::PowerLaw { beta: 2.0 }).image(64, 64)?;
//! assert_eq!(img.data.len(), 64 * 64);
//! let field = PeriodicGrid::from_image(&img, 1.0);
//! // Periodic: one period away gives the same value.
//! assert_eq!(field.eval(0.25, 0.625, 0.0, 0.0), field.eval(1.25, -0.375, 0.0, 0.0));
//! # Ok::<(), proctex_fields::fourier::FourierError>(())
//! ```
//!
//! # In a graph
//! The `fourier` node (`proctex nodes fourier` lists every parameter):
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.noise]
//! type = "fourier"
//! size = 256
//! spectrum = "power_law"
//! beta = 2
//!
//! [outputs.value]
//! node = "noise"
//! ```

use rustfft::num_complex::Complex;

use crate::analysis::{fft_nd, signed_freq};
use crate::field::Kernel;
use crate::hash::lattice;
use crate::lane::{Real, Uint};

/// A radial power spectrum `P(f)`, `f` in cycles per image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spectrum {
    /// `P(f) = f^{−β}`.
    PowerLaw {
        /// Exponent `β`, in [−4, 8].
        beta: f32,
    },
    /// `P(f) = 1` for `f0 ≤ f ≤ f1`, else 0.
    BandPass {
        /// Lowest frequency kept.
        f0: f32,
        /// Highest frequency kept.
        f1: f32,
    },
}

impl Spectrum {
    /// `P(f)` (0 at `f = 0`).
    #[must_use]
    pub fn power(self, f: f64) -> f64 {
        if f <= 0.0 {
            return 0.0;
        }
        match self {
            Spectrum::PowerLaw { beta } => libm::pow(f, -f64::from(beta)),
            Spectrum::BandPass { f0, f1 } => {
                if f >= f64::from(f0) && f <= f64::from(f1) {
                    1.0
                } else {
                    0.0
                }
            }
        }
    }
}

/// How the coefficient moduli are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Amplitudes {
    /// `|X(k)| = √P(f)`: only the phases are random.
    #[default]
    Fixed,
    /// `|X(k)| = √(P(f)·(−ln u))`: complex Gaussian coefficients (Gaussian random field).
    Rayleigh,
}

/// Why a synthesis was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum FourierError {
    /// A size is not a power of two in the allowed range.
    BadSize {
        /// The size given.
        size: usize,
        /// The largest allowed.
        max: usize,
    },
    /// A spectrum parameter is out of range (named).
    BadSpectrum(&'static str),
    /// The spectrum keeps no frequency of this grid (the image would be constant).
    EmptyBand,
}

impl core::fmt::Display for FourierError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FourierError::BadSize { size, max } => {
                write!(f, "grid size {size} is not a power of two in [2, {max}]")
            }
            FourierError::BadSpectrum(what) => write!(f, "bad spectrum: {what}"),
            FourierError::EmptyBand => write!(f, "the spectrum keeps no frequency of this grid"),
        }
    }
}

impl std::error::Error for FourierError {}

/// A synthesized periodic image, row-major (`data[y * width + x]`).
#[derive(Clone, Debug, PartialEq)]
pub struct FourierImage {
    /// Width in samples.
    pub width: usize,
    /// Height in samples.
    pub height: usize,
    /// Samples, zero mean and unit variance.
    pub data: Vec<f32>,
}

/// A synthesized periodic volume (`data[(z * height + y) * width + x]`).
#[derive(Clone, Debug, PartialEq)]
pub struct FourierVolume {
    /// Width in samples.
    pub width: usize,
    /// Height in samples.
    pub height: usize,
    /// Depth in samples.
    pub depth: usize,
    /// Samples, zero mean and unit variance.
    pub data: Vec<f32>,
}

/// Fourier-synthesis settings (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FourierSynth {
    /// Phase seed.
    pub seed: u32,
    /// Radial power spectrum.
    pub spectrum: Spectrum,
    /// Coefficient moduli.
    pub amplitudes: Amplitudes,
}

fn check_size(n: usize, max: usize) -> Result<(), FourierError> {
    if n >= 2 && n <= max && n.is_power_of_two() {
        Ok(())
    } else {
        Err(FourierError::BadSize { size: n, max })
    }
}

impl FourierSynth {
    /// Settings with fixed amplitudes.
    #[must_use]
    pub fn new(seed: u32, spectrum: Spectrum) -> Self {
        FourierSynth {
            seed,
            spectrum,
            amplitudes: Amplitudes::Fixed,
        }
    }

    /// Replaces the amplitude model.
    #[must_use]
    pub fn with_amplitudes(mut self, amplitudes: Amplitudes) -> Self {
        self.amplitudes = amplitudes;
        self
    }

    fn check_spectrum(&self) -> Result<(), FourierError> {
        match self.spectrum {
            Spectrum::PowerLaw { beta } => {
                if !(beta.is_finite() && (-4.0..=8.0).contains(&beta)) {
                    return Err(FourierError::BadSpectrum("beta must be in [-4, 8]"));
                }
            }
            Spectrum::BandPass { f0, f1 } => {
                if !(f0.is_finite() && f1.is_finite() && f0 >= 0.0 && f0 <= f1) {
                    return Err(FourierError::BadSpectrum("band needs finite 0 <= f0 <= f1"));
                }
            }
        }
        Ok(())
    }

    /// A periodic `width × height` image.
    ///
    /// # Errors
    /// [`FourierError`] for a bad size or spectrum, or a band that keeps nothing.
    pub fn image(&self, width: usize, height: usize) -> Result<FourierImage, FourierError> {
        check_size(width, 4096)?;
        check_size(height, 4096)?;
        let data = self.synthesize([width, height, 1])?;
        Ok(FourierImage {
            width,
            height,
            data,
        })
    }

    /// A periodic `width × height × depth` volume.
    ///
    /// # Errors
    /// [`FourierError`] for a bad size or spectrum, or a band that keeps nothing.
    pub fn volume(
        &self,
        width: usize,
        height: usize,
        depth: usize,
    ) -> Result<FourierVolume, FourierError> {
        for n in [width, height, depth] {
            check_size(n, 256)?;
        }
        let data = self.synthesize([width, height, depth])?;
        Ok(FourierVolume {
            width,
            height,
            depth,
            data,
        })
    }

    /// The Hermitian coefficient array `X(k)` (before the inverse DFT).
    fn coefficients(&self, dims: [usize; 3]) -> Result<Vec<Complex<f64>>, FourierError> {
        self.check_spectrum()?;
        let [w, h, d] = dims;
        let mut buf = vec![Complex::new(0.0f64, 0.0); w * h * d];
        // The partner of a signed frequency: negated, except Nyquist, which is its own.
        let partner = |s: i64, n: usize| if n > 1 && s == (n / 2) as i64 { s } else { -s };
        let mut any = false;
        for z in 0..d {
            let sz = signed_freq(z, d);
            for y in 0..h {
                let sy = signed_freq(y, h);
                for x in 0..w {
                    let sx = signed_freq(x, w);
                    let f = ((sx * sx + sy * sy + sz * sz) as f64).sqrt();
                    let p = self.spectrum.power(f);
                    if p <= 0.0 {
                        continue;
                    }
                    any = true;
                    let me = (sz, sy, sx);
                    let other = (partner(sz, d), partner(sy, h), partner(sx, w));
                    let canon = me.max(other);
                    let key = [
                        canon.2 as i32 as u32,
                        canon.1 as i32 as u32,
                        canon.0 as i32 as u32,
                    ];
                    let h1 = lattice::<u32, 3>(self.seed, key);
                    let h2 = lattice::<u32, 3>(self.seed ^ 0x4f55_5249, key);
                    let mut amp = p.sqrt();
                    if self.amplitudes == Amplitudes::Rayleigh {
                        // u in (0, 1]: never ln 0.
                        let u = (f64::from(h2 >> 8) + 1.0) / 16_777_216.0;
                        amp *= (-libm::log(u)).sqrt();
                    }
                    let c = if me == other {
                        // Self-conjugate: a real coefficient of random sign.
                        Complex::new(if h1 & 1 == 0 { amp } else { -amp }, 0.0)
                    } else {
                        let phi = f64::from(h1 >> 8) / 16_777_216.0 * core::f64::consts::TAU;
                        let sign = if me == canon { 1.0 } else { -1.0 };
                        let (s, c) = libm::sincos(phi);
                        Complex::new(amp * c, sign * amp * s)
                    };
                    buf[(z * h + y) * w + x] = c;
                }
            }
        }
        if !any {
            return Err(FourierError::EmptyBand);
        }
        Ok(buf)
    }

    fn synthesize(&self, dims: [usize; 3]) -> Result<Vec<f32>, FourierError> {
        let mut buf = self.coefficients(dims)?;
        fft_nd(&mut buf, &dims, true);
        let n = buf.len() as f64;
        let mean = buf.iter().map(|c| c.re).sum::<f64>() / n;
        let var = buf
            .iter()
            .map(|c| (c.re - mean) * (c.re - mean))
            .sum::<f64>()
            / n;
        if var <= 0.0 || !var.is_finite() {
            return Err(FourierError::EmptyBand);
        }
        let inv = 1.0 / var.sqrt();
        Ok(buf.iter().map(|c| ((c.re - mean) * inv) as f32).collect())
    }
}

/// A periodic grid sampled as a field: bilinear (2D, `depth == 1`) or trilinear (3D)
/// interpolation with wrap-around.
///
/// The grid covers `[0, period)` along each axis (all axes share one period, so texels are
/// square only for square grids), texel centres at `(i + ½)·period/size`; it repeats
/// forever. Output range: within `[min, max]` of the grid (a convex combination).
///
/// | name | meaning | default | range |
/// | --- | --- | --- | --- |
/// | `period` | field units per repetition | 1 | finite, > 0 (else 1) |
///
/// ```
/// use proctex_fields::{Field, fourier::{FourierSynth, PeriodicGrid, Spectrum}};
/// let vol = FourierSynth::new(1, Spectrum::BandPass { f0: 2.0, f1: 4.0 }).volume(16, 16, 16)?;
/// let f = PeriodicGrid::from_volume(&vol, 2.0);
/// assert_eq!(f.eval(0.125, 0.25, 0.375, 0.0), f.eval(2.125, 4.25, -1.625, 0.0));
/// # Ok::<(), proctex_fields::fourier::FourierError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodicGrid {
    size: [usize; 3],
    period: f32,
    data: Vec<f32>,
}

impl PeriodicGrid {
    fn new(size: [usize; 3], period: f32, data: Vec<f32>) -> Self {
        let period = if period.is_finite() && period > 0.0 {
            period
        } else {
            1.0
        };
        PeriodicGrid { size, period, data }
    }
    /// Samples a synthesized image (copied), repeating every `period` units.
    #[must_use]
    pub fn from_image(img: &FourierImage, period: f32) -> Self {
        Self::new([img.width, img.height, 1], period, img.data.clone())
    }
    /// Samples a synthesized volume (copied), repeating every `period` units.
    #[must_use]
    pub fn from_volume(vol: &FourierVolume, period: f32) -> Self {
        Self::new([vol.width, vol.height, vol.depth], period, vol.data.clone())
    }
}

impl Kernel for PeriodicGrid {
    compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        let axes = if self.size[2] == 1 { 2 } else { 3 };
        let mut i0 = [R::U::splat(0); 3];
        let mut i1 = [R::U::splat(0); 3];
        let mut fr = [R::zero(); 3];
        for a in 0..axes {
            let n = self.size[a];
            // Texel space with centres at integers.
            let x = p[a] * R::splat(n as f32 / self.period) - R::splat(0.5);
            let m = R::U::splat(n as u32 - 1);
            let c = x.floor_to_u();
            i0[a] = c & m;
            i1[a] = c.wadd(R::U::splat(1)) & m;
            fr[a] = x - x.floor();
        }
        let w = R::U::splat(self.size[0] as u32);
        let wh = R::U::splat((self.size[0] * self.size[1]) as u32);
        let at =
            |x: R::U, y: R::U, z: R::U| R::gather(&self.data, x.wadd(y.wmul(w)).wadd(z.wmul(wh)));
        let lerp = |a: R, b: R, t: R| a + (b - a) * t;
        let plane = |z: R::U| {
            let a = lerp(at(i0[0], i0[1], z), at(i1[0], i0[1], z), fr[0]);
            let b = lerp(at(i0[0], i1[1], z), at(i1[0], i1[1], z), fr[0]);
            lerp(a, b, fr[1])
        };
        if axes == 2 {
            plane(R::U::splat(0))
        } else {
            lerp(plane(i0[2]), plane(i1[2]), fr[2])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn imaginary_part_vanishes() {
        // Hermitian symmetry X(−k) = conj X(k) makes the inverse DFT real: its imaginary
        // parts are rounding noise (1e-12 of the real parts), including the Nyquist planes.
        for dims in [[16usize, 8, 1], [8, 4, 16], [2, 2, 2]] {
            let s = FourierSynth::new(5, Spectrum::PowerLaw { beta: 0.5 })
                .with_amplitudes(Amplitudes::Rayleigh);
            let mut buf = s.coefficients(dims).unwrap();
            fft_nd(&mut buf, &dims, true);
            let re = buf.iter().map(|c| c.re.abs()).fold(0.0, f64::max);
            let im = buf.iter().map(|c| c.im.abs()).fold(0.0, f64::max);
            assert!(re > 0.1 && im < 1e-12 * re, "{dims:?}: {re} {im}");
        }
    }

    #[test]
    fn band_is_exactly_the_prescribed_one() {
        // The synthesized image must carry exactly the prescribed band: its forward DFT is
        // non-zero on the kept frequencies and zero (to rounding) elsewhere. A coefficient
        // that broke Hermitian symmetry would lose its imaginary half and show up as a
        // wrong magnitude; here the band is checked directly.
        let s = FourierSynth::new(9, Spectrum::BandPass { f0: 1.0, f1: 6.0 });
        let [w, h, d] = [16usize, 8, 4];
        let img = s.synthesize([w, h, d]).unwrap();
        // Forward DFT of the real result must be Hermitian: X(−k) = conj X(k).
        let mut buf: Vec<Complex<f64>> = img
            .iter()
            .map(|&v| Complex::new(f64::from(v), 0.0))
            .collect();
        fft_nd(&mut buf, &[w, h, d], false);
        let mut kept = 0;
        for z in 0..d {
            for y in 0..h {
                for x in 0..w {
                    let f = ((signed_freq(x, w).pow(2)
                        + signed_freq(y, h).pow(2)
                        + signed_freq(z, d).pow(2)) as f64)
                        .sqrt();
                    let mag = buf[(z * h + y) * w + x].norm();
                    if (1.0..=6.0).contains(&f) {
                        kept += 1;
                        assert!(mag > 1e-3);
                    } else {
                        assert!(mag < 1e-3, "leak at {x},{y},{z}: {mag}");
                    }
                }
            }
        }
        assert!(kept > 50);
    }
}
