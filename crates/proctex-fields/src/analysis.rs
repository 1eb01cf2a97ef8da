//! Statistics and spectra of 2D sample grids: the measuring tools of the noise tests.
//!
//! All functions are pure, take a row-major grid (`data[y * width + x]`) and return plain
//! structs; none prints. Sums are accumulated in `f64`.
//!
//! - [`stats`]: count, mean, variance (population, `Σ(x − m)²/N`), min, max;
//! - [`histogram`]: `n` equal bins over `[lo, hi)`, with under/overflow counts;
//! - [`radial_power_spectrum`]: the periodogram `P(u, v) = |DFT(w·(x − m))|² / Σw²`
//!   (window `w`: none or Hann), averaged over rings of integer radius
//!   `k = round(√(u² + v²))` in cycles per image (signed frequencies; for a non-square grid
//!   each axis counts cycles across its own extent). With this normalisation white noise of
//!   variance σ² has `E[P] = σ²` in every bin, and `Σ P = N·variance` without a window
//!   (Parseval);
//! - [`lag1_autocorrelation`]: `ρ_x = mean over x-neighbour pairs of (xᵢ − m)(xᵢ₊₁ − m) / variance`,
//!   and `ρ_y` likewise (no wrap-around);
//! - [`loglog_fit`]: least-squares line through `(ln k, ln P(k))` over a bin range; for a
//!   power spectrum `P ∝ 1/f^β` the slope is `−β`.
//!
//! # Example
//! ```
//! use proctex_fields::analysis::{stats, radial_power_spectrum, Window};
//! let data: Vec<f32> =
//!     (0..64).map(|i| ((i % 8) as f32 * core::f32::consts::FRAC_PI_4).sin()).collect();
//! let s = stats(&data)?;
//! assert!(s.mean.abs() < 1e-6);
//! let spec = radial_power_spectrum(&data, 8, 8, Window::None)?;
//! assert_eq!(spec.peak_bin(1), Some(1)); // one cycle per image along x
//! # Ok::<(), proctex_fields::analysis::AnalysisError>(())
//! ```

use rustfft::num_complex::Complex;
use rustfft::FftPlannerScalar;

/// Why an analysis could not be done.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AnalysisError {
    /// No samples.
    Empty,
    /// `width · height` differs from the data length.
    SizeMismatch {
        /// Width given.
        width: usize,
        /// Height given.
        height: usize,
        /// Samples given.
        len: usize,
    },
    /// A sample is NaN or infinite.
    NonFinite,
    /// All samples are equal (a correlation is undefined).
    ZeroVariance,
    /// An argument is out of range (the message names it).
    BadArgument(&'static str),
    /// Fewer than two usable points for a fit.
    TooFewPoints,
}

impl core::fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            AnalysisError::Empty => write!(f, "no samples"),
            AnalysisError::SizeMismatch { width, height, len } => {
                write!(f, "grid {width}×{height} does not match {len} samples")
            }
            AnalysisError::NonFinite => write!(f, "a sample is not finite"),
            AnalysisError::ZeroVariance => write!(f, "all samples are equal"),
            AnalysisError::BadArgument(what) => write!(f, "bad argument: {what}"),
            AnalysisError::TooFewPoints => write!(f, "fewer than two points to fit"),
        }
    }
}

impl std::error::Error for AnalysisError {}

/// Summary statistics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// Number of samples.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Population variance `Σ(x − m)²/N`.
    pub variance: f64,
    /// Smallest sample.
    pub min: f32,
    /// Largest sample.
    pub max: f32,
}

impl Stats {
    /// Standard deviation.
    #[must_use]
    pub fn sd(&self) -> f64 {
        self.variance.sqrt()
    }
}

/// Mean, variance, min and max of finite samples.
///
/// # Errors
/// [`AnalysisError::Empty`] or [`AnalysisError::NonFinite`].
pub fn stats(data: &[f32]) -> Result<Stats, AnalysisError> {
    if data.is_empty() {
        return Err(AnalysisError::Empty);
    }
    if data.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::NonFinite);
    }
    let n = data.len() as f64;
    let mean = data.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let variance = data
        .iter()
        .map(|&v| (f64::from(v) - mean) * (f64::from(v) - mean))
        .sum::<f64>()
        / n;
    let min = data.iter().copied().fold(f32::INFINITY, f32::min);
    let max = data.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    Ok(Stats {
        count: data.len(),
        mean,
        variance,
        min,
        max,
    })
}

/// Pearson's χ² statistic of bin counts against the uniform distribution,
/// `χ² = Σᵢ (cᵢ − e)² / e` with `e` the mean count (Pearson 1900; with `k` bins and
/// independent uniform samples it follows the χ² distribution with `k − 1` degrees of
/// freedom). No bins give 0; bins that are all empty give NaN.
#[must_use]
pub fn chi2_uniform(counts: &[u32]) -> f64 {
    let n: f64 = counts.iter().map(|&c| f64::from(c)).sum();
    let e = n / counts.len() as f64;
    counts.iter().map(|&c| (f64::from(c) - e).powi(2) / e).sum()
}

/// A histogram of equal bins over `[lo, hi)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    /// Lower edge of the first bin.
    pub lo: f32,
    /// Upper edge of the last bin.
    pub hi: f32,
    /// Count per bin.
    pub counts: Vec<usize>,
    /// Samples below `lo`.
    pub below: usize,
    /// Samples at or above `hi` (and NaNs).
    pub above: usize,
}

impl Histogram {
    /// Width of one bin.
    #[must_use]
    pub fn bin_width(&self) -> f32 {
        (self.hi - self.lo) / self.counts.len() as f32
    }
}

/// Histogram of `data` in `bins` equal bins over `[lo, hi)`.
///
/// # Errors
/// [`AnalysisError::BadArgument`] when `bins == 0` or `lo < hi` fails (or is not finite).
pub fn histogram(data: &[f32], bins: usize, lo: f32, hi: f32) -> Result<Histogram, AnalysisError> {
    if bins == 0 {
        return Err(AnalysisError::BadArgument("bins must be at least 1"));
    }
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(AnalysisError::BadArgument(
            "histogram range needs finite lo < hi",
        ));
    }
    let mut h = Histogram {
        lo,
        hi,
        counts: vec![0; bins],
        below: 0,
        above: 0,
    };
    let scale = bins as f64 / (f64::from(hi) - f64::from(lo));
    for &v in data {
        if v < lo {
            h.below += 1;
        } else if v < hi {
            let i = ((f64::from(v) - f64::from(lo)) * scale) as usize;
            h.counts[i.min(bins - 1)] += 1;
        } else {
            h.above += 1;
        }
    }
    Ok(h)
}

/// The window applied before a periodogram.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Window {
    /// No window (right for periodic data).
    None,
    /// Separable Hann window `w(x) = sin²(π(x + ½)/W)` (for non-periodic data: suppresses the
    /// leakage of the border discontinuity).
    Hann,
}

/// A ring-averaged power spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct RadialSpectrum {
    /// Mean periodogram value of ring `k` (0 where the ring is empty).
    pub power: Vec<f64>,
    /// Number of frequencies in ring `k`.
    pub counts: Vec<usize>,
}

impl RadialSpectrum {
    /// The ring with the largest power among rings `from..`, if any.
    #[must_use]
    pub fn peak_bin(&self, from: usize) -> Option<usize> {
        (from..self.power.len())
            .filter(|&k| self.counts[k] > 0)
            .max_by(|&a, &b| self.power[a].total_cmp(&self.power[b]))
    }
    /// Sum of `power[k]·counts[k]` over `lo..=hi` (the periodogram mass in those rings).
    #[must_use]
    pub fn energy(&self, lo: usize, hi: usize) -> f64 {
        (lo..=hi.min(self.power.len().saturating_sub(1)))
            .map(|k| self.power[k] * self.counts[k] as f64)
            .sum()
    }
}

fn check_grid(data: &[f32], width: usize, height: usize) -> Result<(), AnalysisError> {
    if data.is_empty() || width == 0 || height == 0 {
        return Err(AnalysisError::Empty);
    }
    if width.checked_mul(height) != Some(data.len()) {
        return Err(AnalysisError::SizeMismatch {
            width,
            height,
            len: data.len(),
        });
    }
    if data.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::NonFinite);
    }
    Ok(())
}

/// In-place multi-dimensional DFT of a row-major array (`dims[0]` varies fastest).
/// Forward: `X(k) = Σ x(n) e^{−2πi k·n/N}`; inverse: the same with `+i` and no scaling.
///
/// Fourier noise is synthesised through the inverse transform, so its bits are output
/// bits. `FftPlanner` picks AVX, SSE or NEON code by the CPU it runs on, and those
/// algorithms round differently; the scalar planner chooses its algorithms by length
/// alone, so the result does not depend on the CPU's instruction set. (rustfft still
/// computes its twiddle factors with `f64::cos` / `f64::sin` of the platform's maths
/// library.)
pub(crate) fn fft_nd(buf: &mut [Complex<f64>], dims: &[usize], inverse: bool) {
    let mut planner = FftPlannerScalar::<f64>::new();
    let mut stride = 1;
    for &n in dims {
        if n > 1 {
            let fft = if inverse {
                planner.plan_fft_inverse(n)
            } else {
                planner.plan_fft_forward(n)
            };
            let mut line = vec![Complex::new(0.0, 0.0); n];
            let block = stride * n;
            for start in (0..buf.len()).step_by(block) {
                for off in 0..stride {
                    let base = start + off;
                    for (i, v) in line.iter_mut().enumerate() {
                        *v = buf[base + i * stride];
                    }
                    fft.process(&mut line);
                    for (i, v) in line.iter().enumerate() {
                        buf[base + i * stride] = *v;
                    }
                }
            }
        }
        stride *= n;
    }
}

/// Signed frequency of DFT index `i` of an axis of length `n` (`n/2` stays positive).
pub(crate) fn signed_freq(i: usize, n: usize) -> i64 {
    if i <= n / 2 {
        i as i64
    } else {
        i as i64 - n as i64
    }
}

/// The full periodogram `P(u, v)` (row-major, DC at index 0), normalised as in the module
/// docs; the mean is removed first.
///
/// # Errors
/// As [`radial_power_spectrum`].
pub fn periodogram(
    data: &[f32],
    width: usize,
    height: usize,
    window: Window,
) -> Result<Vec<f64>, AnalysisError> {
    check_grid(data, width, height)?;
    let mean = data.iter().map(|&v| f64::from(v)).sum::<f64>() / data.len() as f64;
    let wfun = |i: usize, n: usize| match window {
        Window::None => 1.0,
        Window::Hann => {
            let s = libm::sin(core::f64::consts::PI * (i as f64 + 0.5) / n as f64);
            s * s
        }
    };
    let wx: Vec<f64> = (0..width).map(|i| wfun(i, width)).collect();
    let wy: Vec<f64> = (0..height).map(|i| wfun(i, height)).collect();
    let mut buf = Vec::with_capacity(data.len());
    let mut w2 = 0.0;
    for y in 0..height {
        for x in 0..width {
            let w = wx[x] * wy[y];
            w2 += w * w;
            buf.push(Complex::new(
                (f64::from(data[y * width + x]) - mean) * w,
                0.0,
            ));
        }
    }
    fft_nd(&mut buf, &[width, height], false);
    Ok(buf.iter().map(|c| c.norm_sqr() / w2).collect())
}

/// The ring-averaged periodogram (see the module docs).
///
/// # Errors
/// [`AnalysisError::Empty`], [`AnalysisError::SizeMismatch`] or [`AnalysisError::NonFinite`].
pub fn radial_power_spectrum(
    data: &[f32],
    width: usize,
    height: usize,
    window: Window,
) -> Result<RadialSpectrum, AnalysisError> {
    let p = periodogram(data, width, height, window)?;
    let kmax = ((width / 2).pow(2) as f64 + (height / 2).pow(2) as f64)
        .sqrt()
        .round() as usize;
    let mut power = vec![0.0; kmax + 1];
    let mut counts = vec![0usize; kmax + 1];
    for v in 0..height {
        let fv = signed_freq(v, height) as f64;
        for u in 0..width {
            let fu = signed_freq(u, width) as f64;
            let k = (fu * fu + fv * fv).sqrt().round() as usize;
            power[k] += p[v * width + u];
            counts[k] += 1;
        }
    }
    for (pw, &c) in power.iter_mut().zip(&counts) {
        if c > 0 {
            *pw /= c as f64;
        }
    }
    Ok(RadialSpectrum { power, counts })
}

/// Lag-1 autocorrelation coefficients along x and y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Autocorrelation {
    /// Between horizontal neighbours.
    pub x: f64,
    /// Between vertical neighbours.
    pub y: f64,
}

/// Lag-1 autocorrelation (see the module docs). A direction with no pairs (width or height
/// 1) gives 0.
///
/// # Errors
/// Grid errors as [`radial_power_spectrum`]; [`AnalysisError::ZeroVariance`] for constant data.
pub fn lag1_autocorrelation(
    data: &[f32],
    width: usize,
    height: usize,
) -> Result<Autocorrelation, AnalysisError> {
    check_grid(data, width, height)?;
    let s = stats(data)?;
    if s.variance <= 0.0 {
        return Err(AnalysisError::ZeroVariance);
    }
    let d = |i: usize| f64::from(data[i]) - s.mean;
    let (mut sx, mut nx, mut sy, mut ny) = (0.0, 0usize, 0.0, 0usize);
    for y in 0..height {
        for x in 0..width {
            let i = y * width + x;
            if x + 1 < width {
                sx += d(i) * d(i + 1);
                nx += 1;
            }
            if y + 1 < height {
                sy += d(i) * d(i + width);
                ny += 1;
            }
        }
    }
    let rho = |s_: f64, n: usize| {
        if n == 0 {
            0.0
        } else {
            s_ / n as f64 / s.variance
        }
    };
    Ok(Autocorrelation {
        x: rho(sx, nx),
        y: rho(sy, ny),
    })
}

/// A least-squares line `ln P = intercept + slope · ln k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogLogFit {
    /// Slope (`−β` for `P ∝ 1/f^β`).
    pub slope: f64,
    /// Intercept.
    pub intercept: f64,
    /// Coefficient of determination.
    pub r_squared: f64,
    /// Number of points fitted.
    pub points: usize,
}

/// Fits a line through `(ln x, ln y)` for the pairs with `x > 0` and `y > 0`.
///
/// # Errors
/// [`AnalysisError::TooFewPoints`] with fewer than two distinct usable `x`.
pub fn loglog_fit_points(xs: &[f64], ys: &[f64]) -> Result<LogLogFit, AnalysisError> {
    let pts: Vec<(f64, f64)> = xs
        .iter()
        .zip(ys)
        .filter(|(&x, &y)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite())
        .map(|(&x, &y)| (libm::log(x), libm::log(y)))
        .collect();
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return Err(AnalysisError::TooFewPoints);
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let syy: f64 = pts.iter().map(|p| (p.1 - my) * (p.1 - my)).sum();
    if sxx <= 0.0 {
        return Err(AnalysisError::TooFewPoints);
    }
    let slope = sxy / sxx;
    let r_squared = if syy > 0.0 {
        sxy * sxy / (sxx * syy)
    } else {
        1.0
    };
    Ok(LogLogFit {
        slope,
        intercept: my - slope * mx,
        r_squared,
        points: pts.len(),
    })
}

/// Log-log fit of a radial spectrum over the rings `lo..=hi` (cycles per image).
///
/// # Errors
/// [`AnalysisError::BadArgument`] when `lo == 0` or `lo > hi`;
/// [`AnalysisError::TooFewPoints`] when fewer than two rings are usable.
pub fn loglog_fit(spec: &RadialSpectrum, lo: usize, hi: usize) -> Result<LogLogFit, AnalysisError> {
    if lo == 0 || lo > hi {
        return Err(AnalysisError::BadArgument("fit range needs 1 <= lo <= hi"));
    }
    let hi = hi.min(spec.power.len().saturating_sub(1));
    let ks: Vec<f64> = (lo..=hi)
        .filter(|&k| spec.counts[k] > 0)
        .map(|k| k as f64)
        .collect();
    let ps: Vec<f64> = (lo..=hi)
        .filter(|&k| spec.counts[k] > 0)
        .map(|k| spec.power[k])
        .collect();
    loglog_fit_points(&ks, &ps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_and_histogram_of_known_data() {
        let d = [1.0f32, 2.0, 3.0, 4.0];
        let s = stats(&d).unwrap();
        assert_eq!((s.mean, s.variance, s.min, s.max), (2.5, 1.25, 1.0, 4.0));
        let h = histogram(&d, 2, 1.0, 4.0).unwrap();
        assert_eq!((h.counts.clone(), h.below, h.above), (vec![2, 1], 0, 1));
        assert!(stats(&[]).is_err());
        assert!(stats(&[f32::NAN]).is_err());
        assert!(histogram(&d, 0, 0.0, 1.0).is_err());
    }

    #[test]
    fn parseval_and_pure_tone() {
        // A cosine of 3 cycles along x and 2 along y on 16×8 puts all its power at (3, 2):
        // ring round(√13) = 4. Without a window Σ P = N · variance (Parseval).
        let (w, h) = (16, 8);
        let d: Vec<f32> = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f64, (i / w) as f64);
                (core::f64::consts::TAU * (3.0 * x / w as f64 + 2.0 * y / h as f64)).cos() as f32
            })
            .collect();
        let p = periodogram(&d, w, h, Window::None).unwrap();
        let total: f64 = p.iter().sum();
        let s = stats(&d).unwrap();
        assert!((total - s.variance * (w * h) as f64).abs() < 1e-6 * total);
        let spec = radial_power_spectrum(&d, w, h, Window::None).unwrap();
        assert_eq!(spec.peak_bin(1), Some(4));
        assert!((spec.energy(4, 4) - total).abs() < 1e-6 * total);
    }

    #[test]
    fn autocorrelation_and_fit_of_known_data() {
        // A ramp along x: x-neighbours are almost perfectly correlated, y-neighbours equal.
        let (w, h) = (32, 4);
        let d: Vec<f32> = (0..w * h).map(|i| (i % w) as f32).collect();
        let a = lag1_autocorrelation(&d, w, h).unwrap();
        assert!(a.x > 0.9 && a.x < 1.0, "{a:?}");
        assert!((a.y - 1.0).abs() < 1e-12);
        assert!(lag1_autocorrelation(&[1.0; 4], 2, 2).is_err());
        // y = 5 x^-2 exactly.
        let xs: Vec<f64> = (1..20).map(f64::from).collect();
        let ys: Vec<f64> = xs.iter().map(|x| 5.0 / (x * x)).collect();
        let f = loglog_fit_points(&xs, &ys).unwrap();
        assert!((f.slope + 2.0).abs() < 1e-12 && (f.intercept - 5f64.ln()).abs() < 1e-12);
        assert!(matches!(
            loglog_fit_points(&[1.0], &[1.0]),
            Err(AnalysisError::TooFewPoints)
        ));
    }
}
