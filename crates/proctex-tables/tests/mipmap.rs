//! Mip-map pyramid and footprint lookups: sizes, mean preservation, trilinear level choice,
//! and EWA against aliasing on a receding checkerboard.

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

mod common;
use common::random_table;

use proctex_tables::ewa::{weight_table, WEIGHT_TABLE_SIZE};
use proctex_tables::mipmap::downsample;
use proctex_tables::{Footprint, MipFilter, MipMap, Table, WrapMode};

#[test]
fn pyramid_sizes_for_odd_and_non_square_tables() {
    let sizes = |w, h| -> Vec<(usize, usize)> {
        MipMap::new(Table::filled(w, h, 1, 0.0).unwrap(), WrapMode::REPEAT)
            .levels()
            .iter()
            .map(|l| (l.width(), l.height()))
            .collect()
    };
    assert_eq!(sizes(8, 8), [(8, 8), (4, 4), (2, 2), (1, 1)]);
    assert_eq!(sizes(13, 5), [(13, 5), (6, 2), (3, 1), (1, 1)]);
    assert_eq!(sizes(1, 7), [(1, 7), (1, 3), (1, 1)]);
    assert_eq!(sizes(1, 1), [(1, 1)]);
}

#[test]
fn every_level_preserves_the_mean() {
    for &(w, h) in &[(13usize, 5usize), (6, 9), (7, 7), (16, 3), (1, 11)] {
        let t = random_table(w, h, 3, (w * h) as u64);
        let m0 = t.mean();
        let mip = MipMap::new(t, WrapMode::REPEAT);
        for (l, level) in mip.levels().iter().enumerate() {
            let m = level.mean();
            for c in 0..3 {
                assert!(
                    (m[c] - m0[c]).abs() < 1e-6,
                    "{w}x{h} level {l} channel {c}: {} vs {}",
                    m[c],
                    m0[c]
                );
            }
        }
    }
}

#[test]
fn odd_downsampling_weights() {
    // n = 5 → 2 texels with weights (0.4, 0.4, 0.2) and (0.2, 0.4, 0.4).
    let t = Table::new(5, 1, 1, vec![1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
    let d = downsample(&t);
    assert_eq!((d.width(), d.height()), (2, 1));
    assert!((d.data()[0] - (0.4 + 0.8 + 0.6)).abs() < 1e-6);
    assert!((d.data()[1] - (0.6 + 1.6 + 2.0)).abs() < 1e-6);
    // Even: the 2-tap box.
    let t = Table::new(2, 2, 1, vec![1.0, 2.0, 3.0, 6.0]).unwrap();
    assert_eq!(downsample(&t).data(), &[3.0]);
}

#[test]
fn trilinear_picks_levels_by_footprint() {
    // Levels of a 16×16 table with a distinct constant per level are not available directly,
    // so use a checkerboard: level 0 alternates, level ≥ 1 is uniformly 0.5.
    let t = Table::from_texels(16, 16, 1, |i, j, o| o[0] = ((i + j) % 2) as f32).unwrap();
    let mip = MipMap::new(t, WrapMode::REPEAT);
    let (u, v) = (3.5 / 16.0, 4.5 / 16.0); // a texel centre, value 1
    assert_eq!(mip.trilinear(u, v, Footprint::POINT)[0], 1.0);
    assert_eq!(
        mip.trilinear(u, v, Footprint::isotropic(1.0 / 16.0))[0],
        1.0
    );
    // ρ = 1.5 texels: λ = log2 1.5 ≈ 0.585, blend of 1 and 0.5.
    let x = mip.trilinear(u, v, Footprint::isotropic(1.5 / 16.0))[0];
    let want = 1.0 - 0.5 * 1.5f32.log2();
    assert!((x - want).abs() < 1e-5, "{x} vs {want}");
    assert!((mip.trilinear(u, v, Footprint::isotropic(4.0 / 16.0))[0] - 0.5).abs() < 1e-6);
    // A footprint larger than the table gives the 1×1 level, the mean.
    assert!((mip.trilinear(u, v, Footprint::isotropic(10.0))[0] - 0.5).abs() < 1e-6);
}

#[test]
fn gaussian_weight_table() {
    let w = weight_table();
    assert!((w[0] - (1.0 - (-2.0f32).exp())).abs() < 1e-6);
    assert!(w[WEIGHT_TABLE_SIZE - 1].abs() < 1e-7);
    assert!(
        w.windows(2).all(|p| p[0] > p[1]),
        "weights decrease with r²"
    );
}

#[test]
fn ewa_on_constant_and_on_magnified_tables() {
    let t = Table::filled(7, 5, 2, 0.25).unwrap();
    let mip = MipMap::new(t, WrapMode::CLAMP);
    for fp in [
        Footprint::POINT,
        Footprint::isotropic(0.01),
        Footprint {
            dudx: 0.3,
            dvdx: 0.01,
            dudy: -0.02,
            dvdy: 0.001,
        },
    ] {
        let v = mip.ewa(0.3, 0.6, fp, 8.0);
        assert!(
            (v[0] - 0.25).abs() < 1e-6 && (v[1] - 0.25).abs() < 1e-6,
            "{v:?}"
        );
    }
    // Magnified (tiny footprint) EWA stays close to the texel it sits on for a smooth table.
    let t = Table::from_uv_fn(16, 16, 1, |u, v, o| o[0] = u + 2.0 * v).unwrap();
    let mip = MipMap::new(t, WrapMode::CLAMP);
    let e = mip.ewa(0.5, 0.5, Footprint::isotropic(1e-4), 8.0)[0];
    assert!((e - 1.5).abs() < 0.02, "{e}");
    // Non-finite footprints do not poison the result.
    let nan = Footprint {
        dudx: f32::NAN,
        dvdx: f32::INFINITY,
        dudy: 0.0,
        dvdy: 0.0,
    };
    assert!(mip.ewa(0.5, 0.5, nan, 8.0)[0].is_finite());
    assert!(mip.trilinear(0.5, 0.5, nan)[0].is_finite());
}

/// Renders the far rows of a ground plane textured with a checkerboard, seen in perspective,
/// and returns the mean squared deviation from the true average 0.5 per filter.
///
/// Screen point `(xs, ys)`, `ys` below the horizon: ground point `X = xs/ys`, `Z = 1/ys`,
/// texture coordinates `u = s·X`, `v = s·Z`, so `∂u/∂xs = s/ys`, `∂u/∂ys = −s·xs/ys²`,
/// `∂v/∂xs = 0`, `∂v/∂ys = −s/ys²`, times the pixel size.
fn receding_checkerboard_error(filter: Option<MipFilter>) -> f64 {
    const ROWS: usize = 14;
    // 32×32 table with 4×4-texel squares (8×8 checks per tile), repeated.
    let t = Table::from_texels(32, 32, 1, |i, j, o| o[0] = ((i / 4 + j / 4) % 2) as f32).unwrap();
    let mip = MipMap::new(t, WrapMode::REPEAT);
    let (nx, ny) = (64usize, 200usize);
    let pix = 1.0 / ny as f32;
    let s = 0.5f32;
    let mut err = 0.0f64;
    let mut n = 0usize;
    // The 40 rows nearest the horizon, where a pixel covers many checks.
    for row in 0..ROWS {
        let ys = (row as f32 + 0.5) * pix;
        for col in 0..nx {
            let xs = (col as f32 + 0.5) / nx as f32 - 0.5;
            let (u, v) = (s * xs / ys, s / ys);
            let fp = Footprint {
                dudx: s / ys * pix,
                dvdx: 0.0,
                dudy: -s * xs / (ys * ys) * pix,
                dvdy: -s / (ys * ys) * pix,
            };
            let val = match filter {
                None => mip.nearest(0, u, v)[0],
                Some(f) => mip.filter(u, v, fp, f)[0],
            };
            err += (f64::from(val) - 0.5).powi(2);
            n += 1;
        }
    }
    err / n as f64
}

#[test]
fn ewa_removes_the_aliasing_nearest_shows() {
    let nearest = receding_checkerboard_error(None);
    let trilinear = receding_checkerboard_error(Some(MipFilter::Trilinear));
    let ewa = receding_checkerboard_error(Some(MipFilter::Ewa {
        max_anisotropy: 8.0,
    }));
    // Nearest samples 0 or 1: deviation² = 0.25 everywhere.
    eprintln!("far-row mean squared error: nearest {nearest}, trilinear {trilinear}, EWA {ewa}");
    assert!((nearest - 0.25).abs() < 1e-9, "nearest {nearest}");
    assert!(
        ewa < 0.01 * nearest,
        "EWA far-row error {ewa} vs nearest {nearest}"
    );
    assert!(
        trilinear < 0.05 * nearest,
        "trilinear far-row error {trilinear}"
    );
}

#[test]
fn ewa_is_anisotropic_in_the_right_direction() {
    // Smooth diagonal stripes, constant along (1, −1), period 8 texels in i + j.
    let n = 32usize;
    let t = Table::from_texels(n, n, 1, |i, j, o| {
        o[0] = 0.5 + 0.5 * (std::f32::consts::TAU * (i + j) as f32 / 8.0).cos()
    })
    .unwrap();
    let mip = MipMap::new(t, WrapMode::REPEAT);
    let (u, v) = (4.5 / n as f32, 4.5 / n as f32); // texel (4, 4): i + j = 8, a ridge (1.0)
    let texel = 1.0 / n as f32;
    let (long, short) = (16.0 * texel / 2f32.sqrt(), 0.5 * texel / 2f32.sqrt());
    // Footprint running along the ridge: keeps it.
    let along = Footprint {
        dudx: long,
        dvdx: -long,
        dudy: short,
        dvdy: short,
    };
    // Footprint running across the stripes: averages them.
    let across = Footprint {
        dudx: long,
        dvdx: long,
        dudy: short,
        dvdy: -short,
    };
    let a = mip.ewa(u, v, along, 64.0)[0];
    let b = mip.ewa(u, v, across, 64.0)[0];
    eprintln!("EWA along the ridge {a}, across the stripes {b}");
    assert!(a > 0.85, "along the ridge: {a}");
    assert!((b - 0.5).abs() < 0.15, "across the stripes: {b}");
    // Trilinear cannot tell the two apart (it only sees the longer axis).
    let ta = mip.trilinear(u, v, along)[0];
    let tb = mip.trilinear(u, v, across)[0];
    assert!((ta - tb).abs() < 1e-6 && ta < 0.7, "trilinear {ta} {tb}");
}

#[test]
fn ewa_matches_a_direct_gaussian_average() {
    // Independent evaluation of the same formula at level 0 (footprint under one texel in
    // its minor axis, so no level blend): exact exp weights over every texel of the tile,
    // the ellipse from the footprint axes with + 1 on the diagonal terms.
    let (w, h) = (24usize, 20usize);
    let t = random_table(w, h, 1, 77);
    let mip = MipMap::new(t.clone(), WrapMode::REPEAT);
    let (u, v) = (0.43f32, 0.61f32);
    let fp = Footprint {
        dudx: 3.0 / w as f32,
        dvdx: 1.0 / h as f32,
        dudy: -0.3 / w as f32,
        dvdy: 0.6 / h as f32,
    };
    // Axis lengths in texels: (3, 1) and (−0.3, 0.6): minor ≈ 0.67 → level 0.
    let got = mip.ewa(u, v, fp, 16.0)[0];
    let (s, tt) = (f64::from(u) * w as f64 - 0.5, f64::from(v) * h as f64 - 0.5);
    let (ax, ay, bx, by) = (3.0f64, 1.0f64, -0.3f64, 0.6f64);
    let a0 = ay * ay + by * by + 1.0;
    let b0 = -2.0 * (ax * ay + bx * by);
    let c0 = ax * ax + bx * bx + 1.0;
    let f = a0 * c0 - b0 * b0 / 4.0;
    let (mut sum, mut wsum) = (0.0f64, 0.0f64);
    let (mut qsum, mut qwsum) = (0.0f64, 0.0f64);
    let table = weight_table();
    for dj in -12i64..=12 {
        for di in -12i64..=12 {
            let (i, j) = (s.floor() as i64 + di, tt.floor() as i64 + dj);
            let (x, y) = (i as f64 - s, j as f64 - tt);
            let r2 = (a0 * x * x + b0 * x * y + c0 * y * y) / f;
            if r2 < 1.0 {
                let val = f64::from(
                    t.texel(
                        i.rem_euclid(w as i64) as usize,
                        j.rem_euclid(h as i64) as usize,
                    )[0],
                );
                let wgt = (-2.0 * r2).exp() - (-2.0f64).exp();
                sum += wgt * val;
                wsum += wgt;
                let q = f64::from(
                    table[((r2 * WEIGHT_TABLE_SIZE as f64) as usize).min(WEIGHT_TABLE_SIZE - 1)],
                );
                qsum += q * val;
                qwsum += q;
            }
        }
    }
    let want = sum / wsum;
    let want_q = qsum / qwsum;
    // With the same quantised weights the two agree to rounding.
    assert!(
        (f64::from(got) - want_q).abs() < 1e-5,
        "EWA {got} vs direct (table weights) {want_q}"
    );
    // The library reads the weights from a 128-entry table: agreement to about 1%.
    assert!(
        (f64::from(got) - want).abs() < 0.01,
        "EWA {got} vs direct {want}"
    );
}
