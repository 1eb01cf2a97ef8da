//! Patterns and distance fields.

use proctex_fields::distance::{AxisDistance, PlaneDistance};
use proctex_fields::pattern::{Checker, StripeProfile, Stripes};

use crate::compile::NodeCtx;
use crate::error::GraphError;
use crate::program::ValReg;
use crate::registry::{
    DefaultValue as D, NodeSpec, OutputRule, ParamKind as K, ParamSpec, RangeRule,
};

const VEC3: K = K::Vector {
    len: 3,
    min: -1.0e6,
    max: 1.0e6,
    broadcast: false,
};

choices! {
    /// The axes, as coordinate indices.
    AXES, fn axis(ctx) -> usize {
        "x" => 0,
        "y" => 1,
        "z" => 2,
    }
}

choices! {
    /// The stripes' wave shapes.
    PROFILES, fn profile(ctx) -> StripeProfile {
        "square" => StripeProfile::Square,
        "triangle" => StripeProfile::Triangle,
    }
}

pub(crate) static CHECKER: NodeSpec = NodeSpec {
    name: "checker",
    family: "patterns",
    summary: "checkerboard of 0 and 1",
    doc: "C(p) = (⌊f·x⌋ + ⌊f·y⌋ [+ ⌊f·z⌋]) mod 2. pbrt-v4 §10.5.",
    params: &[
        ParamSpec::number("frequency", 0.0, 1.0e6, 8.0, "squares per unit length"),
        ParamSpec::integer(
            "dimensions",
            2,
            3,
            2,
            "2 = squares in (x, y); 3 = cubes in (x, y, z)",
        ),
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        ctx.tile_period(ctx.number("frequency")?, 2)?;
        let k = Checker {
            frequency: ctx.number("frequency")?,
            dims: ctx.integer("dimensions")? as usize,
        };
        Ok(ctx.field(k))
    },
};

pub(crate) static STRIPES: NodeSpec = NodeSpec {
    name: "stripes",
    family: "patterns",
    summary: "stripes across one axis (square or triangle profile)",
    doc: "u = frac(f·p_axis); square: [u < duty]; triangle: 1 − |2u − 1|. Range [0, 1].",
    params: &[
        ParamSpec::number("frequency", 0.0, 1.0e6, 8.0, "stripes per unit length"),
        ParamSpec {
            name: "axis",
            kind: K::Choice(AXES),
            default: D::Choice("x"),
            doc: "the axis the stripes vary along",
        },
        ParamSpec::number(
            "duty",
            0.0,
            1.0,
            0.5,
            "fraction of each period that is 1 (square profile)",
        ),
        ParamSpec {
            name: "profile",
            kind: K::Choice(PROFILES),
            default: D::Choice("square"),
            doc: "wave shape",
        },
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let axis = axis(ctx, "axis")?;
        let profile = profile(ctx, "profile")?;
        ctx.tile_period(ctx.number("frequency")?, 1)?;
        let k = Stripes {
            frequency: ctx.number("frequency")?,
            axis,
            duty: ctx.number("duty")?,
            profile,
        };
        Ok(ctx.field(k))
    },
};

pub(crate) static PLANE_DISTANCE: NodeSpec = NodeSpec {
    name: "plane_distance",
    family: "patterns",
    summary: "signed distance to a plane (marble's strata)",
    doc: "D(p) = n·(p − o) with n normalised. Perlin 1985 (marble's stratum plane).",
    params: &[
        ParamSpec {
            name: "normal",
            kind: VEC3,
            default: D::Vector(&[1.0, 0.0, 0.0]),
            doc: "plane normal",
        },
        ParamSpec {
            name: "origin",
            kind: VEC3,
            default: D::Vector(&[0.0, 0.0, 0.0]),
            doc: "a point on the plane",
        },
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        ctx.check_tileable("a distance to a plane is not periodic")?;
        let n = ctx.vector("normal")?;
        let o = ctx.vector("origin")?;
        let d = ctx.field(PlaneDistance::new([n[0], n[1], n[2]], [o[0], o[1], o[2]]));
        ctx.set_slope(d, 1.0);
        Ok(d)
    },
};

pub(crate) static AXIS_DISTANCE: NodeSpec = NodeSpec {
    name: "axis_distance",
    family: "patterns",
    summary: "distance to a line (wood's trunk axis)",
    doc: "D(p) = |(p − o) − ((p − o)·a)·a| with a normalised. Peachey, Texturing and Modeling ch. 2 (wood's trunk axis).",
    params: &[
        ParamSpec {
            name: "direction",
            kind: VEC3,
            default: D::Vector(&[0.0, 0.0, 1.0]),
            doc: "axis direction",
        },
        ParamSpec {
            name: "origin",
            kind: VEC3,
            default: D::Vector(&[0.5, 0.5, 0.0]),
            doc: "a point on the axis",
        },
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        ctx.check_tileable("a distance to an axis is not periodic")?;
        let a = ctx.vector("direction")?;
        let o = ctx.vector("origin")?;
        let d = ctx.field(AxisDistance::new([a[0], a[1], a[2]], [o[0], o[1], o[2]]));
        ctx.set_slope(d, 1.0);
        Ok(d)
    },
};
