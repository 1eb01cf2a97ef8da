//! Small vector helpers on `[f32; 3]`: the arithmetic of points, directions and normals
//! shared by the texture contexts, mappings, bump mapping and the caustics simulation.
//! Every function is the plain IEEE-754 expression written out (no fused operations), so
//! results are the same on every machine.

/// A 3-vector (point, direction or normal).
pub type Vec3 = [f32; 3];

/// `a + b`.
#[must_use]
#[inline]
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
/// `a − b`.
#[must_use]
#[inline]
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
/// `s·a`.
#[must_use]
#[inline]
pub fn scale(a: Vec3, s: f32) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
/// `a·b`.
#[must_use]
#[inline]
pub fn dot(a: Vec3, b: Vec3) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
/// `a × b` (right-handed).
#[must_use]
#[inline]
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
/// `|a|`.
#[must_use]
#[inline]
pub fn length(a: Vec3) -> f32 {
    dot(a, a).sqrt()
}
/// `a / |a|`, or `None` for a zero or non-finite vector.
#[must_use]
#[inline]
pub fn normalize(a: Vec3) -> Option<Vec3> {
    let l = length(a);
    if l > 0.0 && l.is_finite() {
        Some(scale(a, 1.0 / l))
    } else {
        None
    }
}

/// `|a − b|`.
#[must_use]
#[inline]
pub fn distance(a: Vec3, b: Vec3) -> f32 {
    length(sub(a, b))
}

/// `a / |a|`, or `a` itself when `|a|` is zero or NaN (a direction that may be
/// degenerate and is used as it is then).
#[must_use]
#[inline]
pub fn normalize_or_self(a: Vec3) -> Vec3 {
    let l = length(a);
    if l > 0.0 {
        a.map(|v| v / l)
    } else {
        a
    }
}
