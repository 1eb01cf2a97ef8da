//! The material interface: what a texture returns at a hit, and the Phong model it feeds.
//!
//! A [`SurfaceShader`] is called once per hit with a [`ShadingContext`]: the texture layer's
//! [`TextureEvalContext`] of the hit in the object's own space (pbrt-v4's
//! `TextureEvalContext`: point, normal, the shape's `(u, v)` with `∂p/∂u`, `∂p/∂v`, and the
//! screen-space footprint from ray differentials, `∂p/∂x`, `∂p/∂y`, `∂u/∂x`, …; pbrt 4th ed.,
//! §10.1.1), plus the world-space geometry the renderer lights with. It returns a
//! [`SurfaceSample`]: linear RGB colour, the Phong weights `kD`, `kS`, the exponent `h` and
//! optionally a perturbed normal. Alternatively the shader supplies a height (bump) field
//! through [`SurfaceShader::height`], a texture-layer [`HeightField`] that the renderer
//! hands to [`proctex_textures::bump`] (see [`mod@crate::render`]).
//!
//! # Phong model
//! For a light of colour `L` in unit direction `l`, unit normal `n`, unit view direction
//! `v` and reflected light direction `r = 2(n·l)n − l` (B. T. Phong, "Illumination for
//! computer generated pictures", CACM 18(6), 1975):
//!
//! ```text
//! I = ambient ⊙ colour + Σ_lights vis · L ⊙ (kD · colour · max(0, n·l) + kS · max(0, r·v)^h)
//! ```
//!
//! The specular term is white (the light's colour), as in Phong's paper.
//!
//! A material from a texture graph implements the trait; a height field gives bump mapping
//! for free:
//!
//! ```
//! use proctex_render::{ShadingContext, SurfaceSample, SurfaceShader, Vec3};
//! use proctex_textures::{bump::HeightField, context::TextureEvalContext};
//! /// Stripes along x in object space, with grooves between them.
//! struct Stripes;
//! impl SurfaceShader for Stripes {
//!     fn shade(&self, ctx: &ShadingContext) -> SurfaceSample {
//!         let on = (ctx.texture.p[0] * 4.0).floor().rem_euclid(2.0) == 0.0;
//!         let colour = if on { Vec3::new(0.9, 0.8, 0.2) } else { Vec3::splat(0.1) };
//!         SurfaceSample::new(colour, 0.8, 0.3, 40.0)
//!     }
//!     fn height(&self) -> Option<&dyn HeightField> {
//!         Some(self)
//!     }
//! }
//! impl HeightField for Stripes {
//!     fn height(&self, ctx: &TextureEvalContext) -> f32 {
//!         0.01 * (ctx.p[0] * 8.0 * std::f32::consts::PI).sin()
//!     }
//! }
//! let s = Stripes.shade(&ShadingContext::at_point(Vec3::new(0.1, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)));
//! assert_eq!(s.colour, Vec3::new(0.9, 0.8, 0.2));
//! ```
//!
//! ```
//! use proctex_render::{Phong, ShadingContext, SurfaceShader, Vec3};
//! let red = Phong::new(Vec3::new(0.8, 0.1, 0.1), 0.9, 0.3, 40.0);
//! let s = red.shade(&ShadingContext::at_point(Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0)));
//! assert_eq!(s.kd, 0.9);
//! ```

use proctex_fields::patterns::{FilteredChecker, FilteredPattern};
use proctex_fields::Field;
use proctex_textures::bump::HeightField;
use proctex_textures::context::TextureEvalContext;

use crate::math::Vec3;

/// Everything a shader may read at a hit: what a texture reads, in the object's own space,
/// and the world-space geometry. Directions are unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingContext {
    /// The hit as the texture layer sees it, in object space (solid textures move with the
    /// object): point `p`, shading normal `n` (on the viewer's side; the inverse transform
    /// of the world normal, exact in direction for rotations, translations and uniform
    /// scales), `uv` of the shape's natural parameterisation with `∂p/∂u`, `∂p/∂v`, and the
    /// footprint of one sample step: `∂p/∂x`, `∂p/∂y` (0 without differentials), `∂u/∂x`,
    /// `∂v/∂x`, `∂u/∂y`, `∂v/∂y`.
    pub texture: TextureEvalContext,
    /// Hit point in world space.
    pub p_world: Vec3,
    /// Geometric normal, turned to face the viewer.
    pub n_geometric: Vec3,
    /// Shading normal (interpolated vertex normals on meshes), on the viewer's side.
    pub n_shading: Vec3,
    /// Direction from the hit towards the viewer.
    pub wo: Vec3,
    /// `∂p/∂u` in world space.
    pub dpdu: Vec3,
    /// `∂p/∂v` in world space.
    pub dpdv: Vec3,
    /// `∂p/∂x`: world-space change of the hit point per sample step in x (0 without
    /// differentials).
    pub dpdx: Vec3,
    /// `∂p/∂y`: world-space change of the hit point per sample step in y.
    pub dpdy: Vec3,
    /// Index of the object in the scene.
    pub object: usize,
}

impl ShadingContext {
    /// A context at world point `p` (also the object point) with normal `n` and no
    /// footprint — for tests and for evaluating a shader outside the renderer.
    #[must_use]
    pub fn at_point(p: Vec3, n: Vec3) -> Self {
        ShadingContext {
            texture: TextureEvalContext::at_point(p.to_f32(), n.to_f32()),
            p_world: p,
            n_geometric: n,
            n_shading: n,
            wo: n,
            dpdu: Vec3::ZERO,
            dpdv: Vec3::ZERO,
            dpdx: Vec3::ZERO,
            dpdy: Vec3::ZERO,
            object: 0,
        }
    }
}

/// What a shader returns: the inputs of the Phong model at one hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceSample {
    /// Surface colour, linear RGB.
    pub colour: Vec3,
    /// Diffuse weight `kD`.
    pub kd: f64,
    /// Specular weight `kS`.
    pub ks: f64,
    /// Phong exponent `h` (shininess).
    pub h: f64,
    /// A perturbed world-space shading normal (need not be unit length), overriding any
    /// height from [`SurfaceShader::height`].
    pub normal: Option<Vec3>,
}

impl SurfaceSample {
    /// A sample with no normal perturbation.
    #[must_use]
    pub const fn new(colour: Vec3, kd: f64, ks: f64, h: f64) -> Self {
        SurfaceSample {
            colour,
            kd,
            ks,
            h,
            normal: None,
        }
    }
}

/// A material: evaluated at each hit, it supplies colour, `kD`, `kS`, `h` and optionally a
/// bump. Implementations must be deterministic functions of the context.
pub trait SurfaceShader: Send + Sync {
    /// The Phong inputs at the hit.
    fn shade(&self, ctx: &ShadingContext) -> SurfaceSample;

    /// The bump height field `B` (a displacement along the normal, + outwards, in world
    /// units), read at the hit's object-space [`TextureEvalContext`], or `None` for no bump.
    /// The renderer bump-maps with [`proctex_textures::bump::bump`]: central differences
    /// along `u` and `v` over half the pixel footprint, or the field's own gradient
    /// (Blinn 1978; pbrt-v4 §10.5.3).
    fn height(&self) -> Option<&dyn HeightField> {
        None
    }
}

/// A constant Phong material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phong {
    /// The sample returned everywhere.
    pub sample: SurfaceSample,
}

impl Phong {
    /// A constant material of the given colour and Phong parameters.
    #[must_use]
    pub const fn new(colour: Vec3, kd: f64, ks: f64, h: f64) -> Self {
        Phong {
            sample: SurfaceSample::new(colour, kd, ks, h),
        }
    }
}

impl SurfaceShader for Phong {
    fn shade(&self, _ctx: &ShadingContext) -> SurfaceSample {
        self.sample
    }
}

/// A 2D checkerboard over the shape's `(u, v)`: colour `a` where
/// `⌊u·scale⌋ + ⌊v·scale⌋` is even, `b` where it is odd.
///
/// With `filter` on, the board is [`FilteredChecker`] — box-filtered in closed form over the
/// sample's footprint (pbrt 3rd ed., §10.5.1): a square box whose half-side is the largest
/// of `|∂u/∂x|`, `|∂u/∂y|`, `|∂v/∂x|`, `|∂v/∂y|` — and the colour is `a + (b − a) ·` the
/// odd-square fraction, so distant squares blend to grey instead of aliasing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checker {
    /// Colour of the even squares.
    pub a: Vec3,
    /// Colour of the odd squares.
    pub b: Vec3,
    /// Squares per unit of `u` and `v`.
    pub scale: f64,
    /// `kD`.
    pub kd: f64,
    /// `kS`.
    pub ks: f64,
    /// `h`.
    pub h: f64,
    /// Box-filter over the footprint (antialiased) instead of point sampling.
    pub filter: bool,
}

impl SurfaceShader for Checker {
    fn shade(&self, ctx: &ShadingContext) -> SurfaceSample {
        let t = &ctx.texture;
        let half = t
            .dudx
            .abs()
            .max(t.dudy.abs())
            .max(t.dvdx.abs())
            .max(t.dvdy.abs());
        let width = if self.filter && half.is_finite() {
            2.0 * half
        } else {
            0.0
        };
        let board = FilteredChecker {
            frequency: self.scale as f32,
            dims: 2,
        };
        let odd = f64::from(board.eval_filtered([t.uv[0], t.uv[1], 0.0, 0.0], width));
        let colour = if odd == 0.0 {
            self.a
        } else if odd == 1.0 {
            self.b
        } else {
            self.a.lerp(self.b, odd)
        };
        SurfaceSample::new(colour, self.kd, self.ks, self.h)
    }
}

/// A solid texture: a scalar [`Field`] evaluated at the object-space hit point, mapped to a
/// colour by a linear ramp, with an optional bump from a second field.
///
/// `colour = low + (high − low) · (offset + gain · F(s · p_object))` (not clamped), and, with
/// a bump field `G` and amplitude `a`, `B(p) = a · G(s · p_object)`.
pub struct SolidTexture<F, G = F> {
    /// The colour field `F`.
    pub field: F,
    /// Colour at ramp value 0.
    pub low: Vec3,
    /// Colour at ramp value 1.
    pub high: Vec3,
    /// Ramp offset.
    pub offset: f64,
    /// Ramp gain.
    pub gain: f64,
    /// Domain scale `s` applied to the point before evaluation.
    pub scale: f64,
    /// `kD`.
    pub kd: f64,
    /// `kS`.
    pub ks: f64,
    /// `h`.
    pub h: f64,
    /// The bump field `G` and its amplitude `a`.
    pub bump: Option<(G, f64)>,
}

impl<F: Field> SolidTexture<F, F> {
    /// A grey ramp `0.5 + 0.5·F` with `kD = 0.8`, `kS = 0.2`, `h = 30` and no bump.
    #[must_use]
    pub fn grey(field: F) -> Self {
        SolidTexture {
            field,
            low: Vec3::ZERO,
            high: Vec3::ONE,
            offset: 0.5,
            gain: 0.5,
            scale: 1.0,
            kd: 0.8,
            ks: 0.2,
            h: 30.0,
            bump: None,
        }
    }
}

/// `F(s · p)` at the object-space point `p`.
fn eval_at<F: Field>(f: &F, p: [f32; 3], s: f64) -> f64 {
    let q = p.map(|c| (f64::from(c) * s) as f32);
    f64::from(f.eval(q[0], q[1], q[2], 0.0))
}

impl<F: Field, G: Field> SurfaceShader for SolidTexture<F, G> {
    fn shade(&self, ctx: &ShadingContext) -> SurfaceSample {
        let v = self.offset + self.gain * eval_at(&self.field, ctx.texture.p, self.scale);
        SurfaceSample::new(self.low.lerp(self.high, v), self.kd, self.ks, self.h)
    }
    fn height(&self) -> Option<&dyn HeightField> {
        self.bump.as_ref().map(|_| self as &dyn HeightField)
    }
}

impl<F: Field, G: Field> HeightField for SolidTexture<F, G> {
    fn height(&self, ctx: &TextureEvalContext) -> f32 {
        self.bump
            .as_ref()
            .map_or(0.0, |(g, a)| (a * eval_at(g, ctx.p, self.scale)) as f32)
    }
}

/// Wraps a shader and adds a bump height from a closure-free [`Field`]:
/// `B = amplitude · G(scale · p_object)`; all other outputs come from the inner shader.
pub struct WithBump<S, G> {
    /// The shader whose colour and Phong parameters are used.
    pub inner: S,
    /// The height field `G`.
    pub field: G,
    /// Amplitude `a`.
    pub amplitude: f64,
    /// Domain scale.
    pub scale: f64,
}

impl<S: SurfaceShader, G: Field> SurfaceShader for WithBump<S, G> {
    fn shade(&self, ctx: &ShadingContext) -> SurfaceSample {
        self.inner.shade(ctx)
    }
    fn height(&self) -> Option<&dyn HeightField> {
        Some(self)
    }
}

impl<S: SurfaceShader, G: Field> HeightField for WithBump<S, G> {
    fn height(&self, ctx: &TextureEvalContext) -> f32 {
        (self.amplitude * eval_at(&self.field, ctx.p, self.scale)) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker(filter: bool) -> Checker {
        Checker {
            a: Vec3::ZERO,
            b: Vec3::ONE,
            scale: 1.0,
            kd: 1.0,
            ks: 0.0,
            h: 1.0,
            filter,
        }
    }

    /// The grey level of the filtered checker at `uv` with footprint `(∂u/∂x, ∂v/∂y)`.
    fn grey(filter: bool, uv: [f32; 2], dudx: f32, dvdy: f32) -> f64 {
        let mut ctx = ShadingContext::at_point(Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0));
        ctx.texture.uv = uv;
        ctx.texture.dudx = dudx;
        ctx.texture.dvdy = dvdy;
        checker(filter).shade(&ctx).colour.x
    }

    #[test]
    fn filtered_checker_averages_over_the_footprint() {
        let close = |c: f64, want: f64| assert!((c - want).abs() < 1e-6, "{c} vs {want}");
        // No footprint: the point sample (odd square), exactly.
        assert_eq!(grey(true, [1.3, 0.2], 0.0, 0.0), 1.0);
        // A footprint inside the odd square keeps it.
        close(grey(true, [1.3, 0.2], 0.1, 0.1), 1.0);
        // Half-side 0.5 at (1.3, 1.5): u spans [0.8, 1.8] (0.8 odd), v spans [1, 2] (all
        // odd), so the odd-square fraction is 0.8 + 1 − 2·0.8 = 0.2.
        close(grey(true, [1.3, 1.5], 0.5, 0.0), 0.2);
        // A huge footprint blends to the mean.
        let c = grey(true, [1.3, 1.5], 100.0, 100.0);
        assert!((c - 0.5).abs() < 0.02, "{c}");
        // Unfiltered, the same point is sampled (⌊1.3⌋ + ⌊1.5⌋ is even).
        assert_eq!(grey(false, [1.3, 1.5], 100.0, 100.0), 0.0);
    }
}
