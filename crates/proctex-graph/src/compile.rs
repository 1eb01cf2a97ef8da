//! Compilation: a validated document becomes one [`Program`] per output.
//!
//! Each node is compiled at a *point register* — the domain it is evaluated at. A transform
//! or a fractal octave compiles its source at new points; the same node at the same points
//! is compiled once (memoised), so shared subgraphs cost nothing extra.

use std::collections::HashMap;
use std::sync::Arc;

use proctex_fields::fractal::{FractalKind, Octave, OctaveSum};
use proctex_fields::hash::derive_seed;
use proctex_fields::{Field, Points};
use proctex_textures::color::{parse_hex, Rgb};

use crate::document::{Document, NodeDef, Value};
use crate::error::{ErrorKind, GraphError};
use crate::limits::{self, estimate, figure, Budget};
use crate::material::Role;
use crate::program::{
    Binary, FusedOctaves, Op, Program, PtReg, RampFilter, SharedField, Unary, ValReg, FIRST_FREE,
};
use crate::registry::{self, DefaultValue, NodeSpec, ParamKind, RangeRule};
use crate::validate::validate;

/// A compiled document: a program per output.
#[derive(Clone, Debug)]
pub struct Graph {
    outputs: Vec<CompiledOutput>,
    /// The document's `[material]` bindings: (role, index into `outputs`).
    material: Vec<(Role, usize)>,
}

/// One compiled output.
#[derive(Clone, Debug)]
pub struct CompiledOutput {
    /// The output's name.
    pub name: String,
    /// Its program.
    pub program: Program,
    /// For a scalar output: the range mapped to black..white in images (the output's
    /// `range`, else the node's nominal range). `None` for colours.
    pub range: Option<[f64; 2]>,
}

/// Which files `image` nodes may read.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum FileAccess {
    /// Any path the process can read; relative paths are relative to the working
    /// directory (the command line).
    #[default]
    Any,
    /// None: an `image` node is an error ([`ErrorKind::Forbidden`]).
    Denied,
    /// Only files below this folder: a relative path is resolved against it; absolute
    /// paths, `..` components and symbolic links that lead outside it are refused
    /// ([`ErrorKind::Forbidden`]).
    Under(std::path::PathBuf),
}

impl FileAccess {
    /// The file `path` names under this policy.
    ///
    /// # Errors
    /// [`ErrorKind::Forbidden`] when the policy refuses it (the message says why).
    pub fn resolve(&self, path: &str) -> Result<std::path::PathBuf, GraphError> {
        use std::path::{Component, Path};
        let forbid = |why: String| GraphError::new(ErrorKind::Forbidden, why);
        match self {
            FileAccess::Any => Ok(Path::new(path).to_path_buf()),
            FileAccess::Denied => Err(forbid(format!(
                "cannot read '{path}': file access is not allowed here"
            ))),
            FileAccess::Under(dir) => {
                let p = Path::new(path);
                if p.is_absolute() || p.has_root() {
                    return Err(forbid(format!(
                        "cannot read '{path}': absolute paths are not allowed (give a path \
                         relative to the assets folder)"
                    )));
                }
                if p.components()
                    .any(|c| matches!(c, Component::ParentDir | Component::Prefix(_)))
                {
                    return Err(forbid(format!(
                        "cannot read '{path}': '..' is not allowed (give a path inside the \
                         assets folder)"
                    )));
                }
                let joined = dir.join(p);
                let (Ok(real), Ok(root)) = (joined.canonicalize(), dir.canonicalize()) else {
                    // A missing file: the loader reports it (with the path as given).
                    return Ok(joined);
                };
                if !real.starts_with(&root) {
                    return Err(forbid(format!(
                        "cannot read '{path}': it leads outside the assets folder (a symbolic \
                         link)"
                    )));
                }
                Ok(real)
            }
        }
    }
}

/// Options of [`Graph::compile_with`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CompileOptions {
    /// Make the output tile over the domain square: every lattice noise gets the integer
    /// period (in cells) that makes it repeat with period 1 in x and y — `frequency` times
    /// the scale its points carry from transforms and fractal octaves. A node that cannot
    /// tile (a non-integer cell count, a rotated domain, a non-periodic field such as a
    /// distance to a plane) is an error naming the node, rather than a silent seam.
    pub tileable: bool,
    /// Make the output periodic in time with this period (seconds of `t`), for seamless
    /// animation loops: every lattice noise gets, per axis, the period in cells that its
    /// points move through while `t` advances by `loop_time` — `frequency` times the
    /// point's rate of change with `t` times `loop_time`. A noise read at `t` directly gets
    /// a period in its t axis; one whose domain drifts in y as `t` grows (a transform
    /// coupling t into y) gets a period in y equal to the drift over one loop. The value at
    /// `t + loop_time` then equals the value at `t` bit-exactly. A non-whole cell count is
    /// an error naming the node. `None`: no time period.
    pub loop_time: Option<f32>,
    /// The work the graph may imply ([`crate::limits`]): an output whose per-sample cost,
    /// or a document whose one-time compile work, is over it is an error naming the
    /// estimate, the budget and the node, found before the work is done.
    pub budget: Budget,
    /// Which files `image` nodes may read.
    pub files: FileAccess,
}

impl Graph {
    /// Validates and compiles every output of `doc`.
    pub fn compile(doc: &Document) -> Result<Graph, GraphError> {
        Self::compile_with(doc, &CompileOptions::default())
    }

    /// Validates and compiles every output of `doc` with `options`.
    pub fn compile_with(doc: &Document, options: &CompileOptions) -> Result<Graph, GraphError> {
        validate(doc)?;
        let index = doc.node_index();
        let mut setup = 0.0;
        let mut outputs = Vec::new();
        for o in &doc.outputs {
            let mut c = Compiler {
                doc,
                index: &index,
                budget: options.budget,
                cost: 0.0,
                setup: &mut setup,
                ops: Vec::new(),
                registers: FIRST_FREE,
                memo: HashMap::new(),
                linear: HashMap::from([(PtReg::INPUT, Some([1.0; 4]))]),
                footprint_scale: HashMap::from([(PtReg::INPUT, 1.0)]),
                detail: HashMap::new(),
                slope: HashMap::new(),
                time_rate: HashMap::from([(PtReg::INPUT, Some([0.0, 0.0, 0.0, 1.0]))]),
                tileable: options.tileable,
                loop_time: options.loop_time,
                files: &options.files,
            };
            let node = doc.node(&o.node).ok_or_else(|| {
                GraphError::new(
                    ErrorKind::DanglingReference,
                    format!("undefined node '{}'", o.node),
                )
            })?;
            let result = c.compile_node(node, PtReg::INPUT).map_err(|e| {
                if e.kind == ErrorKind::LimitExceeded && e.key.is_none() {
                    over_budget(doc, o.name.as_str(), node, e, options.budget)
                } else {
                    e
                }
            })?;
            let mut program = Program {
                ops: c.ops,
                registers: c.registers,
                result,
            };
            program.measure_fades();
            outputs.push(CompiledOutput {
                name: o.name.clone(),
                program,
                range: o
                    .range
                    .or_else(|| (result.channels == 1).then(|| nominal_range(doc, node, 0))),
            });
        }
        let material = doc
            .material
            .iter()
            .filter_map(|b| Some((b.role, outputs.iter().position(|o| o.name == b.output)?)))
            .collect();
        Ok(Graph { outputs, material })
    }

    /// The output called `name`, or the first output for `None`.
    pub fn output(&self, name: Option<&str>) -> Result<&CompiledOutput, GraphError> {
        match name {
            None => self.outputs.first().ok_or_else(|| {
                GraphError::new(ErrorKind::UnknownOutput, "the document defines no output")
            }),
            Some(n) => self.outputs.iter().find(|o| o.name == n).ok_or_else(|| {
                let valid: Vec<&str> = self.outputs.iter().map(|o| o.name.as_str()).collect();
                GraphError::new(
                    ErrorKind::UnknownOutput,
                    format!("no output named '{n}' (valid: {})", valid.join(", ")),
                )
            }),
        }
    }

    /// The output that plays `role` in a material (see [`crate::material`]): the one the
    /// document's `[material]` table binds, else the first output named by
    /// [`Role::conventional_names`] (for [`Role::BaseColor`], then the first colour output).
    #[must_use]
    pub fn role(&self, role: Role) -> Option<&CompiledOutput> {
        if let Some(&(_, i)) = self.material.iter().find(|(r, _)| *r == role) {
            return self.outputs.get(i);
        }
        let by_name = role
            .conventional_names()
            .iter()
            .find_map(|n| self.outputs.iter().find(|o| o.name == *n));
        by_name.or_else(|| {
            (role == Role::BaseColor)
                .then(|| self.outputs.iter().find(|o| o.program.channels() == 3))
                .flatten()
        })
    }

    /// All outputs, in document order.
    #[must_use]
    pub fn outputs(&self) -> &[CompiledOutput] {
        &self.outputs
    }
}

/// The nominal range of a node's output from the registry's [`RangeRule`]s.
fn nominal_range(doc: &Document, node: &NodeDef, depth: usize) -> [f64; 2] {
    const UNIT: [f64; 2] = [0.0, 1.0];
    let Some(spec) = registry::find(&node.node_type) else {
        return UNIT;
    };
    let of_input = |key: &str| -> [f64; 2] {
        if depth > 64 {
            return UNIT;
        }
        match node.param(key).map(|p| &p.value) {
            Some(Value::Ref(r, _)) => doc
                .node(r)
                .map_or(UNIT, |n| nominal_range(doc, n, depth + 1)),
            Some(Value::Node(n)) => nominal_range(doc, n, depth + 1),
            _ => UNIT,
        }
    };
    match spec.range {
        RangeRule::Unit => UNIT,
        RangeRule::Signed => [-1.0, 1.0],
        RangeRule::Input(key) => of_input(key),
        RangeRule::Fractal => match node.param("kind").map(|p| &p.value) {
            Some(Value::Text(k, _)) if k != "fbm" => UNIT,
            _ => of_input("source"),
        },
    }
}

/// The error for an output whose compile passed the per-sample budget at `at`'s node: the
/// budget, the figure counted so far, and the document's [`estimate`] of the whole output.
fn over_budget(
    doc: &Document,
    output: &str,
    root: &NodeDef,
    at: GraphError,
    budget: Budget,
) -> GraphError {
    let whole = estimate(doc, root);
    let node = at.node.clone().unwrap_or_default();
    let size = if whole > budget.sample_cost {
        format!("an estimated {} units", figure(whole))
    } else {
        format!("more than {} units", figure(budget.sample_cost))
    };
    GraphError::new(
        ErrorKind::LimitExceeded,
        format!(
            "output '{output}' costs too much work per sample: {size} (the budget is {}); \
             compiling passed the budget at node '{node}' ({})",
            figure(budget.sample_cost),
            at.message
        ),
    )
    .node(&root.name)
}

struct Compiler<'d> {
    doc: &'d Document,
    index: &'d HashMap<&'d str, usize>,
    budget: Budget,
    files: &'d FileAccess,
    /// Units of work per sample counted so far ([`crate::limits`]).
    cost: f64,
    /// Units of one-time work counted so far, over every output.
    setup: &'d mut f64,
    ops: Vec<Op>,
    registers: u32,
    memo: HashMap<(String, PtReg), ValReg>,
    /// Per point register, the diagonal of its linear map from the input points (`None`
    /// when the map is not diagonal, e.g. rotated).
    linear: HashMap<PtReg, Option<[f32; 4]>>,
    /// Per point register, how much wider a footprint is there than at the input points
    /// (the largest stretch of a unit step along x, y or z; a warp keeps its source's).
    footprint_scale: HashMap<PtReg, f32>,
    /// Per scalar register, the highest frequency it holds in cycles per unit of the input
    /// points, where known (a node's `frequency` at its points; the largest of the inputs).
    detail: HashMap<u32, f32>,
    /// Per scalar register, how fast its linear part changes per unit of the input points,
    /// where known (distances to planes and axes, scaled and summed): what a colour ramp
    /// of it is filtered by.
    slope: HashMap<u32, f32>,
    /// Per point register, the rate of change of its coordinates with the input `t`
    /// (`None` when unknown), for [`CompileOptions::loop_time`].
    time_rate: HashMap<PtReg, Option<[f32; 4]>>,
    tileable: bool,
    loop_time: Option<f32>,
}

impl<'d> Compiler<'d> {
    fn alloc(&mut self, n: u32) -> u32 {
        let r = self.registers;
        self.registers += n;
        r
    }

    fn compile_node(&mut self, node: &'d NodeDef, pts: PtReg) -> Result<ValReg, GraphError> {
        let key = (node.name.clone(), pts);
        if let Some(r) = self.memo.get(&key) {
            return Ok(*r);
        }
        let spec = registry::find(&node.node_type).ok_or_else(|| {
            GraphError::new(
                ErrorKind::UnknownNodeType,
                format!("unknown node type '{}'", node.node_type),
            )
            .node(&node.name)
        })?;
        let (setup, what) = limits::setup_cost(node);
        if setup > 0.0 {
            let key = if node.node_type == "fourier" {
                "size"
            } else {
                "steps"
            };
            let span = node.param(key).map_or(&node.span, |p| p.value.span());
            *self.setup += setup;
            if *self.setup > self.budget.setup_cost {
                return Err(GraphError::new(
                    ErrorKind::LimitExceeded,
                    format!(
                        "{what} needs {} units of work to compile ({} in the document so \
                         far); the budget is {}",
                        figure(setup),
                        figure(*self.setup),
                        figure(self.budget.setup_cost)
                    ),
                )
                .node(&node.name)
                .key(key)
                .at(&self.doc.source, span));
            }
        }
        self.cost += limits::sample_extra(node);
        let seed = derive_seed(self.doc.seed, &node.name);
        let mut ctx = NodeCtx {
            c: self,
            node,
            spec,
            pts,
            seed,
        };
        let r = (spec.compile)(&mut ctx)?;
        if self.cost > self.budget.sample_cost {
            return Err(GraphError::new(
                ErrorKind::LimitExceeded,
                format!("{} units per sample counted", figure(self.cost)),
            )
            .node(&node.name));
        }
        self.memo.insert(key, r);
        Ok(r)
    }

    fn compile_value(
        &mut self,
        node: &NodeDef,
        key: &str,
        v: &'d Value,
        pts: PtReg,
    ) -> Result<ValReg, GraphError> {
        match v {
            Value::Integer(..) | Value::Number(..) => {
                let x = v.as_f64().unwrap_or(0.0) as f32;
                Ok(self.constant(&[x]))
            }
            Value::Text(..) | Value::List(..) => {
                let c = color_of(v).map_err(|m| {
                    GraphError::new(ErrorKind::InvalidValue, m)
                        .node(&node.name)
                        .key(key)
                })?;
                Ok(self.constant(&c))
            }
            Value::Ref(name, _) => {
                let target = self.index.get(name.as_str()).map(|&i| &self.doc.nodes[i]);
                let target = target.ok_or_else(|| {
                    GraphError::new(
                        ErrorKind::DanglingReference,
                        format!("undefined node '{name}'"),
                    )
                    .node(&node.name)
                    .key(key)
                })?;
                self.compile_node(target, pts)
            }
            Value::Node(inner) => self.compile_node(inner, pts),
            other => Err(GraphError::new(
                ErrorKind::TypeMismatch,
                format!("cannot use {} as an input", other.describe()),
            )
            .node(&node.name)
            .key(key)),
        }
    }

    fn constant(&mut self, v: &[f32]) -> ValReg {
        let dst = ValReg {
            base: self.alloc(v.len() as u32),
            channels: v.len() as u8,
        };
        let mut value = [0.0; 3];
        value[..v.len()].copy_from_slice(v);
        self.cost += 1.0;
        self.ops.push(Op::Const { dst, value });
        dst
    }
}

/// A linear colour from a colour constant (`"#rrggbb"` or `[r, g, b]`).
pub fn color_of(v: &Value) -> Result<Rgb, String> {
    match v {
        Value::Text(s, _) => parse_hex(s),
        Value::List(items, _) if items.len() == 3 => {
            let c: Vec<f32> = items
                .iter()
                .filter_map(|i| i.as_f64())
                .map(|x| x as f32)
                .collect();
            if c.len() == 3 {
                Ok([c[0], c[1], c[2]])
            } else {
                Err("a colour array holds three numbers".into())
            }
        }
        other => Err(format!("expected a colour, found {}", other.describe())),
    }
}

/// What a node's compile function sees: its parameters (defaults filled in), its inputs,
/// its seed and its points, and the program being built.
pub struct NodeCtx<'c, 'd> {
    c: &'c mut Compiler<'d>,
    node: &'d NodeDef,
    spec: &'static NodeSpec,
    pts: PtReg,
    seed: u32,
}

impl<'d> NodeCtx<'_, 'd> {
    /// The node's seed: derived from the document seed and the node's name.
    #[must_use]
    pub fn seed(&self) -> u32 {
        self.seed
    }

    /// The file `path` names under the compile's [`FileAccess`].
    ///
    /// # Errors
    /// [`ErrorKind::Forbidden`] when the policy refuses it.
    pub fn file(&self, path: &str) -> Result<std::path::PathBuf, GraphError> {
        self.c.files.resolve(path)
    }

    /// The node's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.node.name
    }

    /// The points the node is evaluated at.
    #[must_use]
    pub fn points(&self) -> PtReg {
        self.pts
    }

    fn error(&self, key: &str, msg: String) -> GraphError {
        GraphError::new(ErrorKind::InvalidValue, msg)
            .node(&self.node.name)
            .key(key)
    }

    /// The error for a choice word no declaration maps (the validator and [`Self::choice`]
    /// refuse words outside the list first, so this names a node whose mapping lacks one).
    pub(crate) fn unknown_choice(&self, key: &str, word: &str) -> GraphError {
        self.error(key, format!("no value is declared for the word \"{word}\""))
    }

    fn default(&self, key: &str) -> DefaultValue {
        self.spec
            .param(key)
            .map_or(DefaultValue::Absent, |p| p.default)
    }

    fn value(&self, key: &str) -> Option<&'d Value> {
        self.node.param(key).map(|p| &p.value)
    }

    /// True when the parameter was given.
    #[must_use]
    pub fn has(&self, key: &str) -> bool {
        self.node.param(key).is_some()
    }

    /// A number parameter (or its default).
    pub fn number(&self, key: &str) -> Result<f32, GraphError> {
        match (self.value(key), self.default(key)) {
            (Some(v), _) => v
                .as_f64()
                .map(|x| x as f32)
                .ok_or_else(|| self.error(key, "expected a number".into())),
            (None, DefaultValue::Number(x)) => Ok(x as f32),
            (None, DefaultValue::Integer(x)) => Ok(x as f32),
            _ => Err(self.error(key, "missing number".into())),
        }
    }

    /// An integer parameter (or its default).
    pub fn integer(&self, key: &str) -> Result<i64, GraphError> {
        match (self.value(key), self.default(key)) {
            (Some(Value::Integer(i, _)), _) => Ok(*i),
            (None, DefaultValue::Integer(x)) => Ok(x),
            _ => Err(self.error(key, "expected an integer".into())),
        }
    }

    /// A boolean parameter (or its default).
    pub fn flag(&self, key: &str) -> Result<bool, GraphError> {
        match (self.value(key), self.default(key)) {
            (Some(Value::Bool(b, _)), _) => Ok(*b),
            (None, DefaultValue::Bool(b)) => Ok(b),
            _ => Err(self.error(key, "expected a boolean".into())),
        }
    }

    /// A text parameter (required: text parameters have no default).
    pub fn text(&self, key: &str) -> Result<&'d str, GraphError> {
        match self.value(key) {
            Some(Value::Text(s, _)) => Ok(s.as_str()),
            _ => Err(self.error(key, "expected a string".into())),
        }
    }

    /// A choice parameter (or its default), as the registry's word.
    pub fn choice(&self, key: &str) -> Result<&'static str, GraphError> {
        let choices = match self.spec.param(key).map(|p| p.kind) {
            Some(ParamKind::Choice(c)) => c,
            _ => return Err(self.error(key, "not a choice parameter".into())),
        };
        let word = match (self.value(key), self.default(key)) {
            (Some(Value::Text(s, _)), _) => s.as_str(),
            (None, DefaultValue::Choice(c)) => c,
            _ => return Err(self.error(key, "expected a word".into())),
        };
        choices.iter().copied().find(|c| *c == word).ok_or_else(|| {
            self.error(
                key,
                format!("unknown value \"{word}\" (valid: {})", choices.join(", ")),
            )
        })
    }

    /// A vector parameter (or its default), a broadcast number expanded.
    pub fn vector(&self, key: &str) -> Result<Vec<f32>, GraphError> {
        let len = match self.spec.param(key).map(|p| p.kind) {
            Some(ParamKind::Vector { len, .. }) => len,
            _ => return Err(self.error(key, "not a vector parameter".into())),
        };
        match (self.value(key), self.default(key)) {
            (Some(Value::List(items, _)), _) => Ok(items
                .iter()
                .map(|i| i.as_f64().unwrap_or(0.0) as f32)
                .collect()),
            (Some(v), _) => {
                let x = v
                    .as_f64()
                    .ok_or_else(|| self.error(key, "expected numbers".into()))?;
                Ok(vec![x as f32; len])
            }
            (None, DefaultValue::Vector(d)) => Ok(d.iter().map(|x| *x as f32).collect()),
            _ => Err(self.error(key, "missing vector".into())),
        }
    }

    /// A list of vectors (3 or 4 components; a missing t is 0). Empty when absent.
    pub fn vectors(&self, key: &str) -> Result<Vec<[f32; 4]>, GraphError> {
        let Some(Value::List(items, _)) = self.value(key) else {
            return Ok(Vec::new());
        };
        items
            .iter()
            .map(|it| match it {
                Value::List(c, _) => {
                    let mut v = [0.0f32; 4];
                    for (k, x) in c.iter().take(4).enumerate() {
                        v[k] = x.as_f64().unwrap_or(0.0) as f32;
                    }
                    Ok(v)
                }
                _ => Err(self.error(key, "expected a vector".into())),
            })
            .collect()
    }

    /// Colour-ramp stops.
    pub fn stops(&self, key: &str) -> Result<Vec<(f32, Rgb)>, GraphError> {
        let Some(Value::List(items, _)) = self.value(key) else {
            return Err(self.error(key, "missing stops".into()));
        };
        let mut out = Vec::with_capacity(items.len());
        for it in items {
            let Value::Table(entries, _) = it else {
                return Err(self.error(key, "expected a stop".into()));
            };
            let at = entries
                .iter()
                .find(|(k, _)| k == "at")
                .and_then(|(_, v)| v.as_f64());
            let color = entries
                .iter()
                .find(|(k, _)| k == "color")
                .map(|(_, v)| color_of(v));
            match (at, color) {
                (Some(at), Some(Ok(c))) => out.push((at as f32, c)),
                (_, Some(Err(m))) => return Err(self.error(key, m)),
                _ => return Err(self.error(key, "a stop needs 'at' and 'color'".into())),
            }
        }
        Ok(out)
    }

    /// Compiles input `key` at the node's points (its constant default if absent).
    pub fn input(&mut self, key: &str) -> Result<ValReg, GraphError> {
        let pts = self.pts;
        self.input_at(key, pts)
    }

    /// Compiles input `key` at other points.
    pub fn input_at(&mut self, key: &str, pts: PtReg) -> Result<ValReg, GraphError> {
        match self.value(key) {
            Some(v) => {
                let node = self.node;
                self.c.compile_value(node, key, v, pts)
            }
            None => match self.default(key) {
                DefaultValue::Number(x) => Ok(self.c.constant(&[x as f32])),
                DefaultValue::Vector(v) if v.len() == 3 => {
                    Ok(self.c.constant(&[v[0] as f32, v[1] as f32, v[2] as f32]))
                }
                _ => Err(GraphError::new(
                    ErrorKind::MissingKey,
                    format!("missing required key '{key}'"),
                )
                .node(&self.node.name)
                .key(key)),
            },
        }
    }

    /// How much wider a footprint is at `pts` than at the input points.
    #[must_use]
    pub fn footprint_scale_at(&self, pts: PtReg) -> f32 {
        self.c.footprint_scale.get(&pts).copied().unwrap_or(1.0)
    }

    /// The highest frequency of a compiled value in cycles per unit of the input points,
    /// where known.
    #[must_use]
    pub fn detail(&self, v: ValReg) -> Option<f32> {
        self.c.detail.get(&v.base).copied()
    }

    /// Records `v`'s highest frequency (cycles per unit of the input points), where a node
    /// knows it better than its `frequency` parameter says.
    pub fn set_detail(&mut self, v: ValReg, cycles: f32) {
        self.c.detail.insert(v.base, cycles);
    }

    /// Records that `v`, computed at the node's points, changes by `local` per unit of those
    /// points (1 for a distance to a plane or an axis): a colour ramp of it is then filtered
    /// under a footprint ([`RampFilter`]).
    pub fn set_slope(&mut self, v: ValReg, local: f32) {
        let s = local.abs() * self.footprint_scale_at(self.pts);
        self.c.slope.insert(v.base, s);
    }

    /// The node's band limit at `pts` in cycles per unit of the input points: its
    /// `frequency` (1 for a node without one) times the footprint scale there.
    fn band_at(&self, pts: PtReg) -> f32 {
        let f = if self.spec.param("frequency").is_some() {
            self.number("frequency").unwrap_or(1.0)
        } else {
            1.0
        };
        f.abs() * self.footprint_scale_at(pts)
    }

    /// Emits an antialiased pattern: `fixed` (the pattern at its own `width`) when
    /// point-sampled, `varying` over the footprint at the node's points combined with
    /// `width` otherwise ([`Op::Filtered`]).
    pub fn filtered(
        &mut self,
        fixed: impl Field + 'static,
        varying: Arc<dyn crate::program::VaryingFilter>,
        width: f32,
    ) -> ValReg {
        let pts = self.pts;
        let dst = self.alloc(1);
        let scale = self.footprint_scale_at(pts);
        self.emit(Op::Filtered {
            pts,
            dst: dst.base,
            fixed: SharedField(Arc::new(fixed)),
            varying,
            width,
            scale,
        });
        let band = self.band_at(pts);
        self.c.detail.insert(dst.base, band);
        dst
    }

    /// Allocates a value register of `channels` channels.
    pub fn alloc(&mut self, channels: u8) -> ValReg {
        ValReg {
            base: self.c.alloc(u32::from(channels)),
            channels,
        }
    }

    /// Allocates a point register.
    pub fn alloc_points(&mut self) -> PtReg {
        PtReg(self.c.alloc(4))
    }

    /// Appends an operation (its destination must be freshly allocated).
    pub fn emit(&mut self, mut op: Op) {
        let derived = match &op {
            Op::Affine { src, dst, m } => {
                let diagonal = (0..4).all(|i| (0..4).all(|j| i == j || m[i][j] == 0.0));
                let d = self.c.linear.get(src).copied().flatten();
                Some((
                    *dst,
                    d.filter(|_| diagonal)
                        .map(|d| [0, 1, 2, 3].map(|i| d[i] * m[i][i])),
                ))
            }
            Op::ScaleShift {
                src, dst, scale, ..
            } => {
                let d = self.c.linear.get(src).copied().flatten();
                Some((*dst, d.map(|d| d.map(|v| v * scale))))
            }
            Op::Displace { src, dst, .. } => {
                Some((*dst, self.c.linear.get(src).copied().flatten()))
            }
            _ => None,
        };
        let rate = match &op {
            Op::Affine { src, dst, m } => Some((
                *dst,
                self.c
                    .time_rate
                    .get(src)
                    .copied()
                    .flatten()
                    .map(|r| [0, 1, 2, 3].map(|i| (0..4).map(|j| m[i][j] * r[j]).sum::<f32>())),
            )),
            Op::ScaleShift {
                src, dst, scale, ..
            } => Some((
                *dst,
                self.c
                    .time_rate
                    .get(src)
                    .copied()
                    .flatten()
                    .map(|r| r.map(|v| v * scale)),
            )),
            // A warp adds a displacement that is itself periodic in time under a loop
            // compile, so the time rate of the undisplaced points carries over.
            Op::Displace { src, dst, .. } => {
                Some((*dst, self.c.time_rate.get(src).copied().flatten()))
            }
            _ => None,
        };
        if let Some((dst, d)) = derived {
            self.c.linear.insert(dst, d);
        }
        let scale_of =
            |c: &Compiler<'_>, p: &PtReg| c.footprint_scale.get(p).copied().unwrap_or(1.0);
        let stretch = match &op {
            Op::Affine { src, dst, m } => {
                let column = |j: usize| (0..3).map(|i| m[i][j] * m[i][j]).sum::<f32>().sqrt();
                let s = column(0).max(column(1)).max(column(2));
                Some((*dst, scale_of(self.c, src) * s))
            }
            Op::ScaleShift {
                src, dst, scale, ..
            } => Some((*dst, scale_of(self.c, src) * scale.abs())),
            Op::Displace { src, dst, .. } => Some((*dst, scale_of(self.c, src))),
            _ => None,
        };
        if let Some((dst, s)) = stretch {
            self.c.footprint_scale.insert(dst, s);
        }
        let detail = |c: &Compiler<'_>, regs: &[u32]| {
            regs.iter()
                .filter_map(|r| c.detail.get(r).copied())
                .reduce(f32::max)
        };
        let band = match &op {
            Op::Map { src, dst, .. } => Some((dst.base, detail(self.c, &[src.base]))),
            Op::Zip { a, b, dst, .. } => Some((dst.base, detail(self.c, &[a.base, b.base]))),
            Op::Mix { a, b, t, dst } => Some((dst.base, detail(self.c, &[a.base, b.base, *t]))),
            Op::Fractal { values, dst, .. } => Some((*dst, detail(self.c, values))),
            Op::Ramp { src, dst, .. } => Some((dst.base, detail(self.c, &[*src]))),
            Op::Custom { inputs, dst, .. } => Some((*dst, detail(self.c, inputs))),
            _ => None,
        };
        if let Some((dst, Some(f))) = band {
            self.c.detail.insert(dst, f);
        }
        let slope = |c: &Compiler<'_>, r: u32| c.slope.get(&r).copied();
        let change = match &op {
            Op::Map { src, dst, f } if src.channels == 1 => match f {
                Unary::ScaleBias(s, _) => slope(self.c, src.base).map(|v| (dst.base, v * s.abs())),
                _ => slope(self.c, src.base).map(|v| (dst.base, v)),
            },
            Op::Zip { a, b, dst, f } if dst.channels == 1 => {
                let (x, y) = (slope(self.c, a.base), slope(self.c, b.base));
                match f {
                    Binary::Add | Binary::Sub if x.is_some() || y.is_some() => {
                        Some((dst.base, x.unwrap_or(0.0) + y.unwrap_or(0.0)))
                    }
                    Binary::Min | Binary::Max if x.is_some() || y.is_some() => {
                        Some((dst.base, x.unwrap_or(0.0).max(y.unwrap_or(0.0))))
                    }
                    _ => None,
                }
            }
            _ => None,
        };
        if let Some((dst, v)) = change {
            self.c.slope.insert(dst, v);
        }
        if let Op::Ramp {
            src, ramp, filter, ..
        } = &mut op
        {
            if let Some(s) = self.c.slope.get(src) {
                *filter = RampFilter::new(ramp, *s);
            }
        }
        if let Some((dst, r)) = rate {
            self.c.time_rate.insert(dst, r);
        }
        self.c.cost += 1.0;
        self.c.ops.push(op);
    }

    /// The number of operations emitted so far: where a fractal sum's octaves start, for
    /// [`NodeCtx::fuse_octaves`].
    #[must_use]
    pub fn emitted(&self) -> usize {
        self.c.ops.len()
    }

    /// Takes the operations emitted from `start` on as the [`FusedOctaves`] of a fractal
    /// sum at `base`, when they are what a fractal of one lattice noise emits — per octave
    /// `i`, a `ScaleShift` of `base` and the noise at its points giving `values[i]` — and
    /// the noise has its own octave sum ([`Field::octave_sum_block`]). A tileable or
    /// time-loop compile fits each octave's noise period to its points (the octaves' noises
    /// then differ), so it is not fused; otherwise a node's noise depends on its parameters
    /// and seed alone, and every octave's is the same. `None` leaves the operations in place.
    pub fn fuse_octaves(
        &mut self,
        start: usize,
        base: PtReg,
        kind: FractalKind,
        octaves: &[Octave],
        values: &[u32],
    ) -> Option<Box<FusedOctaves>> {
        if self.tileable() || self.c.loop_time.is_some() {
            return None;
        }
        let ops = self.c.ops.get(start..)?;
        if ops.len() != 2 * octaves.len() || values.len() != octaves.len() || octaves.is_empty() {
            return None;
        }
        let mut fused = Vec::with_capacity(octaves.len());
        let mut field = None;
        for ((pair, o), &v) in ops.chunks_exact(2).zip(octaves).zip(values) {
            let [Op::ScaleShift {
                src,
                dst,
                scale,
                shift,
            }, Op::Field {
                pts,
                dst: out,
                field: f,
            }] = pair
            else {
                return None;
            };
            if *src != base || pts != dst || *out != v {
                return None;
            }
            fused.push(Octave {
                frequency: *scale,
                amplitude: o.amplitude,
                drift: *shift,
            });
            field.get_or_insert_with(|| f.clone());
        }
        let field = field?;
        let empty = Points::new(&[], &[], &[], &[]);
        let sum = OctaveSum {
            kind,
            octaves: &fused,
        };
        if !field.0.octave_sum_block(sum, empty, &mut []) {
            return None;
        }
        Some(Box::new(FusedOctaves {
            field,
            pts: base,
            octaves: fused,
            ops: self.c.ops.split_off(start),
        }))
    }

    /// True when compiling for a tileable output ([`CompileOptions::tileable`]).
    #[must_use]
    pub fn tileable(&self) -> bool {
        self.c.tileable
    }

    /// For a tileable output, the lattice period `[px, py, 0, 0]` (in cells) that makes a
    /// lattice of `frequency` cells per unit repeat with period 1 in x and y at this node's
    /// points; `None` when the output need not tile. `multiple` is the cell count the
    /// pattern repeats after (1 for noise, 2 for a checkerboard).
    ///
    /// With [`CompileOptions::loop_time`] the period also covers time: each axis whose
    /// coordinate moves with `t` gets the whole number of cells it moves through in one
    /// loop (it must be a multiple of the tiling period where both apply).
    pub fn tile_period(
        &self,
        frequency: f32,
        multiple: u32,
    ) -> Result<Option<[u32; 4]>, GraphError> {
        let space = self.space_period(frequency, multiple)?;
        let Some(loop_time) = self.c.loop_time else {
            return Ok(space);
        };
        let Some(rate) = self.c.time_rate.get(&self.pts).copied().flatten() else {
            return Err(self.unloopable("its domain's motion in time is unknown"));
        };
        let mut period = space.unwrap_or([0; 4]);
        for (a, axis) in ["x", "y", "z", "t"].iter().enumerate() {
            let cells = (f64::from(frequency) * f64::from(rate[a]) * f64::from(loop_time)).abs();
            if cells < 1e-9 {
                continue;
            }
            let whole = cells.round();
            let m = f64::from(multiple.max(1));
            if whole < 1.0 || (cells - whole).abs() > 1e-4 * whole || whole % m != 0.0 {
                return Err(self.unloopable(&format!(
                    "its points move {cells} lattice cells in {axis} over one loop; a loop needs \
                     a whole{} number (change the period, the frequency or the speed)",
                    if multiple > 1 {
                        format!(", multiple-of-{multiple}")
                    } else {
                        String::new()
                    }
                )));
            }
            let w = whole as u32;
            if period[a] != 0 && !w.is_multiple_of(period[a]) {
                return Err(self.unloopable(&format!(
                    "its {w}-cell motion in {axis} over one loop is not a multiple of its \
                     {}-cell tiling period",
                    period[a]
                )));
            }
            period[a] = w;
        }
        Ok(Some(period))
    }

    fn unloopable(&self, why: &str) -> GraphError {
        GraphError::new(
            ErrorKind::InvalidValue,
            format!("cannot make the output loop in time: {why}"),
        )
        .node(&self.node.name)
    }

    /// True when compiling for a time loop ([`CompileOptions::loop_time`]).
    #[must_use]
    pub fn loop_time(&self) -> Option<f32> {
        self.c.loop_time
    }

    fn space_period(&self, frequency: f32, multiple: u32) -> Result<Option<[u32; 4]>, GraphError> {
        if !self.c.tileable {
            return Ok(None);
        }
        let Some(d) = self.c.linear.get(&self.pts).copied().flatten() else {
            return Err(self.untileable("its domain is rotated or sheared"));
        };
        let mut period = [0u32; 4];
        for (a, axis) in ["x", "y"].iter().enumerate() {
            let cells = f64::from(frequency) * f64::from(d[a]).abs();
            let whole = cells.round();
            let m = f64::from(multiple.max(1));
            if whole < 1.0 || (cells - whole).abs() > 1e-4 * whole.max(1.0) || whole % m != 0.0 {
                return Err(self.untileable(&format!(
                    "it has {cells} lattice cells across the unit square in {axis}; tiling needs a \
                     whole{} number",
                    if multiple > 1 { format!(", multiple-of-{multiple}") } else { String::new() }
                )));
            }
            period[a] = whole as u32;
        }
        Ok(Some(period))
    }

    /// For a tileable output, an error saying this node cannot tile (a field that is not
    /// periodic, such as a distance to a plane); `Ok` otherwise.
    pub fn check_tileable(&self, why: &str) -> Result<(), GraphError> {
        if self.c.tileable {
            Err(self.untileable(why))
        } else {
            Ok(())
        }
    }

    fn untileable(&self, why: &str) -> GraphError {
        GraphError::new(
            ErrorKind::InvalidValue,
            format!("cannot make the output tileable: {why}"),
        )
        .node(&self.node.name)
    }

    /// Emits `field` evaluated at `pts` and returns its scalar register.
    pub fn field_at(&mut self, field: Arc<dyn Field>, pts: PtReg) -> ValReg {
        let dst = self.alloc(1);
        self.emit(Op::Field {
            pts,
            dst: dst.base,
            field: SharedField(field),
        });
        let band = self.band_at(pts);
        self.c.detail.insert(dst.base, band);
        dst
    }

    /// Emits `field` evaluated at the node's points.
    pub fn field(&mut self, field: impl Field + 'static) -> ValReg {
        let pts = self.pts;
        self.field_at(Arc::new(field), pts)
    }
}
