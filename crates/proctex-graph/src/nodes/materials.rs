//! Solid materials (Perlin 1985; Peachey in Ebert et al., *Texturing and Modeling*, ch. 2): wood and marble, compiled from the distance fields, Perlin
//! noise, fractal sums and colour ramps that other nodes use — each material is a small
//! program of existing operations, not a kernel of its own.
//!
//! | node | scalar s | colour |
//! | --- | --- | --- |
//! | `wood` | `rings·D + amplitude·N` or `rings·D + amplitude·N·N'`, D = distance to the trunk axis | `B(s)`, ramp repeating per unit |
//! | `marble` | `frequency·D + amplitude·Turb`, D = signed distance to the stratum plane | `B(s)`, ramp repeating per unit |
//!
//! ```toml
//! [nodes.w]
//! type = "wood"
//! rings = 12.0
//! origin = [0.5, -0.3, 0.0]
//! direction = [0.0, 0.0, 1.0]
//! ```

use std::sync::Arc;

use proctex_fields::distance::{AxisDistance, PlaneDistance};
use proctex_fields::fractal::FractalParams;
use proctex_fields::perlin::Perlin;
use proctex_textures::color::{parse_hex, Rgb};
use proctex_textures::color_ramp::{ColorRamp, RampInterpolation};

use crate::compile::NodeCtx;
use crate::error::{ErrorKind, GraphError};
use crate::program::{Binary, Op, PtReg, ValReg};
use crate::registry::{
    DefaultValue as D, NodeSpec, OutputRule, ParamKind as K, ParamSpec, RangeRule,
};

const VEC3: K = K::Vector {
    len: 3,
    min: -1.0e6,
    max: 1.0e6,
    broadcast: false,
};

const POSITIVE: K = K::Number {
    min: 0.0,
    max: 1.0e6,
};

const STOPS: ParamSpec = ParamSpec {
    name: "stops",
    kind: K::Stops,
    default: D::Absent,
    doc: "the colour spline B over one period of s (the material's default colours when absent)",
};

pub(crate) static WOOD: NodeSpec = NodeSpec {
    name: "wood",
    family: "materials",
    summary: "wood: colour rings around a trunk axis, disturbed by noise",
    doc: "D(p) = distance from p to the trunk axis (origin, direction); s = rings·D + \
          amplitude·N(p) (variant \"noise\") or s = rings·D + amplitude·N(p)·N'(p) \
          (\"noise_product\"), N and N' seed-form Perlin noise (N' at twice the frequency, \
          its own seed); colour B(s) with the ramp repeating every unit of s, so there are \
          `rings` rings per unit of distance. `grain` stretches the noise along the axis \
          (its frequency along the axis is divided by 1 + grain), giving long fibres. \
          Peachey, Texturing and Modeling ch. 2. With amplitude 0 the colour \
          depends on D only: the rings are exact circles. Not tileable; static in time.",
    params: &[
        ParamSpec {
            name: "rings",
            kind: POSITIVE,
            default: D::Number(10.0),
            doc: "rings per unit of distance from the axis (ring frequency)",
        },
        ParamSpec {
            name: "origin",
            kind: VEC3,
            default: D::Vector(&[0.5, 0.5, 0.0]),
            doc: "a point on the trunk axis",
        },
        ParamSpec {
            name: "direction",
            kind: VEC3,
            default: D::Vector(&[0.0, 0.0, 1.0]),
            doc: "the trunk axis direction",
        },
        ParamSpec::number(
            "grain",
            0.0,
            1000.0,
            4.0,
            "stretch of the noise along the axis (0 = isotropic)",
        ),
        ParamSpec {
            name: "noise_frequency",
            kind: POSITIVE,
            default: D::Number(4.0),
            doc: "frequency of the ring-disturbing noise",
        },
        ParamSpec::number(
            "amplitude",
            -1.0e6,
            1.0e6,
            0.6,
            "noise amplitude, in units of s (rings)",
        ),
        ParamSpec {
            name: "variant",
            kind: K::Choice(&["noise", "noise_product"]),
            default: D::Choice("noise"),
            doc: "B(D + Noise) or B(D + Noise·Noise')",
        },
        STOPS,
    ],
    output: OutputRule::Color,
    range: RangeRule::Unit,
    compile: compile_wood,
};

pub(crate) static MARBLE: NodeSpec = NodeSpec {
    name: "marble",
    family: "materials",
    summary: "marble: strata parallel to a plane, folded by turbulence",
    doc: "D(p) = n·p, the signed distance to the stratum plane through the origin with \
          normal n; s = frequency·D + amplitude·Turb(p), Turb a normalised turbulence \
          (Σ gainⁱ·|N(2ⁱ·f·p + dᵢ)| / Σ gainⁱ over `octaves`, N seed-form Perlin noise, \
          f = turbulence_frequency); colour B(s) with the ramp repeating every unit of s. \
          Perlin, \"An image synthesizer\", SIGGRAPH 1985. With amplitude 0 the colour is constant on planes parallel \
          to the stratum plane. Not tileable; static in time.",
    params: &[
        ParamSpec {
            name: "normal",
            kind: VEC3,
            default: D::Vector(&[1.0, 0.3, 0.0]),
            doc: "normal of the stratum plane",
        },
        ParamSpec {
            name: "frequency",
            kind: POSITIVE,
            default: D::Number(4.0),
            doc: "strata per unit of distance from the plane",
        },
        ParamSpec::integer("octaves", 1, 16, 6, "turbulence octaves"),
        ParamSpec {
            name: "turbulence_frequency",
            kind: POSITIVE,
            default: D::Number(3.0),
            doc: "frequency of the first turbulence octave",
        },
        ParamSpec::number(
            "amplitude",
            -1.0e6,
            1.0e6,
            2.5,
            "turbulence amplitude, in units of s (strata)",
        ),
        STOPS,
    ],
    output: OutputRule::Color,
    range: RangeRule::Unit,
    compile: compile_marble,
};

fn default_stops(hex: &[(f32, &str)]) -> Vec<(f32, Rgb)> {
    hex.iter()
        .map(|(at, h)| (*at, parse_hex(h).unwrap_or([0.5; 3])))
        .collect()
}

/// The ramp of `stops` (or the defaults), repeating every unit.
fn ramp(ctx: &NodeCtx<'_, '_>, defaults: &[(f32, &str)]) -> Result<ColorRamp, GraphError> {
    let stops = if ctx.has("stops") {
        ctx.stops("stops")?
    } else {
        default_stops(defaults)
    };
    ColorRamp::new(stops, RampInterpolation::Smooth, true).map_err(|m| {
        GraphError::new(ErrorKind::InvalidValue, m)
            .node(ctx.name())
            .key("stops")
    })
}

fn vec3(ctx: &NodeCtx<'_, '_>, key: &str) -> Result<[f32; 3], GraphError> {
    let v = ctx.vector(key)?;
    Ok([v[0], v[1], v[2]])
}

fn zip(ctx: &mut NodeCtx<'_, '_>, a: ValReg, b: ValReg, f: Binary) -> ValReg {
    let dst = ctx.alloc(1);
    ctx.emit(Op::Zip { a, b, dst, f });
    dst
}

fn scaled(ctx: &mut NodeCtx<'_, '_>, v: ValReg, k: f32) -> ValReg {
    let dst = ctx.alloc(1);
    ctx.emit(Op::Map {
        src: v,
        dst,
        f: crate::program::Unary::ScaleBias(k, 0.0),
    });
    dst
}

fn colour(ctx: &mut NodeCtx<'_, '_>, s: ValReg, ramp: ColorRamp) -> ValReg {
    let dst = ctx.alloc(3);
    ctx.emit(Op::Ramp {
        src: s.base,
        dst,
        ramp: Arc::new(ramp),
        filter: None,
    });
    dst
}

fn normalised(v: [f32; 3]) -> [f32; 3] {
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if len > 0.0 && len.is_finite() {
        v.map(|c| c / len)
    } else {
        [0.0, 0.0, 1.0]
    }
}

fn compile_wood(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    ctx.check_tileable("a distance to an axis is not periodic")?;
    let ramp = ramp(
        ctx,
        &[
            (0.0, "#c89a5e"),
            (0.45, "#b07a42"),
            (0.75, "#7a4a22"),
            (0.9, "#94602f"),
            (1.0, "#c89a5e"),
        ],
    )?;
    let dir = vec3(ctx, "direction")?;
    let origin = vec3(ctx, "origin")?;
    let rings = ctx.number("rings")?;
    let amplitude = ctx.number("amplitude")?;
    let frequency = ctx.number("noise_frequency")?;
    let grain = ctx.number("grain")?;
    let product = ctx.choice("variant")? == "noise_product";

    let d = ctx.field(AxisDistance::new(dir, origin));
    ctx.set_slope(d, 1.0);
    let mut s = scaled(ctx, d, rings);
    if amplitude != 0.0 {
        // Noise points: p − k·(p·a)·a shrinks the component along the axis by 1/(1 + grain).
        let a = normalised(dir);
        let k = grain / (1.0 + grain);
        let mut m = [[0.0f32; 5]; 4];
        for (i, row) in m.iter_mut().enumerate().take(3) {
            for (j, c) in row.iter_mut().enumerate().take(3) {
                *c = f32::from(u8::from(i == j)) - k * a[i] * a[j];
            }
        }
        m[3][3] = 1.0;
        let src = ctx.points();
        let pts = ctx.alloc_points();
        ctx.emit(Op::Affine { src, dst: pts, m });
        let n = noise(ctx, 0, frequency, pts);
        let n = if product {
            let n2 = noise(ctx, 1, 2.0 * frequency, pts);
            zip(ctx, n, n2, Binary::Mul)
        } else {
            n
        };
        let n = scaled(ctx, n, amplitude);
        s = zip(ctx, s, n, Binary::Add);
    }
    Ok(colour(ctx, s, ramp))
}

/// Seed-form 3D Perlin noise number `k` of this node (its own seed) at `pts`.
fn noise(ctx: &mut NodeCtx<'_, '_>, k: u32, frequency: f32, pts: PtReg) -> ValReg {
    let seed = ctx.seed().wrapping_add(k.wrapping_mul(0x9e37_79b9));
    let n = Perlin::new(seed, 3).with_frequency(frequency);
    let v = ctx.field_at(Arc::new(n), pts);
    ctx.set_detail(v, frequency.abs() * ctx.footprint_scale_at(pts));
    v
}

fn compile_marble(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    ctx.check_tileable("a distance to a plane is not periodic")?;
    let ramp = ramp(
        ctx,
        &[
            (0.0, "#f2efe8"),
            (0.35, "#dcd8cf"),
            (0.48, "#8f8a84"),
            (0.52, "#5e5a57"),
            (0.6, "#c9c4bb"),
            (1.0, "#f2efe8"),
        ],
    )?;
    let normal = vec3(ctx, "normal")?;
    let frequency = ctx.number("frequency")?;
    let amplitude = ctx.number("amplitude")?;
    let octaves = ctx.integer("octaves")? as usize;
    let f0 = ctx.number("turbulence_frequency")?;

    let d = ctx.field(PlaneDistance::new(normal, [0.0; 3]));
    ctx.set_slope(d, 1.0);
    let mut s = scaled(ctx, d, frequency);
    if amplitude != 0.0 {
        let params = FractalParams::turbulence(octaves);
        let turb =
            super::fractal::octave_sum(ctx, params.kind, params.schedule(), f0, |ctx, pts| {
                Ok(noise(ctx, 0, 1.0, pts))
            })?;
        let t = scaled(ctx, turb, amplitude);
        s = zip(ctx, s, t, Binary::Add);
    }
    Ok(colour(ctx, s, ramp))
}
