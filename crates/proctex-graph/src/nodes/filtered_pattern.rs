//! Antialiased patterns (proctex_fields::patterns): each evaluated as the mean over a box.
//! Point-sampled, the box has the side of the `footprint` parameter (texture units; 0 gives
//! the exact point value); under an evaluation footprint (a render's pixel, a ray's
//! differentials) its side is `hypot(footprint, w)` with `w` the footprint at the node's
//! points — the two boxes convolved, matched in variance.

use std::sync::Arc;

use proctex_fields::patterns::{
    run_filtered, Bricks, Dots, Filtered, FilteredChecker, FilteredPattern, FilteredStripes,
    LinearGradient, RadialGradient, SphericalGradient, Star,
};
use proctex_fields::Points;

use crate::compile::NodeCtx;
use crate::error::GraphError;
use crate::program::{ValReg, VaryingFilter};
use crate::registry::{NodeSpec, OutputRule, ParamSpec, RangeRule};

const FOOTPRINT: ParamSpec = ParamSpec::number(
    "footprint",
    0.0,
    1.0e6,
    0.0,
    "box filter width in texture units (0: point sampling); a render or preview with \
     footprints widens it to hypot(footprint, pixel footprint)",
);

const SAMPLES: ParamSpec = ParamSpec::integer(
    "samples",
    1,
    16,
    4,
    "sub-samples per axis when the footprint is supersampled",
);

fn filtered<P>(ctx: &mut NodeCtx<'_, '_>, pattern: P) -> Result<ValReg, GraphError>
where
    P: FilteredPattern + Clone + std::fmt::Debug + 'static,
{
    let width = ctx.number("footprint")?;
    let varying = Arc::new(PerPoint(pattern.clone()));
    Ok(ctx.filtered(Filtered { pattern, width }, varying, width))
}

/// A pattern filtered over a box of its own side per point ([`run_filtered`]).
#[derive(Debug)]
struct PerPoint<P>(P);

impl<P: FilteredPattern + std::fmt::Debug> VaryingFilter for PerPoint<P> {
    fn eval_widths(&self, p: Points<'_>, widths: &[f32], out: &mut [f32]) {
        run_filtered(&self.0, p, widths, out);
    }
}

fn samples(ctx: &NodeCtx<'_, '_>) -> Result<usize, GraphError> {
    Ok(ctx.integer("samples")?.clamp(1, 16) as usize)
}

fn vec3(ctx: &NodeCtx<'_, '_>, key: &str) -> Result<[f32; 3], GraphError> {
    let v = ctx.vector(key)?;
    Ok([
        v.first().copied().unwrap_or(0.0),
        v.get(1).copied().unwrap_or(0.0),
        v.get(2).copied().unwrap_or(0.0),
    ])
}

pub(crate) static CHECKER_AA: NodeSpec = NodeSpec {
    name: "checker_aa",
    family: "patterns",
    summary: "box-filtered checkerboard (closed form)",
    doc: "The checkerboard (⌊f·x⌋ + ⌊f·y⌋ [+ ⌊f·z⌋]) mod 2 averaged over the footprint: per \
          axis c̄ = (I(t + h) − I(t − h)) / 2h with I(t) = ⌊t/2⌋ + max(0, t − 2⌊t/2⌋ − 1), \
          combined as a + b − 2ab. pbrt-v4 §10.5.",
    params: &[
        ParamSpec::number("frequency", 0.0, 1.0e6, 8.0, "squares per unit length"),
        ParamSpec::integer(
            "dimensions",
            2,
            3,
            2,
            "2 = squares in (x, y); 3 = cubes in (x, y, z)",
        ),
        FOOTPRINT,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let p = FilteredChecker {
            frequency: ctx.number("frequency")?,
            dims: ctx.integer("dimensions")?.clamp(2, 3) as usize,
        };
        filtered(ctx, p)
    },
};

pub(crate) static STRIPES_AA: NodeSpec = NodeSpec {
    name: "stripes_aa",
    family: "patterns",
    summary: "box-filtered square stripes along a direction (closed form)",
    doc: "[frac(f·p·d) < duty] averaged over the footprint along d: \
          (I(t + h) − I(t − h)) / 2h with I(t) = ⌊t⌋·duty + min(frac t, duty).",
    params: &[
        ParamSpec::number("frequency", 0.0, 1.0e6, 8.0, "stripes per unit length"),
        ParamSpec::vector(
            "direction",
            -1.0e6,
            1.0e6,
            &[1.0, 0.0, 0.0],
            "direction the stripes vary along",
        ),
        ParamSpec::number("duty", 0.0, 1.0, 0.5, "fraction of each period that is 1"),
        FOOTPRINT,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let p = FilteredStripes {
            frequency: ctx.number("frequency")?,
            dir: vec3(ctx, "direction")?,
            duty: ctx.number("duty")?,
        };
        filtered(ctx, p)
    },
};

pub(crate) static STAR: NodeSpec = NodeSpec {
    name: "star",
    family: "patterns",
    summary: "n-pointed stars, one per cell (supersampled)",
    doc: "Inside r ≤ size·(1 − s + s·q²), q = (1 + cos nθ)/2, θ from +y, in each cell of side \
          1/frequency; 1 inside, 0 outside.",
    params: &[
        ParamSpec::number("frequency", 0.0, 1.0e6, 4.0, "cells per unit length"),
        ParamSpec::integer("points", 2, 64, 5, "number of tips"),
        ParamSpec::number("size", 0.0, 1.0, 0.45, "outer radius in cell units"),
        ParamSpec::number("sharpness", 0.0, 1.0, 0.6, "0 = disc, 1 = thin spikes"),
        FOOTPRINT,
        SAMPLES,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let p = Star {
            frequency: ctx.number("frequency")?,
            points: ctx.integer("points")?.clamp(2, 64) as u32,
            size: ctx.number("size")?,
            sharpness: ctx.number("sharpness")?,
            samples: samples(ctx)?,
        };
        filtered(ctx, p)
    },
};

pub(crate) static DOTS: NodeSpec = NodeSpec {
    name: "dots",
    family: "patterns",
    summary: "round dots on a grid, odd rows optionally staggered (supersampled)",
    doc: "Inside |p − cell centre| ≤ radius (cell units); odd rows shifted by `stagger` cells.",
    params: &[
        ParamSpec::number("frequency", 0.0, 1.0e6, 8.0, "cells per unit length"),
        ParamSpec::number("radius", 0.0, 1.0, 0.3, "dot radius in cell units"),
        ParamSpec::number(
            "stagger",
            0.0,
            1.0,
            0.0,
            "shift of odd rows in cells (0.5: hexagonal-like packing)",
        ),
        FOOTPRINT,
        SAMPLES,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let p = Dots {
            frequency: ctx.number("frequency")?,
            radius: ctx.number("radius")?,
            stagger: ctx.number("stagger")?,
            samples: samples(ctx)?,
        };
        filtered(ctx, p)
    },
};

pub(crate) static BRICKS: NodeSpec = NodeSpec {
    name: "bricks",
    family: "patterns",
    summary: "bricks or tiles with mortar joints (closed form for tiles, else supersampled)",
    doc: "1 on a brick, 0 in the joints of width `mortar`; row j shifted by j·offset brick \
          widths (0.5: running bond, 0: tiles).",
    params: &[
        ParamSpec::number(
            "brick_width",
            1.0e-6,
            1.0e6,
            0.25,
            "brick cell width, joint included",
        ),
        ParamSpec::number(
            "brick_height",
            1.0e-6,
            1.0e6,
            0.125,
            "brick cell height, joint included",
        ),
        ParamSpec::number("mortar", 0.0, 1.0e6, 0.01, "joint width"),
        ParamSpec::number("offset", 0.0, 1.0, 0.5, "row offset in brick widths"),
        FOOTPRINT,
        SAMPLES,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let p = Bricks {
            brick_width: ctx.number("brick_width")?,
            brick_height: ctx.number("brick_height")?,
            mortar: ctx.number("mortar")?,
            offset: ctx.number("offset")?,
            samples: samples(ctx)?,
        };
        filtered(ctx, p)
    },
};

pub(crate) static LINEAR_GRADIENT: NodeSpec = NodeSpec {
    name: "linear_gradient",
    family: "patterns",
    summary: "clamped linear ramp along a direction (closed-form box filter)",
    doc: "clamp((p − origin)·d / length, 0, 1), filtered with the integral of the clamp.",
    params: &[
        ParamSpec::vector(
            "origin",
            -1.0e6,
            1.0e6,
            &[0.0, 0.0, 0.0],
            "where the ramp is 0",
        ),
        ParamSpec::vector(
            "direction",
            -1.0e6,
            1.0e6,
            &[1.0, 0.0, 0.0],
            "direction of increase",
        ),
        ParamSpec::number(
            "length",
            1.0e-6,
            1.0e6,
            1.0,
            "distance over which it rises from 0 to 1",
        ),
        FOOTPRINT,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let p = LinearGradient {
            origin: vec3(ctx, "origin")?,
            dir: vec3(ctx, "direction")?,
            length: ctx.number("length")?,
        };
        filtered(ctx, p)
    },
};

pub(crate) static RADIAL_GRADIENT: NodeSpec = NodeSpec {
    name: "radial_gradient",
    family: "patterns",
    summary: "distance from a centre in the xy plane over a radius, clamped (supersampled)",
    doc: "clamp(|p.xy − centre| / radius, 0, 1): 0 at the centre, 1 from the rim on.",
    params: &[
        ParamSpec::vector("centre", -1.0e6, 1.0e6, &[0.5, 0.5], "centre (x, y)"),
        ParamSpec::number("radius", 1.0e-6, 1.0e6, 0.5, "radius at which it reaches 1"),
        FOOTPRINT,
        SAMPLES,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let c = ctx.vector("centre")?;
        let p = RadialGradient {
            centre: [
                c.first().copied().unwrap_or(0.0),
                c.get(1).copied().unwrap_or(0.0),
            ],
            radius: ctx.number("radius")?,
            samples: samples(ctx)?,
        };
        filtered(ctx, p)
    },
};

pub(crate) static SPHERICAL_GRADIENT: NodeSpec = NodeSpec {
    name: "spherical_gradient",
    family: "patterns",
    summary: "distance from a centre in 3D over a radius, clamped (supersampled)",
    doc: "clamp(|p − centre| / radius, 0, 1), a solid texture.",
    params: &[
        ParamSpec::vector("centre", -1.0e6, 1.0e6, &[0.5, 0.5, 0.0], "centre"),
        ParamSpec::number("radius", 1.0e-6, 1.0e6, 0.5, "radius at which it reaches 1"),
        FOOTPRINT,
        ParamSpec::integer(
            "samples",
            1,
            8,
            3,
            "sub-samples per axis (the footprint cube takes samples³)",
        ),
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let p = SphericalGradient {
            centre: vec3(ctx, "centre")?,
            radius: ctx.number("radius")?,
            samples: ctx.integer("samples")?.clamp(1, 8) as usize,
        };
        filtered(ctx, p)
    },
};
