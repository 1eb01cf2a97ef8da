//! Reaction-diffusion: a simulation run once when the graph is compiled, sampled as a
//! seamless periodic table.

use std::sync::Arc;

use proctex_textures::reaction_diffusion::{
    gray_scott_table, turing_table, Anisotropy, GrayScott, GrayScottPreset, RdSampler, Seeding,
    Species, Turing,
};

use crate::compile::NodeCtx;
use crate::error::{ErrorKind, GraphError};
use crate::program::ValReg;
use crate::registry::{
    DefaultValue as D, NodeSpec, OutputRule, ParamKind as K, ParamSpec, RangeRule,
};

const PRESETS: &[&str] = &["spots", "stripes", "labyrinth", "holes", "mitosis"];

choices! {
    /// The two concentrations.
    SPECIES, fn species(ctx) -> Species {
        "v" => Species::V,
        "u" => Species::U,
    }
}

pub(crate) static REACTION_DIFFUSION: NodeSpec = NodeSpec {
    name: "reaction_diffusion",
    family: "sources",
    summary: "Gray-Scott or Turing reaction-diffusion, simulated once into a seamless table",
    doc: "Gray-Scott (Pearson 1993): ∂u/∂t = Du∇²u − uv² + F(1 − u), ∂v/∂t = Dv∇²v + uv² − \
          (F + k)v; Turing spots in Turk's (1991) form: ∂a/∂t = s(16 − ab) + Da∇²a, ∂b/∂t = \
          s(ab − b − β) + Db∇²b. Explicit Euler, 5-point Laplacian on a periodic size × size \
          grid; the table covers [0, 1)² (times 1/frequency) and repeats, sampled bilinearly. \
          The simulation runs when the graph is compiled (size² × steps cell updates).",
    params: &[
        ParamSpec {
            name: "model",
            kind: K::Choice(&["gray_scott", "turing"]),
            default: D::Choice("gray_scott"),
            doc: "the reaction",
        },
        ParamSpec {
            name: "preset",
            kind: K::Choice(PRESETS),
            default: D::Choice("spots"),
            doc: "Gray-Scott parameter set (F, k) from Pearson's map",
        },
        ParamSpec {
            name: "feed",
            kind: K::Number { min: 0.0, max: 1.0 },
            default: D::Absent,
            doc: "Gray-Scott feed rate F (default: the preset's)",
        },
        ParamSpec {
            name: "kill",
            kind: K::Number { min: 0.0, max: 1.0 },
            default: D::Absent,
            doc: "Gray-Scott kill rate k (default: the preset's)",
        },
        ParamSpec {
            name: "size",
            kind: K::Integer { min: 8, max: 2048 },
            default: D::Integer(256),
            doc: "grid cells per side",
        },
        ParamSpec::integer("steps", 0, 1_000_000, 8000, "time steps simulated"),
        ParamSpec {
            name: "anisotropy",
            kind: K::Vector {
                len: 2,
                min: 0.0,
                max: 16.0,
                broadcast: true,
            },
            default: D::Vector(&[1.0, 1.0]),
            doc: "diffusion scale along x and y (stretches spots, aligns stripes)",
        },
        ParamSpec {
            name: "species",
            kind: K::Choice(SPECIES),
            default: D::Choice("v"),
            doc: "which concentration to output (v / b draws the pattern)",
        },
        ParamSpec::number(
            "frequency",
            1.0e-6,
            1.0e6,
            1.0,
            "table repeats per unit length",
        ),
        ParamSpec::number(
            "scale",
            -1.0e6,
            1.0e6,
            1.0,
            "factor applied to the concentration",
        ),
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: |ctx: &mut NodeCtx<'_, '_>| -> Result<ValReg, GraphError> {
        let size = ctx.integer("size")?.clamp(8, 2048) as usize;
        let steps = ctx.integer("steps")?.clamp(0, 1_000_000) as usize;
        let an = ctx.vector("anisotropy")?;
        let anisotropy = Anisotropy {
            x: an.first().copied().unwrap_or(1.0),
            y: an.get(1).copied().unwrap_or(1.0),
        };
        let seed = u64::from(ctx.seed());
        let fail = |ctx: &NodeCtx<'_, '_>, e: String| {
            GraphError::new(ErrorKind::InvalidValue, e).node(ctx.name())
        };
        let table = match ctx.choice("model")? {
            "turing" => {
                let model = Turing::default().with_anisotropy(anisotropy);
                turing_table(size, size, model, seed, steps, &|_, _| {})
            }
            _ => {
                let preset = GrayScottPreset::from_name(ctx.choice("preset")?)
                    .unwrap_or(GrayScottPreset::Spots);
                let mut model = GrayScott::preset(preset).with_anisotropy(anisotropy);
                if ctx.has("feed") {
                    model.feed = ctx.number("feed")?;
                }
                if ctx.has("kill") {
                    model.kill = ctx.number("kill")?;
                }
                gray_scott_table(
                    size,
                    size,
                    model,
                    &Seeding::default(),
                    seed,
                    steps,
                    &|_, _| {},
                )
            }
        }
        .map_err(|e| fail(ctx, e.to_string()))?;
        let species = species(ctx, "species")?;
        let field = RdSampler {
            table: Arc::new(table),
            species,
            scale: ctx.number("scale")?,
            frequency: ctx.number("frequency")?,
        };
        Ok(ctx.field(field))
    },
};
