//! Distance fields used by solid materials: to a plane (marble strata) and to an axis
//! (wood's trunk).
//!
//! # Formulas
//! - Plane with unit normal `n` through the point `o`: `D(p) = n·(p − o)` (signed).
//! - Line through `o` with unit direction `a`: `D(p) = |(p − o) − ((p − o)·a) a|`.
//!
//! Source: marble and wood in Perlin 1985 and Peachey in Ebert et al., *Texturing and Modeling*, ch. 2.

use crate::field::Kernel;
use crate::lane::Real;

fn normalized(v: [f32; 3]) -> [f32; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if l > 0.0 && l.is_finite() {
        v.map(|c| c / l)
    } else {
        [0.0, 0.0, 1.0]
    }
}

/// Signed distance to a plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneDistance {
    normal: [f32; 3],
    origin: [f32; 3],
}

impl PlaneDistance {
    /// The plane through `origin` with normal `normal` (normalised here; a zero normal
    /// becomes +z).
    #[must_use]
    pub fn new(normal: [f32; 3], origin: [f32; 3]) -> Self {
        PlaneDistance {
            normal: normalized(normal),
            origin,
        }
    }
}

impl Kernel for PlaneDistance {
    compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        let mut d = R::zero();
        for a in 0..3 {
            d = d + (p[a] - R::splat(self.origin[a])) * R::splat(self.normal[a]);
        }
        d
    }
}

/// Distance to a line (an ideal trunk axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisDistance {
    direction: [f32; 3],
    origin: [f32; 3],
}

impl AxisDistance {
    /// The line through `origin` along `direction` (normalised; zero becomes +z).
    #[must_use]
    pub fn new(direction: [f32; 3], origin: [f32; 3]) -> Self {
        AxisDistance {
            direction: normalized(direction),
            origin,
        }
    }
}

impl Kernel for AxisDistance {
    compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        let q: [R; 3] = crate::lane::gen_array(|a| p[a] - R::splat(self.origin[a]));
        let mut along = R::zero();
        for (a, qa) in q.iter().enumerate() {
            along = along + *qa * R::splat(self.direction[a]);
        }
        let mut r2 = R::zero();
        for (a, qa) in q.iter().enumerate() {
            let c = *qa - along * R::splat(self.direction[a]);
            r2 = r2 + c * c;
        }
        r2.sqrt()
    }
}
