//! Small linear algebra: 3-vectors, rays and affine transforms (`f64`).
//!
//! Conventions (ARCHITECTURE): right-handed coordinates, +y up. Geometry is computed in
//! `f64` so the shadow and self-intersection epsilons can stay small; texture fields are
//! evaluated in `f32` at the hit point.

use core::ops::{Add, AddAssign, Div, Index, Mul, Neg, Sub};

/// A 3-vector (point, direction, normal or linear RGB colour).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec3 {
    /// x component (red for a colour).
    pub x: f64,
    /// y component (green for a colour).
    pub y: f64,
    /// z component (blue for a colour).
    pub z: f64,
}

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };
    /// The vector (1, 1, 1) (white).
    pub const ONE: Vec3 = Vec3 {
        x: 1.0,
        y: 1.0,
        z: 1.0,
    };

    /// A vector from its components.
    #[must_use]
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3 { x, y, z }
    }
    /// All three components equal to `v`.
    #[must_use]
    pub const fn splat(v: f64) -> Self {
        Vec3 { x: v, y: v, z: v }
    }
    /// A vector from an array.
    #[must_use]
    pub const fn from_array(a: [f64; 3]) -> Self {
        Vec3 {
            x: a[0],
            y: a[1],
            z: a[2],
        }
    }
    /// The components as an array.
    #[must_use]
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
    /// A vector from the texture layer's `[f32; 3]` (exact).
    #[must_use]
    pub fn from_f32(a: [f32; 3]) -> Self {
        Vec3::new(f64::from(a[0]), f64::from(a[1]), f64::from(a[2]))
    }
    /// The components as the texture layer's `[f32; 3]` (rounded to nearest).
    #[must_use]
    pub fn to_f32(self) -> [f32; 3] {
        [self.x as f32, self.y as f32, self.z as f32]
    }
    /// Dot product `a·b`.
    #[must_use]
    pub fn dot(self, o: Vec3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product `a × b` (right-handed).
    #[must_use]
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Euclidean length.
    #[must_use]
    pub fn length(self) -> f64 {
        self.dot(self).sqrt()
    }
    /// Unit vector in the same direction (the zero vector stays zero).
    #[must_use]
    pub fn normalize(self) -> Vec3 {
        let l = self.length();
        if l > 0.0 {
            self / l
        } else {
            self
        }
    }
    /// Component-wise product (colour modulation).
    #[must_use]
    pub fn mul_elem(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x * o.x, self.y * o.y, self.z * o.z)
    }
    /// Component-wise minimum.
    #[must_use]
    pub fn min(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x.min(o.x), self.y.min(o.y), self.z.min(o.z))
    }
    /// Component-wise maximum.
    #[must_use]
    pub fn max(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x.max(o.x), self.y.max(o.y), self.z.max(o.z))
    }
    /// Largest absolute component.
    #[must_use]
    pub fn max_abs(self) -> f64 {
        self.x.abs().max(self.y.abs()).max(self.z.abs())
    }
    /// True when every component is finite.
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
    /// Linear interpolation `a + (b − a)·t`.
    #[must_use]
    pub fn lerp(self, o: Vec3, t: f64) -> Vec3 {
        self + (o - self) * t
    }
    /// Mirror reflection of the direction `self` about the unit normal `n`:
    /// `r = 2(n·d)n − d` for `d` pointing *away* from the surface (Phong's `R`).
    #[must_use]
    pub fn reflect_about(self, n: Vec3) -> Vec3 {
        n * (2.0 * n.dot(self)) - self
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl AddAssign for Vec3 {
    fn add_assign(&mut self, o: Vec3) {
        *self = *self + o;
    }
}
impl Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Neg for Vec3 {
    type Output = Vec3;
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}
impl Mul<f64> for Vec3 {
    type Output = Vec3;
    fn mul(self, s: f64) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }
}
impl Div<f64> for Vec3 {
    type Output = Vec3;
    fn div(self, s: f64) -> Vec3 {
        Vec3::new(self.x / s, self.y / s, self.z / s)
    }
}
impl Index<usize> for Vec3 {
    type Output = f64;
    fn index(&self, i: usize) -> &f64 {
        match i {
            0 => &self.x,
            1 => &self.y,
            _ => &self.z,
        }
    }
}

/// A ray `o + t·d`, `t ≥ 0`. The direction need not be unit length (object-space rays keep
/// the world `t`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub origin: Vec3,
    /// Direction.
    pub dir: Vec3,
}

impl Ray {
    /// A ray from origin and direction.
    #[must_use]
    pub const fn new(origin: Vec3, dir: Vec3) -> Self {
        Ray { origin, dir }
    }
    /// The point at parameter `t`.
    #[must_use]
    pub fn at(&self, t: f64) -> Vec3 {
        self.origin + self.dir * t
    }
}

/// An affine transform `p ↦ A·p + b` stored with its inverse.
///
/// Points map with `A` and `b`, directions with `A`, normals with `A⁻ᵀ` (pbrt 4th ed.,
/// §3.10.3 "Applying transformations: normals").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    m: [[f64; 3]; 3],
    b: Vec3,
    inv: [[f64; 3]; 3],
    inv_b: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}

fn mat_vec(a: &[[f64; 3]; 3], v: Vec3) -> Vec3 {
    Vec3::new(
        a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z,
        a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
        a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z,
    )
}

fn mat_t_vec(a: &[[f64; 3]; 3], v: Vec3) -> Vec3 {
    Vec3::new(
        a[0][0] * v.x + a[1][0] * v.y + a[2][0] * v.z,
        a[0][1] * v.x + a[1][1] * v.y + a[2][1] * v.z,
        a[0][2] * v.x + a[1][2] * v.y + a[2][2] * v.z,
    )
}

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        m: I3,
        b: Vec3::ZERO,
        inv: I3,
        inv_b: Vec3::ZERO,
    };

    /// Translation by `t`.
    #[must_use]
    pub fn translate(t: Vec3) -> Self {
        Transform {
            m: I3,
            b: t,
            inv: I3,
            inv_b: -t,
        }
    }
    /// Scale by `s` per axis, or `None` when a factor is zero or not finite.
    #[must_use]
    pub fn scale(s: Vec3) -> Option<Self> {
        if !(s.is_finite() && s.x != 0.0 && s.y != 0.0 && s.z != 0.0) {
            return None;
        }
        let m = [[s.x, 0.0, 0.0], [0.0, s.y, 0.0], [0.0, 0.0, s.z]];
        let inv = [
            [1.0 / s.x, 0.0, 0.0],
            [0.0, 1.0 / s.y, 0.0],
            [0.0, 0.0, 1.0 / s.z],
        ];
        Some(Transform {
            m,
            b: Vec3::ZERO,
            inv,
            inv_b: Vec3::ZERO,
        })
    }
    /// Rotation by `degrees` about the x (`axis = 0`), y (1) or z (2) axis, counter-clockwise
    /// looking down the axis towards the origin (right-hand rule).
    #[must_use]
    pub fn rotate_axis(axis: usize, degrees: f64) -> Self {
        let (s, c) = libm::sincos(degrees.to_radians());
        let m = match axis {
            0 => [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
            1 => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
            _ => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
        };
        // A rotation's inverse is its transpose.
        let mut inv = [[0.0; 3]; 3];
        for (i, row) in inv.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = m[j][i];
            }
        }
        Transform {
            m,
            b: Vec3::ZERO,
            inv,
            inv_b: Vec3::ZERO,
        }
    }
    /// The composition `self ∘ inner`: apply `inner` first, then `self`.
    #[must_use]
    pub fn then_after(&self, inner: &Transform) -> Transform {
        // self(inner(p)) = M(A p + a) + b = (MA) p + (M a + b)
        let m = mat_mul(&self.m, &inner.m);
        let b = mat_vec(&self.m, inner.b) + self.b;
        let inv = mat_mul(&inner.inv, &self.inv);
        let inv_b = mat_vec(&inner.inv, self.inv_b) + inner.inv_b;
        Transform { m, b, inv, inv_b }
    }
    /// Scale, then rotate about x, y, z (degrees, in that order), then translate — the order
    /// of the scene file's `scale`, `rotate`, `translate` keys.
    #[must_use]
    pub fn from_srt(scale: Vec3, rotate_deg: Vec3, translate: Vec3) -> Option<Self> {
        let s = Self::scale(scale)?;
        let r = Self::rotate_axis(2, rotate_deg.z)
            .then_after(&Self::rotate_axis(1, rotate_deg.y))
            .then_after(&Self::rotate_axis(0, rotate_deg.x));
        Some(Self::translate(translate).then_after(&r.then_after(&s)))
    }
    /// Maps a point.
    #[must_use]
    pub fn point(&self, p: Vec3) -> Vec3 {
        mat_vec(&self.m, p) + self.b
    }
    /// Maps a direction (no translation).
    #[must_use]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        mat_vec(&self.m, v)
    }
    /// Maps a normal with the inverse transpose (not renormalised).
    #[must_use]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        mat_t_vec(&self.inv, n)
    }
    /// Maps a point by the inverse.
    #[must_use]
    pub fn inv_point(&self, p: Vec3) -> Vec3 {
        mat_vec(&self.inv, p) + self.inv_b
    }
    /// Maps a direction by the inverse.
    #[must_use]
    pub fn inv_vector(&self, v: Vec3) -> Vec3 {
        mat_vec(&self.inv, v)
    }
    /// Maps a ray by the inverse (world → object); the parameter `t` is preserved.
    #[must_use]
    pub fn inv_ray(&self, r: &Ray) -> Ray {
        Ray::new(self.inv_point(r.origin), self.inv_vector(r.dir))
    }
}

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Minimum corner.
    pub min: Vec3,
    /// Maximum corner.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box (min = +∞, max = −∞).
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f64::INFINITY),
        max: Vec3::splat(f64::NEG_INFINITY),
    };
    /// The smallest box holding both.
    #[must_use]
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }
    /// The smallest box holding `self` and `p`.
    #[must_use]
    pub fn grow(self, p: Vec3) -> Aabb {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }
    /// Centre point.
    #[must_use]
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
    /// Surface area (0 for an empty box).
    #[must_use]
    pub fn area(&self) -> f64 {
        let d = self.max - self.min;
        if d.x < 0.0 || d.y < 0.0 || d.z < 0.0 {
            return 0.0;
        }
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }
    /// Slab test (Kay & Kajiya 1986): the entry and exit parameters of the ray within
    /// `[t_min, t_max]`, or `None` when it misses. `inv_dir` is `1/d` per component.
    #[must_use]
    pub fn hit(&self, o: Vec3, inv_dir: Vec3, t_min: f64, t_max: f64) -> Option<(f64, f64)> {
        let mut t0 = t_min;
        let mut t1 = t_max;
        for a in 0..3 {
            let ta = (self.min[a] - o[a]) * inv_dir[a];
            let tb = (self.max[a] - o[a]) * inv_dir[a];
            let (near, far) = if ta <= tb { (ta, tb) } else { (tb, ta) };
            // NaN (0·∞ on a slab boundary) falls through these max/min without effect.
            t0 = if near > t0 { near } else { t0 };
            t1 = if far < t1 { far } else { t1 };
            if t0 > t1 {
                return None;
            }
        }
        Some((t0, t1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transform_roundtrip_and_normals() {
        let t = Transform::from_srt(
            Vec3::new(2.0, 0.5, 1.5),
            Vec3::new(30.0, -45.0, 10.0),
            Vec3::new(1.0, 2.0, 3.0),
        )
        .unwrap();
        let p = Vec3::new(0.3, -0.7, 1.1);
        let q = t.inv_point(t.point(p));
        assert!((q - p).length() < 1e-12);
        // A normal stays perpendicular to a transformed tangent.
        let tangent = Vec3::new(1.0, 2.0, 0.0);
        let n = Vec3::new(-2.0, 1.0, 0.0);
        assert!(tangent.dot(n).abs() < 1e-15);
        assert!(t.vector(tangent).dot(t.normal(n)).abs() < 1e-12);
        assert!(Transform::scale(Vec3::new(1.0, 0.0, 1.0)).is_none());
    }

    #[test]
    fn slab_test() {
        let b = Aabb {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        };
        let d = Vec3::new(1.0, 0.0, 0.0);
        let inv = Vec3::new(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
        let (t0, t1) = b
            .hit(Vec3::new(-5.0, 0.0, 0.0), inv, 0.0, f64::INFINITY)
            .unwrap();
        assert_eq!((t0, t1), (4.0, 6.0));
        assert!(b
            .hit(Vec3::new(-5.0, 2.0, 0.0), inv, 0.0, f64::INFINITY)
            .is_none());
    }
}
