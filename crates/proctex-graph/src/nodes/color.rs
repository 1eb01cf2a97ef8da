//! Colour nodes.

use std::sync::Arc;

use proctex_textures::color_ramp::{ColorRamp, RampInterpolation};

use crate::compile::NodeCtx;
use crate::error::{ErrorKind, GraphError};
use crate::program::{Op, ValReg};
use crate::registry::{
    DefaultValue as D, InputType, NodeSpec, OutputRule, ParamKind as K, ParamSpec, RangeRule,
};

choices! {
    /// How a colour ramp blends between its stops.
    RAMP_INTERPOLATIONS, fn ramp_interpolation(ctx) -> RampInterpolation {
        "linear" => RampInterpolation::Linear,
        "smooth" => RampInterpolation::Smooth,
        "constant" => RampInterpolation::Constant,
    }
}

pub(crate) static COLOR_RAMP: NodeSpec = NodeSpec {
    name: "color_ramp",
    family: "colour",
    summary: "a colour spline over a scalar",
    doc: "B(v) between stops (sᵢ, cᵢ): cᵢ + (cᵢ₊₁ − cᵢ)·φ(u), u = (v − sᵢ)/(sᵢ₊₁ − sᵢ), \
          φ linear, smoothstep or constant; end colours hold outside, or the value wraps \
          with repeat. Colours as \"#rrggbb\" (sRGB) or [r, g, b] (linear). Under a \
          footprint, a ramp of a distance to a plane or an axis (scaled and summed) is \
          box-filtered over the span h of its input the footprint covers, once h passes half \
          the narrowest stop interval.",
    params: &[
        ParamSpec {
            name: "input",
            kind: K::Input(InputType::Scalar),
            default: D::Required,
            doc: "the scalar mapped to colour",
        },
        ParamSpec {
            name: "stops",
            kind: K::Stops,
            default: D::Required,
            doc: "positions and colours, positions non-decreasing",
        },
        ParamSpec {
            name: "interpolation",
            kind: K::Choice(RAMP_INTERPOLATIONS),
            default: D::Choice("linear"),
            doc: "blend between stops",
        },
        ParamSpec {
            name: "repeat",
            kind: K::Bool,
            default: D::Bool(false),
            doc: "wrap the input periodically over the stops",
        },
    ],
    output: OutputRule::Color,
    range: RangeRule::Unit,
    compile: compile_ramp,
};

fn compile_ramp(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let interp = ramp_interpolation(ctx, "interpolation")?;
    let ramp = ColorRamp::new(ctx.stops("stops")?, interp, ctx.flag("repeat")?).map_err(|m| {
        GraphError::new(ErrorKind::InvalidValue, m)
            .node(ctx.name())
            .key("stops")
    })?;
    let src = ctx.input("input")?;
    let dst = ctx.alloc(3);
    ctx.emit(Op::Ramp {
        src: src.base,
        dst,
        ramp: Arc::new(ramp),
        filter: None,
    });
    Ok(dst)
}
