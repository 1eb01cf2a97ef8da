//! Interpolation: texel-centre reproduction, continuity at the knots, agreement with an
//! independent evaluation of each formula, derivatives, wrap modes and the B-spline
//! prefilter.

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

mod common;
use common::random_table;

use proctex_tables::bspline::{borders, prefilter, prefilter_line, CLAMP_BORDER};
use proctex_tables::sample::sample_raw;
use proctex_tables::{Interpolation, Table, TableSampler, Wrap, WrapMode};

const ALL_WRAPS: [WrapMode; 4] = [
    WrapMode::REPEAT,
    WrapMode::CLAMP,
    WrapMode::MIRROR,
    WrapMode {
        u: Wrap::Repeat,
        v: Wrap::Mirror,
    },
];

#[test]
fn every_interpolating_mode_reproduces_texel_centres() {
    for &(w, h) in &[(7usize, 5usize), (4, 9), (1, 3), (6, 1)] {
        let t = random_table(w, h, 3, (w * 31 + h) as u64);
        for wrap in ALL_WRAPS {
            for interp in [
                Interpolation::Nearest,
                Interpolation::Bilinear,
                Interpolation::CatmullRom,
                Interpolation::BSpline,
            ] {
                let s = TableSampler::new(t.clone(), interp, wrap);
                for j in 0..h {
                    for i in 0..w {
                        let [u, v] = Table::texel_center(i, j, w, h);
                        let got = s.eval(u, v);
                        for c in 0..3 {
                            let want = t.texel(i, j)[c];
                            assert!(
                                (got[c] - want).abs() < 2e-5,
                                "{interp:?} {wrap:?} {w}x{h} texel ({i},{j}) c{c}: {} vs {want}",
                                got[c]
                            );
                        }
                        assert_eq!(got[3], 0.0, "unused channel must be 0");
                    }
                }
            }
        }
    }
}

#[test]
fn bspline_without_prefilter_does_not_interpolate() {
    let t = random_table(8, 6, 1, 3);
    let s = TableSampler::without_prefilter(t.clone(), Interpolation::BSpline, WrapMode::REPEAT);
    let mut max_err = 0.0f32;
    for j in 0..6 {
        for i in 0..8 {
            let [u, v] = Table::texel_center(i, j, 8, 6);
            max_err = max_err.max((s.eval(u, v)[0] - t.texel(i, j)[0]).abs());
        }
    }
    // Random values in [0, 1): smoothing by (1, 4, 1)/6 ⊗ (1, 4, 1)/6 moves them visibly.
    assert!(
        max_err > 0.1,
        "unfiltered B-spline reproduced the table (max error {max_err})"
    );
}

/// Dense Gaussian elimination of the interpolation system `(c[k−1] + 4c[k] + c[k+1])/6 = s`
/// with the neighbour indices given by `wrap` (the independent check of the prefilter).
fn solve_spline_system(s: &[f64], wrap: Wrap) -> Vec<f64> {
    let n = s.len();
    let mut a = vec![vec![0.0f64; n + 1]; n];
    for k in 0..n {
        for (off, wgt) in [(-1i64, 1.0), (0, 4.0), (1, 1.0)] {
            let col = wrap.index(k as i64 + off, n);
            a[k][col] += wgt / 6.0;
        }
        a[k][n] = s[k];
    }
    for p in 0..n {
        let piv = (p..n)
            .max_by(|&x, &y| a[x][p].abs().total_cmp(&a[y][p].abs()))
            .unwrap();
        a.swap(p, piv);
        for r in 0..n {
            if r != p {
                let f = a[r][p] / a[p][p];
                for c in p..=n {
                    a[r][c] -= f * a[p][c];
                }
            }
        }
    }
    (0..n).map(|k| a[k][n] / a[k][k]).collect()
}

/// The coefficients of the edge-extended signal `s[clamp(k)]` at `k = −pad … n − 1 + pad`:
/// a dense solve of the line padded by `pad + 40` edge samples on each side (the padding's
/// own boundary moves the kept coefficients by less than `(2 − √3)^40 < 10⁻²²`).
fn solve_clamped(s: &[f64], pad: usize) -> Vec<f64> {
    let (n, extra) = (s.len(), pad + 40);
    let long: Vec<f64> = (0..n + 2 * extra)
        .map(|k| s[(k as i64 - extra as i64).clamp(0, n as i64 - 1) as usize])
        .collect();
    let c = solve_spline_system(&long, Wrap::Mirror);
    c[40..40 + n + 2 * pad].to_vec()
}

#[test]
fn prefilter_matches_dense_solve() {
    for n in [1usize, 2, 3, 5, 8, 13, 50] {
        let t = random_table(n, 1, 1, n as u64);
        let s: Vec<f64> = t.data().iter().map(|&v| f64::from(v)).collect();
        for wrap in [Wrap::Repeat, Wrap::Mirror, Wrap::Clamp] {
            let mut c = s.clone();
            prefilter_line(&mut c, wrap);
            let want = match wrap {
                Wrap::Clamp => solve_clamped(&s, 0),
                _ => solve_spline_system(&s, wrap),
            };
            for k in 0..n {
                assert!(
                    (c[k] - want[k]).abs() < 1e-10,
                    "n={n} {wrap:?} k={k}: {} vs {}",
                    c[k],
                    want[k]
                );
            }
        }
        // A clamped table axis keeps CLAMP_BORDER coefficients of the extension each side.
        let wrap = WrapMode {
            u: Wrap::Clamp,
            v: Wrap::Repeat,
        };
        assert_eq!(borders(wrap), [CLAMP_BORDER, 0]);
        let c = prefilter(&t, wrap);
        assert_eq!((c.width(), c.height()), (n + 2 * CLAMP_BORDER, 1));
        let want = solve_clamped(&s, CLAMP_BORDER);
        for (k, &w) in want.iter().enumerate() {
            let got = f64::from(c.texel(k, 0)[0]);
            assert!((got - w).abs() < 4e-7, "n={n} bordered k={k}: {got} vs {w}");
        }
    }
}

#[test]
fn clamped_border_in_both_axes_is_the_tensor_product() {
    // The corner coefficients of a table clamped on both axes are those of the 2D
    // edge-extended signal: prefiltering the table padded by hand and reading it without a
    // border gives the same coefficients.
    let (w, h, b) = (5usize, 4usize, CLAMP_BORDER);
    let t = random_table(w, h, 2, 17);
    let c = prefilter(&t, WrapMode::CLAMP);
    assert_eq!((c.width(), c.height()), (w + 2 * b, h + 2 * b));
    let extra = b + 40;
    let padded = Table::from_texels(w + 2 * extra, h + 2 * extra, 2, |i, j, o| {
        let i = (i as i64 - extra as i64).clamp(0, w as i64 - 1) as usize;
        let j = (j as i64 - extra as i64).clamp(0, h as i64 - 1) as usize;
        o.copy_from_slice(t.texel(i, j));
    })
    .unwrap();
    let cp = prefilter(&padded, WrapMode::MIRROR);
    for j in 0..h + 2 * b {
        for i in 0..w + 2 * b {
            for ch in 0..2 {
                let (got, want) = (c.texel(i, j)[ch], cp.texel(i + 40, j + 40)[ch]);
                assert!(
                    (got - want).abs() < 1e-6,
                    "({i},{j}) c{ch}: {got} vs {want}"
                );
            }
        }
    }
}

fn cubic_bspline(x: f64) -> f64 {
    let a = x.abs();
    if a < 1.0 {
        (4.0 - 6.0 * a * a + 3.0 * a * a * a) / 6.0
    } else if a < 2.0 {
        (2.0 - a).powi(3) / 6.0
    } else {
        0.0
    }
}

/// Catmull-Rom through p0..p3 at t ∈ [0, 1] in its Hermite form (a different algebra from
/// the library's weights).
fn catmull_rom(p: [f64; 4], t: f64) -> f64 {
    let m1 = 0.5 * (p[2] - p[0]);
    let m2 = 0.5 * (p[3] - p[1]);
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * p[1]
        + (t3 - 2.0 * t2 + t) * m1
        + (-2.0 * t3 + 3.0 * t2) * p[2]
        + (t3 - t2) * m2
}

#[test]
fn kernels_match_independent_formulas() {
    let (w, h) = (5usize, 4usize);
    let t = random_table(w, h, 1, 11);
    let at = |i: i64, j: i64| {
        f64::from(
            t.texel(
                i.rem_euclid(w as i64) as usize,
                j.rem_euclid(h as i64) as usize,
            )[0],
        )
    };
    let coef = prefilter(&t, WrapMode::REPEAT);
    let cat = |i: i64, j: i64| {
        f64::from(
            coef.texel(
                i.rem_euclid(w as i64) as usize,
                j.rem_euclid(h as i64) as usize,
            )[0],
        )
    };
    for k in 0..40 {
        let u = -0.3 + 1.6 * (k as f32 * 0.618_034).fract();
        let v = -0.2 + 1.4 * (k as f32 * 0.414_214).fract();
        let x = f64::from(u) * w as f64 - 0.5;
        let y = f64::from(v) * h as f64 - 0.5;
        let (i0, j0) = (x.floor() as i64, y.floor() as i64);
        let (tx, ty) = (x - x.floor(), y - y.floor());
        // Bilinear.
        let bl = (1.0 - ty) * ((1.0 - tx) * at(i0, j0) + tx * at(i0 + 1, j0))
            + ty * ((1.0 - tx) * at(i0, j0 + 1) + tx * at(i0 + 1, j0 + 1));
        // Catmull-Rom: rows first, then the column.
        let rows: Vec<f64> = (-1..=2)
            .map(|dj| catmull_rom([-1, 0, 1, 2].map(|di| at(i0 + di, j0 + dj)), tx))
            .collect();
        let cr = catmull_rom([rows[0], rows[1], rows[2], rows[3]], ty);
        // B-spline as the sum over all coefficients of β³(x − k)·β³(y − l).
        let mut bs = 0.0;
        for l in j0 - 3..=j0 + 3 {
            for kk in i0 - 3..=i0 + 3 {
                bs += cat(kk, l) * cubic_bspline(x - kk as f64) * cubic_bspline(y - l as f64);
            }
        }
        // Nearest: the texel containing the point.
        let nn = at(
            (f64::from(u) * w as f64).floor() as i64,
            (f64::from(v) * h as f64).floor() as i64,
        );
        for (interp, want) in [
            (Interpolation::Bilinear, bl),
            (Interpolation::CatmullRom, cr),
            (Interpolation::BSpline, bs),
            (Interpolation::Nearest, nn),
        ] {
            let got = TableSampler::new(t.clone(), interp, WrapMode::REPEAT).eval(u, v)[0];
            assert!(
                (f64::from(got) - want).abs() < 1e-5,
                "{interp:?} at ({u},{v}): {got} vs {want}"
            );
        }
    }
}

/// Values and analytic derivatives of one mode along the line `v = v0`, in texel units x.
fn along_u(s: &TableSampler, w: usize, x: f64, v0: f32) -> (f64, f64) {
    let u = ((x + 0.5) / w as f64) as f32;
    let d = s.eval_with_derivatives(u, v0);
    (f64::from(d.value[0]), f64::from(d.du[0]) / w as f64)
}

/// Largest jumps over the interior knots (texel centres for the cubic and linear modes,
/// texel edges for nearest) of the value, the first and the second derivative.
fn knot_jumps(interp: Interpolation, knots_at_edges: bool) -> (f64, f64, f64) {
    let (w, h) = (9usize, 6usize);
    let t = random_table(w, h, 1, 5);
    let s = TableSampler::new(t, interp, WrapMode::REPEAT);
    let v0 = 0.37f32;
    let hh = 1e-3;
    let (mut j0, mut j1, mut j2) = (0.0f64, 0.0f64, 0.0f64);
    for k in 1..w - 1 {
        let b = k as f64 - if knots_at_edges { 0.5 } else { 0.0 };
        let (fl, _) = along_u(&s, w, b - hh * 0.01, v0);
        let (fr, _) = along_u(&s, w, b + hh * 0.01, v0);
        let (_, dl) = along_u(&s, w, b - hh * 0.01, v0);
        let (_, dr) = along_u(&s, w, b + hh * 0.01, v0);
        let (_, dl2) = along_u(&s, w, b - 2.0 * hh, v0);
        let (_, dl1) = along_u(&s, w, b - hh, v0);
        let (_, dr1) = along_u(&s, w, b + hh, v0);
        let (_, dr2) = along_u(&s, w, b + 2.0 * hh, v0);
        j0 = j0.max((fr - fl).abs());
        j1 = j1.max((dr - dl).abs());
        j2 = j2.max(((dr2 - dr1) / hh - (dl1 - dl2) / hh).abs());
    }
    (j0, j1, j2)
}

#[test]
fn continuity_matches_the_claims() {
    // Nearest: jumps at texel edges (C−1).
    let (j0, _, _) = knot_jumps(Interpolation::Nearest, true);
    assert!(
        j0 > 0.1,
        "nearest should jump at texel edges, max jump {j0}"
    );
    // Bilinear: C0, but the slope jumps at texel centres.
    let (j0, j1, _) = knot_jumps(Interpolation::Bilinear, false);
    assert!(j0 < 1e-4, "bilinear value jump {j0}");
    assert!(j1 > 0.05, "bilinear slope should jump, max {j1}");
    // Catmull-Rom: C1, the second derivative jumps.
    let (j0, j1, j2) = knot_jumps(Interpolation::CatmullRom, false);
    assert!(j0 < 1e-4 && j1 < 1e-3, "Catmull-Rom jumps {j0} {j1}");
    assert!(
        j2 > 0.1,
        "Catmull-Rom second derivative should jump, max {j2}"
    );
    // B-spline: C2.
    let (j0, j1, j2) = knot_jumps(Interpolation::BSpline, false);
    assert!(j0 < 1e-4 && j1 < 1e-3, "B-spline jumps {j0} {j1}");
    assert!(j2 < 0.05, "B-spline second derivative jump {j2}");
}

#[test]
fn analytic_derivatives_match_finite_differences() {
    let (w, h) = (6usize, 5usize);
    let t = random_table(w, h, 2, 9);
    for interp in [
        Interpolation::Bilinear,
        Interpolation::CatmullRom,
        Interpolation::BSpline,
    ] {
        let s = TableSampler::new(t.clone(), interp, WrapMode::MIRROR);
        for k in 0..25 {
            // Points away from the knots (bilinear's derivative jumps there).
            let u = (((k % 5) as f64 + 0.5 + 0.27) / w as f64) as f32;
            let v = (((k / 5) as f64 + 0.5 + 0.61) / h as f64) as f32;
            let e = 1e-4f32;
            let d = s.eval_with_derivatives(u, v);
            for c in 0..2 {
                let fu = (s.eval(u + e, v)[c] - s.eval(u - e, v)[c]) / (2.0 * e);
                let fv = (s.eval(u, v + e)[c] - s.eval(u, v - e)[c]) / (2.0 * e);
                assert!(
                    (fu - d.du[c]).abs() < 2e-2 * (1.0 + fu.abs()),
                    "{interp:?} du {fu} vs {}",
                    d.du[c]
                );
                assert!(
                    (fv - d.dv[c]).abs() < 2e-2 * (1.0 + fv.abs()),
                    "{interp:?} dv {fv} vs {}",
                    d.dv[c]
                );
            }
        }
    }
    // Nearest is piecewise constant.
    let s = TableSampler::new(t, Interpolation::Nearest, WrapMode::REPEAT);
    let d = s.eval_with_derivatives(0.3, 0.3);
    assert_eq!((d.du, d.dv), ([0.0; 4], [0.0; 4]));
}

#[test]
fn wrap_index_rules() {
    let n = 4;
    let rep: Vec<usize> = (-5..9).map(|i| Wrap::Repeat.index(i, n)).collect();
    assert_eq!(rep, [3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0]);
    let cl: Vec<usize> = (-3..7).map(|i| Wrap::Clamp.index(i, n)).collect();
    assert_eq!(cl, [0, 0, 0, 0, 1, 2, 3, 3, 3, 3]);
    let mi: Vec<usize> = (-5..13).map(|i| Wrap::Mirror.index(i, n)).collect();
    assert_eq!(mi, [3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3]);
    assert_eq!(Wrap::Mirror.index(0, 1), 0);
    assert_eq!(
        Wrap::Repeat.index(i64::MIN + 1, 3),
        (i64::MIN + 1).rem_euclid(3) as usize
    );
}

#[test]
fn wrap_modes_at_and_beyond_the_edges() {
    let (w, h) = (5usize, 3usize);
    let t = random_table(w, h, 1, 21);
    for interp in [
        Interpolation::Bilinear,
        Interpolation::CatmullRom,
        Interpolation::BSpline,
    ] {
        let rep = TableSampler::new(t.clone(), interp, WrapMode::REPEAT);
        let cla = TableSampler::new(t.clone(), interp, WrapMode::CLAMP);
        let mir = TableSampler::new(t.clone(), interp, WrapMode::MIRROR);
        for k in 0..20 {
            let u = 0.05 * k as f32;
            let v = 0.31 + 0.02 * k as f32;
            let a = rep.eval(u, v)[0];
            // Repeat: period 1 in u and v.
            assert!((rep.eval(u + 1.0, v)[0] - a).abs() < 1e-5);
            assert!((rep.eval(u - 3.0, v + 2.0)[0] - a).abs() < 1e-4);
            // Mirror: symmetric about the edges u = 0 and u = 1.
            let m = mir.eval(u, v)[0];
            assert!(
                (mir.eval(-u, v)[0] - m).abs() < 1e-5,
                "{interp:?} mirror at 0"
            );
            assert!(
                (mir.eval(2.0 - u, v)[0] - m).abs() < 1e-4,
                "{interp:?} mirror at 1"
            );
        }
        // Clamp: the taps read the edge-extended table. Whole texels beyond the table the
        // interpolating kernels give the edge texel; where every tap reads the edge texel
        // (bilinear beyond the edge centres, Catmull-Rom one texel further out, the B-spline
        // beyond its coefficient border) they are constant.
        let reach = match interp {
            Interpolation::Bilinear => 0.0,
            Interpolation::CatmullRom => 1.0,
            _ => 1.0 + CLAMP_BORDER as f32,
        };
        for v in [0.1f32, 0.5, 0.83] {
            let j = nearest_row(v, h);
            let (edge_l, edge_r) = (t.texel(0, j)[0], t.texel(w - 1, j)[0]);
            let at_v = |x: f32| cla.eval((x + 0.5) / w as f32, v)[0];
            let (cl, cr) = (at_v(0.0), at_v(w as f32 - 1.0));
            for k in 1..6 {
                let x = k as f32;
                // The v = const line is not on a texel centre: compare with the lookup at
                // the edge centres of the same line, which the extension repeats.
                assert!((at_v(-x) - cl).abs() < 1e-5, "{interp:?} clamp left {k}");
                assert!(
                    (at_v(w as f32 - 1.0 + x) - cr).abs() < 1e-5,
                    "{interp:?} clamp right {k}"
                );
            }
            for x in [0.01f32, 0.3, 2.5, 40.0] {
                let l = at_v(-reach - x);
                let r = at_v(w as f32 - 1.0 + reach + x);
                assert_eq!(l, at_v(-reach - 100.0), "{interp:?} constant left");
                assert_eq!(r, at_v(w as f32 - 1.0 + reach + 100.0), "{interp:?} right");
            }
            // On a texel row the extension gives the edge texel itself.
            let v_row = (j as f32 + 0.5) / h as f32;
            for x in [1.0f32, 2.0, 7.0] {
                let l = cla.eval((0.5 - x) / w as f32, v_row)[0];
                let r = cla.eval((w as f32 - 0.5 + x) / w as f32, v_row)[0];
                assert!((l - edge_l).abs() < 1e-5, "{interp:?} edge left {x}");
                assert!((r - edge_r).abs() < 1e-5, "{interp:?} edge right {x}");
            }
        }
        // Between the edge centre and the table edge the cubics still bend towards the inner
        // texels: each tap is clamped, so the inner neighbours keep their weights.
        if interp != Interpolation::Bilinear {
            let v = 0.5f32;
            let at_v = |x: f32| cla.eval((x + 0.5) / w as f32, v)[0];
            assert!(
                (at_v(-0.4) - at_v(0.0)).abs() > 1e-4,
                "{interp:?} clamp band is not flat"
            );
        }
    }
    // At the exact edges, nearest reads the edge texels under every mode.
    for wrap in [WrapMode::REPEAT, WrapMode::CLAMP, WrapMode::MIRROR] {
        let s = TableSampler::new(t.clone(), Interpolation::Nearest, wrap);
        assert_eq!(s.eval(0.0, 0.0)[0], t.texel(0, 0)[0]);
        assert_eq!(s.eval(0.999_999, 0.999_999)[0], t.texel(w - 1, h - 1)[0]);
    }
    // Beyond: repeat wraps to the other side, clamp stays, mirror reflects.
    let near =
        |wrap| TableSampler::new(t.clone(), Interpolation::Nearest, wrap).eval(-0.01, 0.5)[0];
    assert_eq!(near(WrapMode::REPEAT), t.texel(w - 1, 1)[0]);
    assert_eq!(near(WrapMode::CLAMP), t.texel(0, 1)[0]);
    assert_eq!(near(WrapMode::MIRROR), t.texel(0, 1)[0]);
}

#[test]
fn v_runs_bottom_up_and_memory_is_top_first() {
    // Two rows: memory row 0 (top) holds 1, memory row 1 (bottom) holds 0.
    let t = Table::new(1, 2, 1, vec![1.0, 0.0]).unwrap();
    assert_eq!(t.texel(0, 0), &[0.0]);
    assert_eq!(t.pixel(0, 0), &[1.0]);
    let s = TableSampler::new(t, Interpolation::Bilinear, WrapMode::CLAMP);
    assert_eq!(s.eval(0.5, 0.1)[0], 0.0);
    assert_eq!(s.eval(0.5, 0.9)[0], 1.0);
    assert!(
        s.eval_with_derivatives(0.5, 0.5).dv[0] > 0.0,
        "value grows with v"
    );
}

#[test]
fn non_finite_coordinates_do_not_panic_or_poison() {
    let t = random_table(3, 3, 1, 1);
    for interp in [
        Interpolation::Nearest,
        Interpolation::Bilinear,
        Interpolation::CatmullRom,
        Interpolation::BSpline,
    ] {
        let s = TableSampler::new(t.clone(), interp, WrapMode::REPEAT);
        for (u, v) in [
            (f32::NAN, 0.5),
            (f32::INFINITY, 0.2),
            (0.1, f32::NEG_INFINITY),
            (1e30, -1e30),
        ] {
            assert!(s.eval(u, v)[0].is_finite(), "{interp:?} at ({u}, {v})");
        }
    }
}

#[test]
fn table_shape_errors() {
    assert!(Table::new(0, 3, 1, vec![]).is_err());
    assert!(Table::new(2, 2, 5, vec![0.0; 20]).is_err());
    assert!(Table::new(2, 2, 1, vec![0.0; 3]).is_err());
    assert!(Table::filled(usize::MAX, 3, 4, 0.0).is_err());
    let t = Table::from_uv_fn(4, 2, 1, |u, v, o| o[0] = u * 10.0 + v).unwrap();
    assert_eq!(t.texel(1, 0)[0], 0.375 * 10.0 + 0.25);
    assert_eq!(
        sample_raw(&t, Interpolation::Nearest, WrapMode::CLAMP, 0.4, 0.3).value[0],
        t.texel(1, 0)[0]
    );
}

/// The texel row whose centre is nearest to `v`.
fn nearest_row(v: f32, h: usize) -> usize {
    (v * h as f32 - 0.5).round().clamp(0.0, h as f32 - 1.0) as usize
}

#[test]
fn clamped_axes_have_zero_derivative_where_every_tap_reads_the_edge() {
    let (w, h) = (5usize, 4usize);
    let t = random_table(w, h, 1, 8);
    let wrap = WrapMode {
        u: Wrap::Clamp,
        v: Wrap::Repeat,
    };
    // Texel coordinates x = u·W − ½ beyond which the lookup is constant along u, per kernel:
    // (left, right).
    let b = CLAMP_BORDER as f32;
    for (interp, lo, hi) in [
        (Interpolation::Bilinear, 0.0f32, w as f32 - 1.0),
        (Interpolation::CatmullRom, -1.0, w as f32),
        (Interpolation::BSpline, -1.0 - b, w as f32 + b),
    ] {
        let s = TableSampler::new(t.clone(), interp, wrap);
        let du_at = |x: f32| s.eval_with_derivatives((x + 0.5) / w as f32, 0.4);
        for x in [lo - 0.3, lo - 7.0, hi + 0.2, hi + 40.0] {
            let d = du_at(x);
            assert_eq!(d.du[0], 0.0, "{interp:?} at x = {x}");
            assert!(d.dv[0] != 0.0, "{interp:?}: v still varies");
        }
        assert!(du_at(2.3).du[0] != 0.0);
        if interp != Interpolation::Bilinear {
            // In the half-texel band and just beyond the table the cubics still vary along u.
            for x in [-0.8f32, -0.3, w as f32 - 0.7, w as f32 - 0.2] {
                assert!(du_at(x).du[0] != 0.0, "{interp:?} at x = {x}");
            }
        }
    }
}
