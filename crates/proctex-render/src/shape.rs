//! Shapes in object space: sphere, plane, box and triangle mesh.
//!
//! Every shape intersects a ray given in its own object space and returns a [`LocalHit`]:
//! the parameter `t`, the hit point, the geometric normal, the shape's natural surface
//! parameterisation `(u, v)` and its partial derivatives `∂p/∂u`, `∂p/∂v` (pbrt 4th ed.,
//! ch. 6). Object space is turned into world space by the object's [`crate::Transform`].
//!
//! | shape | object space | `(u, v)` |
//! | --- | --- | --- |
//! | [`Shape::Sphere`] | centre 0, radius `r` | `u = φ/2π`, `φ = atan2(−z, x) ∈ [0, 2π)`; `v = 1 − θ/π`, `θ = acos(y/r)` (v = 1 at the +y pole) |
//! | [`Shape::Plane`] | the plane `y = 0`, normal +y | `u = x`, `v = −z` (so `∂p/∂u × ∂p/∂v = +y`) |
//! | [`Shape::Cuboid`] | centre 0, half extents `h` | per face, `[0, 1]²` across the face |
//! | [`Shape::Mesh`] | the mesh's own coordinates | the mesh's `vt`, else pbrt's default (0,0), (1,0), (1,1) |
//!
//! The sphere's poles are singular: `∂p/∂u` vanishes there, which [`LocalHit`] reports
//! honestly (the normal is still exact, from `p/r`).
//!
//! ```
//! use proctex_render::{Ray, Shape, Vec3};
//! let s = Shape::Sphere { radius: 1.0 };
//! let hit = s.intersect(&Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, -1.0)), 0.0, f64::INFINITY).unwrap();
//! assert!((hit.t - 4.0).abs() < 1e-12);
//! assert!((hit.n - Vec3::new(0.0, 0.0, 1.0)).length() < 1e-12);
//! ```

use std::f64::consts::PI;
use std::sync::Arc;

use crate::math::{Aabb, Ray, Vec3};
use crate::mesh::Mesh;

/// A ray–shape intersection in object space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalHit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// Hit point.
    pub p: Vec3,
    /// Unit geometric normal (outward for closed shapes; for meshes oriented to agree with
    /// the vertex normals when there are any, else by counter-clockwise winding).
    pub n: Vec3,
    /// Unit shading normal (interpolated vertex normals for meshes; `n` otherwise).
    pub ns: Vec3,
    /// Surface parameters `(u, v)`.
    pub uv: [f64; 2],
    /// `∂p/∂u`.
    pub dpdu: Vec3,
    /// `∂p/∂v`.
    pub dpdv: Vec3,
}

/// A shape in object space.
#[derive(Clone, Debug)]
pub enum Shape {
    /// A sphere centred at the origin.
    Sphere {
        /// Radius (> 0).
        radius: f64,
    },
    /// The infinite plane `y = 0`.
    Plane,
    /// An axis-aligned box centred at the origin.
    Cuboid {
        /// Half extents along x, y, z (> 0).
        half: Vec3,
    },
    /// A triangle mesh with its BVH.
    Mesh(Arc<Mesh>),
}

impl Shape {
    /// The nearest hit with `t_min < t < t_max`, if any.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        match self {
            Shape::Sphere { radius } => sphere_hit(*radius, ray, t_min, t_max),
            Shape::Plane => plane_hit(ray, t_min, t_max),
            Shape::Cuboid { half } => cuboid_hit(*half, ray, t_min, t_max),
            Shape::Mesh(m) => m.intersect(ray, t_min, t_max),
        }
    }

    /// True when some hit with `t_min < t < t_max` exists (shadow rays).
    #[must_use]
    pub fn occludes(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        match self {
            Shape::Mesh(m) => m.occludes(ray, t_min, t_max),
            _ => self.intersect(ray, t_min, t_max).is_some(),
        }
    }

    /// Object-space bounds (`None` for the unbounded plane).
    #[must_use]
    pub fn bounds(&self) -> Option<Aabb> {
        match self {
            Shape::Sphere { radius } => Some(Aabb {
                min: Vec3::splat(-radius),
                max: Vec3::splat(*radius),
            }),
            Shape::Plane => None,
            Shape::Cuboid { half } => Some(Aabb {
                min: -*half,
                max: *half,
            }),
            Shape::Mesh(m) => Some(m.bounds()),
        }
    }
}

fn sphere_hit(r: f64, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
    // |o + t d|² = r²  →  a t² + 2 b t + c = 0 with a = d·d, b = o·d, c = o·o − r².
    let (o, d) = (ray.origin, ray.dir);
    let a = d.dot(d);
    let b = o.dot(d);
    let c = o.dot(o) - r * r;
    let disc = b * b - a * c;
    if disc.is_nan() || disc < 0.0 || a == 0.0 {
        return None;
    }
    // Numerically stable roots (Press et al., Numerical Recipes §5.6).
    let q = -(b + b.signum() * disc.sqrt());
    let (mut t0, mut t1) = if q != 0.0 { (q / a, c / q) } else { (0.0, 0.0) };
    if t0 > t1 {
        core::mem::swap(&mut t0, &mut t1);
    }
    let t = if t0 > t_min && t0 < t_max {
        t0
    } else if t1 > t_min && t1 < t_max {
        t1
    } else {
        return None;
    };
    let mut p = ray.at(t);
    // Reproject onto the surface to remove the root's rounding error.
    p = p * (r / p.length());
    let n = p / r;
    let cos_theta = (p.y / r).clamp(-1.0, 1.0);
    let theta = libm::acos(cos_theta);
    let mut phi = libm::atan2(-p.z, p.x);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    let sin_theta = libm::sin(theta);
    let (sin_phi, cos_phi) = libm::sincos(phi);
    // p = r (sinθ cosφ, cosθ, −sinθ sinφ); u = φ/2π, v = 1 − θ/π.
    let dpdu = Vec3::new(p.z, 0.0, -p.x) * (2.0 * PI);
    let dpdv = Vec3::new(
        -r * cos_theta * cos_phi,
        r * sin_theta,
        r * cos_theta * sin_phi,
    ) * PI;
    Some(LocalHit {
        t,
        p,
        n,
        ns: n,
        uv: [phi / (2.0 * PI), 1.0 - theta / PI],
        dpdu,
        dpdv,
    })
}

fn plane_hit(ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
    if ray.dir.y == 0.0 {
        return None;
    }
    let t = -ray.origin.y / ray.dir.y;
    if !(t > t_min && t < t_max) {
        return None;
    }
    let mut p = ray.at(t);
    p.y = 0.0;
    let n = Vec3::new(0.0, 1.0, 0.0);
    Some(LocalHit {
        t,
        p,
        n,
        ns: n,
        uv: [p.x, -p.z],
        dpdu: Vec3::new(1.0, 0.0, 0.0),
        dpdv: Vec3::new(0.0, 0.0, -1.0),
    })
}

fn cuboid_hit(h: Vec3, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
    let bx = Aabb { min: -h, max: h };
    let d = ray.dir;
    let inv = Vec3::new(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
    let (t0, t1) = bx.hit(ray.origin, inv, f64::NEG_INFINITY, f64::INFINITY)?;
    let t = if t0 > t_min && t0 < t_max {
        t0
    } else if t1 > t_min && t1 < t_max {
        t1
    } else {
        return None;
    };
    let p = ray.at(t);
    // The face: the axis where |p_a| / h_a is largest.
    let rel = [p.x / h.x, p.y / h.y, p.z / h.z];
    let mut a = 0;
    for k in 1..3 {
        if rel[k].abs() > rel[a].abs() {
            a = k;
        }
    }
    let s = if rel[a] >= 0.0 { 1.0 } else { -1.0 };
    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
    let axis = |i: usize, len: f64| {
        let mut v = [0.0; 3];
        v[i] = len;
        Vec3::from_array(v)
    };
    let n = axis(a, s);
    let hb = h[b];
    let hc = h[c];
    let fb = (p[b] / hb + 1.0) * 0.5;
    let fc = (p[c] / hc + 1.0) * 0.5;
    // e_b × e_c = e_a, so (u along b, v along c) on the + face and swapped on the − face
    // keeps ∂p/∂u × ∂p/∂v outward.
    let (uv, dpdu, dpdv) = if s > 0.0 {
        ([fb, fc], axis(b, 2.0 * hb), axis(c, 2.0 * hc))
    } else {
        ([fc, fb], axis(c, 2.0 * hc), axis(b, 2.0 * hb))
    };
    Some(LocalHit {
        t,
        p,
        n,
        ns: n,
        uv,
        dpdu,
        dpdv,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_frame(h: &LocalHit) {
        // ∂p/∂u × ∂p/∂v agrees with the normal (away from singular points).
        let c = h.dpdu.cross(h.dpdv);
        assert!(c.normalize().dot(h.n) > 0.999, "{h:?}");
    }

    #[test]
    fn sphere_uv_and_derivatives() {
        let s = Shape::Sphere { radius: 2.0 };
        let r = Ray::new(Vec3::new(0.3, 0.4, 6.0), Vec3::new(0.0, 0.0, -1.0));
        let h = s.intersect(&r, 0.0, f64::INFINITY).unwrap();
        check_frame(&h);
        // Finite-difference check of ∂p/∂u from the parameterisation.
        let eval = |u: f64, v: f64| {
            let phi = u * 2.0 * PI;
            let theta = (1.0 - v) * PI;
            Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            ) * 2.0
        };
        let [u, v] = h.uv;
        assert!((eval(u, v) - h.p).length() < 1e-9);
        let e = 1e-6;
        let fd_u = (eval(u + e, v) - eval(u - e, v)) / (2.0 * e);
        let fd_v = (eval(u, v + e) - eval(u, v - e)) / (2.0 * e);
        assert!((fd_u - h.dpdu).length() < 1e-5);
        assert!((fd_v - h.dpdv).length() < 1e-5);
        // From inside, the far root.
        let inner = Ray::new(Vec3::ZERO, Vec3::new(1.0, 0.0, 0.0));
        assert!((s.intersect(&inner, 0.0, f64::INFINITY).unwrap().t - 2.0).abs() < 1e-12);
    }

    #[test]
    fn plane_and_box_frames() {
        let r = Ray::new(Vec3::new(0.2, 3.0, 0.1), Vec3::new(0.1, -1.0, 0.05));
        let h = Shape::Plane.intersect(&r, 0.0, f64::INFINITY).unwrap();
        check_frame(&h);
        assert_eq!(h.uv, [h.p.x, -h.p.z]);
        let b = Shape::Cuboid {
            half: Vec3::new(1.0, 0.5, 2.0),
        };
        for d in [
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.0, 0.0, -1.0),
        ] {
            let o = -d * 10.0 + Vec3::new(0.01, 0.02, 0.03);
            let h = b.intersect(&Ray::new(o, d), 0.0, f64::INFINITY).unwrap();
            assert!((h.n + d).length() < 1e-12);
            check_frame(&h);
            assert!(h.uv.iter().all(|v| (0.0..=1.0).contains(v)));
        }
    }
}
