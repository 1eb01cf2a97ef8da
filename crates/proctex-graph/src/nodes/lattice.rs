//! Lattice noise sources: white, value, Perlin (seed form and improved) and simplex.
//!
//! The formulas, sources, ranges and parameter tables of the kernels are in the
//! `proctex_fields` modules `white`, `value`, `perlin`, `improved` and `simplex`; the specs
//! here carry the graph-facing summary. Every lattice noise except simplex takes a
//! `period` (whole lattice cells per axis, 0 = not periodic) for seamless maps.

use proctex_fields::fade::Fade;
use proctex_fields::improved::ImprovedPerlin;
use proctex_fields::perlin::Perlin;
use proctex_fields::simplex::Simplex;
use proctex_fields::value::{ValueInterp, ValueNoise};
use proctex_fields::white::{WhiteNoise, WhiteScheme};

use crate::compile::NodeCtx;
use crate::error::{ErrorKind, GraphError};
use crate::program::ValReg;
use crate::registry::{
    DefaultValue as D, NodeSpec, OutputRule, ParamKind as K, ParamSpec, RangeRule,
};

/// The `frequency` parameter shared by lattice noises.
pub(crate) const FREQUENCY: ParamSpec = ParamSpec {
    name: "frequency",
    kind: K::Number {
        min: 0.0,
        max: 1.0e6,
    },
    default: D::Number(1.0),
    doc: "lattice cells per unit length (the point is multiplied by it)",
};

/// The `dimensions` parameter shared by lattice noises.
pub(crate) const DIMENSIONS: ParamSpec = ParamSpec {
    name: "dimensions",
    kind: K::Integer { min: 1, max: 4 },
    default: D::Integer(3),
    doc: "coordinates used: 2 = (x, y), 3 = (x, y, z), 4 = (x, y, z, t)",
};

/// The `period` parameter of tileable lattice noises.
pub(crate) const PERIOD: ParamSpec = ParamSpec {
    name: "period",
    kind: K::Vector {
        len: 4,
        min: 0.0,
        max: 16_777_216.0,
        broadcast: true,
    },
    default: D::Vector(&[0.0, 0.0, 0.0, 0.0]),
    doc: "period per axis [x, y, z, t] in whole lattice cells (0 = not periodic); the \
          noise repeats every period/frequency units, exactly",
};

/// Reads `period` as whole cells; a tileable compile replaces x and y with the periods that
/// make the node repeat over the unit square.
fn period(ctx: &NodeCtx<'_, '_>) -> Result<[u32; 4], GraphError> {
    period_of(ctx, ctx.number("frequency")?, 1)
}

/// Reads `period` as whole cells of a lattice of `frequency` cells per unit whose periods
/// must be multiples of `multiple`; a tileable compile replaces x and y with the periods
/// that make the node repeat over the unit square.
pub(crate) fn period_of(
    ctx: &NodeCtx<'_, '_>,
    frequency: f32,
    multiple: u32,
) -> Result<[u32; 4], GraphError> {
    if let Some(p) = ctx.tile_period(frequency, multiple)? {
        return Ok(p);
    }
    let v = ctx.vector("period")?;
    let mut out = [0u32; 4];
    for (o, &p) in out.iter_mut().zip(&v) {
        if p.fract() != 0.0 || p < 0.0 {
            return Err(invalid(
                ctx,
                "period",
                format!("{p} is not a whole number of cells"),
            ));
        }
        *o = p as u32;
        if multiple > 1 && !o.is_multiple_of(multiple) {
            return Err(invalid(
                ctx,
                "period",
                format!("{p} is not a multiple of {multiple} cells"),
            ));
        }
    }
    Ok(out)
}

fn invalid(ctx: &NodeCtx<'_, '_>, key: &str, msg: String) -> GraphError {
    GraphError::new(ErrorKind::InvalidValue, msg)
        .node(ctx.name())
        .key(key)
}

fn dims(ctx: &NodeCtx<'_, '_>) -> Result<usize, GraphError> {
    Ok(ctx.integer("dimensions")?.clamp(1, 4) as usize)
}

choices! {
    /// White noise's hashing schemes.
    WHITE_SCHEMES, fn white_scheme(ctx) -> WhiteScheme {
        "hash" => WhiteScheme::Hash,
        "table" => WhiteScheme::Table,
    }
}

choices! {
    /// Value noise's interpolations (`smoothstep` is the cubic weight).
    VALUE_INTERPOLATIONS, fn value_interpolation(ctx) -> ValueInterp {
        "nearest" => ValueInterp::Nearest,
        "linear" => ValueInterp::Linear,
        "smoothstep" => ValueInterp::Cubic,
        "quintic" => ValueInterp::Quintic,
        "catmull_rom" => ValueInterp::CatmullRom,
        "bspline" => ValueInterp::BSpline,
    }
}

choices! {
    /// The weight functions of Perlin's 1985 noise.
    FADES, fn fade(ctx) -> Fade {
        "cubic" => Fade::Cubic,
        "quintic" => Fade::Quintic,
    }
}

pub(crate) static WHITE: NodeSpec = NodeSpec {
    name: "white",
    family: "sources",
    summary: "white noise: an independent uniform value per lattice cell",
    doc: "N(x) = v(⌊f·x⌋), v uniform in [−1, 1], independent per cell (flat spectrum). \
          scheme = \"table\": nested random permutations of the low 8 coordinate bits into \
          a stratified value table (Perlin 1985; Peachey, Texturing and Modeling ch. 2; \
          period 256); \"hash\": the integer lattice hash (Wellons' lowbias32). Range \
          [−1, 1], mean 0, variance 1/3.",
    params: &[
        FREQUENCY,
        DIMENSIONS,
        ParamSpec {
            name: "scheme",
            kind: K::Choice(WHITE_SCHEMES),
            default: D::Choice("hash"),
            doc: "integer hash, or the classic permutation tables",
        },
        PERIOD,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Signed,
    compile: compile_white,
};

fn compile_white(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let scheme = white_scheme(ctx, "scheme")?;
    let n = WhiteNoise::new(ctx.seed(), dims(ctx)?)
        .with_scheme(scheme)
        .with_frequency(ctx.number("frequency")?)
        .with_period(period(ctx)?);
    Ok(ctx.field(n))
}

pub(crate) static VALUE: NodeSpec = NodeSpec {
    name: "value",
    family: "sources",
    summary: "value noise: random lattice values, interpolated",
    doc: "N(x) = Σ_c Π_a w(x_a − c_a)·v_c, v_c uniform in [−1, 1] from the lattice hash; \
          two-point weights (nearest, linear, smoothstep, quintic: 2ⁿ values) or four-point \
          cubic kernels (Catmull-Rom, B-spline: 4ⁿ values). Range [−1, 1] (Catmull-Rom \
          overshoots, |N| ≤ 1.25ⁿ); variance (1/3)·cⁿ with c = ∫Σw². Ebert et al., \
          Texturing and Modeling, ch. 2; kernels: Catmull & Rom 1974, Keys 1981.",
    params: &[
        FREQUENCY,
        DIMENSIONS,
        ParamSpec {
            name: "interpolation",
            kind: K::Choice(VALUE_INTERPOLATIONS),
            default: D::Choice("smoothstep"),
            doc: "how lattice values are blended (bspline is C2 but does not interpolate)",
        },
        PERIOD,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Signed,
    compile: compile_value,
};

fn compile_value(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let interp = value_interpolation(ctx, "interpolation")?;
    let n = ValueNoise::new(ctx.seed(), dims(ctx)?)
        .with_interp(interp)
        .with_frequency(ctx.number("frequency")?)
        .with_period(period(ctx)?);
    Ok(ctx.field(n))
}

pub(crate) static PERLIN: NodeSpec = NodeSpec {
    name: "perlin",
    family: "sources",
    summary: "Perlin gradient noise: Perlin 1985's gradient + value form, or improved (2002)",
    doc: "variant = \"seed\": N(x) = Σ_corners Π w(x − xᵢ)·(dᵢ + gᵢ·(x − xᵢ)), \
          w(t) = 2|t|³ − 3t² + 1 (or quintic), unit gradients by rejection sampling, values d \
          in [−1, 1]; N = d at lattice points; bound 1 + √n (Perlin 1985). \
          variant = \"improved\": 12 cube-edge gradients, quintic fade, permutation hash; \
          with permutation = \"reference\" it reproduces Perlin's published noise(x, y, z) \
          (Perlin 2002); 0 at lattice points; about [−1.02, 1.02] in 3D.",
    params: &[
        FREQUENCY,
        DIMENSIONS,
        ParamSpec {
            name: "variant",
            kind: K::Choice(&["seed", "improved"]),
            default: D::Choice("seed"),
            doc: "Perlin 1985's gradient + value form, or Perlin's improved noise",
        },
        ParamSpec {
            name: "fade",
            kind: K::Choice(FADES),
            default: D::Choice("cubic"),
            doc: "weight function of the 1985 variant: its cubic or the quintic",
        },
        ParamSpec {
            name: "permutation",
            kind: K::Choice(&["seeded", "reference"]),
            default: D::Choice("seeded"),
            doc: "improved variant: a permutation shuffled from the seed, or Perlin's \
                  published one",
        },
        PERIOD,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Signed,
    compile: compile_perlin,
};

fn compile_perlin(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let frequency = ctx.number("frequency")?;
    let period = period(ctx)?;
    let d = dims(ctx)?;
    if ctx.choice("variant")? == "improved" {
        if ctx.has("fade") {
            return Err(invalid(
                ctx,
                "fade",
                "the improved variant always uses the quintic fade".into(),
            ));
        }
        let mut n = ImprovedPerlin::new(ctx.seed(), d)
            .with_frequency(frequency)
            .with_period(period);
        if ctx.choice("permutation")? == "reference" {
            n = n.with_reference_permutation();
        }
        return Ok(ctx.field(n));
    }
    if ctx.has("permutation") {
        return Err(invalid(
            ctx,
            "permutation",
            "permutation applies to variant = \"improved\" only".into(),
        ));
    }
    let fade = fade(ctx, "fade")?;
    let n = Perlin::new(ctx.seed(), d)
        .with_fade(fade)
        .with_frequency(frequency)
        .with_period(period);
    Ok(ctx.field(n))
}

pub(crate) static SIMPLEX: NodeSpec = NodeSpec {
    name: "simplex",
    family: "sources",
    summary: "simplex noise: gradient noise on a simplex lattice (2D to 4D)",
    doc: "N(x) = S·Σ_k max(0, ½ − |dₖ|²)⁴·(gₖ·dₖ) over the n + 1 vertices of the simplex \
          holding x (skew F = (√(n+1) − 1)/n). Perlin 2001; Gustavson, Simplex noise \
          demystified, 2005. About [−1, 1] (measured max 0.99); 0 at the vertices. 3D tiles \
          with periods that are multiples of 3 cells (skew 1/3); a periodic 2D simplex is the \
          z = 0 slice of periodic 3D simplex (the 2D skew is irrational; variance 0.15 \
          instead of 0.22); 4D does not tile.",
    params: &[
        FREQUENCY,
        ParamSpec {
            name: "dimensions",
            kind: K::Integer { min: 2, max: 4 },
            default: D::Integer(3),
            doc: "coordinates used: 2 = (x, y), 3 = (x, y, z), 4 = (x, y, z, t)",
        },
        ParamSpec {
            name: "period",
            kind: K::Vector {
                len: 4,
                min: 0.0,
                max: 16_777_216.0,
                broadcast: true,
            },
            default: D::Vector(&[0.0, 0.0, 0.0, 0.0]),
            doc: "period per axis [x, y, z, t] in whole lattice cells, multiples of 3 (0 = not \
                  periodic; t and 4D cannot be periodic); 2D with a period is the z = 0 slice \
                  of periodic 3D simplex",
        },
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Signed,
    compile: compile_simplex,
};

fn compile_simplex(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let d = dims(ctx)?;
    if d == 4 {
        ctx.check_tileable(
            "4D simplex noise has no axis-aligned integer periods (its skew (√5 − 1)/4 is \
             irrational); use dimensions = 2 or 3",
        )?;
    }
    let period = period_of(ctx, ctx.number("frequency")?, 3)?;
    let n = Simplex::new(ctx.seed(), d)
        .with_frequency(ctx.number("frequency")?)
        .with_period(period)
        .map_err(|e| invalid(ctx, "period", e.to_string()))?;
    Ok(ctx.field(n))
}

#[cfg(test)]
mod tests {
    use proctex_fields::hash::derive_seed;
    use proctex_fields::improved::ImprovedPerlin;
    use proctex_fields::Field;

    use crate::{parse, Graph};

    fn compile(nodes: &str) -> Result<Graph, crate::GraphError> {
        let text =
            format!("format = \"proctex/1\"\nseed = 5\n{nodes}\n[outputs.out]\nnode = \"n\"\n");
        Graph::compile(&parse(&text, None)?)
    }

    fn eval(g: &Graph, p: [f32; 4]) -> f32 {
        g.output(None).unwrap().program.eval_point(p)[0]
    }

    #[test]
    fn lattice_nodes_compile_to_their_kernels() {
        let seed = derive_seed(5, "n");
        let p = [0.3, 1.7, -2.2, 0.4];
        let cases: Vec<(&str, Box<dyn Field>)> = vec![
            (
                "type = \"white\"\nscheme = \"table\"\ndimensions = 2",
                Box::new(
                    proctex_fields::white::WhiteNoise::new(seed, 2)
                        .with_scheme(proctex_fields::white::WhiteScheme::Table),
                ),
            ),
            (
                "type = \"value\"\ninterpolation = \"bspline\"\nfrequency = 2.0",
                Box::new(
                    proctex_fields::value::ValueNoise::new(seed, 3)
                        .with_interp(proctex_fields::value::ValueInterp::BSpline)
                        .with_frequency(2.0),
                ),
            ),
            (
                "type = \"perlin\"\nfade = \"quintic\"\nperiod = [4, 4, 0, 0]",
                Box::new(
                    proctex_fields::perlin::Perlin::new(seed, 3)
                        .with_fade(proctex_fields::fade::Fade::Quintic)
                        .with_period([4, 4, 0, 0]),
                ),
            ),
            (
                "type = \"perlin\"\nvariant = \"improved\"\npermutation = \"reference\"",
                Box::new(ImprovedPerlin::reference(3)),
            ),
            (
                "type = \"simplex\"\ndimensions = 4",
                Box::new(proctex_fields::simplex::Simplex::new(seed, 4)),
            ),
        ];
        for (body, kernel) in cases {
            let g = compile(&format!("[nodes.n]\n{body}\n")).unwrap();
            let want = kernel.eval(p[0], p[1], p[2], p[3]);
            assert_eq!(eval(&g, p).to_bits(), want.to_bits(), "{body}");
        }
    }

    #[test]
    fn period_tiles_and_misuse_is_reported() {
        let g = compile("[nodes.n]\ntype = \"value\"\nperiod = 3\nfrequency = 2.0\n").unwrap();
        let a = eval(&g, [0.25, 0.5, 0.75, 0.0]);
        assert_eq!(a.to_bits(), eval(&g, [1.75, -1.0, 2.25, 0.0]).to_bits());
        assert_ne!(a.to_bits(), eval(&g, [0.75, 0.5, 0.75, 0.0]).to_bits());
        for bad in [
            "type = \"perlin\"\nvariant = \"improved\"\nfade = \"cubic\"",
            "type = \"perlin\"\npermutation = \"reference\"",
            "type = \"white\"\nperiod = [1.5, 0, 0, 0]",
        ] {
            let e = compile(&format!("[nodes.n]\n{bad}\n")).err();
            assert!(e.is_some(), "accepted: {bad}");
        }
    }
}
