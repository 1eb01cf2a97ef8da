//! Bump mapping: a scalar height `B` displaces the surface along its normal and the
//! shading normal follows the displaced surface (Blinn, "Simulation of wrinkled
//! surfaces", SIGGRAPH 1978; pbrt-v4 §10.5.3 "Bump Mapping").
//!
//! With the surface `P(u, v)`, its normal `N = ∂P/∂u × ∂P/∂v` and `N̂ = N/|N|`,
//!
//! ```text
//! P'(u, v) = P + B·N̂
//! ∂P'/∂u ≈ ∂P/∂u + (∂B/∂u)·N̂ + B·∂N̂/∂u
//! ∂P'/∂v ≈ ∂P/∂v + (∂B/∂v)·N̂ + B·∂N̂/∂v
//! N'     = ∂P'/∂u × ∂P'/∂v, normalised and turned to the side of N
//! ```
//!
//! (`∂N̂/∂u` is taken as the context's `∂n/∂u`, exact for a unit-length normal field; the
//! term is dropped when the context has none, as pbrt does for flat surfaces.)
//!
//! # Partial derivatives of B
//! - **Analytic** when the height supplies them ([`HeightField::gradient`]): a solid height
//!   with a world gradient `∇B` gives `∂B/∂u = ∇B·∂P/∂u`; a table gives the derivatives of its
//!   interpolant ([`proctex_tables::Sample`]).
//! - **Central differences** otherwise: `∂B/∂u ≈ (B(u + δ) − B(u − δ))/(2δ)`, where the shifted
//!   context moves `p`, `n` and `uv` to first order ([`TextureEvalContext::shifted`]). The
//!   step is `δ = ½(|∂u/∂x| + |∂u/∂y|)` (half the pixel footprint, pbrt's choice) and
//!   [`DEFAULT_STEP`] when the context has no footprint; [`BumpOptions::step`] overrides it.
//!   Tables are read through their wrap mode, so a [`proctex_tables::Wrap::Repeat`] table is
//!   differenced across its seam as if it were tiled.

use crate::context::TextureEvalContext;
use crate::vector::{add, cross, dot, normalize, scale, Vec3};
use proctex_fields::Field;
use proctex_tables::TableSampler;

/// Step (in `u` and `v` units) of the central differences when the context has no footprint.
pub const DEFAULT_STEP: f32 = 1.0 / 1024.0;

/// A scalar height `B` over shading contexts (positive outwards).
pub trait HeightField: Send + Sync {
    /// `B` at the context.
    fn height(&self, ctx: &TextureEvalContext) -> f32;
    /// `(∂B/∂u, ∂B/∂v)` when the height can give them analytically; `None` (the default)
    /// makes [`bump`] use central differences.
    fn gradient(&self, ctx: &TextureEvalContext) -> Option<[f32; 2]> {
        let _ = ctx;
        None
    }
}

/// A solid height `B(p)` given as a closure over the point.
#[derive(Clone, Copy, Debug)]
pub struct SolidHeight<F> {
    /// `B(p)`.
    pub f: F,
}

impl<F: Fn(Vec3) -> f32 + Send + Sync> HeightField for SolidHeight<F> {
    fn height(&self, ctx: &TextureEvalContext) -> f32 {
        (self.f)(ctx.p)
    }
}

/// A solid height `B(p)` with its world-space gradient `∇B(p)`; `∂B/∂u = ∇B·∂P/∂u`.
#[derive(Clone, Copy, Debug)]
pub struct SolidHeightWithGradient<F, G> {
    /// `B(p)`.
    pub f: F,
    /// `∇B(p)`.
    pub gradient: G,
}

impl<F, G> HeightField for SolidHeightWithGradient<F, G>
where
    F: Fn(Vec3) -> f32 + Send + Sync,
    G: Fn(Vec3) -> Vec3 + Send + Sync,
{
    fn height(&self, ctx: &TextureEvalContext) -> f32 {
        (self.f)(ctx.p)
    }
    fn gradient(&self, ctx: &TextureEvalContext) -> Option<[f32; 2]> {
        let g = (self.gradient)(ctx.p);
        Some([dot(g, ctx.dpdu), dot(g, ctx.dpdv)])
    }
}

/// A height `B(u, v)` over the surface parameters, given as a closure.
#[derive(Clone, Copy, Debug)]
pub struct UvHeight<F> {
    /// `B(u, v)`.
    pub f: F,
}

impl<F: Fn(f32, f32) -> f32 + Send + Sync> HeightField for UvHeight<F> {
    fn height(&self, ctx: &TextureEvalContext) -> f32 {
        (self.f)(ctx.uv[0], ctx.uv[1])
    }
}

/// A noise or pattern [`Field`] as a solid height: `B(p) = amplitude·field(p, t)`.
#[derive(Clone, Copy, Debug)]
pub struct FieldHeight<F> {
    /// The field.
    pub field: F,
    /// Scale of the height.
    pub amplitude: f32,
}

impl<F: Field> HeightField for FieldHeight<F> {
    fn height(&self, ctx: &TextureEvalContext) -> f32 {
        self.amplitude * self.field.eval(ctx.p[0], ctx.p[1], ctx.p[2], ctx.time)
    }
}

/// A height table read at the context's `uv`: `B = amplitude·table(u, v)[channel]`, with the
/// analytic derivatives of the interpolant (none for nearest, whose derivative is 0 almost
/// everywhere; central differences are used then).
#[derive(Clone, Debug)]
pub struct TableHeight {
    /// The interpolated table.
    pub sampler: TableSampler,
    /// Channel read (clamped to the table's channels).
    pub channel: usize,
    /// Scale of the height.
    pub amplitude: f32,
    /// Use the interpolant's derivatives (`true`) or central differences (`false`).
    pub analytic: bool,
}

impl TableHeight {
    /// Height from channel 0 of `sampler`, amplitude 1, analytic derivatives.
    #[must_use]
    pub fn new(sampler: TableSampler) -> Self {
        TableHeight {
            sampler,
            channel: 0,
            amplitude: 1.0,
            analytic: true,
        }
    }
    fn channel(&self) -> usize {
        self.channel.min(self.sampler.channels() - 1)
    }
}

impl HeightField for TableHeight {
    fn height(&self, ctx: &TextureEvalContext) -> f32 {
        self.amplitude * self.sampler.eval(ctx.uv[0], ctx.uv[1])[self.channel()]
    }
    fn gradient(&self, ctx: &TextureEvalContext) -> Option<[f32; 2]> {
        if !self.analytic || self.sampler.interpolation() == proctex_tables::Interpolation::Nearest
        {
            return None;
        }
        let s = self.sampler.eval_with_derivatives(ctx.uv[0], ctx.uv[1]);
        let c = self.channel();
        Some([self.amplitude * s.du[c], self.amplitude * s.dv[c]])
    }
}

/// Options of [`bump_with`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BumpOptions {
    /// Central-difference step in `u`/`v` units; `None` for the footprint rule.
    pub step: Option<f32>,
    /// Use central differences even when the height has an analytic gradient.
    pub force_differences: bool,
}

/// The displaced surface at a context.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bumped {
    /// `P' = P + B·N̂`.
    pub p: Vec3,
    /// The unit shading normal of `P'`.
    pub n: Vec3,
    /// `∂P'/∂u`.
    pub dpdu: Vec3,
    /// `∂P'/∂v`.
    pub dpdv: Vec3,
    /// `B`.
    pub height: f32,
    /// `(∂B/∂u, ∂B/∂v)` as used.
    pub height_gradient: [f32; 2],
}

/// The central-difference step at `ctx` (see the module documentation).
#[must_use]
pub fn difference_step(ctx: &TextureEvalContext, dv_axis: bool) -> f32 {
    let d = if dv_axis {
        0.5 * (ctx.dvdx.abs() + ctx.dvdy.abs())
    } else {
        0.5 * (ctx.dudx.abs() + ctx.dudy.abs())
    };
    if d > 0.0 && d.is_finite() {
        d
    } else {
        DEFAULT_STEP
    }
}

/// Bump mapping with the default options.
///
/// ```
/// use proctex_textures::{bump::{bump, UvHeight}, context::TextureEvalContext};
/// // B = 0.1·u on the plane z = 0: the normal tilts against +u.
/// let h = UvHeight { f: |u: f32, _v: f32| 0.1 * u };
/// let b = bump(&h, &TextureEvalContext::on_plane([0.5, 0.5, 0.0], 0.0));
/// let want = [-0.1, 0.0, 1.0].map(|c: f32| c / 1.01f32.sqrt());
/// assert!((0..3).all(|k| (b.n[k] - want[k]).abs() < 1e-4));
/// ```
#[must_use]
pub fn bump(height: &dyn HeightField, ctx: &TextureEvalContext) -> Bumped {
    bump_with(height, ctx, BumpOptions::default())
}

/// Bump mapping: the displaced point and its shading normal (module documentation).
/// A context with no usable normal takes `∂p/∂u × ∂p/∂v`; with neither, `+z`.
#[must_use]
pub fn bump_with(height: &dyn HeightField, ctx: &TextureEvalContext, opt: BumpOptions) -> Bumped {
    let n_geo = normalize(ctx.n)
        .or_else(|| normalize(cross(ctx.dpdu, ctx.dpdv)))
        .unwrap_or([0.0, 0.0, 1.0]);
    let b = finite(height.height(ctx));
    let analytic = if opt.force_differences {
        None
    } else {
        height.gradient(ctx)
    };
    let grad = match analytic {
        Some(g) => g.map(finite),
        None => {
            let step = |dv| match opt.step {
                Some(s) if s > 0.0 && s.is_finite() => s,
                _ => difference_step(ctx, dv),
            };
            let (su, sv) = (step(false), step(true));
            let bu = (height.height(&ctx.shifted(su, 0.0)) - height.height(&ctx.shifted(-su, 0.0)))
                / (2.0 * su);
            let bv = (height.height(&ctx.shifted(0.0, sv)) - height.height(&ctx.shifted(0.0, -sv)))
                / (2.0 * sv);
            [finite(bu), finite(bv)]
        }
    };
    let dpdu = add(add(ctx.dpdu, scale(n_geo, grad[0])), scale(ctx.dndu, b));
    let dpdv = add(add(ctx.dpdv, scale(n_geo, grad[1])), scale(ctx.dndv, b));
    let n = match normalize(cross(dpdu, dpdv)) {
        Some(n) if dot(n, n_geo) < 0.0 => scale(n, -1.0),
        Some(n) => n,
        None => n_geo,
    };
    Bumped {
        p: add(ctx.p, scale(n_geo, b)),
        n,
        dpdu,
        dpdv,
        height: b,
        height_gradient: grad,
    }
}

fn finite(x: f32) -> f32 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}
