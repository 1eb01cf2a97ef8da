//! Tables: an image file sampled as a texture.

use std::sync::{Arc, OnceLock};

use proctex_tables::load::{load_table, LoadOptions};
use proctex_tables::{
    ColorSpace, Footprint, Interpolation, MipMap, Table, TableSampler, Wrap, WrapMode,
};

use crate::compile::NodeCtx;
use crate::error::{ErrorKind, GraphError};
use crate::program::{BlockOp, Op, ValReg, FOOTPRINT};
use crate::registry::{
    DefaultValue as D, NodeSpec, OutputRule, ParamKind as K, ParamSpec, RangeRule,
};

choices! {
    /// The table's interpolation.
    INTERPOLATIONS, fn interpolation(ctx) -> Interpolation {
        "nearest" => Interpolation::Nearest,
        "bilinear" => Interpolation::Bilinear,
        "catmull_rom" => Interpolation::CatmullRom,
        "bspline" => Interpolation::BSpline,
    }
}

choices! {
    /// The wrap modes of an axis.
    WRAPS, fn wrap(ctx) -> Wrap {
        "repeat" => Wrap::Repeat,
        "clamp" => Wrap::Clamp,
        "mirror" => Wrap::Mirror,
    }
}

choices! {
    /// How integer colour values are decoded (`None`: sRGB for 8-bit colour, linear
    /// otherwise).
    COLOR_SPACES, fn color_space(ctx) -> Option<ColorSpace> {
        "auto" => None,
        "srgb" => Some(ColorSpace::Srgb),
        "linear" => Some(ColorSpace::Linear),
    }
}

pub(crate) static IMAGE: NodeSpec = NodeSpec {
    name: "image",
    family: "sources",
    summary: "an image file (PNG, JPEG, EXR) sampled at (u, v) = (x, y)",
    doc: "colour(p) = interpolate(table, u = x, v = y); texel (i, j) is centred at \
          ((i + 0.5)/W, (j + 0.5)/H), v = 0 at the bottom row. 8-bit colour images are \
          decoded from sRGB unless color_space says otherwise; grey images give grey colours. \
          The path is relative to the working directory. Under a footprint wider than a \
          texel the lookup is trilinear in the table's mip-map (Williams 1983), level \
          log₂ of the footprint in texels. See docs/tables.md.",
    params: &[
        ParamSpec {
            name: "path",
            kind: K::Text,
            default: D::Required,
            doc: "image file (PNG 8/16-bit, JPEG or OpenEXR)",
        },
        ParamSpec {
            name: "interpolation",
            kind: K::Choice(INTERPOLATIONS),
            default: D::Choice("bilinear"),
            doc:
                "nearest (blocky), bilinear (C0), Catmull-Rom (C1), prefiltered cubic B-spline (C2)",
        },
        ParamSpec {
            name: "wrap",
            kind: K::Choice(WRAPS),
            default: D::Choice("repeat"),
            doc: "wrap mode of both axes",
        },
        ParamSpec {
            name: "wrap_u",
            kind: K::Choice(WRAPS),
            default: D::Absent,
            doc: "wrap mode along u (overrides wrap)",
        },
        ParamSpec {
            name: "wrap_v",
            kind: K::Choice(WRAPS),
            default: D::Absent,
            doc: "wrap mode along v (overrides wrap)",
        },
        ParamSpec {
            name: "color_space",
            kind: K::Choice(COLOR_SPACES),
            default: D::Choice("auto"),
            doc: "how integer colour values are decoded: auto = sRGB for 8-bit colour, \
                  linear otherwise",
        },
    ],
    output: OutputRule::Color,
    range: RangeRule::Unit,
    compile: compile_image,
};

fn compile_image(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let path = ctx.text("path")?.to_owned();
    let interpolation = interpolation(ctx, "interpolation")?;
    let both = wrap(ctx, "wrap")?;
    let u = if ctx.has("wrap_u") {
        wrap(ctx, "wrap_u")?
    } else {
        both
    };
    let v = if ctx.has("wrap_v") {
        wrap(ctx, "wrap_v")?
    } else {
        both
    };
    let color_space = color_space(ctx, "color_space")?;
    let file = ctx
        .file(&path)
        .map_err(|e| e.node(ctx.name()).key("path"))?;
    let table = load_table(&file, LoadOptions { color_space }).map_err(|e| {
        GraphError::new(ErrorKind::InvalidValue, e.to_string())
            .node(ctx.name())
            .key("path")
    })?;
    let wrap = WrapMode { u, v };
    let texels = table.width().max(table.height()) as f32;
    let sampler = TableSampler::new(table.clone(), interpolation, wrap);
    let pts = ctx.points();
    let scale = ctx.footprint_scale_at(pts);
    let dst = ctx.alloc(3);
    ctx.emit(Op::Custom {
        inputs: vec![pts.0, pts.0 + 1, FOOTPRINT],
        dst: dst.base,
        outputs: 3,
        op: Arc::new(ImageOp {
            sampler,
            source: table,
            wrap,
            mip: OnceLock::new(),
            texels,
            scale,
        }),
    });
    Ok(dst)
}

/// Samples the table at `(u, v) = (x, y)` into three colour registers (grey broadcast):
/// with the node's interpolation where the footprint is at most a texel, trilinear in the
/// mip-map (built on first use) where it is wider.
#[derive(Debug)]
struct ImageOp {
    sampler: TableSampler,
    source: Table,
    wrap: WrapMode,
    mip: OnceLock<MipMap>,
    /// The larger side of the table in texels.
    texels: f32,
    /// Input footprint to uv units at the node's points.
    scale: f32,
}

impl BlockOp for ImageOp {
    fn run(&self, inputs: &[&[f32]], outputs: &mut [&mut [f32]]) {
        let (xs, ys, ws) = (inputs[0], inputs[1], inputs[2]);
        // Grey (and grey + alpha) images give grey colours.
        let map: [usize; 3] = if self.sampler.channels() < 3 {
            [0, 0, 0]
        } else {
            [0, 1, 2]
        };
        for i in 0..xs.len().min(ys.len()) {
            let w = ws.get(i).map_or(0.0, |w| (w * self.scale).abs());
            let s = if w * self.texels > 1.0 {
                let mip = self
                    .mip
                    .get_or_init(|| MipMap::new(self.source.clone(), self.wrap));
                mip.trilinear(xs[i], ys[i], Footprint::isotropic(w))
            } else {
                self.sampler.eval(xs[i], ys[i])
            };
            for (c, out) in outputs.iter_mut().enumerate().take(3) {
                out[i] = s[map[c]];
            }
        }
    }
}
