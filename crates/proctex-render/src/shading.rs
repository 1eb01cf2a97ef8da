//! The material interface: what a texture returns at a hit, and the Phong model it feeds.
//!
//! A [`SurfaceShader`] is called once per hit with a [`ShadingContext`] — the pbrt-style
//! evaluation context: object- and world-space point, normals, the shape's `(u, v)` with
//! `∂p/∂u`, `∂p/∂v`, and the screen-space footprint from ray differentials (`∂p/∂x`,
//! `∂p/∂y`, `∂u/∂x`, `∂v/∂x`, `∂u/∂y`, `∂v/∂y`; pbrt 4th ed., §10.1.1). It returns a
//! [`SurfaceSample`]: linear RGB colour, the Phong weights `kD`, `kS`, the exponent `h` and
//! optionally a perturbed normal. Alternatively the shader supplies a height (bump) field
//! through [`SurfaceShader::height`], which the renderer differentiates (see
//! [`mod@crate::render`]).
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
//! A material from a texture graph implements the trait; the height hook gives bump
//! mapping for free:
//!
//! ```
//! use proctex_render::{ShadingContext, SurfaceSample, SurfaceShader, Vec3};
//! /// Stripes along x in object space, with grooves between them.
//! struct Stripes;
//! impl SurfaceShader for Stripes {
//!     fn shade(&self, ctx: &ShadingContext) -> SurfaceSample {
//!         let on = (ctx.p_object.x * 4.0).floor().rem_euclid(2.0) == 0.0;
//!         let colour = if on { Vec3::new(0.9, 0.8, 0.2) } else { Vec3::splat(0.1) };
//!         SurfaceSample::new(colour, 0.8, 0.3, 40.0)
//!     }
//!     fn height(&self, ctx: &ShadingContext) -> Option<f64> {
//!         Some(0.01 * (ctx.p_object.x * 8.0 * std::f64::consts::PI).sin())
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

use proctex_fields::Field;

use crate::math::Vec3;

/// Everything a shader may read at a hit. Directions are world space and unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingContext {
    /// Hit point in the object's own space (for solid textures that move with the object).
    pub p_object: Vec3,
    /// Hit point in world space.
    pub p_world: Vec3,
    /// Geometric normal, turned to face the viewer.
    pub n_geometric: Vec3,
    /// Shading normal (interpolated vertex normals on meshes), on the viewer's side.
    pub n_shading: Vec3,
    /// Direction from the hit towards the viewer.
    pub wo: Vec3,
    /// Surface parameters of the shape's natural parameterisation.
    pub uv: [f64; 2],
    /// `∂p/∂u` in world space.
    pub dpdu: Vec3,
    /// `∂p/∂v` in world space.
    pub dpdv: Vec3,
    /// `∂p/∂x`: world-space change of the hit point per sample step in x (0 without
    /// differentials).
    pub dpdx: Vec3,
    /// `∂p/∂y`: world-space change of the hit point per sample step in y.
    pub dpdy: Vec3,
    /// `∂u/∂x`.
    pub dudx: f64,
    /// `∂v/∂x`.
    pub dvdx: f64,
    /// `∂u/∂y`.
    pub dudy: f64,
    /// `∂v/∂y`.
    pub dvdy: f64,
    /// Index of the object in the scene.
    pub object: usize,
}

impl ShadingContext {
    /// A context at world point `p` (also used as the object point) with normal `n` and no
    /// footprint — for tests and for evaluating a shader outside the renderer.
    #[must_use]
    pub fn at_point(p: Vec3, n: Vec3) -> Self {
        ShadingContext {
            p_object: p,
            p_world: p,
            n_geometric: n,
            n_shading: n,
            wo: n,
            uv: [0.0, 0.0],
            dpdu: Vec3::ZERO,
            dpdv: Vec3::ZERO,
            dpdx: Vec3::ZERO,
            dpdy: Vec3::ZERO,
            dudx: 0.0,
            dvdx: 0.0,
            dudy: 0.0,
            dvdy: 0.0,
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

    /// The bump height `B` at the hit (a displacement along the normal, + outwards, in world
    /// units), or `None` for no bump. The renderer differentiates it by forward differences
    /// along `u` and `v` (Blinn 1978; pbrt-v4 §10.5.3).
    fn height(&self, ctx: &ShadingContext) -> Option<f64> {
        let _ = ctx;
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
/// With `filter` on, the checker is box-filtered over the pixel footprint (the
/// closed-form integral of pbrt 3rd ed., §10.5.1): with `s = u·scale`,
/// `Δs = scale · max(|∂u/∂x|, |∂u/∂y|)` and `I(x) = ⌊x/2⌋ + 2 max(x/2 − ⌊x/2⌋ − ½, 0)` (the
/// integral of the odd-column indicator), the odd fraction along s is
/// `f_s = (I(s + Δs) − I(s − Δs)) / 2Δs`, likewise `f_t`, and the odd-square fraction is
/// `f_s + f_t − 2 f_s f_t`. The colour is `a + (b − a) ·` that fraction, so distant squares
/// blend to grey instead of aliasing.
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

/// `∫₀ˣ odd(t) dt` for the indicator of odd unit intervals.
fn odd_integral(x: f64) -> f64 {
    let h = (x * 0.5).floor();
    h + 2.0 * (x * 0.5 - h - 0.5).max(0.0)
}

impl SurfaceShader for Checker {
    fn shade(&self, ctx: &ShadingContext) -> SurfaceSample {
        let s = ctx.uv[0] * self.scale;
        let t = ctx.uv[1] * self.scale;
        let ds = self.scale * ctx.dudx.abs().max(ctx.dudy.abs());
        let dt = self.scale * ctx.dvdx.abs().max(ctx.dvdy.abs());
        let point = |s: f64, t: f64| {
            let i = s.floor() + t.floor();
            if i.rem_euclid(2.0) >= 1.0 {
                1.0
            } else {
                0.0
            }
        };
        let within = (s - ds).floor() == (s + ds).floor() && (t - dt).floor() == (t + dt).floor();
        let odd = if !self.filter || within || !(ds.is_finite() && dt.is_finite()) {
            point(s, t)
        } else {
            let frac = |c: f64, d: f64| {
                if d > 0.0 {
                    (odd_integral(c + d) - odd_integral(c - d)) / (2.0 * d)
                } else {
                    point(c, 0.0)
                }
            };
            let (fs, ft) = (frac(s, ds), frac(t, dt));
            fs + ft - 2.0 * fs * ft
        };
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

fn eval_at<F: Field>(f: &F, p: Vec3, s: f64) -> f64 {
    let q = p * s;
    f64::from(f.eval(q.x as f32, q.y as f32, q.z as f32, 0.0))
}

impl<F: Field, G: Field> SurfaceShader for SolidTexture<F, G> {
    fn shade(&self, ctx: &ShadingContext) -> SurfaceSample {
        let v = self.offset + self.gain * eval_at(&self.field, ctx.p_object, self.scale);
        SurfaceSample::new(self.low.lerp(self.high, v), self.kd, self.ks, self.h)
    }
    fn height(&self, ctx: &ShadingContext) -> Option<f64> {
        let (g, a) = self.bump.as_ref()?;
        Some(a * eval_at(g, ctx.p_object, self.scale))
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
    fn height(&self, ctx: &ShadingContext) -> Option<f64> {
        Some(self.amplitude * eval_at(&self.field, ctx.p_object, self.scale))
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

    #[test]
    fn filtered_checker_averages_over_the_footprint() {
        let mut ctx = ShadingContext::at_point(Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0));
        ctx.uv = [1.3, 0.2];
        // No footprint: the point sample (odd square).
        assert_eq!(checker(true).shade(&ctx).colour, Vec3::ONE);
        // A footprint inside the square changes nothing.
        ctx.dudx = 0.1;
        ctx.dvdy = 0.1;
        assert_eq!(checker(true).shade(&ctx).colour, Vec3::ONE);
        // Along u only, [0.8, 1.8] is 0.8 odd; t = 0.5 lies in an even row.
        ctx.uv = [1.3, 0.5];
        ctx.dudx = 0.5;
        ctx.dvdy = 0.0;
        let c = checker(true).shade(&ctx).colour.x;
        assert!((c - 0.8).abs() < 1e-12, "{c}");
        // A huge footprint blends to the mean.
        ctx.dudx = 100.0;
        ctx.dvdy = 100.0;
        let c = checker(true).shade(&ctx).colour.x;
        assert!((c - 0.5).abs() < 0.02, "{c}");
        // Unfiltered, the same context point-samples (⌊1.3⌋ + ⌊0.5⌋ is odd).
        assert_eq!(checker(false).shade(&ctx).colour, Vec3::ONE);
    }
}
