//! Elliptically weighted average (EWA) filtering of one table level.
//!
//! A pixel's footprint in texture space is approximated by the ellipse spanned by two axis
//! vectors `a` and `b` (the texture-coordinate derivatives along screen x and y). In texel
//! coordinates of the level (`x = u·W − ½`, `y = v·H − ½`, axes scaled by `W` and `H`) the
//! ellipse is the set `A·x² + B·x·y + C·y² < 1` with
//!
//! ```text
//! A = a_y² + b_y² + 1,  B = −2·(a_x·a_y + b_x·b_y),  C = a_x² + b_x² + 1,
//! then A, B, C divided by F = A·C − B²/4.
//! ```
//!
//! The `+ 1` keeps the ellipse at least one texel wide, so magnification still averages the
//! neighbouring texels and no lookup falls between them. Every texel inside the ellipse's
//! bounding box with `r² = A·x² + B·x·y + C·y² < 1` is weighted by a truncated Gaussian
//! `w(r²) = e^(−α·r²) − e^(−α)` (α = 2), read from a table of [`WEIGHT_TABLE_SIZE`] entries,
//! and the weighted sum is normalised by the sum of the weights.
//!
//! Sources: Greene & Heckbert, "Creating raster Omnimax images from multiple perspective
//! views using the elliptical weighted average filter", IEEE CG&A 1986; Heckbert,
//! "Fundamentals of texture mapping and image warping", 1989; pbrt-v4 (Pharr, Jakob,
//! Humphreys), §10.4.4 "Elliptically Weighted Average" — the coefficients, the Gaussian
//! table and the bounding box follow the book's description. The level selection and the
//! anisotropy limit live in [`crate::mipmap::MipMap::ewa`].

use crate::table::Table;
use crate::wrap::WrapMode;
use std::sync::OnceLock;

/// Number of entries of the Gaussian weight table.
pub const WEIGHT_TABLE_SIZE: usize = 128;
/// Gaussian falloff α of the EWA weight `e^(−α·r²) − e^(−α)`.
pub const ALPHA: f64 = 2.0;

/// The Gaussian weight table: entry `k` holds `e^(−α·r²) − e^(−α)` at `r² = k/(N − 1)`.
#[must_use]
pub fn weight_table() -> &'static [f32; WEIGHT_TABLE_SIZE] {
    static TABLE: OnceLock<[f32; WEIGHT_TABLE_SIZE]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = [0.0f32; WEIGHT_TABLE_SIZE];
        for (k, w) in t.iter_mut().enumerate() {
            let r2 = k as f64 / (WEIGHT_TABLE_SIZE - 1) as f64;
            *w = (libm::exp(-ALPHA * r2) - libm::exp(-ALPHA)) as f32;
        }
        t
    })
}

/// EWA-filtered value of `table` at `(u, v)` for the footprint axes `a`, `b` given in uv
/// units (`[du, dv]`). Unused channels are 0. Non-finite inputs give the texel under
/// `(u, v)` (or zeros for a non-finite point).
#[must_use]
pub fn ewa(table: &Table, wrap: WrapMode, u: f32, v: f32, a: [f32; 2], b: [f32; 2]) -> [f32; 4] {
    let (w, h, ch) = (table.width(), table.height(), table.channels());
    let (wf, hf) = (w as f64, h as f64);
    if !(u.is_finite() && v.is_finite()) {
        return [0.0; 4];
    }
    let s = f64::from(u) * wf - 0.5;
    let t = f64::from(v) * hf - 0.5;
    let fin = |x: f32| if x.is_finite() { f64::from(x) } else { 0.0 };
    let (ax, ay) = (fin(a[0]) * wf, fin(a[1]) * hf);
    let (bx, by) = (fin(b[0]) * wf, fin(b[1]) * hf);
    let mut ca = ay * ay + by * by + 1.0;
    let mut cb = -2.0 * (ax * ay + bx * by);
    let mut cc = ax * ax + bx * bx + 1.0;
    let f = ca * cc - 0.25 * cb * cb;
    ca /= f;
    cb /= f;
    cc /= f;
    let det = 4.0 * ca * cc - cb * cb;
    // Half extents of the bounding box, capped so a footprint larger than the level does
    // not loop over copies of it.
    let cap = 2.0 * wf.max(hf) + 2.0;
    let half_x = (2.0 * (det * cc).sqrt() / det).min(cap);
    let half_y = (2.0 * (det * ca).sqrt() / det).min(cap);
    let (x0, x1) = ((s - half_x).ceil() as i64, (s + half_x).floor() as i64);
    let (y0, y1) = ((t - half_y).ceil() as i64, (t + half_y).floor() as i64);
    let weights = weight_table();
    let mut sum = [0.0f64; 4];
    let mut wsum = 0.0f64;
    for iy in y0..=y1 {
        let dy = iy as f64 - t;
        let j = wrap.v.index(iy, h);
        for ix in x0..=x1 {
            let dx = ix as f64 - s;
            let r2 = ca * dx * dx + cb * dx * dy + cc * dy * dy;
            if r2 < 1.0 {
                let k = ((r2 * WEIGHT_TABLE_SIZE as f64) as usize).min(WEIGHT_TABLE_SIZE - 1);
                let wt = f64::from(weights[k]);
                let i = wrap.u.index(ix, w);
                let texel = table.texel(i, j);
                for c in 0..ch {
                    sum[c] += wt * f64::from(texel[c]);
                }
                wsum += wt;
            }
        }
    }
    if wsum > 0.0 {
        sum.map(|x| (x / wsum) as f32)
    } else {
        // Unreachable for a valid ellipse (the + 1 makes it contain the nearest texel).
        let i = wrap.u.index((s + 0.5).floor() as i64, w);
        let j = wrap.v.index((t + 0.5).floor() as i64, h);
        table.texel4(i, j)
    }
}
