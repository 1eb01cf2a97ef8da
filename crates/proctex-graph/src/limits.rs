//! Work limits: what a document may ask for before any work is done.
//!
//! A graph is data, and a document from a file, a web request or a worker queue is
//! untrusted: its size, its depth and the work it implies are bounded before anything is
//! allocated or simulated, and a document over a bound is an error that names the limit,
//! the estimate and the node — never a stack overflow, an out-of-memory abort or a render
//! that runs for hours.
//!
//! | bound | limit | checked by |
//! |---|---|---|
//! | nodes in a document (named and inline) | [`MAX_NODES`] | [`validate`](crate::validate::validate) |
//! | depth of nested inputs (references and inline nodes) | [`MAX_DEPTH`] | [`validate`](crate::validate::validate) |
//! | work per sample | [`Budget::sample_cost`] | [`Graph::compile_with`](crate::Graph::compile_with) |
//! | one-time work while compiling | [`Budget::setup_cost`] | [`Graph::compile_with`](crate::Graph::compile_with) |
//!
//! # The cost model
//! The **per-sample cost** of an output counts the operations of its compiled program —
//! one unit per operation run on every sample: a noise or pattern evaluation, an arithmetic
//! node, a transform, a fractal octave's domain — plus the work inside the impulse and
//! cellular nodes, one unit per four expected impulses or feature points visited
//! ([`sample_extra`]). The program is flat, with shared subgraphs compiled once, so the
//! count is exact for what runs; what it leaves out (the cost difference between a
//! constant and a noise) is a factor of a few, not of the thousands that nested fractal
//! sums reach: a fractal multiplies its source's cost by its octave count, so fractals of
//! fractals of 24 octaves cost 24ⁿ. Compilation stops as soon as the count passes the
//! budget, so an over-budget document costs no more than the budget to reject.
//!
//! The **setup cost** counts one-time work done while compiling: the cell updates of a
//! `reaction_diffusion` simulation (size² × steps) and the samples of a `fourier` grid
//! times their FFT passes (sizeᵈ × log₂ sizeᵈ) ([`setup_cost`]), summed over every place
//! the node is compiled.
//!
//! The defaults ([`Budget::DEFAULT`]) admit every preset with a wide margin (each uses
//! under a twentieth of the per-sample budget and a hundredth of the setup budget, which
//! the presets' tests check) and refuse what would take hours; [`Budget::scaled`] raises
//! or lowers every limit at once (the CLI's `--budget` flag).

use crate::document::{Document, NodeDef, Value};
use crate::registry::{self, DefaultValue, ParamKind};

/// The most nodes a document may hold, named and inline together.
pub const MAX_NODES: usize = 100_000;

/// The deepest chain of nested inputs (a node's input referring to or holding a node whose
/// input refers to another, …) a document may have. Validation, compilation and the
/// nominal-range rule walk inputs recursively, and this bound keeps their stack use under
/// about 1 MiB on any thread, so documents can be compiled on small worker stacks.
pub const MAX_DEPTH: usize = 256;

/// The work a compiled graph may imply (see the module docs for the units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// The most units of work per sample of one output.
    pub sample_cost: f64,
    /// The most units of one-time work (simulations, spectral synthesis) while compiling.
    pub setup_cost: f64,
}

impl Budget {
    /// The default limits: 4 096 units per sample (a few microseconds a sample), and 10¹⁰
    /// setup units (seconds to a minute of simulation on one core).
    pub const DEFAULT: Budget = Budget {
        sample_cost: 4096.0,
        setup_cost: 1.0e10,
    };

    /// No limits (for trusted documents whose cost is known).
    pub const UNLIMITED: Budget = Budget {
        sample_cost: f64::INFINITY,
        setup_cost: f64::INFINITY,
    };

    /// Every limit of the default multiplied by `factor` (a factor that is not a positive
    /// number gives the default).
    #[must_use]
    pub fn scaled(factor: f64) -> Budget {
        if factor.is_nan() || factor <= 0.0 {
            return Budget::DEFAULT;
        }
        Budget {
            sample_cost: Budget::DEFAULT.sample_cost * factor,
            setup_cost: Budget::DEFAULT.setup_cost * factor,
        }
    }
}

impl Default for Budget {
    fn default() -> Self {
        Budget::DEFAULT
    }
}

/// A number parameter of `node` as given, else its registry default.
fn number(node: &NodeDef, key: &str) -> Option<f64> {
    if let Some(p) = node.param(key) {
        return p.value.as_f64();
    }
    let spec = registry::find(&node.node_type)?;
    match spec.param(key)?.default {
        DefaultValue::Number(x) => Some(x),
        DefaultValue::Integer(i) => Some(i as f64),
        _ => None,
    }
}

/// A choice parameter of `node` as given, else its registry default.
fn word<'a>(node: &'a NodeDef, key: &str) -> Option<&'a str> {
    if let Some(p) = node.param(key) {
        return match &p.value {
            Value::Text(s, _) => Some(s.as_str()),
            _ => None,
        };
    }
    let spec = registry::find(&node.node_type)?;
    match spec.param(key)?.default {
        DefaultValue::Choice(c) => Some(c),
        _ => None,
    }
}

/// The work per sample inside a node beyond its one operation: one unit per four expected
/// impulses or feature points visited. Gabor and sparse convolution visit `density`
/// impulses in each of the 3ᵈ cells around the point; Worley with Poisson points visits
/// `density` points in each of up to 5ᵈ cells. Other nodes: 0.
#[must_use]
pub fn sample_extra(node: &NodeDef) -> f64 {
    let dims = number(node, "dimensions").unwrap_or(2.0).clamp(1.0, 4.0);
    match node.node_type.as_str() {
        "gabor" | "sparse_convolution" => {
            number(node, "density").unwrap_or(1.0).max(0.0) * 3f64.powi(dims as i32) / 4.0
        }
        "worley" if word(node, "points") == Some("poisson") => {
            number(node, "density").unwrap_or(1.0).max(0.0) * 5f64.powi(dims as i32) / 4.0
        }
        _ => 0.0,
    }
}

/// The one-time work of compiling a node, with a phrase saying what it is: a
/// `reaction_diffusion` simulation costs size² × steps cell updates, a `fourier` grid
/// sizeᵈ samples times log₂ sizeᵈ FFT passes. Other nodes: 0.
#[must_use]
pub fn setup_cost(node: &NodeDef) -> (f64, String) {
    match node.node_type.as_str() {
        "reaction_diffusion" => {
            let size = number(node, "size").unwrap_or(0.0).max(0.0);
            let steps = number(node, "steps").unwrap_or(0.0).max(0.0);
            (
                size * size * steps,
                format!("a {size}² grid simulated for {steps} steps"),
            )
        }
        "fourier" => {
            let size = number(node, "size").unwrap_or(0.0).max(2.0);
            let dims = number(node, "dimensions").unwrap_or(2.0).clamp(1.0, 3.0);
            let samples = size.powi(dims as i32);
            (
                samples * samples.log2().max(1.0),
                format!("a {size}^{dims} spectral synthesis"),
            )
        }
        _ => (0.0, String::new()),
    }
}

/// An estimate of the per-sample cost of `node` in `doc`, made from the document without
/// compiling: one unit for the node (a fractal: one per octave for its domain and one for
/// its sum; `marble` and `wood`: the operations of their built-in noise), its
/// [`sample_extra`], and the cost of every input (times the octave count for a fractal's
/// source). Shared subgraphs are counted at every use, so it can exceed what compiling
/// counts; constants and small helper operations are left out, so it can fall a little
/// below. It is the figure errors quote beside the budget. Saturates at `f64::MAX`.
/// Expects a validated document (its depth is bounded by [`MAX_DEPTH`]).
#[must_use]
pub fn estimate(doc: &Document, node: &NodeDef) -> f64 {
    let index = doc.node_index();
    let mut memo = std::collections::HashMap::new();
    estimate_in(doc, &index, node, &mut memo, 0)
}

fn estimate_in<'d>(
    doc: &'d Document,
    index: &std::collections::HashMap<&'d str, usize>,
    node: &'d NodeDef,
    memo: &mut std::collections::HashMap<&'d str, f64>,
    depth: usize,
) -> f64 {
    if let Some(c) = (!node.inline)
        .then(|| memo.get(node.name.as_str()))
        .flatten()
    {
        return *c;
    }
    let octaves = if node.node_type == "fractal" {
        number(node, "octaves").unwrap_or(1.0).max(1.0)
    } else {
        1.0
    };
    let own = match node.node_type.as_str() {
        "fractal" => 2.0 * octaves + 1.0,
        "marble" => 2.0 * number(node, "octaves").unwrap_or(1.0).max(1.0) + 6.0,
        "wood" => 10.0,
        _ => 1.0,
    };
    let mut cost = own + sample_extra(node);
    if let Some(spec) = registry::find(&node.node_type) {
        for ps in spec.params {
            if !matches!(ps.kind, ParamKind::Input(_)) {
                continue;
            }
            let Some(p) = node.param(ps.name) else {
                continue;
            };
            let input = match &p.value {
                Value::Ref(r, _) => index.get(r.as_str()).map(|&i| &doc.nodes[i]),
                Value::Node(inner) => Some(&**inner),
                _ => None,
            };
            let Some(input) = input.filter(|_| depth < MAX_DEPTH) else {
                continue;
            };
            let times = if ps.name == "source" { octaves } else { 1.0 };
            cost += times * estimate_in(doc, index, input, memo, depth + 1);
        }
    }
    let cost = cost.min(f64::MAX);
    if !node.inline {
        memo.insert(node.name.as_str(), cost);
    }
    cost
}

/// `x` written with thousands separators (`12 345`), or in scientific notation when large.
#[must_use]
pub fn figure(x: f64) -> String {
    if !x.is_finite() || x >= 1.0e12 {
        return format!("{x:.2e}");
    }
    let digits = format!("{:.0}", x.max(0.0));
    let mut out = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(ch);
    }
    out
}
