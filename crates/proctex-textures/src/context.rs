//! The texture evaluation context: what a surface hit hands to a texture.
//!
//! Following pbrt-v4's `TextureEvalContext` (Pharr, Jakob, Humphreys, *Physically Based
//! Rendering*, 4th ed., §10.1–10.3), a context holds the shading point `p`, its surface
//! normal `n`, the surface parametrisation `uv` with its partial derivatives `∂p/∂u`,
//! `∂p/∂v`, `∂n/∂u`, `∂n/∂v`, and the screen-space derivatives `∂p/∂x`, `∂p/∂y`,
//! `∂u/∂x`, … that describe a pixel's footprint. A mapping ([`crate::mapping`]) turns the
//! context into texture coordinates with their footprint; a texture then evaluates there.
//!
//! Coordinates are right-handed with `+y` up; vectors are `[f32; 3]` ([`crate::vector`]).

use crate::vector::{add, scale, Vec3};

/// Everything a texture may read at a shading point.
///
/// ```
/// use proctex_textures::context::TextureEvalContext;
/// // A point on the plane z = 0 parametrised by (u, v) = (x, y), seen with a footprint of
/// // 0.01 units per pixel.
/// let ctx = TextureEvalContext::on_plane([0.3, 0.4, 0.0], 0.01);
/// assert_eq!(ctx.uv, [0.3, 0.4]);
/// assert_eq!(ctx.dpdx, [0.01, 0.0, 0.0]);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TextureEvalContext {
    /// The shading point.
    pub p: Vec3,
    /// `∂p/∂x`: how `p` moves from one pixel to the next along screen x.
    pub dpdx: Vec3,
    /// `∂p/∂y`.
    pub dpdy: Vec3,
    /// The surface normal (not necessarily unit length; outwards).
    pub n: Vec3,
    /// The surface parameters `(u, v)`.
    pub uv: [f32; 2],
    /// `∂u/∂x`.
    pub dudx: f32,
    /// `∂u/∂y`.
    pub dudy: f32,
    /// `∂v/∂x`.
    pub dvdx: f32,
    /// `∂v/∂y`.
    pub dvdy: f32,
    /// `∂p/∂u` (tangent).
    pub dpdu: Vec3,
    /// `∂p/∂v` (bitangent).
    pub dpdv: Vec3,
    /// `∂n/∂u`.
    pub dndu: Vec3,
    /// `∂n/∂v`.
    pub dndv: Vec3,
    /// Time (animated textures).
    pub time: f32,
}

impl TextureEvalContext {
    /// A context at point `p` with normal `n` and nothing else (a solid-texture lookup with
    /// no footprint).
    #[must_use]
    pub fn at_point(p: Vec3, n: Vec3) -> Self {
        TextureEvalContext {
            p,
            n,
            ..Default::default()
        }
    }

    /// A point on the plane `z = 0` with `uv = (x, y)`, `∂p/∂u = x̂`, `∂p/∂v = ŷ`, normal
    /// `+z`, and an isotropic footprint of `pixel` units (`∂p/∂x = pixel·x̂`,
    /// `∂p/∂y = pixel·ŷ`).
    #[must_use]
    pub fn on_plane(p: Vec3, pixel: f32) -> Self {
        TextureEvalContext {
            p,
            dpdx: [pixel, 0.0, 0.0],
            dpdy: [0.0, pixel, 0.0],
            n: [0.0, 0.0, 1.0],
            uv: [p[0], p[1]],
            dudx: pixel,
            dudy: 0.0,
            dvdx: 0.0,
            dvdy: pixel,
            dpdu: [1.0, 0.0, 0.0],
            dpdv: [0.0, 1.0, 0.0],
            dndu: [0.0; 3],
            dndv: [0.0; 3],
            time: 0.0,
        }
    }

    /// The same context moved by `du`, `dv` along the surface to first order:
    /// `p + du·∂p/∂u + dv·∂p/∂v`, `n + du·∂n/∂u + dv·∂n/∂v`, `uv + (du, dv)` (the shift
    /// used by finite differences in [`crate::bump`]).
    #[must_use]
    pub fn shifted(&self, du: f32, dv: f32) -> Self {
        let mut c = *self;
        c.p = add(add(self.p, scale(self.dpdu, du)), scale(self.dpdv, dv));
        c.n = add(add(self.n, scale(self.dndu, du)), scale(self.dndv, dv));
        c.uv = [self.uv[0] + du, self.uv[1] + dv];
        c
    }
}
