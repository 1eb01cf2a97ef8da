//! Measuring a texture: statistics, histogram, radially averaged power spectrum with its
//! log-log slope, and lag-1 autocorrelation of a 2D grid of scalars — an image's luminance
//! or a rendered graph output — with a text report and a plot picture.
//!
//! The measurements are those of [`proctex_fields::analysis`]. The spectrum is the
//! Hann-windowed periodogram (renders and images are in general not periodic), averaged over
//! rings of integer radius `k` cycles per image and grouped into octave bands
//! `[1], [2, 3], [4, 7], …` for the table. The slope is the least-squares line through
//! `(ln k, ln P(k))` over the rings `2..=N/4` (`N` the shorter side) unless chosen: the ring
//! `k = 1` carries the window's leakage of the mean, and above `N/4` the pixel sampling
//! itself starts to shape the spectrum. White noise gives a slope near 0; `1/f^β` noise `−β`.
//!
//! Nothing here prints or panics on user data; [`Report::to_text`] returns the report.

use std::fmt::{self, Write as _};
use std::path::Path;

use proctex_fields::analysis::{
    histogram, lag1_autocorrelation, loglog_fit, radial_power_spectrum, stats, AnalysisError,
    Autocorrelation, Histogram, LogLogFit, RadialSpectrum, Stats, Window,
};
use proctex_graph::CompiledOutput;
use proctex_tables::color_space::ColorSpace;
use proctex_tables::load::{load_table, LoadError, LoadOptions};
use proctex_tables::write::{write_image, Depth, RasterRef, WriteError, WriteOptions};

use crate::font;
use crate::output::{self, render_output, RenderOptions};

/// Rec. 709 luminance weights of linear R, G, B.
pub const LUMA: [f32; 3] = [0.2126, 0.7152, 0.0722];

/// Why an analysis failed.
#[derive(Debug)]
pub enum Error {
    /// The image could not be loaded.
    Load(LoadError),
    /// The graph could not be rendered.
    Render(output::Error),
    /// The data cannot be measured (empty, non-finite, bad option).
    Analysis(AnalysisError),
    /// The plot could not be drawn.
    Plot(String),
    /// The plot could not be written.
    Write(WriteError),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Load(e) => e.fmt(f),
            Error::Render(e) => e.fmt(f),
            Error::Analysis(e) => write!(f, "cannot analyse: {e}"),
            Error::Plot(m) => write!(f, "cannot draw the plot: {m}"),
            Error::Write(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for Error {}

impl From<AnalysisError> for Error {
    fn from(e: AnalysisError) -> Self {
        Error::Analysis(e)
    }
}

/// A 2D grid of scalars, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Width in samples.
    pub width: usize,
    /// Height in samples.
    pub height: usize,
    /// `data[y * width + x]`.
    pub data: Vec<f32>,
    /// What the samples are (for the report), e.g. `luminance of 3 channels`.
    pub what: String,
}

/// The scalar of each pixel of interleaved `channels`-channel data: the single channel for
/// 1, the grey channel for 2 (grey + alpha), [`LUMA`]-weighted R, G, B for 3 and 4 (alpha
/// ignored). Returns the scalars and their description.
#[must_use]
pub fn luminance(data: &[f32], channels: usize) -> (Vec<f32>, String) {
    match channels {
        0 | 1 => (data.to_vec(), "single channel".to_string()),
        2 => (
            data.chunks_exact(2).map(|p| p[0]).collect(),
            "grey channel (alpha ignored)".to_string(),
        ),
        c => (
            data.chunks_exact(c)
                .map(|p| LUMA[0] * p[0] + LUMA[1] * p[1] + LUMA[2] * p[2])
                .collect(),
            format!("Rec. 709 luminance of {c} channels"),
        ),
    }
}

/// Loads an image file (PNG, JPEG, EXR) as linear floats and takes its [`luminance`].
///
/// # Errors
/// [`Error::Load`].
pub fn load_image(path: &Path) -> Result<Grid, Error> {
    let table = load_table(path, LoadOptions::default()).map_err(Error::Load)?;
    let (data, what) = luminance(table.data(), table.channels());
    Ok(Grid {
        width: table.width(),
        height: table.height(),
        data,
        what: format!("{what} of '{}' (linear)", path.display()),
    })
}

/// Renders `output` raw (no display mapping) at `size × size` and takes its [`luminance`].
///
/// # Errors
/// [`Error::Render`] (zero or too large sizes included).
pub fn render_grid(output: &CompiledOutput, size: usize) -> Result<Grid, Error> {
    let opts = RenderOptions {
        width: size,
        height: size,
        ..RenderOptions::default()
    };
    let raster = render_output(output, &opts, &|_, _| {}).map_err(Error::Render)?;
    let (data, what) = luminance(&raster.data, raster.channels);
    Ok(Grid {
        width: raster.width,
        height: raster.height,
        data,
        what: format!("{what} of output '{}' (raw values)", output.name),
    })
}

/// Options of [`analyze`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Histogram bins over `[min, max]`.
    pub bins: usize,
    /// Rings `(lo, hi)` of the log-log fit; `None`: `2..=N/4`.
    pub fit: Option<(usize, usize)>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            bins: 16,
            fit: None,
        }
    }
}

/// One octave band of the spectrum table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Lowest ring (cycles per image).
    pub lo: usize,
    /// Highest ring.
    pub hi: usize,
    /// Mean periodogram value over the band's frequencies.
    pub power: f64,
}

/// The measurements of a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// What was measured.
    pub what: String,
    /// Grid width.
    pub width: usize,
    /// Grid height.
    pub height: usize,
    /// Mean, variance, min, max.
    pub stats: Stats,
    /// Histogram over `[min, max]` (the maximum falls in the last bin).
    pub histogram: Histogram,
    /// Ring-averaged Hann-windowed periodogram.
    pub spectrum: RadialSpectrum,
    /// Octave bands of the spectrum.
    pub bands: Vec<Band>,
    /// The rings fitted.
    pub fit_range: (usize, usize),
    /// The log-log fit (`None` when too few rings have power, e.g. a constant image).
    pub fit: Option<LogLogFit>,
    /// Lag-1 autocorrelation (`None` for constant data).
    pub autocorrelation: Option<Autocorrelation>,
}

/// The next `f32` above a finite `x` (`f32::next_up` needs a newer Rust than the MSRV).
fn next_up(x: f32) -> f32 {
    if x == 0.0 {
        f32::from_bits(1)
    } else if x > 0.0 {
        f32::from_bits(x.to_bits() + 1)
    } else {
        f32::from_bits(x.to_bits() - 1)
    }
}

/// Measures `grid`.
///
/// # Errors
/// [`Error::Analysis`] for empty or non-finite data, zero bins or a bad fit range.
pub fn analyze(grid: &Grid, opts: &Options) -> Result<Report, Error> {
    let (w, h) = (grid.width, grid.height);
    let s = stats(&grid.data)?;
    if opts.bins == 0 {
        return Err(AnalysisError::BadArgument("--bins must be at least 1").into());
    }
    let (lo, hi) = if s.max > s.min {
        (s.min, next_up(s.max))
    } else {
        (s.min - 0.5, s.min + 0.5)
    };
    let hist = histogram(&grid.data, opts.bins, lo, hi)?;
    let spectrum = radial_power_spectrum(&grid.data, w, h, Window::Hann)?;
    let kmax = w.min(h) / 2;
    let fit_range = match opts.fit {
        Some(r) => r,
        None => (2, (w.min(h) / 4).max(3)),
    };
    if fit_range.0 == 0 || fit_range.0 > fit_range.1 {
        return Err(AnalysisError::BadArgument("fit range needs 1 <= lo <= hi").into());
    }
    let fit = loglog_fit(&spectrum, fit_range.0, fit_range.1).ok();
    let mut bands = Vec::new();
    let mut b = 1;
    while b <= kmax.max(1) {
        let top = (2 * b - 1).min(kmax.max(1));
        let (mut sum, mut n) = (0.0, 0usize);
        for k in b..=top.min(spectrum.power.len().saturating_sub(1)) {
            sum += spectrum.power[k] * spectrum.counts[k] as f64;
            n += spectrum.counts[k];
        }
        if n > 0 {
            bands.push(Band {
                lo: b,
                hi: top,
                power: sum / n as f64,
            });
        }
        b *= 2;
    }
    let autocorrelation = lag1_autocorrelation(&grid.data, w, h).ok();
    Ok(Report {
        what: grid.what.clone(),
        width: w,
        height: h,
        stats: s,
        histogram: hist,
        spectrum,
        bands,
        fit_range,
        fit,
        autocorrelation,
    })
}

impl Report {
    /// The report as text: one `key value` line per statistic, then the histogram, the
    /// spectrum table and the autocorrelation.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut t = String::new();
        let s = &self.stats;
        let _ = writeln!(t, "source    {}", self.what);
        let _ = writeln!(t, "samples   {} ({}x{})", s.count, self.width, self.height);
        let _ = writeln!(t, "mean      {:.6}", s.mean);
        let _ = writeln!(t, "variance  {:.6}", s.variance);
        let _ = writeln!(t, "sd        {:.6}", s.sd());
        let _ = writeln!(t, "min       {:.6}", s.min);
        let _ = writeln!(t, "max       {:.6}", s.max);
        let h = &self.histogram;
        let _ = writeln!(
            t,
            "histogram {} bins over [{:.4}, {:.4}]",
            h.counts.len(),
            h.lo,
            h.hi
        );
        let peak = h.counts.iter().copied().max().unwrap_or(0).max(1);
        let bw = h.bin_width();
        for (i, &c) in h.counts.iter().enumerate() {
            let a = h.lo + bw * i as f32;
            let bar = "#".repeat((c * 40).div_ceil(peak));
            let _ = writeln!(t, "  {:>10.4} .. {:<10.4} {:>8}  {}", a, a + bw, c, bar);
        }
        let _ = writeln!(
            t,
            "spectrum  ring-averaged power (Hann window), octave bands in cycles/image"
        );
        for b in &self.bands {
            let _ = writeln!(t, "  {:>5} .. {:<5} {:>14.6e}", b.lo, b.hi, b.power);
        }
        match &self.fit {
            Some(f) => {
                let _ = writeln!(
                    t,
                    "slope     {:.4} (log-log fit over rings {}..{}, r² {:.3}; white 0, 1/f^β: −β)",
                    f.slope, self.fit_range.0, self.fit_range.1, f.r_squared
                );
            }
            None => {
                let _ = writeln!(t, "slope     none (no power to fit)");
            }
        }
        match &self.autocorrelation {
            Some(a) => {
                let _ = writeln!(t, "lag1      x {:.6}  y {:.6}", a.x, a.y);
            }
            None => {
                let _ = writeln!(t, "lag1      none (constant data)");
            }
        }
        t
    }
}

/// Width of the plot picture.
pub const PLOT_WIDTH: u32 = 720;
/// Height of the plot picture.
pub const PLOT_HEIGHT: u32 = 320;

/// Draws the histogram (left) and the log-log spectrum with its fitted line (right) into an
/// RGB8 buffer of [`PLOT_WIDTH`] × [`PLOT_HEIGHT`].
///
/// # Errors
/// [`Error::Plot`] when the drawing backend fails.
pub fn plot_rgb(report: &Report) -> Result<Vec<u8>, Error> {
    use plotters::prelude::*;
    let (w, h) = (PLOT_WIDTH, PLOT_HEIGHT);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    // Panels: [x0, x1] × [y0, y1] in pixels.
    let (top, bottom) = (28i32, h as i32 - 26);
    let left = (40i32, w as i32 / 2 - 14);
    let right = (w as i32 / 2 + 40, w as i32 - 14);
    let mut labels: Vec<(i64, i64, String)> = Vec::new();
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| Error::Plot(format!("{e:?}"));
        root.fill(&WHITE).map_err(e)?;
        let frame =
            |(x0, x1): (i32, i32)| Rectangle::new([(x0, top), (x1, bottom)], BLACK.stroke_width(1));
        // Histogram bars.
        let hist = &report.histogram;
        let peak = hist.counts.iter().copied().max().unwrap_or(0).max(1) as f64;
        let n = hist.counts.len().max(1) as f64;
        let span = f64::from(left.1 - left.0);
        for (i, &c) in hist.counts.iter().enumerate() {
            let x0 = left.0 + (span * i as f64 / n).round() as i32;
            let x1 = left.0 + (span * (i + 1) as f64 / n).round() as i32;
            let y0 = bottom - (f64::from(bottom - top) * c as f64 / peak).round() as i32;
            root.draw(&Rectangle::new(
                [(x0, y0), (x1.max(x0 + 1), bottom)],
                RGBColor(70, 110, 180).filled(),
            ))
            .map_err(e)?;
        }
        root.draw(&frame(left)).map_err(e)?;
        labels.push((left.0 as i64, 10, "HISTOGRAM".into()));
        labels.push((left.0 as i64, bottom as i64 + 8, format!("{:.3}", hist.lo)));
        let hi_txt = format!("{:.3}", hist.hi);
        labels.push((
            left.1 as i64 - font::text_width(&hi_txt, 1) as i64,
            bottom as i64 + 8,
            hi_txt,
        ));
        // Spectrum: ln P against ln k for rings 1..=N/2 with power.
        let kmax = (report.width.min(report.height) / 2).min(report.spectrum.power.len() - 1);
        let pts: Vec<(f64, f64)> = (1..=kmax)
            .filter(|&k| report.spectrum.counts[k] > 0 && report.spectrum.power[k] > 0.0)
            .map(|k| (libm::log(k as f64), libm::log(report.spectrum.power[k])))
            .collect();
        root.draw(&frame(right)).map_err(e)?;
        labels.push((right.0 as i64, 10, "POWER SPECTRUM (LN P VS LN K)".into()));
        if pts.len() >= 2 {
            let (xa, xb) = (pts[0].0, pts[pts.len() - 1].0.max(pts[0].0 + 1e-9));
            let ya = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let yb = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            let yb = if yb > ya { yb } else { ya + 1.0 };
            let sx = f64::from(right.1 - right.0) / (xb - xa);
            let sy = f64::from(bottom - top) / (yb - ya);
            let map = |(x, y): (f64, f64)| {
                (
                    right.0 + ((x - xa) * sx).round() as i32,
                    bottom - ((y - ya) * sy).round() as i32,
                )
            };
            let line: Vec<(i32, i32)> = pts.iter().copied().map(map).collect();
            root.draw(&PathElement::new(
                line,
                RGBColor(70, 110, 180).stroke_width(2),
            ))
            .map_err(e)?;
            if let Some(f) = &report.fit {
                let (k0, k1) = (
                    libm::log(report.fit_range.0 as f64),
                    libm::log(report.fit_range.1.min(kmax) as f64),
                );
                let seg = vec![
                    map((k0, f.intercept + f.slope * k0)),
                    map((k1, f.intercept + f.slope * k1)),
                ];
                root.draw(&PathElement::new(
                    seg,
                    RGBColor(200, 40, 40).stroke_width(2),
                ))
                .map_err(e)?;
                labels.push((
                    right.1 as i64 - 110,
                    top as i64 + 6,
                    format!("SLOPE {:.3}", f.slope),
                ));
            }
            labels.push((right.0 as i64, bottom as i64 + 8, "K 1".into()));
            let kt = format!("K {kmax}");
            labels.push((
                right.1 as i64 - font::text_width(&kt, 1) as i64,
                bottom as i64 + 8,
                kt,
            ));
        }
        root.present().map_err(e)?;
    }
    for (x, y, text) in &labels {
        font::for_each_pixel(text, *x, *y, 1, |px, py| {
            if px >= 0 && py >= 0 && (px as u32) < w && (py as u32) < h {
                let o = ((py as u32 * w + px as u32) * 3) as usize;
                buf[o..o + 3].fill(0);
            }
        });
    }
    Ok(buf)
}

/// Writes the plot of `report` as an 8-bit PNG at `path`, atomically.
///
/// # Errors
/// [`Error::Plot`] or [`Error::Write`].
pub fn write_plot(report: &Report, path: &Path) -> Result<(), Error> {
    let rgb = plot_rgb(report)?;
    // The bytes are display values already: write them as linear codes so they pass through.
    let data: Vec<f32> = rgb.iter().map(|&b| f32::from(b) / 255.0).collect();
    let r = RasterRef {
        width: PLOT_WIDTH as usize,
        height: PLOT_HEIGHT as usize,
        channels: 3,
        data: &data,
    };
    write_image(
        path,
        r,
        WriteOptions {
            depth: Depth::Eight,
            space: ColorSpace::Linear,
        },
    )
    .map_err(Error::Write)
}
