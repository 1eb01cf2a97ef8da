//! Domain transforms.

use crate::compile::NodeCtx;
use crate::error::GraphError;
use crate::program::{Op, ValReg};
use crate::registry::{
    DefaultValue as D, InputType, NodeSpec, OutputRule, ParamKind as K, ParamSpec, RangeRule,
};

pub(crate) static TRANSFORM: NodeSpec = NodeSpec {
    name: "transform",
    family: "transformers",
    summary: "evaluates its source at a scaled, rotated and translated point",
    doc: "source(p') with p' = R·(s ⊙ p) + t + v·time: scale first, then rotate \
          (degrees about x, then y, then z), then translate, plus the drift v·time; time \
          passes through. A scale of 2 makes the \
          pattern twice as dense.",
    params: &[
        ParamSpec {
            name: "source",
            kind: K::Input(InputType::Any),
            default: D::Required,
            doc: "the texture placed",
        },
        ParamSpec {
            name: "scale",
            kind: K::Vector {
                len: 3,
                min: -1.0e6,
                max: 1.0e6,
                broadcast: true,
            },
            default: D::Vector(&[1.0, 1.0, 1.0]),
            doc: "scale per axis (or one number for all)",
        },
        ParamSpec::vector(
            "rotate",
            -1.0e6,
            1.0e6,
            &[0.0, 0.0, 0.0],
            "rotation in degrees about x, y and z, applied in that order",
        ),
        ParamSpec::vector(
            "translate",
            -1.0e6,
            1.0e6,
            &[0.0, 0.0, 0.0],
            "offset added last",
        ),
        ParamSpec::vector(
            "velocity",
            -1.0e6,
            1.0e6,
            &[0.0, 0.0, 0.0],
            "drift per unit of time: v·t is added too, so the texture moves through its \
                  source over time (flames drifting up and away)",
        ),
    ],
    output: OutputRule::Widest,
    range: RangeRule::Input("source"),
    compile: compile_transform,
};

/// 3×3 rotation `Rz·Ry·Rx` for angles in degrees.
fn rotation(deg: &[f32]) -> [[f32; 3]; 3] {
    let [a, b, c] = [deg[0], deg[1], deg[2]].map(|d| f64::from(d).to_radians());
    let (sa, ca) = libm::sincos(a);
    let (sb, cb) = libm::sincos(b);
    let (sc, cc) = libm::sincos(c);
    let rx = [[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]];
    let ry = [[cb, 0.0, sb], [0.0, 1.0, 0.0], [-sb, 0.0, cb]];
    let rz = [[cc, -sc, 0.0], [sc, cc, 0.0], [0.0, 0.0, 1.0]];
    let mul = |p: [[f64; 3]; 3], q: [[f64; 3]; 3]| {
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = (0..3).map(|k| p[i][k] * q[k][j]).sum();
            }
        }
        r
    };
    mul(mul(rz, ry), rx).map(|row| row.map(|v| v as f32))
}

fn compile_transform(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let s = ctx.vector("scale")?;
    let r = rotation(&ctx.vector("rotate")?);
    let t = ctx.vector("translate")?;
    let v = ctx.vector("velocity")?;
    let mut m = [[0.0f32; 5]; 4];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = r[i][j] * s[j];
        }
        m[i][3] = v[i];
        m[i][4] = t[i];
    }
    m[3][3] = 1.0;
    let src = ctx.points();
    let dst = ctx.alloc_points();
    ctx.emit(Op::Affine { src, dst, m });
    ctx.input_at("source", dst)
}
