//! Cubic B-spline prefilter: turns texel values into B-spline coefficients so that the
//! cubic B-spline *interpolates* the texels while staying C2.
//!
//! The cubic B-spline `β³` sampled at the integers is `(1/6, 4/6, 1/6)`, so a spline
//! `f(x) = Σ c[k] β³(x − k)` passes through the samples `s` when
//! `(c[k−1] + 4c[k] + c[k+1]) / 6 = s[k]`. The inverse of that filter factors into a
//! causal and an anti-causal first-order recursion with the pole `z = √3 − 2`
//! (Unser, "Splines: a perfect fit for signal and image processing", IEEE Signal
//! Processing Magazine 16(6), 1999; Thévenaz, Blu, Unser, "Interpolation revisited",
//! IEEE Trans. Medical Imaging 19(7), 2000):
//!
//! ```text
//! c⁺[k] = s[k] + z·c⁺[k−1]          (k = 1 … N−1)
//! c⁻[k] = z·(c⁻[k+1] − c⁺[k])       (k = N−2 … 0)
//! c[k]  = 6·c⁻[k]                   (gain (1 − z)(1 − 1/z) = 6)
//! ```
//!
//! Boundaries follow the wrap mode that will read the coefficients. In every mode the
//! coefficients are those of the signal extended beyond the table by that mode, so the
//! spline `f(x) = Σ_k c[k] β³(x − k)` summed over all integers `k` passes through the
//! extended signal at every integer, inside the table and beyond it:
//! - **periodic** (for [`Wrap::Repeat`]): the exact initial values of a signal of period N,
//!   `c⁺[0] = Σₙ zⁿ s[−n mod N] / (1 − z^N)` and
//!   `c⁻[N−1] = −z/(1 − z^N) · Σₙ zⁿ c⁺[(N−1+n) mod N]`, sums over `n = 0 … N−1`
//!   (truncated where `|z|ⁿ < 10⁻¹⁶`);
//! - **mirror** (for [`Wrap::Mirror`]): the half-sample-symmetric extension
//!   `s[−1−k] = s[k]`, `s[N+k] = s[N−1−k]` (the edge texel repeated, as [`Wrap::Mirror`]
//!   reads it). That extension has period 2N, so the periodic solver is run on
//!   `s[0…N−1], s[N−1…0]` and the first N coefficients are kept; the coefficients of the
//!   extension are the same reflection of them (`c[−1−k] = c[k]`), which is what a
//!   mirrored read of the N coefficients gives;
//! - **clamp** (for [`Wrap::Clamp`]): the edge-extended signal `s[clamp(k, 0, N−1)]` (the
//!   clamp-to-edge convention of GPUs, OpenImageIO and `scipy.ndimage`'s `mode="nearest"`).
//!   Its extension is constant, so the recursions have closed-form initial values:
//!   `c⁺[0] = s[0]/(1 − z)`; to the right `c⁺[N−1+m] = p + (c⁺[N−1] − p)·zᵐ` with
//!   `p = s[N−1]/(1 − z)`, hence `c⁻[N−1] = −z·(p/(1 − z) + (c⁺[N−1] − p)/(1 − z²))`.
//!   Beyond the table the coefficients of a constant signal relax geometrically to the
//!   edge value: `c[N−1+m] = s[N−1] + (c[N−1] − s[N−1])·zᵐ` and
//!   `c[−m] = s[0] + (c[0] − s[0])·zᵐ` for `m ≥ 0` (the decaying solution of
//!   `c[k−1] + 4c[k] + c[k+1] = 0`). They never reach the edge value, so a clamped read of
//!   the N coefficients would not interpolate near the edges; instead [`prefilter`] keeps
//!   [`CLAMP_BORDER`] `= P` of them on each side of a clamped axis and the lookup clamps its
//!   taps into that bordered range. A tap beyond the border reads `c[N−1+P]` instead of
//!   `c[N−1+m]`, `m > P`, an error of at most `|c[N−1] − s[N−1]|·(1 + |z|)·|z|^P`; with
//!   values of range `R`, `|c − s[N−1]| ≤ 3R` (the prefilter's gain `Σ|h| = 3`), and the
//!   B-spline weights are positive with sum 1, so the spline is off by less than
//!   `3R·(1 + |z|)·|z|^P` per axis: for `P = 16`, `3·10⁻⁹·R`, below `f32` resolution
//!   (`6·10⁻⁸·R`), and only more than `P − 2` texels beyond the last texel centre. This
//!   is the padding `scipy.ndimage` applies before its spline filter for
//!   `mode="nearest"` (`_prepad_for_spline_filter`, 12 edge samples, after which the
//!   padded array is filtered); here the recursion runs on the table line with the exact
//!   initial values above and the border comes from the closed form.
//!
//! All arithmetic is in `f64`. The clamp boundary and its border use only additions,
//! multiplications and divisions (the powers `zᵐ` are running products).

use crate::table::Table;
use crate::wrap::{Wrap, WrapMode};

/// The pole of the cubic B-spline prefilter, `z = √3 − 2`.
pub const POLE: f64 = -0.267_949_192_431_122_7;

/// Coefficients [`prefilter`] keeps beyond each end of a [`Wrap::Clamp`] axis, `P = 16`:
/// further out the coefficients of the edge-extended signal differ from the last one kept
/// by at most `(1 + |z|)·|z|^16 ≈ 9·10⁻¹⁰` times `|c[N−1] − s[N−1]|` (module docs).
pub const CLAMP_BORDER: usize = 16;

/// The border of coefficients [`prefilter`] adds on each side of an axis read with `wrap`:
/// [`CLAMP_BORDER`] for [`Wrap::Clamp`], none for the periodic modes.
#[must_use]
pub const fn border(wrap: Wrap) -> usize {
    match wrap {
        Wrap::Clamp => CLAMP_BORDER,
        Wrap::Repeat | Wrap::Mirror => 0,
    }
}

/// The borders of [`prefilter`]'s output, `[along u, along v]`.
#[must_use]
pub const fn borders(wrap: WrapMode) -> [usize; 2] {
    [border(wrap.u), border(wrap.v)]
}

/// Prefilters one periodic signal in place (period `s.len()`).
fn prefilter_periodic(s: &mut [f64]) {
    let n = s.len();
    if n < 2 {
        // A constant signal: (c + 4c + c)/6 = s gives c = s.
        return;
    }
    let z = POLE;
    let zn = z.powi(n.min(1 << 20) as i32);
    let horizon = n.min(40);
    // Causal initial value.
    let mut acc = 0.0;
    let mut zk = 1.0;
    for k in 0..horizon {
        acc += zk * s[(n - k) % n];
        zk *= z;
    }
    s[0] = acc / (1.0 - zn);
    for k in 1..n {
        s[k] += z * s[k - 1];
    }
    // Anti-causal initial value.
    let mut acc = 0.0;
    let mut zk = 1.0;
    for k in 0..horizon {
        acc += zk * s[(n - 1 + k) % n];
        zk *= z;
    }
    s[n - 1] = -z / (1.0 - zn) * acc;
    for k in (0..n - 1).rev() {
        s[k] = z * (s[k + 1] - s[k]);
    }
    for v in s.iter_mut() {
        *v *= 6.0;
    }
}

/// Prefilters the edge-extended signal `s[clamp(k, 0, N−1)]` in place: the coefficients at
/// `k = 0 … N−1`, with the closed-form initial values of the module docs.
fn prefilter_clamped(s: &mut [f64]) {
    let n = s.len();
    if n < 2 {
        return;
    }
    let z = POLE;
    let last = s[n - 1];
    // Causal: the extension to the left is s[0] forever.
    s[0] /= 1.0 - z;
    for k in 1..n {
        s[k] += z * s[k - 1];
    }
    // Anti-causal: c⁺ continues to the right towards its fixed point p.
    let p = last / (1.0 - z);
    s[n - 1] = -z * (p / (1.0 - z) + (s[n - 1] - p) / (1.0 - z * z));
    for k in (0..n - 1).rev() {
        s[k] = z * (s[k + 1] - s[k]);
    }
    for v in s.iter_mut() {
        *v *= 6.0;
    }
}

/// Prefilters the samples `line[b .. len − b]` of an axis read with `wrap` into the
/// coefficients of the whole line, `b` of them beyond each end (`b > 0` only for
/// [`Wrap::Clamp`]: `c[−m] = s[0] + (c[0] − s[0])·zᵐ`, and the same at the other end).
fn prefilter_bordered(line: &mut [f64], wrap: Wrap, b: usize) {
    let n = line.len() - 2 * b;
    if b == 0 || n == 0 {
        prefilter_line(line, wrap);
        return;
    }
    let (first, last) = (line[b], line[b + n - 1]);
    prefilter_line(&mut line[b..b + n], wrap);
    let (d0, d1) = (line[b] - first, line[b + n - 1] - last);
    let mut zm = 1.0;
    for m in 1..=b {
        zm *= POLE;
        line[b - m] = first + d0 * zm;
        line[b + n - 1 + m] = last + d1 * zm;
    }
}

/// Prefilters one line of samples into B-spline coefficients, with the boundary for `wrap`:
/// the coefficients at the line's own indices of the signal extended by `wrap`. Under
/// [`Wrap::Clamp`] they continue beyond the line (see the module docs), which
/// [`prefilter`] stores as a border.
///
/// ```
/// use proctex_tables::bspline::prefilter_line;
/// use proctex_tables::wrap::Wrap;
/// let mut c = vec![0.0, 1.0, 0.0, 0.0];
/// prefilter_line(&mut c, Wrap::Repeat);
/// // The coefficients reproduce the samples through the (1, 4, 1)/6 filter.
/// let s1 = (c[0] + 4.0 * c[1] + c[2]) / 6.0;
/// assert!((s1 - 1.0).abs() < 1e-12);
/// ```
pub fn prefilter_line(s: &mut [f64], wrap: Wrap) {
    match wrap {
        Wrap::Repeat => prefilter_periodic(s),
        Wrap::Clamp => prefilter_clamped(s),
        Wrap::Mirror => {
            let n = s.len();
            let mut ext: Vec<f64> = Vec::with_capacity(2 * n);
            ext.extend_from_slice(s);
            ext.extend(s.iter().rev());
            prefilter_periodic(&mut ext);
            s.copy_from_slice(&ext[..n]);
        }
    }
}

/// Prefilters a whole table separably (rows with `wrap.u`, then columns with `wrap.v`),
/// each channel on its own; arithmetic in `f64`.
///
/// On a [`Wrap::Clamp`] axis the result carries a border of [`CLAMP_BORDER`] coefficients
/// beyond each end (see [`borders`]): a `W × H` table read with `wrap` gives
/// `(W + 2·bᵤ) × (H + 2·bᵥ)` coefficients, the coefficient of texel `(i, j)` at
/// `(i + bᵤ, j + bᵥ)`. Read them with [`crate::sample::sample_bordered`] and those borders
/// (as [`crate::sample::TableSampler`] does); repeat and mirror axes have no border.
///
/// ```
/// use proctex_tables::{bspline::prefilter, table::Table, wrap::WrapMode};
/// let t = Table::new(2, 1, 1, vec![0.0, 1.0]).unwrap();
/// let c = prefilter(&t, WrapMode::MIRROR);
/// // Mirror boundary: (c0 + 4c0 + c1)/6 = 0 and (c0 + 4c1 + c1)/6 = 1.
/// let (c0, c1) = (c.data()[0] as f64, c.data()[1] as f64);
/// assert!((5.0 * c0 + c1).abs() < 1e-5 && ((c0 + 5.0 * c1) / 6.0 - 1.0).abs() < 1e-5);
/// ```
///
/// ```
/// use proctex_tables::bspline::{borders, prefilter, CLAMP_BORDER};
/// use proctex_tables::sample::sample_bordered;
/// use proctex_tables::{Interpolation, Table, Wrap, WrapMode};
/// let t = Table::new(3, 2, 1, vec![0.0, 1.0, 0.5, 0.2, 0.9, 0.4]).unwrap();
/// let wrap = WrapMode { u: Wrap::Clamp, v: Wrap::Repeat };
/// let c = prefilter(&t, wrap);
/// assert_eq!((c.width(), c.height()), (3 + 2 * CLAMP_BORDER, 2));
/// // The spline passes through the edge value a whole texel beyond the table.
/// let s = sample_bordered(&c, borders(wrap), Interpolation::BSpline, wrap, -0.5 / 3.0, 0.25);
/// assert!((s.value[0] - t.texel(0, 0)[0]).abs() < 1e-6);
/// ```
#[must_use]
pub fn prefilter(table: &Table, wrap: WrapMode) -> Table {
    let (w, h, ch) = (table.width(), table.height(), table.channels());
    let [bu, bv] = borders(wrap);
    let (pw, ph) = (w + 2 * bu, h + 2 * bv);
    let src = table.data();
    let mut data = vec![0.0f64; pw * ph * ch];
    let mut line = vec![0.0f64; pw.max(ph)];
    for c in 0..ch {
        // The table's rows (memory rows bv … bv + h − 1 of the output).
        for y in 0..h {
            let row = &mut line[..pw];
            for x in 0..w {
                row[bu + x] = f64::from(src[(y * w + x) * ch + c]);
            }
            prefilter_bordered(row, wrap.u, bu);
            for (x, r) in row.iter().enumerate() {
                data[((y + bv) * pw + x) * ch + c] = *r;
            }
        }
        // Every column, the border columns included (the rows beyond a clamped v axis are
        // copies of the edge rows, so their row coefficients are those of the edge rows).
        for x in 0..pw {
            let col = &mut line[..ph];
            // Memory rows are top first; the v axis runs bottom-up, but the (symmetric)
            // filter and the symmetric border do not care about direction.
            for y in 0..h {
                col[bv + y] = data[((y + bv) * pw + x) * ch + c];
            }
            prefilter_bordered(col, wrap.v, bv);
            for (y, r) in col.iter().enumerate() {
                data[(y * pw + x) * ch + c] = *r;
            }
        }
    }
    let out: Vec<f32> = data.into_iter().map(|v| v as f32).collect();
    // The shape is valid (that of the input, widened), so this cannot fail; fall back to
    // the input if it did.
    Table::new(pw, ph, ch, out).unwrap_or_else(|_| table.clone())
}
