//! A texture graph as a ray-tracer material: [`GraphMaterial`] implements
//! [`proctex_render::SurfaceShader`] from a compiled [`Graph`].
//!
//! # Outputs read
//! | output | kind | drives | when absent |
//! | --- | --- | --- | --- |
//! | `color` (else the first output) | colour or scalar | diffuse colour (linear RGB) | — (a graph needs one output) |
//! | `kd` | scalar | Phong diffuse weight `kD` (clamped to ≥ 0) | [`DEFAULT_KD`] |
//! | `ks` | scalar | Phong specular weight `kS` (clamped to ≥ 0) | [`DEFAULT_KS`] |
//! | `h` | scalar | Phong exponent `h` (clamped to [1, 10⁴]) | [`DEFAULT_H`] |
//! | `height` | scalar | bump height `B = strength · value` (world units) | no bump |
//!
//! A scalar colour output is shown as grey: its value mapped through the output's `range`
//! (else the node's nominal range) to [0, 1] and clamped, as `proctex render` maps it. A
//! colour output is used as it is, with negative and non-finite channels set to 0. A
//! non-finite `kd`, `ks` or `h` falls back to its default. The bump strength defaults to
//! [`DEFAULT_BUMP`] (world units per unit of `height`; the preview objects fit the unit
//! sphere). The material is its own [`HeightField`]: the renderer bump-maps it with
//! `proctex_textures::bump`.
//!
//! # Where the graph is evaluated
//! The graph's point `(x, y, z, t)` comes from the hit through a [`MaterialMapping`]:
//!
//! | mapping | `(x, y, z)` |
//! | --- | --- |
//! | `solid` (default) | the object-space hit point (solid texture: the material moves with the object) |
//! | `uv` | `(u, v, 0)`, the shape's own surface parameters |
//! | `planar` | `(u, v, 0)` with `u = (1 + x)/2`, `v = (1 + y)/2` of the object point (a front projection along z: [−1, 1]² → [0, 1]²) |
//! | `spherical` | `(u, v, 0)` of the polar mapping about the object origin, `u = φ/2π`, `v = 1 − θ/π` (poles ±y; the pole is singular: every `u` meets there and `u` is defined as 0 on the axis) |
//! | `cylindrical` | `(u, v, 0)`, `u = φ/2π` about the object y axis, `v = (1 + y)/2` |
//! | `triplanar` | the three cube-face projections `(u, v, 0)` of the object point, blended by `|nₐ|⁴ / Σ |n_b|⁴` of the object-space normal |
//!
//! `t` is the material's time ([`GraphMaterial::with_time`], default 0). The 2D mappings
//! are `proctex_textures::mapping`'s; `uv` and the 2D mappings make `[0, 1]²` cover the
//! object once, the square `proctex render` shows. Everything is read from the hit's
//! object-space texture context ([`ShadingContext::texture`]); the object-space normal for
//! `triplanar` is the world normal brought back by the object's transform (exact in
//! direction for rotations, translations and uniform scales).
//!
//! # Footprints
//! Point-sampled by default (the renderer's supersampling is the antialiasing). With
//! [`GraphMaterial::with_footprint`] each evaluation carries its filter width, the side of
//! the box one camera sample covers on the texture: from the ray differentials `∂p/∂x`,
//! `∂p/∂y` of the hit, `w = max(|∂q/∂x|, |∂q/∂y|)` with `q` the graph point — the
//! object-space point for `solid`, `(u, v)` through the mapping's Jacobian otherwise
//! (pbrt-v4 §10.1). The graph's fractal sums then fade their octaves above the Nyquist
//! limit of `w` and its antialiased patterns widen their box to it.
//!
//! # Evaluation
//! Each output's program runs through `Program::eval_block` on a one-point block (three
//! points for triplanar) with a per-thread scratch buffer: no allocation per sample once a
//! thread's scratch has grown to the largest program. Every point is evaluated
//! independently, so the value at a hit does not depend on tiles or threads, and equals
//! `program.eval_point` at the same point.
//!
//! ```
//! use proctex::material::{GraphMaterial, MaterialMapping};
//! use proctex_render::{ShadingContext, SurfaceShader, Vec3};
//! let doc = proctex::parse(proctex::presets::find("marble").unwrap().text, None).unwrap();
//! let graph = proctex::Graph::compile(&doc).unwrap();
//! let m = GraphMaterial::new(&graph).unwrap().with_mapping(MaterialMapping::Solid);
//! let p = Vec3::new(0.25, 0.5, 0.0);
//! let s = m.shade(&ShadingContext::at_point(p, Vec3::new(0.0, 0.0, 1.0)));
//! let direct = graph.output(Some("color")).unwrap().program.eval_point([0.25, 0.5, 0.0, 0.0]);
//! assert_eq!(s.colour.x, f64::from(direct[0]));
//! assert_eq!(s.kd, proctex::material::DEFAULT_KD);
//! ```

use std::cell::RefCell;
use std::fmt;
use std::str::FromStr;

use proctex_fields::Points;
use proctex_graph::program::{Footprint, Program, Scratch};
use proctex_graph::{CompiledOutput, Graph, Role};
use proctex_render::{ShadingContext, SurfaceSample, SurfaceShader, Vec3};
use proctex_tables::Footprint as UvFootprint;
use proctex_textures::bump::HeightField;
use proctex_textures::context::TextureEvalContext;
use proctex_textures::mapping::{
    CylindricalMapping, Mapping2D, PlanarMapping, SphericalMapping, TexCoord2D,
    Transform as TexTransform, TriplanarMapping,
};

/// `kD` when the graph has no `kd` output.
pub const DEFAULT_KD: f64 = 0.8;
/// `kS` when the graph has no `ks` output.
pub const DEFAULT_KS: f64 = 0.25;
/// `h` when the graph has no `h` output.
pub const DEFAULT_H: f64 = 40.0;
/// Bump strength: world units of displacement per unit of the `height` output.
pub const DEFAULT_BUMP: f64 = 0.02;

/// How a hit becomes the graph's evaluation point (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MaterialMapping {
    /// The object-space hit point (a solid texture).
    #[default]
    Solid,
    /// The shape's own `(u, v)`.
    Uv,
    /// Front projection along z of the object point, `[−1, 1]² → [0, 1]²`.
    Planar,
    /// Polar mapping about the object origin (poles ±y).
    Spherical,
    /// Cylindrical mapping about the object y axis.
    Cylindrical,
    /// Three axis projections blended by the object normal.
    Triplanar,
}

impl MaterialMapping {
    /// Every mapping with its word, in the order the CLI lists them.
    pub const ALL: [(&'static str, MaterialMapping); 6] = [
        ("solid", MaterialMapping::Solid),
        ("uv", MaterialMapping::Uv),
        ("planar", MaterialMapping::Planar),
        ("spherical", MaterialMapping::Spherical),
        ("cylindrical", MaterialMapping::Cylindrical),
        ("triplanar", MaterialMapping::Triplanar),
    ];

    /// The mapping's word (`solid`, `uv`, …).
    #[must_use]
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, m)| *m == self)
            .map_or("solid", |(n, _)| n)
    }
}

impl fmt::Display for MaterialMapping {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for MaterialMapping {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .iter()
            .find(|(n, _)| *n == s)
            .map(|(_, m)| *m)
            .ok_or_else(|| {
                let valid: Vec<&str> = Self::ALL.iter().map(|(n, _)| *n).collect();
                format!("unknown mapping '{s}' (valid: {})", valid.join(", "))
            })
    }
}

/// Why a graph cannot be a material.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MaterialError {
    /// The graph has no output at all.
    NoOutput,
    /// An output that must be scalar (`kd`, `ks`, `h`, `height`) is a colour.
    NotScalar {
        /// The output's name.
        output: String,
    },
}

impl fmt::Display for MaterialError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MaterialError::NoOutput => f.write_str("the graph defines no output"),
            MaterialError::NotScalar { output } => write!(
                f,
                "output '{output}' drives a scalar material parameter but is a colour"
            ),
        }
    }
}

impl std::error::Error for MaterialError {}

/// The colour output and how to turn it into linear RGB.
#[derive(Clone, Debug)]
struct ColourChannel {
    program: Program,
    /// For a scalar: the range mapped to black..white.
    range: Option<[f64; 2]>,
}

/// A texture graph as a Phong material (see the [module docs](self)).
#[derive(Clone, Debug)]
pub struct GraphMaterial {
    colour: ColourChannel,
    kd: Option<Program>,
    ks: Option<Program>,
    h: Option<Program>,
    height: Option<Program>,
    mapping: MaterialMapping,
    bump: f64,
    time: f32,
    footprint: bool,
}

thread_local! {
    /// Per-thread registers, grown to the largest program evaluated on the thread.
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// Evaluates `program` at `n ≤ 3` points into `out` (`n × channels` values), filtered
/// over `widths` when given.
fn eval(program: &Program, pts: &[[f32; 4]], widths: Option<&[f32; 3]>, out: &mut [f32]) {
    let n = pts.len().min(3);
    let mut xs = [0.0f32; 3];
    let mut ys = [0.0f32; 3];
    let mut zs = [0.0f32; 3];
    let mut ts = [0.0f32; 3];
    for (i, p) in pts.iter().take(n).enumerate() {
        xs[i] = p[0];
        ys[i] = p[1];
        zs[i] = p[2];
        ts[i] = p[3];
    }
    let points = Points::new(&xs[..n], &ys[..n], &zs[..n], &ts[..n]);
    let out = &mut out[..n * program.channels()];
    let fp = match widths {
        Some(w) => Footprint::PerPoint(&w[..n]),
        None => Footprint::Zero,
    };
    SCRATCH.with(|s| match s.try_borrow_mut() {
        Ok(mut scratch) => program.eval_block_with(points, fp, &mut scratch, out),
        // Re-entered on this thread (never in the renderer): use a scratch of its own.
        Err(_) => program.eval_block_with(points, fp, &mut program.scratch(), out),
    });
}

fn scalar_output(graph: &Graph, role: Role) -> Result<Option<Program>, MaterialError> {
    match graph.role(role) {
        None => Ok(None),
        Some(o) if o.program.channels() == 1 => Ok(Some(o.program.clone())),
        Some(o) => Err(MaterialError::NotScalar {
            output: o.name.clone(),
        }),
    }
}

impl GraphMaterial {
    /// The material of `graph`: colour from the `base_color` role (`color`, else the first
    /// colour output, else the first output), `kD`, `kS`, `h` from the roles `kd`, `ks`, `h`
    /// and bump from `height` when present (roles as the document's `[material]` table
    /// binds them, else outputs of those names: [`Graph::role`]); solid mapping, bump
    /// strength [`DEFAULT_BUMP`], time 0.
    ///
    /// # Errors
    /// [`MaterialError::NoOutput`] for a graph without outputs,
    /// [`MaterialError::NotScalar`] when `kd`, `ks`, `h` or `height` is a colour.
    pub fn new(graph: &Graph) -> Result<Self, MaterialError> {
        let colour: &CompiledOutput = graph
            .role(Role::BaseColor)
            .or_else(|| graph.outputs().first())
            .ok_or(MaterialError::NoOutput)?;
        Ok(GraphMaterial {
            colour: ColourChannel {
                program: colour.program.clone(),
                range: if colour.program.channels() == 1 {
                    colour.range
                } else {
                    None
                },
            },
            kd: scalar_output(graph, Role::Kd)?,
            ks: scalar_output(graph, Role::Ks)?,
            h: scalar_output(graph, Role::H)?,
            height: scalar_output(graph, Role::Height)?,
            mapping: MaterialMapping::Solid,
            bump: DEFAULT_BUMP,
            time: 0.0,
            footprint: false,
        })
    }

    /// The same material evaluated through `mapping`.
    #[must_use]
    pub fn with_mapping(mut self, mapping: MaterialMapping) -> Self {
        self.mapping = mapping;
        self
    }

    /// The same material with bump strength `strength` (0 turns the bump off; non-finite
    /// values are ignored).
    #[must_use]
    pub fn with_bump(mut self, strength: f64) -> Self {
        if strength.is_finite() {
            self.bump = strength;
        }
        self
    }

    /// The same material evaluated at time `t` (non-finite values are ignored).
    #[must_use]
    pub fn with_time(mut self, t: f32) -> Self {
        if t.is_finite() {
            self.time = t;
        }
        self
    }

    /// The same material filtered over each camera sample's footprint (see the
    /// [module docs](self)) when `on`; point-sampled otherwise (the default).
    #[must_use]
    pub fn with_footprint(mut self, on: bool) -> Self {
        self.footprint = on;
        self
    }

    /// The mapping in use.
    #[must_use]
    pub fn mapping(&self) -> MaterialMapping {
        self.mapping
    }

    /// True when the graph has a `height` output and the strength is not zero.
    #[must_use]
    pub fn has_bump(&self) -> bool {
        self.height.is_some() && self.bump != 0.0
    }

    /// The graph points for a texture context (object space), their weights and their
    /// footprint widths: one point with weight 1, or three for triplanar.
    fn points(&self, ctx: &TextureEvalContext) -> Sampled {
        let t = self.time;
        let p = ctx.p;
        // The screen derivatives of the object-space point; zero when point-sampled.
        let mut tctx = *ctx;
        if !self.footprint {
            tctx.dpdx = [0.0; 3];
            tctx.dpdy = [0.0; 3];
        }
        let uv_width = |f: &UvFootprint| f32::hypot(f.dudx, f.dvdx).max(f32::hypot(f.dudy, f.dvdy));
        let one = |tc: TexCoord2D| Sampled {
            pts: [[tc.uv[0], tc.uv[1], 0.0, t], [0.0; 4], [0.0; 4]],
            weights: [1.0, 0.0, 0.0],
            widths: [uv_width(&tc.footprint), 0.0, 0.0],
            n: 1,
        };
        match self.mapping {
            MaterialMapping::Solid => Sampled {
                pts: [[p[0], p[1], p[2], t], [0.0; 4], [0.0; 4]],
                weights: [1.0, 0.0, 0.0],
                widths: [length(tctx.dpdx).max(length(tctx.dpdy)), 0.0, 0.0],
                n: 1,
            },
            MaterialMapping::Uv => one(TexCoord2D {
                uv: ctx.uv,
                footprint: UvFootprint {
                    dudx: ctx.dudx,
                    dvdx: ctx.dvdx,
                    dudy: ctx.dudy,
                    dvdy: ctx.dvdy,
                },
            }),
            MaterialMapping::Planar => {
                one(PlanarMapping::new([0.5, 0.0, 0.0], [0.0, 0.5, 0.0], 0.5, 0.5).map(&tctx))
            }
            MaterialMapping::Spherical => one(SphericalMapping::default().map(&tctx)),
            MaterialMapping::Cylindrical => {
                let to_local = TexTransform::translate([0.0, 1.0, 0.0])
                    .then(&TexTransform::scale([1.0, 0.5, 1.0]));
                one(CylindricalMapping::new(to_local).map(&tctx))
            }
            MaterialMapping::Triplanar => {
                let three = TriplanarMapping::default().map3(&tctx);
                let mut s = Sampled {
                    pts: [[0.0f32; 4]; 3],
                    weights: [0.0; 3],
                    widths: [0.0; 3],
                    n: 3,
                };
                for (k, (tc, wk)) in three.iter().enumerate() {
                    s.pts[k] = [tc.uv[0], tc.uv[1], 0.0, t];
                    s.weights[k] = *wk;
                    s.widths[k] = uv_width(&tc.footprint);
                }
                s
            }
        }
    }

    /// `program`'s value(s) at the hit, blended over the mapping's points; `channels` must
    /// be the program's channel count (1 or 3).
    fn value(&self, program: &Program, s: &Sampled) -> [f32; 3] {
        let (w, n) = (&s.weights, s.n);
        let c = program.channels().min(3);
        let mut raw = [0.0f32; 9];
        let widths = self.footprint.then_some(&s.widths);
        eval(program, &s.pts[..n], widths, &mut raw);
        if n == 1 {
            return [raw[0], raw[1.min(c - 1)], raw[2.min(c - 1)]];
        }
        let mut out = [0.0f32; 3];
        for k in 0..n {
            for (ch, o) in out.iter_mut().enumerate().take(c) {
                *o += w[k] * raw[k * c + ch];
            }
        }
        out
    }

    fn scalar(&self, program: &Option<Program>, s: &Sampled) -> Option<f64> {
        let p = program.as_ref()?;
        Some(f64::from(self.value(p, s)[0]))
    }
}

/// The graph points of one hit.
struct Sampled {
    pts: [[f32; 4]; 3],
    weights: [f32; 3],
    widths: [f32; 3],
    n: usize,
}

fn length(v: [f32; 3]) -> f32 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn finite_or(v: Option<f64>, default: f64) -> f64 {
    match v {
        Some(x) if x.is_finite() => x,
        _ => default,
    }
}

impl SurfaceShader for GraphMaterial {
    fn shade(&self, ctx: &ShadingContext) -> SurfaceSample {
        let s = self.points(&ctx.texture);
        let c = self.value(&self.colour.program, &s);
        let colour = if self.colour.program.channels() == 1 {
            let v = f64::from(c[0]);
            let g = match self.colour.range {
                Some([lo, hi]) if hi != lo => (v - lo) / (hi - lo),
                _ => v,
            };
            let g = if g.is_finite() {
                g.clamp(0.0, 1.0)
            } else {
                0.0
            };
            Vec3::splat(g)
        } else {
            let ch = |x: f32| {
                let x = f64::from(x);
                if x.is_finite() {
                    x.max(0.0)
                } else {
                    0.0
                }
            };
            Vec3::new(ch(c[0]), ch(c[1]), ch(c[2]))
        };
        let kd = finite_or(self.scalar(&self.kd, &s), DEFAULT_KD).max(0.0);
        let ks = finite_or(self.scalar(&self.ks, &s), DEFAULT_KS).max(0.0);
        let h = finite_or(self.scalar(&self.h, &s), DEFAULT_H).clamp(1.0, 1e4);
        SurfaceSample::new(colour, kd, ks, h)
    }

    fn height(&self) -> Option<&dyn HeightField> {
        self.has_bump().then_some(self as &dyn HeightField)
    }
}

impl HeightField for GraphMaterial {
    /// `strength · height` at the context (0 where it is not finite or there is no bump).
    fn height(&self, ctx: &TextureEvalContext) -> f32 {
        if !self.has_bump() {
            return 0.0;
        }
        let s = self.points(ctx);
        let b = self.scalar(&self.height, &s).map_or(0.0, |b| self.bump * b);
        if b.is_finite() {
            b as f32
        } else {
            0.0
        }
    }
}
