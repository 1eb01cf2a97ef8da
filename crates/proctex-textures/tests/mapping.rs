//! Mappings: round trips point → uv → point, footprints against finite differences, and no
//! NaN anywhere on a sphere, poles included.

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

use proctex_textures::context::TextureEvalContext;
use proctex_textures::mapping::{
    CubeFace, CubeMapping, CylindricalMapping, Mapping2D, PlanarMapping, SolidMapping,
    SphericalMapping, Transform, TriplanarMapping,
};
use proctex_textures::vector::{distance, Vec3};

fn placed() -> Transform {
    // World → local: move the centre (1, −2, 0.5) to the origin, then shrink by 1/2.
    Transform::translate([-1.0, 2.0, -0.5]).then(&Transform::scale([0.5, 0.5, 0.5]))
}

fn ctx(p: Vec3, n: Vec3, dpdx: Vec3, dpdy: Vec3) -> TextureEvalContext {
    TextureEvalContext {
        p,
        n,
        dpdx,
        dpdy,
        ..Default::default()
    }
}

/// Difference of u values modulo the period.
fn du_wrapped(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(1.0);
    d.min(1.0 - d)
}

#[test]
fn sphere_round_trips() {
    let m = SphericalMapping::new(placed());
    let radius = 1.0; // local radius: world radius 2 about (1, −2, 0.5)
    for i in 0..16 {
        for j in 0..=16 {
            let uv = [i as f32 / 16.0, j as f32 / 16.0];
            let p = m.point_at(uv, radius);
            let back = m.map(&TextureEvalContext::at_point(p, [0.0; 3]));
            assert!(
                (back.uv[1] - uv[1]).abs() < 1e-5,
                "v at {uv:?}: {:?}",
                back.uv
            );
            if j > 0 && j < 16 {
                assert!(
                    du_wrapped(back.uv[0], uv[0]) < 1e-5,
                    "u at {uv:?}: {:?}",
                    back.uv
                );
            } else {
                assert_eq!(back.uv[0], 0.0, "u is defined as 0 at the poles");
            }
            // uv → point → uv → point closes too (poles included, where u is arbitrary).
            let again = m.point_at(back.uv, radius);
            assert!(distance(again, p) < 1e-5, "{p:?} vs {again:?}");
        }
    }
}

#[test]
fn cylinder_planar_and_cube_round_trips() {
    let cyl = CylindricalMapping::new(placed());
    for k in 0..50 {
        let uv = [(k as f32 * 0.618_034).fract(), -3.0 + 0.13 * k as f32];
        let p = cyl.point_at(uv, 0.7);
        let back = cyl.map(&TextureEvalContext::at_point(p, [0.0; 3])).uv;
        assert!(
            du_wrapped(back[0], uv[0]) < 1e-5 && (back[1] - uv[1]).abs() < 1e-5,
            "{uv:?} {back:?}"
        );
    }
    let pl = PlanarMapping::new([0.25, 0.0, 0.1], [0.0, -0.5, 0.0], 0.3, -0.2);
    for k in 0..20 {
        let uv = [0.1 * k as f32 - 1.0, 0.07 * k as f32];
        let p = pl.point_at(uv).unwrap();
        let back = pl.map(&TextureEvalContext::at_point(p, [0.0; 3])).uv;
        assert!((back[0] - uv[0]).abs() < 1e-5 && (back[1] - uv[1]).abs() < 1e-5);
    }
    assert!(
        PlanarMapping::new([1.0, 0.0, 0.0], [2.0, 0.0, 0.0], 0.0, 0.0)
            .point_at([0.0, 0.0])
            .is_none()
    );
    let cube = CubeMapping::new(placed());
    let to_world = placed().inverse();
    for face in [
        CubeFace::PosX,
        CubeFace::NegX,
        CubeFace::PosY,
        CubeFace::NegY,
        CubeFace::PosZ,
        CubeFace::NegZ,
    ] {
        for k in 0..10 {
            let uv = [0.05 + 0.09 * k as f32, 0.95 - 0.08 * k as f32];
            let q = face.point_at(uv);
            let p = to_world.point(q);
            let n = to_world.normal(face.axis());
            let (got_face, tc) = cube.map_face(&TextureEvalContext::at_point(p, n));
            assert_eq!(got_face, face);
            assert!(
                (tc.uv[0] - uv[0]).abs() < 1e-5 && (tc.uv[1] - uv[1]).abs() < 1e-5,
                "{face:?} {uv:?} {:?}",
                tc.uv
            );
        }
    }
    // Seen from outside, u runs to the right and v up: right × up points out of the face.
    for face in [
        CubeFace::PosX,
        CubeFace::NegX,
        CubeFace::PosY,
        CubeFace::NegY,
        CubeFace::PosZ,
        CubeFace::NegZ,
    ] {
        let (gu, gv) = face.gradients();
        let out = proctex_textures::vector::cross(gu, gv).map(|c| 4.0 * c);
        assert_eq!(out, face.axis(), "{face:?}");
    }
    // On +Z, +x is right and +y up.
    assert_eq!(CubeFace::PosZ.uv([1.0, 1.0, 1.0]), [1.0, 1.0]);
    assert_eq!(CubeFace::NegZ.uv([1.0, 1.0, -1.0]), [0.0, 1.0]);
}

/// Compares a mapping's footprint with central differences of its uv along dpdx and dpdy.
fn check_footprint(m: &dyn Mapping2D, p: Vec3, n: Vec3, dpdx: Vec3, dpdy: Vec3, tol: f32) {
    let tc = m.map(&ctx(p, n, dpdx, dpdy));
    let e = 1e-3f32;
    let at = |d: Vec3, s: f32| {
        m.map(&TextureEvalContext::at_point(
            [0, 1, 2].map(|i| p[i] + s * e * d[i]),
            n,
        ))
        .uv
    };
    let fd = |d: Vec3| {
        let (a, b) = (at(d, 1.0), at(d, -1.0));
        [(a[0] - b[0]) / (2.0 * e), (a[1] - b[1]) / (2.0 * e)]
    };
    let (fx, fy) = (fd(dpdx), fd(dpdy));
    let f = tc.footprint;
    for (got, want, what) in [
        (f.dudx, fx[0], "du/dx"),
        (f.dvdx, fx[1], "dv/dx"),
        (f.dudy, fy[0], "du/dy"),
        (f.dvdy, fy[1], "dv/dy"),
    ] {
        assert!(
            (got - want).abs() < 1e-3 + tol * want.abs(),
            "{what} at {p:?}: {got} vs {want}"
        );
    }
}

#[test]
fn footprints_match_finite_differences() {
    let sph = SphericalMapping::new(placed());
    let cyl = CylindricalMapping::new(placed());
    let pl = PlanarMapping::new([0.25, 0.0, 0.1], [0.0, -0.5, 0.3], 0.0, 0.0);
    let cube = CubeMapping::new(placed());
    let dpdx = [0.3, 0.1, -0.2];
    let dpdy = [-0.1, 0.4, 0.15];
    for k in 0..12 {
        let uv = [0.1 + 0.07 * k as f32, 0.15 + 0.06 * k as f32];
        let p = sph.point_at(uv, 1.0);
        check_footprint(&sph, p, [0.0; 3], dpdx, dpdy, 2e-2);
        let p = cyl.point_at(uv, 0.8);
        check_footprint(&cyl, p, [0.0; 3], dpdx, dpdy, 2e-2);
        check_footprint(&pl, [k as f32, 1.0, -0.5], [0.0; 3], dpdx, dpdy, 1e-2);
        let p = placed().inverse().point(CubeFace::PosY.point_at(uv));
        check_footprint(&cube, p, [0.0, 1.0, 0.0], dpdx, dpdy, 1e-2);
    }
}

#[test]
fn no_nan_anywhere_on_a_sphere() {
    let m = SphericalMapping::default();
    let dirs = [
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [-0.0, 1.0, -0.0],
        [1e-30, 1.0, -1e-30],
        [1e-20, -1.0, 0.0],
    ];
    let mut points: Vec<Vec3> = dirs.to_vec();
    for i in 0..=32 {
        for j in 0..64 {
            let theta = std::f32::consts::PI * i as f32 / 32.0;
            let phi = 2.0 * std::f32::consts::PI * j as f32 / 64.0;
            points.push([
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            ]);
        }
    }
    points.push([0.0; 3]); // the centre
    for &p in &points {
        for (dx, dy) in [
            ([0.01, 0.0, 0.0], [0.0, 0.0, 0.01]),
            ([0.0; 3], [0.0; 3]),
            ([0.0, 0.02, 0.0], [0.01, 0.01, 0.01]),
        ] {
            let tc = m.map(&ctx(p, p, dx, dy));
            let f = tc.footprint;
            let all = [tc.uv[0], tc.uv[1], f.dudx, f.dvdx, f.dudy, f.dvdy];
            assert!(
                all.iter().all(|v| v.is_finite()),
                "non-finite at {p:?}: {all:?}"
            );
            assert!(
                (0.0..1.0).contains(&tc.uv[0]) && (0.0..=1.0).contains(&tc.uv[1]),
                "uv {:?} at {p:?}",
                tc.uv
            );
            assert!(f.dudx.abs() <= 1.0 && f.dudy.abs() <= 1.0);
        }
    }
    // At the pole, every u meets: the u footprint is the whole period when dp ≠ 0.
    let pole = m.map(&ctx(
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.01, 0.0, 0.0],
        [0.0; 3],
    ));
    assert_eq!(
        (pole.uv, pole.footprint.dudx, pole.footprint.dudy),
        ([0.0, 1.0], 1.0, 0.0)
    );
    assert!((pole.footprint.dvdx - 0.01 / std::f32::consts::PI).abs() < 1e-6);
}

#[test]
fn triplanar_weights_and_axis_aligned_normals() {
    let tri = TriplanarMapping::default();
    let cube = CubeMapping::default();
    let c = ctx(
        [0.3, -0.2, 0.9],
        [0.2, -0.5, 0.8],
        [0.01, 0.0, 0.0],
        [0.0, 0.01, 0.0],
    );
    let w: f32 = tri.map3(&c).iter().map(|(_, w)| w).sum();
    assert!((w - 1.0).abs() < 1e-6);
    // w_a = |n_a|^k / Σ|n_b|^k with k = 4: for n ∝ (1, 2, 0), weights (1, 16, 0)/17.
    let c = ctx([0.0; 3], [1.0, 2.0, 0.0], [0.0; 3], [0.0; 3]);
    let ws: Vec<f32> = tri.map3(&c).iter().map(|(_, w)| *w).collect();
    assert!(
        (ws[0] - 1.0 / 17.0).abs() < 1e-6 && (ws[1] - 16.0 / 17.0).abs() < 1e-6 && ws[2] == 0.0,
        "{ws:?}"
    );
    // Along an axis the blend is the cube face alone.
    let c = ctx(
        [0.3, -0.2, 0.9],
        [0.0, 0.0, 1.0],
        [0.01, 0.0, 0.0],
        [0.0, 0.01, 0.0],
    );
    let parts = tri.map3(&c);
    assert_eq!(parts[2].1, 1.0);
    assert_eq!(parts[2].0, cube.map(&c));
    let val = tri.blend(&c, |tc| [tc.uv[0], tc.uv[1], 0.0, 0.0]);
    assert_eq!([val[0], val[1]], cube.map(&c).uv);
}

#[test]
fn solid_mapping_places_a_solid_texture() {
    let m = SolidMapping {
        transform: Transform::scale([2.0, 3.0, 4.0]).then(&Transform::translate([1.0, 0.0, 0.0])),
    };
    let c = ctx(
        [1.0, 1.0, 1.0],
        [0.0, 1.0, 0.0],
        [0.1, 0.0, 0.0],
        [0.0, 0.0, 0.1],
    );
    let t = m.map(&c);
    assert_eq!(t.p, [3.0, 3.0, 4.0]);
    assert_eq!(t.dpdx, [0.2, 0.0, 0.0]);
    assert!((t.width() - 0.4).abs() < 1e-6);
    assert!(Transform::from_rows([
        [1.0, 0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0]
    ])
    .is_none());
}
