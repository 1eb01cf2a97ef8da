//! Bump mapping and normal-map baking.

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

use proctex_fields::{perlin::Perlin, Field};
use proctex_tables::{Interpolation, Table, TableSampler, WrapMode};
use proctex_textures::bump::{
    bump, bump_with, BumpOptions, FieldHeight, SolidHeight, SolidHeightWithGradient, TableHeight,
    UvHeight,
};
use proctex_textures::context::TextureEvalContext;
use proctex_textures::normal_map::{
    decode_normal, encode_normal, height_to_normal_map, height_to_normals, NormalMapConvention,
    NormalMapOptions,
};
use proctex_textures::vector::{dot, normalize, Vec3};
use std::f32::consts::TAU;

const A: f32 = 0.05;

fn wave(u: f32, v: f32) -> f32 {
    A * (TAU * u).sin() * (TAU * v).cos()
}

/// Closed-form normal of `(u, v, B(u, v))`: `(−B_u, −B_v, 1)/|…|`.
fn wave_normal(u: f32, v: f32) -> Vec3 {
    let bu = A * TAU * (TAU * u).cos() * (TAU * v).cos();
    let bv = -A * TAU * (TAU * u).sin() * (TAU * v).sin();
    normalize([-bu, -bv, 1.0]).unwrap()
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() < tol)
}

#[test]
fn analytic_and_difference_normals_agree_with_the_closed_form() {
    let diff = UvHeight { f: wave };
    let analytic = SolidHeightWithGradient {
        f: |p: Vec3| wave(p[0], p[1]),
        gradient: |p: Vec3| {
            let n = wave_normal(p[0], p[1]);
            [-n[0] / n[2], -n[1] / n[2], 0.0]
        },
    };
    let mut worst = 0.0f32;
    for k in 0..40 {
        let (u, v) = (
            (k as f32 * 0.618_034).fract(),
            (k as f32 * 0.414_214).fract(),
        );
        let ctx = TextureEvalContext::on_plane([u, v, 0.0], 1e-3);
        let want = wave_normal(u, v);
        let a = bump(&analytic, &ctx);
        let d = bump(&diff, &ctx);
        assert!(close(a.n, want, 1e-5), "analytic {:?} vs {want:?}", a.n);
        assert!(close(d.n, want, 1e-3), "differences {:?} vs {want:?}", d.n);
        worst = worst.max((0..3).map(|i| (a.n[i] - d.n[i]).abs()).fold(0.0, f32::max));
        // The displaced point moves along the normal by B.
        assert!((a.p[2] - wave(u, v)).abs() < 1e-6 && a.p[0] == u && a.p[1] == v);
        // Forcing differences on the analytic height gives the difference result.
        let f = bump_with(
            &analytic,
            &ctx,
            BumpOptions {
                step: None,
                force_differences: true,
            },
        );
        assert!(close(f.n, d.n, 1e-5));
    }
    assert!(worst < 1e-3, "analytic vs differences {worst}");
}

#[test]
fn flat_height_leaves_the_normal_alone() {
    // A plane, with and without footprint.
    for pixel in [0.0, 0.01] {
        let ctx = TextureEvalContext::on_plane([0.2, 0.7, 0.0], pixel);
        let b = bump(&UvHeight { f: |_, _| 0.25 }, &ctx);
        assert_eq!(b.n, [0.0, 0.0, 1.0]);
        assert_eq!(b.p, [0.2, 0.7, 0.25]);
    }
    // A sphere of radius 2: p = 2·d(u, v), n = d, ∂n/∂u = ∂p/∂u / 2. A constant height is a
    // larger sphere: same normal.
    let (r, u, v) = (2.0f32, 0.3f32, 0.6f32);
    let (phi, theta) = (TAU * u, std::f32::consts::PI * (1.0 - v));
    let d = [
        theta.sin() * phi.cos(),
        theta.cos(),
        -theta.sin() * phi.sin(),
    ];
    let dpdu = [
        -r * TAU * theta.sin() * phi.sin(),
        0.0,
        -r * TAU * theta.sin() * phi.cos(),
    ];
    let dpdv = [0, 1, 2].map(|i| {
        let dd = [
            theta.cos() * phi.cos(),
            -theta.sin(),
            -theta.cos() * phi.sin(),
        ];
        -std::f32::consts::PI * r * dd[i]
    });
    let ctx = TextureEvalContext {
        p: d.map(|c| r * c),
        n: d,
        uv: [u, v],
        dpdu,
        dpdv,
        dndu: dpdu.map(|c| c / r),
        dndv: dpdv.map(|c| c / r),
        ..Default::default()
    };
    let b = bump(&SolidHeight { f: |_p: Vec3| 0.1 }, &ctx);
    assert!(close(b.n, d, 1e-5), "{:?} vs {d:?}", b.n);
    assert!(close(b.p, d.map(|c| 2.1 * c), 1e-5));
    // And a non-constant height does tilt it (the test above can fail).
    let b = bump(
        &SolidHeight {
            f: |p: Vec3| 0.1 * p[1],
        },
        &ctx,
    );
    assert!(dot(b.n, d) < 0.9999);
}

#[test]
fn tileable_table_heights_difference_across_the_seam() {
    let (w, h) = (16usize, 8usize);
    let t = Table::from_uv_fn(w, h, 1, |u, v, o| o[0] = wave(u, v)).unwrap();
    let s = TableSampler::new(t, Interpolation::CatmullRom, WrapMode::REPEAT);
    let analytic = TableHeight::new(s.clone());
    let diff = TableHeight {
        analytic: false,
        ..TableHeight::new(s)
    };
    for (u, v) in [(0.0f32, 0.3f32), (1e-4, 0.7), (0.999_9, 0.1), (0.5, 0.0)] {
        let ctx = TextureEvalContext::on_plane([u, v, 0.0], 1e-3);
        let a = bump(&analytic, &ctx);
        let d = bump(&diff, &ctx);
        assert!(
            close(a.n, d.n, 2e-3),
            "at ({u},{v}): {:?} vs {:?}",
            a.n,
            d.n
        );
        // The interpolated table follows the smooth wave closely.
        assert!(
            close(a.n, wave_normal(u, v), 2e-2),
            "at ({u},{v}): {:?} vs {:?}",
            a.n,
            wave_normal(u, v)
        );
    }
    // Seam: u = 0 and u = 1 are the same point of the tiled height.
    let at = |u: f32| bump(&diff, &TextureEvalContext::on_plane([u, 0.3, 0.0], 1e-3)).n;
    assert!(close(at(0.0), at(1.0), 1e-5));
}

#[test]
fn field_height_reads_the_field() {
    let noise = Perlin::new(7, 3).with_frequency(3.0);
    let h = FieldHeight {
        field: noise.clone(),
        amplitude: 0.2,
    };
    let ctx = TextureEvalContext::on_plane([0.3, 0.4, 0.1], 1e-3);
    let b = bump(&h, &ctx);
    assert!((b.height - 0.2 * noise.eval(0.3, 0.4, 0.1, 0.0)).abs() < 1e-7);
    assert!(b.n.iter().all(|c| c.is_finite()) && (dot(b.n, b.n) - 1.0).abs() < 1e-5);
}

#[test]
fn normal_maps() {
    let (w, h) = (12usize, 7usize);
    let t = Table::from_uv_fn(w, h, 1, |u, v, o| o[0] = wave(u, v)).unwrap();
    let gl = height_to_normal_map(
        &t,
        &NormalMapOptions {
            strength: 3.0,
            ..Default::default()
        },
    );
    let dx = height_to_normal_map(
        &t,
        &NormalMapOptions {
            strength: 3.0,
            convention: NormalMapConvention::DirectX,
            ..Default::default()
        },
    );
    let mut green_varies = false;
    for (a, b) in gl.data().chunks_exact(3).zip(dx.data().chunks_exact(3)) {
        assert_eq!(a[0], b[0]);
        assert!(
            (b[1] - (1.0 - a[1])).abs() < 1e-6,
            "DirectX green {} vs 1 − {}",
            b[1],
            a[1]
        );
        assert_eq!(a[2], b[2]);
        green_varies |= (a[1] - 0.5).abs() > 0.05;
        assert!(a.iter().all(|c| (0.0..=1.0).contains(c)));
    }
    assert!(green_varies, "the test height must tilt the normal along v");
    // Flat heights give the straight-up normal, whatever the strength.
    let flat = height_to_normal_map(
        &Table::filled(5, 3, 1, 0.7).unwrap(),
        &NormalMapOptions {
            strength: 100.0,
            ..Default::default()
        },
    );
    assert!(flat.data().chunks_exact(3).all(|p| p == [0.5, 0.5, 1.0]));
    // A ramp along u (clamped edges): interior normal normalize(−s·a, 0, 1).
    let ramp = Table::from_texels(6, 4, 1, |i, _, o| o[0] = 0.25 * i as f32).unwrap();
    let n = height_to_normals(
        &ramp,
        &NormalMapOptions {
            strength: 2.0,
            wrap: WrapMode::CLAMP,
            ..Default::default()
        },
    );
    let want = normalize([-0.5, 0.0, 1.0]).unwrap();
    assert!(close(
        [n.texel(2, 1)[0], n.texel(2, 1)[1], n.texel(2, 1)[2]],
        want,
        1e-6
    ));
    // Encoding round trip.
    for conv in [NormalMapConvention::OpenGl, NormalMapConvention::DirectX] {
        let v = normalize([0.3, -0.4, 0.8]).unwrap();
        assert!(close(decode_normal(encode_normal(v, conv), conv), v, 1e-6));
    }
}

#[test]
fn normal_map_agrees_with_bump_on_the_plane() {
    // Tile of world size 1 over W texels: strength W. Bilinear table, difference step one
    // texel: the bump normal at a texel centre uses the same two neighbours.
    let (w, h) = (10usize, 10usize);
    let t = Table::from_uv_fn(w, h, 1, |u, v, o| o[0] = wave(u, v)).unwrap();
    let map = height_to_normals(
        &t,
        &NormalMapOptions {
            strength: w as f32,
            ..Default::default()
        },
    );
    let height = TableHeight {
        analytic: false,
        ..TableHeight::new(TableSampler::new(
            t,
            Interpolation::Bilinear,
            WrapMode::REPEAT,
        ))
    };
    let opt = BumpOptions {
        step: Some(1.0 / w as f32),
        force_differences: true,
    };
    for j in 0..h {
        for i in 0..w {
            let [u, v] = Table::texel_center(i, j, w, h);
            let b = bump_with(
                &height,
                &TextureEvalContext::on_plane([u, v, 0.0], 0.0),
                opt,
            );
            let m = map.texel(i, j);
            assert!(
                close(b.n, [m[0], m[1], m[2]], 1e-4),
                "texel ({i},{j}): {:?} vs {m:?}",
                b.n
            );
        }
    }
}

/// Sphere of radius `r` parametrised by `(u, v)`: point, unit normal, ∂p/∂u, ∂p/∂v.
fn sphere(r: f32, u: f32, v: f32) -> (Vec3, Vec3, Vec3, Vec3) {
    let (phi, theta) = (TAU * u, std::f32::consts::PI * (1.0 - v));
    let d = [
        theta.sin() * phi.cos(),
        theta.cos(),
        -theta.sin() * phi.sin(),
    ];
    let dpdu = [
        -r * TAU * theta.sin() * phi.sin(),
        0.0,
        -r * TAU * theta.sin() * phi.cos(),
    ];
    let dd = [
        theta.cos() * phi.cos(),
        -theta.sin(),
        -theta.cos() * phi.sin(),
    ];
    let dpdv = dd.map(|c| -std::f32::consts::PI * r * c);
    (d.map(|c| r * c), d, dpdu, dpdv)
}

#[test]
fn bumped_sphere_matches_the_displaced_surface() {
    // Independent reference: difference the displaced surface P'(u, v) = P + B(P)·N itself.
    let r = 2.0f32;
    let b = |p: Vec3| 0.15 * (1.5 * p[0]).sin() * (1.2 * p[1] + 0.3).cos() + 0.1;
    let displaced = |u: f32, v: f32| {
        let (p, n, _, _) = sphere(r, u, v);
        let h = b(p);
        [0, 1, 2].map(|i| f64::from(p[i]) + f64::from(h) * f64::from(n[i]))
    };
    for (u, v) in [(0.1f32, 0.4f32), (0.35, 0.62), (0.8, 0.25), (0.55, 0.5)] {
        let (p, n, dpdu, dpdv) = sphere(r, u, v);
        let ctx = TextureEvalContext {
            p,
            n,
            uv: [u, v],
            dpdu,
            dpdv,
            dndu: dpdu.map(|c| c / r),
            dndv: dpdv.map(|c| c / r),
            ..Default::default()
        };
        let got = bump(&SolidHeight { f: b }, &ctx);
        let e = 1e-3f32;
        let (a1, a0) = (displaced(u + e, v), displaced(u - e, v));
        let (b1, b0) = (displaced(u, v + e), displaced(u, v - e));
        let su: Vec3 = [0, 1, 2].map(|i| ((a1[i] - a0[i]) / (2.0 * f64::from(e))) as f32);
        let sv: Vec3 = [0, 1, 2].map(|i| ((b1[i] - b0[i]) / (2.0 * f64::from(e))) as f32);
        let mut want = normalize(proctex_textures::vector::cross(su, sv)).unwrap();
        if dot(want, n) < 0.0 {
            want = want.map(|c| -c);
        }
        assert!(
            close(got.n, want, 2e-3),
            "at ({u},{v}): {:?} vs {want:?}",
            got.n
        );
        assert!(
            dot(got.n, n) < 0.9999,
            "the height must tilt the normal here"
        );
    }
}
