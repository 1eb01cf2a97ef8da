//! Mappings: from a shading context to texture coordinates and their footprint.
//!
//! A 2D texture covers a surface through an *inverse mapping* `[x, y, z] → [u, v]`. Every
//! [`Mapping2D`] returns a [`TexCoord2D`]: the `uv` and the footprint
//! `(∂u/∂x, ∂v/∂x, ∂u/∂y, ∂v/∂y)` obtained by the chain rule `∂u/∂x = ∇u · ∂p/∂x` (pbrt-v4
//! §10.2, "Texture Coordinate Generation"). Solid (3D) textures need no mapping; a
//! [`SolidMapping`] only places them with an affine texture-space [`Transform`].
//!
//! The mappings other than [`UvMapping`] and [`PlanarMapping`] first bring the point into a
//! local frame `q = T·p` with an affine [`Transform`] (placement, scale, rotation), and
//! use `+y` as the up axis (right-handed, like the domain):
//!
//! | mapping | `u` | `v` |
//! | --- | --- | --- |
//! | planar | `ds + vs·p` | `dt + vt·p` |
//! | cylindrical (axis `y`) | `φ/2π`, `φ = atan2(−z, x) ∈ [0, 2π)` | `y` |
//! | spherical (poles `±y`) | `φ/2π` | `1 − θ/π`, `θ = acos(y/r)` |
//! | cube (faces of `[−1, 1]³`) | see [`CubeFace`] | see [`CubeFace`] |
//!
//! `φ` grows counter-clockwise seen from above (`+y`), from `+x` towards `−z`; the seam
//! `u = 0 ≡ 1` lies on the half plane `z = 0, x > 0`.
//!
//! # Singularities (shown honestly, never NaN)
//! On the axis of the cylinder and at the poles of the sphere (`x = z = 0`) `φ` is
//! undefined: **`u` is defined as 0 there**, and since every `u` meets at that point, the
//! footprint there is reported as the whole `u` period: `∂u/∂x = 1` when `∂p/∂x ≠ 0`
//! (likewise for y). Near the axis `|∇u|` grows as `1/ρ` (ρ the distance to the axis); the
//! `u` derivatives are clamped to `[−1, 1]` (a footprint wider than the period means the
//! same). At the poles `∂v/∂x = |∂q/∂x projected on the xz plane| / (π·r)`, the limit of
//! `|∇v|` along that direction. At the sphere's centre (`r = 0`) `uv = (0, ½)` with zero
//! derivatives.

use crate::context::TextureEvalContext;
use crate::vector::{dot, length, normalize, Vec3};
use proctex_tables::Footprint;
use std::f64::consts::PI;

/// An affine transform `q = M·p + t` with its inverse.
///
/// ```
/// use proctex_textures::mapping::Transform;
/// let t = Transform::translate([1.0, 2.0, 3.0]).then(&Transform::scale([2.0, 2.0, 2.0]));
/// assert_eq!(t.point([0.0, 0.0, 0.0]), [2.0, 4.0, 6.0]);
/// assert_eq!(t.inverse().point([2.0, 4.0, 6.0]), [0.0, 0.0, 0.0]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    m: [[f32; 4]; 3],
    inv: [[f32; 4]; 3],
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

fn invert(m: &[[f32; 4]; 3]) -> Option<[[f32; 4]; 3]> {
    let a = |r: usize, c: usize| f64::from(m[r][c]);
    let c00 = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
    let c01 = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
    let c02 = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
    let det = a(0, 0) * c00 + a(0, 1) * c01 + a(0, 2) * c02;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let id = 1.0 / det;
    let r = [
        [
            c00,
            a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2),
            a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1),
        ],
        [
            c01,
            a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0),
            a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2),
        ],
        [
            c02,
            a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1),
            a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0),
        ],
    ];
    let mut out = [[0.0f32; 4]; 3];
    for i in 0..3 {
        let mut t = 0.0;
        for j in 0..3 {
            out[i][j] = (r[i][j] * id) as f32;
            t += r[i][j] * id * a(j, 3);
        }
        out[i][3] = (-t) as f32;
    }
    Some(out)
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        m: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ],
        inv: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ],
    };

    /// A transform from the rows of `[M | t]`; `None` when `M` is singular or not finite.
    #[must_use]
    pub fn from_rows(m: [[f32; 4]; 3]) -> Option<Self> {
        invert(&m).map(|inv| Transform { m, inv })
    }
    /// Translation by `t`.
    #[must_use]
    pub fn translate(t: Vec3) -> Self {
        let m = [
            [1.0, 0.0, 0.0, t[0]],
            [0.0, 1.0, 0.0, t[1]],
            [0.0, 0.0, 1.0, t[2]],
        ];
        let inv = [
            [1.0, 0.0, 0.0, -t[0]],
            [0.0, 1.0, 0.0, -t[1]],
            [0.0, 0.0, 1.0, -t[2]],
        ];
        Transform { m, inv }
    }
    /// Scale by `s` per axis (a zero factor is replaced by 1 to stay invertible).
    #[must_use]
    pub fn scale(s: Vec3) -> Self {
        let s = s.map(|v| if v == 0.0 || !v.is_finite() { 1.0 } else { v });
        let m = [
            [s[0], 0.0, 0.0, 0.0],
            [0.0, s[1], 0.0, 0.0],
            [0.0, 0.0, s[2], 0.0],
        ];
        let inv = [
            [1.0 / s[0], 0.0, 0.0, 0.0],
            [0.0, 1.0 / s[1], 0.0, 0.0],
            [0.0, 0.0, 1.0 / s[2], 0.0],
        ];
        Transform { m, inv }
    }
    /// `self` followed by `next`: `next(self(p))`.
    #[must_use]
    pub fn then(&self, next: &Transform) -> Transform {
        let mul = |a: &[[f32; 4]; 3], b: &[[f32; 4]; 3]| {
            let mut o = [[0.0f32; 4]; 3];
            for i in 0..3 {
                for j in 0..4 {
                    let mut s = if j == 3 { a[i][3] } else { 0.0 };
                    for k in 0..3 {
                        s += a[i][k] * b[k][j];
                    }
                    o[i][j] = s;
                }
            }
            o
        };
        Transform {
            m: mul(&next.m, &self.m),
            inv: mul(&self.inv, &next.inv),
        }
    }
    /// The inverse transform.
    #[must_use]
    pub fn inverse(&self) -> Transform {
        Transform {
            m: self.inv,
            inv: self.m,
        }
    }
    /// `M·p + t`.
    #[must_use]
    pub fn point(&self, p: Vec3) -> Vec3 {
        let r = |i: usize| {
            self.m[i][0] * p[0] + self.m[i][1] * p[1] + self.m[i][2] * p[2] + self.m[i][3]
        };
        [r(0), r(1), r(2)]
    }
    /// `M·d` (directions and derivatives).
    #[must_use]
    pub fn vector(&self, d: Vec3) -> Vec3 {
        let r = |i: usize| self.m[i][0] * d[0] + self.m[i][1] * d[1] + self.m[i][2] * d[2];
        [r(0), r(1), r(2)]
    }
    /// `M⁻ᵀ·n` (normals).
    #[must_use]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        let r = |i: usize| self.inv[0][i] * n[0] + self.inv[1][i] * n[1] + self.inv[2][i] * n[2];
        [r(0), r(1), r(2)]
    }
}

/// Texture coordinates with their footprint.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexCoord2D {
    /// `(u, v)`.
    pub uv: [f32; 2],
    /// `(∂u/∂x, ∂v/∂x, ∂u/∂y, ∂v/∂y)`.
    pub footprint: Footprint,
}

/// A context → `(u, v)` mapping.
pub trait Mapping2D: Send + Sync {
    /// The texture coordinates and footprint at `ctx`.
    fn map(&self, ctx: &TextureEvalContext) -> TexCoord2D;
}

fn finite_or_zero(x: f32) -> f32 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// Builds the coordinates from `uv` and the gradients `∇u`, `∇v` in the frame where the
/// screen derivatives `dqdx`, `dqdy` are given.
fn chain(uv: [f32; 2], gu: Vec3, gv: Vec3, dqdx: Vec3, dqdy: Vec3) -> TexCoord2D {
    TexCoord2D {
        uv: uv.map(finite_or_zero),
        footprint: Footprint {
            dudx: finite_or_zero(dot(gu, dqdx)),
            dvdx: finite_or_zero(dot(gv, dqdx)),
            dudy: finite_or_zero(dot(gu, dqdy)),
            dvdy: finite_or_zero(dot(gv, dqdy)),
        },
    }
}

/// The surface's own `(u, v)`, scaled and offset: `u' = su·u + du`, `v' = sv·v + dv`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvMapping {
    /// Scale of `u`.
    pub su: f32,
    /// Scale of `v`.
    pub sv: f32,
    /// Offset of `u`.
    pub du: f32,
    /// Offset of `v`.
    pub dv: f32,
}

impl Default for UvMapping {
    fn default() -> Self {
        UvMapping {
            su: 1.0,
            sv: 1.0,
            du: 0.0,
            dv: 0.0,
        }
    }
}

impl Mapping2D for UvMapping {
    fn map(&self, c: &TextureEvalContext) -> TexCoord2D {
        TexCoord2D {
            uv: [self.su * c.uv[0] + self.du, self.sv * c.uv[1] + self.dv].map(finite_or_zero),
            footprint: Footprint {
                dudx: finite_or_zero(self.su * c.dudx),
                dvdx: finite_or_zero(self.sv * c.dvdx),
                dudy: finite_or_zero(self.su * c.dudy),
                dvdy: finite_or_zero(self.sv * c.dvdy),
            },
        }
    }
}

/// Planar projection: `u = ds + vs·p`, `v = dt + vt·p` (pbrt-v4's planar mapping).
///
/// ```
/// use proctex_textures::{context::TextureEvalContext, mapping::{Mapping2D, PlanarMapping}};
/// let m = PlanarMapping::new([0.5, 0.0, 0.0], [0.0, 0.0, -0.5], 0.0, 0.0);
/// let c = m.map(&TextureEvalContext::at_point([1.0, 7.0, -2.0], [0.0, 1.0, 0.0]));
/// assert_eq!(c.uv, [0.5, 1.0]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarMapping {
    /// Direction (and inverse scale) of `u`.
    pub vs: Vec3,
    /// Direction (and inverse scale) of `v`.
    pub vt: Vec3,
    /// Offset of `u`.
    pub ds: f32,
    /// Offset of `v`.
    pub dt: f32,
}

impl PlanarMapping {
    /// A planar mapping.
    #[must_use]
    pub fn new(vs: Vec3, vt: Vec3, ds: f32, dt: f32) -> Self {
        PlanarMapping { vs, vt, ds, dt }
    }
    /// The point of the plane through the origin spanned by `vs`, `vt` that maps to `uv`
    /// (`None` when `vs`, `vt` are parallel).
    #[must_use]
    pub fn point_at(&self, uv: [f32; 2]) -> Option<Vec3> {
        let (a, b, c) = (
            dot(self.vs, self.vs),
            dot(self.vs, self.vt),
            dot(self.vt, self.vt),
        );
        let det = a * c - b * b;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let (ru, rv) = (uv[0] - self.ds, uv[1] - self.dt);
        let alpha = (c * ru - b * rv) / det;
        let beta = (a * rv - b * ru) / det;
        Some([0, 1, 2].map(|i| alpha * self.vs[i] + beta * self.vt[i]))
    }
}

impl Mapping2D for PlanarMapping {
    fn map(&self, c: &TextureEvalContext) -> TexCoord2D {
        let uv = [self.ds + dot(self.vs, c.p), self.dt + dot(self.vt, c.p)];
        chain(uv, self.vs, self.vt, c.dpdx, c.dpdy)
    }
}

/// `φ = atan2(−z, x)` in `[0, 2π)` and `u = φ/2π`, with `u = 0` on the axis.
fn azimuth_u(q: Vec3) -> f32 {
    let (x, z) = (f64::from(q[0]), f64::from(q[2]));
    if x == 0.0 && z == 0.0 {
        return 0.0;
    }
    let phi = libm::atan2(-z, x);
    let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
    let u = (phi / (2.0 * PI)) as f32 + 0.0;
    if u >= 1.0 {
        0.0
    } else {
        u
    }
}

/// `∂u` along `dq` for `u = φ/2π`: `∇u = (z, 0, −x)/(2π·ρ²)`, clamped to `[−1, 1]`, and 1 on
/// the axis when `dq ≠ 0` (see the module notes).
fn azimuth_du(q: Vec3, dq: Vec3) -> f32 {
    let (x, z) = (f64::from(q[0]), f64::from(q[2]));
    let rho2 = x * x + z * z;
    if rho2 == 0.0 {
        return if length(dq) > 0.0 { 1.0 } else { 0.0 };
    }
    let d = (z * f64::from(dq[0]) - x * f64::from(dq[2])) / (2.0 * PI * rho2);
    if d.is_finite() {
        d.clamp(-1.0, 1.0) as f32
    } else {
        1.0
    }
}

/// Cylindrical mapping around the local `y` axis: `u = φ/2π`, `v = y` (local).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CylindricalMapping {
    /// World → local frame.
    pub to_local: Transform,
}

impl CylindricalMapping {
    /// A cylindrical mapping with the world → local transform `to_local`.
    #[must_use]
    pub fn new(to_local: Transform) -> Self {
        CylindricalMapping { to_local }
    }
    /// The world point at `uv` on the cylinder of local radius `radius`:
    /// local `(r·cos φ, v, −r·sin φ)` with `φ = 2πu`.
    #[must_use]
    pub fn point_at(&self, uv: [f32; 2], radius: f32) -> Vec3 {
        let phi = 2.0 * PI * f64::from(uv[0]);
        let r = f64::from(radius);
        let (sin_phi, cos_phi) = libm::sincos(phi);
        let q = [(r * cos_phi) as f32, uv[1], (-r * sin_phi) as f32];
        self.to_local.inverse().point(q)
    }
}

impl Mapping2D for CylindricalMapping {
    fn map(&self, c: &TextureEvalContext) -> TexCoord2D {
        let q = self.to_local.point(c.p);
        let (dqdx, dqdy) = (self.to_local.vector(c.dpdx), self.to_local.vector(c.dpdy));
        TexCoord2D {
            uv: [azimuth_u(q), finite_or_zero(q[1])],
            footprint: Footprint {
                dudx: azimuth_du(q, dqdx),
                dvdx: finite_or_zero(dqdx[1]),
                dudy: azimuth_du(q, dqdy),
                dvdy: finite_or_zero(dqdy[1]),
            },
        }
    }
}

/// Spherical (polar) mapping about the local origin: `u = φ/2π`, `v = 1 − θ/π`, so `v = 0` at
/// the south pole (`−y`) and 1 at the north pole (`+y`).
///
/// ```
/// use proctex_textures::{context::TextureEvalContext, mapping::{Mapping2D, SphericalMapping}};
/// let m = SphericalMapping::default();
/// // The north pole: u is defined as 0 there; nothing is NaN.
/// let c = m.map(&TextureEvalContext::at_point([0.0, 1.0, 0.0], [0.0, 1.0, 0.0]));
/// assert_eq!(c.uv, [0.0, 1.0]);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SphericalMapping {
    /// World → local frame (centre at the local origin).
    pub to_local: Transform,
}

impl SphericalMapping {
    /// A spherical mapping with the world → local transform `to_local`.
    #[must_use]
    pub fn new(to_local: Transform) -> Self {
        SphericalMapping { to_local }
    }
    /// The world point at `uv` on the sphere of local radius `radius`:
    /// local `r·(sin θ cos φ, cos θ, −sin θ sin φ)`, `φ = 2πu`, `θ = π(1 − v)`.
    #[must_use]
    pub fn point_at(&self, uv: [f32; 2], radius: f32) -> Vec3 {
        let phi = 2.0 * PI * f64::from(uv[0]);
        let theta = PI * (1.0 - f64::from(uv[1]));
        let r = f64::from(radius);
        let (sin_phi, cos_phi) = libm::sincos(phi);
        let (sin_theta, cos_theta) = libm::sincos(theta);
        let q = [
            (r * sin_theta * cos_phi) as f32,
            (r * cos_theta) as f32,
            (-r * sin_theta * sin_phi) as f32,
        ];
        self.to_local.inverse().point(q)
    }
}

impl Mapping2D for SphericalMapping {
    fn map(&self, c: &TextureEvalContext) -> TexCoord2D {
        let q = self.to_local.point(c.p);
        let (dqdx, dqdy) = (self.to_local.vector(c.dpdx), self.to_local.vector(c.dpdy));
        let (x, y, z) = (f64::from(q[0]), f64::from(q[1]), f64::from(q[2]));
        let r2 = x * x + y * y + z * z;
        if r2 == 0.0 || !r2.is_finite() {
            return TexCoord2D {
                uv: [0.0, 0.5],
                footprint: Footprint::POINT,
            };
        }
        let r = r2.sqrt();
        let theta = libm::acos((y / r).clamp(-1.0, 1.0));
        let v = (1.0 - theta / PI) as f32;
        let rho = (x * x + z * z).sqrt();
        // ∇θ = (x·y, −ρ², z·y)/(ρ·r²); ∇v = −∇θ/π.
        let dv = |d: Vec3| -> f32 {
            let (dx, dy, dz) = (f64::from(d[0]), f64::from(d[1]), f64::from(d[2]));
            if rho == 0.0 {
                return ((dx * dx + dz * dz).sqrt() / (PI * r)) as f32;
            }
            let dtheta = (x * y * dx - rho * rho * dy + z * y * dz) / (rho * r2);
            let g = -dtheta / PI;
            if g.is_finite() {
                g as f32
            } else {
                0.0
            }
        };
        TexCoord2D {
            uv: [azimuth_u(q), v],
            footprint: Footprint {
                dudx: azimuth_du(q, dqdx),
                dvdx: dv(dqdx),
                dudy: azimuth_du(q, dqdy),
                dvdy: dv(dqdy),
            },
        }
    }
}

/// A face of the cube `[−1, 1]³`, with its projection to `uv ∈ [0, 1]²` as seen from
/// outside the cube (`u` to the right, `v` up):
///
/// | face | `u` | `v` |
/// | --- | --- | --- |
/// | `+X` | `(1 − z)/2` | `(1 + y)/2` |
/// | `−X` | `(1 + z)/2` | `(1 + y)/2` |
/// | `+Y` | `(1 + x)/2` | `(1 − z)/2` |
/// | `−Y` | `(1 + x)/2` | `(1 + z)/2` |
/// | `+Z` | `(1 + x)/2` | `(1 + y)/2` |
/// | `−Z` | `(1 − x)/2` | `(1 + y)/2` |
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CubeFace {
    /// `+x`.
    PosX,
    /// `−x`.
    NegX,
    /// `+y`.
    PosY,
    /// `−y`.
    NegY,
    /// `+z`.
    PosZ,
    /// `−z`.
    NegZ,
}

impl CubeFace {
    /// The face whose axis dominates `d` (ties go to x, then y); `+Z` for a zero vector.
    #[must_use]
    pub fn dominant(d: Vec3) -> CubeFace {
        let a = d.map(f32::abs);
        if a[0] >= a[1] && a[0] >= a[2] && a[0] > 0.0 {
            if d[0] >= 0.0 {
                CubeFace::PosX
            } else {
                CubeFace::NegX
            }
        } else if a[1] >= a[2] && a[1] > 0.0 {
            if d[1] >= 0.0 {
                CubeFace::PosY
            } else {
                CubeFace::NegY
            }
        } else if d[2] >= 0.0 {
            CubeFace::PosZ
        } else {
            CubeFace::NegZ
        }
    }

    /// The gradients `(∇u, ∇v)` of the face's projection (constant).
    #[must_use]
    pub fn gradients(self) -> (Vec3, Vec3) {
        match self {
            CubeFace::PosX => ([0.0, 0.0, -0.5], [0.0, 0.5, 0.0]),
            CubeFace::NegX => ([0.0, 0.0, 0.5], [0.0, 0.5, 0.0]),
            CubeFace::PosY => ([0.5, 0.0, 0.0], [0.0, 0.0, -0.5]),
            CubeFace::NegY => ([0.5, 0.0, 0.0], [0.0, 0.0, 0.5]),
            CubeFace::PosZ => ([0.5, 0.0, 0.0], [0.0, 0.5, 0.0]),
            CubeFace::NegZ => ([-0.5, 0.0, 0.0], [0.0, 0.5, 0.0]),
        }
    }

    /// The outward axis of the face.
    #[must_use]
    pub fn axis(self) -> Vec3 {
        match self {
            CubeFace::PosX => [1.0, 0.0, 0.0],
            CubeFace::NegX => [-1.0, 0.0, 0.0],
            CubeFace::PosY => [0.0, 1.0, 0.0],
            CubeFace::NegY => [0.0, -1.0, 0.0],
            CubeFace::PosZ => [0.0, 0.0, 1.0],
            CubeFace::NegZ => [0.0, 0.0, -1.0],
        }
    }

    /// `uv` of the local point `q` projected on this face.
    #[must_use]
    pub fn uv(self, q: Vec3) -> [f32; 2] {
        let (gu, gv) = self.gradients();
        [0.5 + dot(gu, q), 0.5 + dot(gv, q)]
    }

    /// The local point on the face (`q·axis = 1`) with texture coordinates `uv`.
    #[must_use]
    pub fn point_at(self, uv: [f32; 2]) -> Vec3 {
        let (gu, gv) = self.gradients();
        // ∇u and ∇v are orthogonal with length ½: q = axis + 4·((u − ½)∇u + (v − ½)∇v).
        let a = self.axis();
        let s = 4.0 * (uv[0] - 0.5);
        let t = 4.0 * (uv[1] - 0.5);
        [0, 1, 2].map(|i| a[i] + s * gu[i] + t * gv[i])
    }
}

/// Cube mapping: the face is chosen by the dominant axis of the local normal (of the local
/// point when the normal is zero) and the point is projected on it (see [`CubeFace`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CubeMapping {
    /// World → local frame (the cube `[−1, 1]³`).
    pub to_local: Transform,
}

impl CubeMapping {
    /// A cube mapping with the world → local transform `to_local`.
    #[must_use]
    pub fn new(to_local: Transform) -> Self {
        CubeMapping { to_local }
    }
    /// The face used at `ctx` and the coordinates on it.
    #[must_use]
    pub fn map_face(&self, c: &TextureEvalContext) -> (CubeFace, TexCoord2D) {
        let q = self.to_local.point(c.p);
        let n = self.to_local.normal(c.n);
        let face = CubeFace::dominant(if length(n) > 0.0 { n } else { q });
        let (gu, gv) = face.gradients();
        let (dqdx, dqdy) = (self.to_local.vector(c.dpdx), self.to_local.vector(c.dpdy));
        (face, chain(face.uv(q), gu, gv, dqdx, dqdy))
    }
}

impl Mapping2D for CubeMapping {
    fn map(&self, c: &TextureEvalContext) -> TexCoord2D {
        self.map_face(c).1
    }
}

/// Triplanar mapping: the three axis projections of [`CubeFace`] (the face on the side of
/// the normal for each axis), blended by `wₐ = |nₐ|^k / Σ |n_b|^k` with the local unit
/// normal `n` and the sharpness `k ≥ 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriplanarMapping {
    /// World → local frame.
    pub to_local: Transform,
    /// Blend sharpness `k` (1 = soft; larger values narrow the blend zones).
    pub sharpness: f32,
}

impl Default for TriplanarMapping {
    fn default() -> Self {
        TriplanarMapping {
            to_local: Transform::IDENTITY,
            sharpness: 4.0,
        }
    }
}

impl TriplanarMapping {
    /// The three projections (x, y, z axis) with their weights (summing to 1).
    #[must_use]
    pub fn map3(&self, c: &TextureEvalContext) -> [(TexCoord2D, f32); 3] {
        let q = self.to_local.point(c.p);
        let n = normalize(self.to_local.normal(c.n))
            .or_else(|| normalize(q))
            .unwrap_or([0.0, 0.0, 1.0]);
        let k = if self.sharpness.is_finite() {
            self.sharpness.max(1.0)
        } else {
            1.0
        };
        let raw = n.map(|a| libm::powf(a.abs(), k));
        let sum: f32 = raw.iter().sum();
        let w = if sum > 0.0 && sum.is_finite() {
            raw.map(|a| a / sum)
        } else {
            [0.0, 0.0, 1.0]
        };
        let (dqdx, dqdy) = (self.to_local.vector(c.dpdx), self.to_local.vector(c.dpdy));
        let faces = [
            if n[0] >= 0.0 {
                CubeFace::PosX
            } else {
                CubeFace::NegX
            },
            if n[1] >= 0.0 {
                CubeFace::PosY
            } else {
                CubeFace::NegY
            },
            if n[2] >= 0.0 {
                CubeFace::PosZ
            } else {
                CubeFace::NegZ
            },
        ];
        core::array::from_fn(|a| {
            let (gu, gv) = faces[a].gradients();
            (chain(faces[a].uv(q), gu, gv, dqdx, dqdy), w[a])
        })
    }

    /// Blends a 2D lookup over the three projections: `Σₐ wₐ·f(coordsₐ)`.
    #[must_use]
    pub fn blend(&self, c: &TextureEvalContext, f: impl Fn(&TexCoord2D) -> [f32; 4]) -> [f32; 4] {
        let mut out = [0.0f32; 4];
        for (tc, w) in self.map3(c) {
            if w > 0.0 {
                let v = f(&tc);
                for k in 0..4 {
                    out[k] += w * v[k];
                }
            }
        }
        out
    }
}

/// A solid-texture point with its screen derivatives, in texture space.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexCoord3D {
    /// The point in texture space.
    pub p: Vec3,
    /// `∂p/∂x` in texture space.
    pub dpdx: Vec3,
    /// `∂p/∂y` in texture space.
    pub dpdy: Vec3,
}

impl TexCoord3D {
    /// A footprint width for filtering solid textures: `max(|∂p/∂x|, |∂p/∂y|)`.
    #[must_use]
    pub fn width(&self) -> f32 {
        length(self.dpdx).max(length(self.dpdy))
    }
}

/// Places a solid texture: `p' = T·p`, `∂p'/∂x = M·∂p/∂x` (no inverse mapping needed).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolidMapping {
    /// World → texture space.
    pub transform: Transform,
}

impl SolidMapping {
    /// The texture-space point and derivatives at `ctx`.
    #[must_use]
    pub fn map(&self, c: &TextureEvalContext) -> TexCoord3D {
        TexCoord3D {
            p: self.transform.point(c.p),
            dpdx: self.transform.vector(c.dpdx),
            dpdy: self.transform.vector(c.dpdy),
        }
    }
}

/// The closed set of 2D mappings as one value (what a texture graph stores).
///
/// ```
/// use proctex_textures::{context::TextureEvalContext, mapping::{Mapping, Mapping2D}};
/// let m = Mapping::Spherical(Default::default());
/// let tc = m.map(&TextureEvalContext::at_point([0.0, -1.0, 0.0], [0.0, -1.0, 0.0]));
/// assert_eq!(tc.uv, [0.0, 0.0]); // the south pole
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mapping {
    /// The surface's own uv.
    Uv(UvMapping),
    /// Planar projection.
    Planar(PlanarMapping),
    /// Cylindrical around local `y`.
    Cylindrical(CylindricalMapping),
    /// Spherical (polar) about the local origin.
    Spherical(SphericalMapping),
    /// Cube faces by the dominant normal axis.
    Cube(CubeMapping),
}

impl Default for Mapping {
    fn default() -> Self {
        Mapping::Uv(UvMapping::default())
    }
}

impl Mapping2D for Mapping {
    fn map(&self, c: &TextureEvalContext) -> TexCoord2D {
        match self {
            Mapping::Uv(m) => m.map(c),
            Mapping::Planar(m) => m.map(c),
            Mapping::Cylindrical(m) => m.map(c),
            Mapping::Spherical(m) => m.map(c),
            Mapping::Cube(m) => m.map(c),
        }
    }
}
