//! Fractal sums of any scalar subgraph.

use proctex_fields::fractal::{FractalKind, FractalParams, Octave};

use crate::compile::NodeCtx;
use crate::error::GraphError;
use crate::program::{Fade, Op, PtReg, ValReg};
use crate::registry::{
    DefaultValue as D, InputType, NodeSpec, OutputRule, ParamKind as K, ParamSpec, RangeRule,
};

choices! {
    /// The fractal sums, each its parameters' constructor for a number of octaves.
    FRACTAL_KINDS, fn fractal_kind(ctx) -> fn(usize) -> FractalParams {
        "fbm" => FractalParams::fbm,
        "turbulence" => FractalParams::turbulence,
        "ridged" => FractalParams::ridged,
        "hybrid" => FractalParams::hybrid,
    }
}

pub(crate) static FRACTAL: NodeSpec = NodeSpec {
    name: "fractal",
    family: "combiners",
    summary: "fBm or turbulence: a sum of octaves of its source",
    doc: "N(p) = Σᵢ aᵢ·S(fᵢ·p + dᵢ) (fbm) or Σᵢ aᵢ·|S(fᵢ·p + dᵢ)| (turbulence), \
          fᵢ = frequency·lacunarityⁱ, aᵢ = gainⁱ, drift dᵢ per octave (Musgrave, Texturing and Modeling ch. 16); \
          with normalize the sum is divided by Σ aᵢ. Perlin 1985; Musgrave, Texturing and \
          Modeling ch. 16. The source is any scalar subgraph, evaluated once per octave. \
          Under a footprint w (a render or preview with footprints) octave i with cᵢ cycles \
          per footprint keeps the weight smoothstep(0.3, 0.7, log₂(0.5/cᵢ)) and tends to the \
          source's mean (of |S| for turbulence and ridged) above its Nyquist limit \
          (pbrt 3rd ed. §10.6.3).",
    params: &[
        ParamSpec {
            name: "source",
            kind: K::Input(InputType::Scalar),
            default: D::Required,
            doc: "the noise summed over octaves",
        },
        ParamSpec {
            name: "kind",
            kind: K::Choice(FRACTAL_KINDS),
            default: D::Choice("fbm"),
            doc: "signed sum (fbm), sum of absolute values (turbulence), or Musgrave's ridged and hybrid multifractals",
        },
        ParamSpec::integer("octaves", 1, 24, 4, "number of octaves"),
        ParamSpec::number("frequency", 0.0, 1.0e6, 1.0, "frequency of the first octave (multiplies the point)"),
        ParamSpec::number("lacunarity", 0.0, 16.0, 2.0, "frequency ratio between octaves"),
        ParamSpec {
            name: "gain",
            kind: K::Number { min: 0.0, max: 4.0 },
            default: D::Absent,
            doc: "amplitude ratio between octaves (default 0.5; hybrid 2^-0.25, Musgrave's H = 0.25)",
        },
        ParamSpec {
            name: "drift",
            kind: K::VectorList,
            default: D::Absent,
            doc: "drift vector per octave, [x, y, z] or [x, y, z, t]; octaves past the list \
                  use i·(0.5173, 0.3129, 0.7871, 0)",
        },
        ParamSpec {
            name: "offset",
            kind: K::Number { min: -16.0, max: 16.0 },
            default: D::Absent,
            doc: "multifractal offset (ridged: 1, hybrid: 0.7, Musgrave)",
        },
        ParamSpec {
            name: "weight_gain",
            kind: K::Number { min: 0.0, max: 16.0 },
            default: D::Number(2.0),
            doc: "ridged only: gain of the weight passed to the next octave",
        },
        ParamSpec {
            name: "normalize",
            kind: K::Bool,
            default: D::Absent,
            doc: "divide by the sum of the amplitudes (keeps the source's range); default true for fbm and turbulence, false for the multifractals",
        },
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Fractal,
    compile: compile_fractal,
};

fn compile_fractal(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let octaves = ctx.integer("octaves")? as usize;
    let mut params = fractal_kind(ctx, "kind")?(octaves);
    params.kind = match params.kind {
        FractalKind::Ridged { offset, .. } => FractalKind::Ridged {
            offset: if ctx.has("offset") {
                ctx.number("offset")?
            } else {
                offset
            },
            weight_gain: ctx.number("weight_gain")?,
        },
        FractalKind::HybridMulti { offset } => FractalKind::HybridMulti {
            offset: if ctx.has("offset") {
                ctx.number("offset")?
            } else {
                offset
            },
        },
        k => k,
    };
    params.lacunarity = ctx.number("lacunarity")?;
    if ctx.has("gain") {
        params.gain = ctx.number("gain")?;
    }
    if ctx.has("normalize") {
        params.normalize = ctx.flag("normalize")?;
    }
    params.drift = ctx.vectors("drift")?;
    let kind = params.kind;
    let base = ctx.number("frequency")?;
    octave_sum(ctx, kind, params.schedule(), base, |ctx, pts| {
        ctx.input_at("source", pts)
    })
}

/// Emits a fractal sum at the node's points: per octave `o` a `ScaleShift` of the points by
/// `o.frequency · base` and `o.drift`, the source compiled at those points (`source`), then
/// the combining op with its footprint fade — fused when the octaves are one lattice noise
/// ([`NodeCtx::fuse_octaves`]). Returns the sum's register.
pub(crate) fn octave_sum(
    ctx: &mut NodeCtx<'_, '_>,
    kind: FractalKind,
    octaves: Vec<Octave>,
    base: f32,
    mut source: impl FnMut(&mut NodeCtx<'_, '_>, PtReg) -> Result<ValReg, GraphError>,
) -> Result<ValReg, GraphError> {
    let mut values = Vec::with_capacity(octaves.len());
    let mut points = Vec::with_capacity(octaves.len());
    let start = ctx.emitted();
    let src = ctx.points();
    for o in &octaves {
        let dst = ctx.alloc_points();
        ctx.emit(Op::ScaleShift {
            src,
            dst,
            scale: o.frequency * base,
            shift: o.drift,
        });
        values.push(source(ctx, dst)?.base);
        points.push(dst);
    }
    let fade = fade_of(ctx, &values, &points);
    let fused = ctx.fuse_octaves(start, src, kind, &octaves, &values);
    let dst = ctx.alloc(1);
    ctx.emit(Op::Fractal {
        values,
        octaves,
        kind,
        fade: Some(fade),
        fused,
        dst: dst.base,
    });
    Ok(dst)
}

/// The footprint fade of a fractal sum whose octave `i` is `values[i]` at `points[i]`:
/// each octave's cycles per unit of footprint are its value's known highest frequency, else
/// one cycle per unit at its points (a source of unit frequency). The mean is measured
/// once the program is complete.
fn fade_of(ctx: &NodeCtx<'_, '_>, values: &[u32], points: &[PtReg]) -> Fade {
    let cycles = values
        .iter()
        .zip(points)
        .map(|(&v, &p)| {
            ctx.detail(ValReg {
                base: v,
                channels: 1,
            })
            .unwrap_or_else(|| ctx.footprint_scale_at(p))
        })
        .collect();
    Fade { cycles, mean: 0.0 }
}
