//! Mip-maps: a pyramid of ever smaller copies of a table, and lookups that pick the
//! level from a pixel's footprint (trilinear) or filter an ellipse (EWA).
//!
//! # Pyramid
//! Level 0 is the table. Each next level halves each axis independently,
//! `n → max(1, ⌊n/2⌋)`, until both are 1; non-square and non-power-of-two tables are fine.
//! The downsampling filter is the **area-weighted box**: output texel `k` of `m` covers
//! the input interval `[k·n/m, (k+1)·n/m]` and averages the input texels by their overlap
//! with it. For even `n` this is the 2-tap box `(½, ½)`; for odd `n = 2m + 1` it is a 3-tap
//! filter whose weights `((m − k), m, (k + 1)) / (2m + 1)` slide with `k` (for `n = 5`:
//! `(0.4, 0.4, 0.2)` then `(0.2, 0.4, 0.4)`). Every input texel's weights sum to `m/n`, so
//! **each level has exactly the mean of the one before** (up to rounding), which the
//! tests check. It is applied separably, u then v, in `f64`.
//!
//! # Footprint and level
//! A [`Footprint`] holds the texture-coordinate derivatives along screen x and y. In
//! level-0 texels the two axis vectors are `(W·∂u/∂x, H·∂v/∂x)` and `(W·∂u/∂y, H·∂v/∂y)`.
//! - **Trilinear** (Williams, "Pyramidal parametrics", SIGGRAPH 1983; OpenGL's level of
//!   detail): `ρ = max(|axis x|, |axis y|)`, `λ = log₂ ρ` clamped to the pyramid; bilinear
//!   lookups in levels `⌊λ⌋` and `⌊λ⌋ + 1`, blended linearly.
//! - **EWA** (pbrt-v4 §10.4.4): the longer axis is the major one; if the minor axis is
//!   shorter than `major / max_anisotropy` it is lengthened to that (bounding the work and
//!   blurring a little more in the most stretched footprints); the level is
//!   `λ = max(0, log₂ |minor|)` and [`crate::ewa::ewa`] is evaluated at `⌊λ⌋` and `⌊λ⌋ + 1`,
//!   blended linearly. A zero minor axis falls back to a bilinear lookup in level 0.

use crate::ewa;
use crate::sample::{sample_raw, Interpolation};
use crate::table::Table;
use crate::wrap::WrapMode;

/// The derivatives of the texture coordinates along the screen axes: a pixel's footprint.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footprint {
    /// `∂u/∂x`.
    pub dudx: f32,
    /// `∂v/∂x`.
    pub dvdx: f32,
    /// `∂u/∂y`.
    pub dudy: f32,
    /// `∂v/∂y`.
    pub dvdy: f32,
}

impl Footprint {
    /// The footprint of a point lookup (no area).
    pub const POINT: Footprint = Footprint {
        dudx: 0.0,
        dvdx: 0.0,
        dudy: 0.0,
        dvdy: 0.0,
    };
    /// An isotropic footprint of `width` uv units.
    #[must_use]
    pub fn isotropic(width: f32) -> Self {
        Footprint {
            dudx: width,
            dvdx: 0.0,
            dudy: 0.0,
            dvdy: width,
        }
    }
}

/// How a footprint lookup filters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MipFilter {
    /// Bilinear in level 0, ignoring the footprint (aliases when minified).
    Bilinear,
    /// Bilinear in the two nearest levels, blended.
    Trilinear,
    /// Elliptically weighted average with a bound on the footprint's eccentricity.
    Ewa {
        /// Largest ratio of major to minor axis (pbrt-v4 uses 8 by default).
        max_anisotropy: f32,
    },
}

impl Default for MipFilter {
    fn default() -> Self {
        MipFilter::Ewa {
            max_anisotropy: 8.0,
        }
    }
}

/// A mip-map pyramid with its wrap mode.
///
/// ```
/// use proctex_tables::{Footprint, MipFilter, MipMap, Table, WrapMode};
/// let t = Table::from_texels(6, 5, 1, |i, j, o| o[0] = ((i + j) % 2) as f32).unwrap();
/// let mip = MipMap::new(t, WrapMode::REPEAT);
/// assert_eq!(mip.level_count(), 3); // 6×5, 3×2, 1×1
/// // A footprint covering the whole table gives about the mean, 0.5.
/// let v = mip.filter(0.5, 0.5, Footprint::isotropic(1.0), MipFilter::Trilinear)[0];
/// assert!((v - 0.5).abs() < 0.1);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct MipMap {
    levels: Vec<Table>,
    wrap: WrapMode,
}

/// Area-weighted box downsampling of one axis (`u_axis`: along rows, else along columns).
fn downsample_axis(src: &Table, u_axis: bool) -> Table {
    let (w, h, ch) = (src.width(), src.height(), src.channels());
    let n = if u_axis { w } else { h };
    let m = (n / 2).max(1);
    let (ow, oh) = if u_axis { (m, h) } else { (w, m) };
    let data = src.data();
    let mut out = vec![0.0f64; ow * oh * ch];
    // Output k covers [k·n, (k+1)·n] in units of 1/m; input i covers [i·m, (i+1)·m].
    for k in 0..m {
        let (lo, hi) = (k * n, (k + 1) * n);
        for i in (lo / m)..hi.div_ceil(m).min(n) {
            let overlap = hi.min((i + 1) * m).saturating_sub(lo.max(i * m));
            if overlap == 0 {
                continue;
            }
            let wgt = overlap as f64 / n as f64;
            if u_axis {
                for y in 0..h {
                    for c in 0..ch {
                        out[(y * ow + k) * ch + c] += wgt * f64::from(data[(y * w + i) * ch + c]);
                    }
                }
            } else {
                for x in 0..w {
                    for c in 0..ch {
                        out[(k * ow + x) * ch + c] += wgt * f64::from(data[(i * w + x) * ch + c]);
                    }
                }
            }
        }
    }
    let out: Vec<f32> = out.into_iter().map(|v| v as f32).collect();
    Table::new(ow, oh, ch, out).unwrap_or_else(|_| src.clone())
}

/// The next level of the pyramid: both axes downsampled by the area-weighted box.
#[must_use]
pub fn downsample(table: &Table) -> Table {
    let t = if table.width() > 1 {
        downsample_axis(table, true)
    } else {
        table.clone()
    };
    if t.height() > 1 {
        downsample_axis(&t, false)
    } else {
        t
    }
}

impl MipMap {
    /// Builds the pyramid of `table`.
    #[must_use]
    pub fn new(table: Table, wrap: WrapMode) -> Self {
        let mut levels = vec![table];
        loop {
            let last = &levels[levels.len() - 1];
            if last.width() == 1 && last.height() == 1 {
                break;
            }
            let next = downsample(last);
            levels.push(next);
        }
        MipMap { levels, wrap }
    }

    /// The levels, finest first.
    #[must_use]
    pub fn levels(&self) -> &[Table] {
        &self.levels
    }
    /// Number of levels.
    #[must_use]
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }
    /// The wrap mode.
    #[must_use]
    pub fn wrap(&self) -> WrapMode {
        self.wrap
    }

    /// Bilinear lookup in level `level` (clamped to the pyramid).
    #[must_use]
    pub fn bilinear(&self, level: usize, u: f32, v: f32) -> [f32; 4] {
        let l = &self.levels[level.min(self.levels.len() - 1)];
        sample_raw(l, Interpolation::Bilinear, self.wrap, u, v).value
    }

    /// Nearest-texel lookup in level `level` (clamped to the pyramid).
    #[must_use]
    pub fn nearest(&self, level: usize, u: f32, v: f32) -> [f32; 4] {
        let l = &self.levels[level.min(self.levels.len() - 1)];
        sample_raw(l, Interpolation::Nearest, self.wrap, u, v).value
    }

    /// The footprint axes in level-0 texels.
    fn texel_axes(&self, fp: Footprint) -> ([f64; 2], [f64; 2]) {
        let (w, h) = (
            self.levels[0].width() as f64,
            self.levels[0].height() as f64,
        );
        let f = |x: f32| if x.is_finite() { f64::from(x) } else { 0.0 };
        (
            [f(fp.dudx) * w, f(fp.dvdx) * h],
            [f(fp.dudy) * w, f(fp.dvdy) * h],
        )
    }

    /// Blends `f(level)` and `f(level + 1)` at the continuous level `lod ≥ 0`.
    fn blend_levels(&self, lod: f64, f: impl Fn(usize) -> [f32; 4]) -> [f32; 4] {
        let last = self.levels.len() - 1;
        let lod = if lod.is_finite() { lod.max(0.0) } else { 0.0 };
        if lod >= last as f64 {
            return f(last);
        }
        let l0 = lod.floor() as usize;
        let t = (lod - l0 as f64) as f32;
        let a = f(l0);
        if t == 0.0 {
            return a;
        }
        let b = f(l0 + 1);
        core::array::from_fn(|c| (1.0 - t) * a[c] + t * b[c])
    }

    /// Trilinear lookup: bilinear in the two levels around `λ = log₂ ρ`, blended.
    #[must_use]
    pub fn trilinear(&self, u: f32, v: f32, fp: Footprint) -> [f32; 4] {
        let (a, b) = self.texel_axes(fp);
        let rho = libm::hypot(a[0], a[1]).max(libm::hypot(b[0], b[1]));
        if rho <= 1.0 {
            return self.bilinear(0, u, v);
        }
        self.blend_levels(libm::log2(rho), |l| self.bilinear(l, u, v))
    }

    /// EWA lookup with the minor axis lengthened to at least `major / max_anisotropy`
    /// (`max_anisotropy` below 1 or not finite is read as 1).
    #[must_use]
    pub fn ewa(&self, u: f32, v: f32, fp: Footprint, max_anisotropy: f32) -> [f32; 4] {
        let (mut major, mut minor) = self.texel_axes(fp);
        let len2 = |p: [f64; 2]| p[0] * p[0] + p[1] * p[1];
        if len2(major) < len2(minor) {
            core::mem::swap(&mut major, &mut minor);
        }
        let major_len = len2(major).sqrt();
        let mut minor_len = len2(minor).sqrt();
        let aniso = if max_anisotropy.is_finite() {
            f64::from(max_anisotropy).max(1.0)
        } else {
            1.0
        };
        if major_len == 0.0 {
            return self.bilinear(0, u, v);
        }
        if minor_len * aniso < major_len {
            if minor_len > 0.0 {
                let scale = major_len / (minor_len * aniso);
                minor = [minor[0] * scale, minor[1] * scale];
            } else {
                // A degenerate footprint: give it a minor axis perpendicular to the major.
                let s = 1.0 / aniso;
                minor = [-major[1] * s, major[0] * s];
            }
            minor_len = major_len / aniso;
        }
        let lod = libm::log2(minor_len);
        let (w0, h0) = (
            self.levels[0].width() as f64,
            self.levels[0].height() as f64,
        );
        // Back to uv units for the per-level evaluation.
        let to_uv = |p: [f64; 2]| [(p[0] / w0) as f32, (p[1] / h0) as f32];
        let (a, b) = (to_uv(major), to_uv(minor));
        self.blend_levels(lod, |l| ewa::ewa(&self.levels[l], self.wrap, u, v, a, b))
    }

    /// A footprint lookup with the chosen filter.
    #[must_use]
    pub fn filter(&self, u: f32, v: f32, fp: Footprint, filter: MipFilter) -> [f32; 4] {
        match filter {
            MipFilter::Bilinear => self.bilinear(0, u, v),
            MipFilter::Trilinear => self.trilinear(u, v, fp),
            MipFilter::Ewa { max_anisotropy } => self.ewa(u, v, fp, max_anisotropy),
        }
    }
}
