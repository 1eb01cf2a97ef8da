//! Every kernel under every wrap mode against an independent `f64` evaluation written from
//! the definitions, inside the table, in the half-texel band along its edges and beyond it.
//!
//! The reference extends the table along each axis by the wrap rule (repeat: `i mod n`;
//! mirror: half-sample reflection, period `2n`; clamp: `s[clamp(i, 0, n − 1)]`) and sums the
//! kernel weights over that extended signal directly: `f(x) = Σᵢ g[i]·K(x − i)`, separably
//! in 2D, with `K` the tent, the Keys cubic with `a = −½` (Catmull-Rom) or the cubic B-spline
//! `β³`. For the B-spline, `g` are the coefficients of the extended signal: the signal is
//! extended by [`MARGIN`] texels on each side through the wrap rule and the tridiagonal
//! system `(g[k−1] + 4g[k] + g[k+1])/6 = s[k]` of that long line is solved by the Thomas
//! algorithm (rows, then columns). The truncation at the ends of the long line changes the
//! coefficients `d` texels beyond the table by about `(2 − √3)^(MARGIN − d)`, below `10⁻¹⁶`
//! wherever the tests read them (`d ≤ REACH + 3`).
//!
//! Tolerance: texels and coefficients are stored as `f32` (relative error `2⁻²⁴`); with
//! values in `[0, 1)` the B-spline coefficients stay within `[−2, 3]`, so each carries an
//! error below `1.8·10⁻⁷`. The B-spline weights are positive with sum 1 per axis and the
//! Catmull-Rom weights have `Σ|w| ≤ 1.3` per axis, so a value is off by at most about
//! `3·10⁻⁷` plus the final `f32` rounding (`6·10⁻⁸`): the bound used is `1·10⁻⁶`. The
//! derivatives sum kernel slopes (`Σ|w′| ≤ 2`) and are scaled by the axis length `n`, so
//! their bound is `2·10⁻⁶·n·2`.

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

mod common;
use common::lcg_table;

use proctex_tables::{Interpolation, Table, TableSampler, Wrap, WrapMode};

/// Texels of the extension on each side of the table for the reference B-spline solve.
const MARGIN: usize = 64;
/// How far beyond the table the reference evaluates; a clamped axis is evaluated at this
/// distance for points further out (the clamp-extended spline is constant there to far
/// below `f32` resolution: it differs from the edge value by `3·(2 − √3)^32 < 10⁻¹⁷`).
const REACH: i64 = 32;
const VALUE_TOL: f64 = 1e-6;

/// The in-table index of `i` under `wrap`, from the definitions.
fn extend(i: i64, n: usize, wrap: Wrap) -> usize {
    let n = n as i64;
    let k = match wrap {
        Wrap::Repeat => ((i % n) + n) % n,
        Wrap::Mirror => {
            let k = ((i % (2 * n)) + 2 * n) % (2 * n);
            if k < n {
                k
            } else {
                2 * n - 1 - k
            }
        }
        Wrap::Clamp => i.max(0).min(n - 1),
    };
    k as usize
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kernel {
    Nearest,
    Tent,
    CatmullRom,
    BSpline,
}

/// `K(d)` and `K′(d)`, `d = x − i`; the tent's slope is the one from the right at its kinks
/// (the side the lookup's `⌊x⌋` picks).
fn kernel(k: Kernel, d: f64) -> (f64, f64) {
    let a = d.abs();
    let sg = if d < 0.0 { -1.0 } else { 1.0 };
    match k {
        Kernel::Nearest => unreachable!(),
        Kernel::Tent => {
            if (-1.0..0.0).contains(&d) {
                (1.0 + d, 1.0)
            } else if (0.0..1.0).contains(&d) {
                (1.0 - d, -1.0)
            } else {
                (0.0, 0.0)
            }
        }
        Kernel::CatmullRom => {
            let c = -0.5;
            if a < 1.0 {
                (
                    (c + 2.0) * a * a * a - (c + 3.0) * a * a + 1.0,
                    sg * (3.0 * (c + 2.0) * a * a - 2.0 * (c + 3.0) * a),
                )
            } else if a < 2.0 {
                (
                    c * a * a * a - 5.0 * c * a * a + 8.0 * c * a - 4.0 * c,
                    sg * (3.0 * c * a * a - 10.0 * c * a + 8.0 * c),
                )
            } else {
                (0.0, 0.0)
            }
        }
        Kernel::BSpline => {
            if a < 1.0 {
                (
                    (4.0 - 6.0 * a * a + 3.0 * a * a * a) / 6.0,
                    sg * (-12.0 * a + 9.0 * a * a) / 6.0,
                )
            } else if a < 2.0 {
                ((2.0 - a).powi(3) / 6.0, -sg * 0.5 * (2.0 - a).powi(2))
            } else {
                (0.0, 0.0)
            }
        }
    }
}

/// Solves `(c[k−1] + 4c[k] + c[k+1])/6 = s[k]` on the whole line (`c` is 0 beyond it) by the
/// Thomas algorithm.
fn thomas(s: &[f64]) -> Vec<f64> {
    let n = s.len();
    let (a, b) = (1.0 / 6.0, 4.0 / 6.0);
    let mut cp = vec![0.0; n];
    let mut dp = vec![0.0; n];
    cp[0] = a / b;
    dp[0] = s[0] / b;
    for k in 1..n {
        let m = b - a * cp[k - 1];
        cp[k] = a / m;
        dp[k] = (s[k] - a * dp[k - 1]) / m;
    }
    let mut c = vec![0.0; n];
    c[n - 1] = dp[n - 1];
    for k in (0..n - 1).rev() {
        c[k] = dp[k] - cp[k] * c[k + 1];
    }
    c
}

/// The reference for one table, wrap mode and channel.
struct Reference {
    w: usize,
    h: usize,
    wrap: WrapMode,
    /// The extended signal, `(w + 2·MARGIN) × (h + 2·MARGIN)`, index `[b][a]` for texel
    /// `(a − MARGIN, b − MARGIN)`.
    signal: Vec<Vec<f64>>,
    /// Its B-spline coefficients.
    coef: Vec<Vec<f64>>,
}

impl Reference {
    fn new(t: &Table, wrap: WrapMode, c: usize) -> Self {
        let (w, h) = (t.width(), t.height());
        let (lw, lh) = (w + 2 * MARGIN, h + 2 * MARGIN);
        let m = MARGIN as i64;
        let signal: Vec<Vec<f64>> = (0..lh)
            .map(|b| {
                (0..lw)
                    .map(|a| {
                        let i = extend(a as i64 - m, w, wrap.u);
                        let j = extend(b as i64 - m, h, wrap.v);
                        f64::from(t.texel(i, j)[c])
                    })
                    .collect()
            })
            .collect();
        let mut coef: Vec<Vec<f64>> = signal.iter().map(|row| thomas(row)).collect();
        for a in 0..lw {
            let col: Vec<f64> = (0..lh).map(|b| coef[b][a]).collect();
            let cc = thomas(&col);
            for b in 0..lh {
                coef[b][a] = cc[b];
            }
        }
        Reference {
            w,
            h,
            wrap,
            signal,
            coef,
        }
    }

    /// The texel coordinate actually read: on a clamped axis points beyond `REACH` read
    /// `REACH` (the extension is constant there).
    fn reach(x: f64, n: usize, wrap: Wrap) -> f64 {
        if wrap == Wrap::Clamp {
            x.clamp(-REACH as f64, (n as i64 - 1 + REACH) as f64)
        } else {
            x
        }
    }

    /// Value, `∂/∂u` and `∂/∂v` at `(u, v)`.
    fn eval(&self, k: Kernel, u: f32, v: f32) -> (f64, f64, f64) {
        let (wf, hf) = (self.w as f64, self.h as f64);
        let m = MARGIN as i64;
        if k == Kernel::Nearest {
            let i = extend((f64::from(u) * wf).floor() as i64, self.w, self.wrap.u);
            let j = extend((f64::from(v) * hf).floor() as i64, self.h, self.wrap.v);
            return (self.signal[j + MARGIN][i + MARGIN], 0.0, 0.0);
        }
        let x = Self::reach(f64::from(u) * wf - 0.5, self.w, self.wrap.u);
        let y = Self::reach(f64::from(v) * hf - 0.5, self.h, self.wrap.v);
        // Repeat and mirror are periodic: bring the point near the table so it stays inside
        // the extended window (the reference signal is periodic too, so this is exact in
        // the texel indices; the offset is a whole number of periods).
        let period = |n: usize, wrap: Wrap| match wrap {
            Wrap::Repeat => n as i64,
            Wrap::Mirror => 2 * n as i64,
            Wrap::Clamp => 0,
        };
        let shift = |x: f64, n: usize, wrap: Wrap| -> (f64, i64) {
            let p = period(n, wrap);
            if p == 0 {
                return (x, 0);
            }
            let q = (x.floor() as i64).div_euclid(p) * p;
            (x, q)
        };
        let (x, qx) = shift(x, self.w, self.wrap.u);
        let (y, qy) = shift(y, self.h, self.wrap.v);
        let grid = if k == Kernel::BSpline {
            &self.coef
        } else {
            &self.signal
        };
        let (i0, j0) = (x.floor() as i64, y.floor() as i64);
        let (mut val, mut dx, mut dy) = (0.0, 0.0, 0.0);
        for j in j0 - 2..=j0 + 3 {
            let (ky, dky) = kernel(k, y - j as f64);
            for i in i0 - 2..=i0 + 3 {
                let (kx, dkx) = kernel(k, x - i as f64);
                let g = grid[(j - qy + m) as usize][(i - qx + m) as usize];
                val += g * kx * ky;
                dx += g * dkx * ky;
                dy += g * kx * dky;
            }
        }
        let on = |x_read: f64, x: f64| if x_read == x { 1.0 } else { 0.0 };
        let xr = f64::from(u) * wf - 0.5;
        let yr = f64::from(v) * hf - 0.5;
        // Beyond REACH a clamped axis is constant: derivative 0.
        (val, dx * wf * on(x, xr), dy * hf * on(y, yr))
    }
}

/// Where a texel coordinate lies along an axis of `n` texels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Region {
    /// Between the first and the last texel centres.
    Interior,
    /// Within half a texel of the table edge, outside the texel centres.
    Band,
    /// Up to four texels beyond the edge.
    Outside,
    /// Far beyond the edge (clamped axes only).
    Far,
}

fn region(x: f64, n: usize) -> Region {
    let hi = n as f64 - 1.0;
    if (0.0..=hi).contains(&x) {
        Region::Interior
    } else if x >= -0.5 && x <= hi + 0.5 {
        Region::Band
    } else if x >= -4.5 && x <= hi + 4.5 {
        Region::Outside
    } else {
        Region::Far
    }
}

/// Coordinates along one axis covering every region (`far` adds points far beyond).
fn axis_points(n: usize, far: bool) -> Vec<f32> {
    let nf = n as f64;
    let mut xs = Vec::new();
    let frac = |k: usize, g: f64| (k as f64 * g).fract();
    for k in 1..=20 {
        xs.push((nf - 1.0) * frac(k, 0.618_033_988_749_895));
    }
    for k in 1..=8 {
        let d = 0.5 * frac(k, 0.414_213_562_373_095);
        xs.push(-d);
        xs.push(nf - 1.0 + d);
        let e = 0.5 + 4.0 * frac(k, 0.732_050_807_568_877);
        xs.push(-e);
        xs.push(nf - 1.0 + e);
    }
    if far {
        for e in [7.3, 15.8, 17.2, 23.5, 38.9, 61.0, 1.0e4 + 0.37] {
            xs.push(-e);
            xs.push(nf - 1.0 + e);
        }
    }
    xs.into_iter().map(|x| ((x + 0.5) / nf) as f32).collect()
}

fn name(k: Kernel) -> (&'static str, Interpolation) {
    match k {
        Kernel::Nearest => ("nearest", Interpolation::Nearest),
        Kernel::Tent => ("bilinear", Interpolation::Bilinear),
        Kernel::CatmullRom => ("catmull_rom", Interpolation::CatmullRom),
        Kernel::BSpline => ("bspline", Interpolation::BSpline),
    }
}

/// Largest value and derivative errors per region of one kernel, wrap mode and table.
fn errors(t: &Table, k: Kernel, wrap: WrapMode) -> [(f64, f64); 4] {
    let (w, h) = (t.width(), t.height());
    let (label, interp) = name(k);
    let s = TableSampler::new(t.clone(), interp, wrap);
    let us = axis_points(w, wrap.u == Wrap::Clamp);
    let vs = axis_points(h, wrap.v == Wrap::Clamp);
    let mut worst = [(0.0f64, 0.0f64); 4];
    for c in 0..t.channels() {
        let r = Reference::new(t, wrap, c);
        for &u in &us {
            for &v in &vs {
                let x = f64::from(u) * w as f64 - 0.5;
                let y = f64::from(v) * h as f64 - 0.5;
                let reg = region(x, w).max(region(y, h)) as usize;
                let (want, wdu, wdv) = r.eval(k, u, v);
                let got = s.eval_with_derivatives(u, v);
                let ev = (f64::from(got.value[c]) - want).abs();
                let ed = (f64::from(got.du[c]) - wdu)
                    .abs()
                    .max((f64::from(got.dv[c]) - wdv).abs());
                worst[reg].0 = worst[reg].0.max(ev);
                worst[reg].1 = worst[reg].1.max(ed);
                let dtol = 4e-6 * w.max(h) as f64;
                assert!(
                    ev <= VALUE_TOL && ed <= dtol,
                    "{label} {wrap:?} {w}x{h} c{c} at ({u}, {v}) (x {x}, y {y}): value {} vs \
                     {want}, du {} vs {wdu}, dv {} vs {wdv}",
                    got.value[c],
                    got.du[c],
                    got.dv[c]
                );
            }
        }
    }
    worst
}

const WRAPS: [WrapMode; 6] = [
    WrapMode::REPEAT,
    WrapMode::MIRROR,
    WrapMode::CLAMP,
    WrapMode {
        u: Wrap::Clamp,
        v: Wrap::Repeat,
    },
    WrapMode {
        u: Wrap::Mirror,
        v: Wrap::Clamp,
    },
    WrapMode {
        u: Wrap::Repeat,
        v: Wrap::Mirror,
    },
];

fn check_kernel(k: Kernel) {
    let tables = [lcg_table(16, 16, 1, 0x5eed), lcg_table(13, 9, 2, 0xbeef)];
    for t in &tables {
        for wrap in WRAPS {
            let e = errors(t, k, wrap);
            println!(
                "{:<12} {:<28} {}x{}: value interior {:.1e} band {:.1e} outside {:.1e} far \
                 {:.1e} | derivative interior {:.1e} band {:.1e} outside {:.1e} far {:.1e}",
                name(k).0,
                format!("{:?}/{:?}", wrap.u, wrap.v),
                t.width(),
                t.height(),
                e[0].0,
                e[1].0,
                e[2].0,
                e[3].0,
                e[0].1,
                e[1].1,
                e[2].1,
                e[3].1
            );
        }
    }
}

#[test]
fn nearest_matches_the_reference_under_every_wrap() {
    check_kernel(Kernel::Nearest);
}

#[test]
fn bilinear_matches_the_reference_under_every_wrap() {
    check_kernel(Kernel::Tent);
}

#[test]
fn catmull_rom_matches_the_reference_under_every_wrap() {
    check_kernel(Kernel::CatmullRom);
}

#[test]
fn bspline_matches_the_reference_under_every_wrap() {
    check_kernel(Kernel::BSpline);
}

#[test]
fn nearest_is_exactly_the_extended_texel() {
    let t = lcg_table(16, 16, 1, 7);
    for wrap in WRAPS {
        let s = TableSampler::new(t.clone(), Interpolation::Nearest, wrap);
        let r = Reference::new(&t, wrap, 0);
        for &u in &axis_points(16, wrap.u == Wrap::Clamp) {
            for &v in &axis_points(16, wrap.v == Wrap::Clamp) {
                let d = s.eval_with_derivatives(u, v);
                assert_eq!(f64::from(d.value[0]), r.eval(Kernel::Nearest, u, v).0);
                assert_eq!((d.du[0], d.dv[0]), (0.0, 0.0));
            }
        }
    }
}
