//! Validation: every check that needs the node registry, run before compiling.
//!
//! Checks, in order: node types exist (the message lists the valid ones); keys are known
//! (listing the valid keys); required keys are present; every value has its parameter's
//! kind and lies in its range and is finite; the document holds at most
//! [`MAX_NODES`] nodes; references name existing nodes; references form no cycle; no chain
//! of nested inputs is deeper than [`MAX_DEPTH`] (checked without recursion, so a
//! document of any depth gets an error, never a stack overflow); inputs get the type they
//! need (a colour where a scalar is needed is an error); outputs name existing nodes.
//! Errors carry file, line, column, node and key.

use std::collections::HashMap;

use proctex_textures::color::parse_hex;

use crate::document::{Document, NodeDef, Value};
use crate::error::{ErrorKind, GraphError, Span};
use crate::limits::{MAX_DEPTH, MAX_NODES};
use crate::registry::{self, DefaultValue, InputType, NodeSpec, OutputRule, ParamKind, ValueType};

struct Checker<'d> {
    doc: &'d Document,
    index: HashMap<&'d str, usize>,
    state: HashMap<&'d str, Option<ValueType>>,
    stack: Vec<&'d str>,
}

/// A reference from one node's input to a named node.
struct Edge<'d> {
    /// The node holding the input (an inline node's path for inputs inside it).
    from: &'d str,
    /// The input's key.
    key: &'d str,
    /// The referenced node.
    to: &'d str,
    /// Where the reference stands.
    span: &'d Span,
    /// Inline nodes between the named node and the reference (0: its own input).
    nesting: usize,
}

/// The references of a named node's inputs (inside its inline nodes too, in the order
/// type checking visits them), and the depth of its deepest inline node.
fn edges<'d>(node: &'d NodeDef, nesting: usize, out: &mut Vec<Edge<'d>>) -> usize {
    let Some(spec) = registry::find(&node.node_type) else {
        return nesting;
    };
    let mut deepest = nesting;
    for ps in spec.params {
        if !matches!(ps.kind, ParamKind::Input(_)) {
            continue;
        }
        match node.param(ps.name).map(|p| &p.value) {
            Some(Value::Ref(r, span)) => out.push(Edge {
                from: &node.name,
                key: ps.name,
                to: r,
                span,
                nesting,
            }),
            Some(Value::Node(inner)) => deepest = deepest.max(edges(inner, nesting + 1, out)),
            _ => {}
        }
    }
    deepest
}

/// Nodes in the document, named and inline.
fn count_nodes(doc: &Document) -> usize {
    fn inline(n: &NodeDef) -> usize {
        n.params
            .iter()
            .map(|p| match &p.value {
                Value::Node(inner) => 1 + inline(inner),
                _ => 0,
            })
            .sum()
    }
    doc.nodes.iter().map(|n| 1 + inline(n)).sum()
}

/// The walk's state of a named node.
enum Mark {
    /// On the walk's stack.
    Open,
    /// Finished: the depth of its deepest chain of nested inputs (1: no node inputs).
    Done(usize),
}

/// A named node on the walk's stack: its references, the next one to visit, and its depth
/// so far.
struct Frame<'d> {
    node: usize,
    edges: Vec<Edge<'d>>,
    next: usize,
    depth: usize,
}

impl<'d> Checker<'d> {
    /// The reference structure, without recursion over references (so any depth is safe):
    /// the node count is at most [`MAX_NODES`], references form no cycle, and no chain of
    /// nested inputs is deeper than [`MAX_DEPTH`]. A depth-first walk with an explicit
    /// stack, visiting nodes and inputs in the order type checking does, so a cycle is
    /// reported as type checking would.
    fn structure(&self) -> Result<(), GraphError> {
        let count = count_nodes(self.doc);
        if count > MAX_NODES {
            return Err(GraphError::new(
                ErrorKind::LimitExceeded,
                format!(
                    "the document has {count} nodes; the limit is {MAX_NODES} (named and inline)"
                ),
            )
            .at(&self.doc.source, &self.doc.nodes[0].span));
        }
        let nodes = &self.doc.nodes;
        let mut mark: Vec<Option<Mark>> = (0..nodes.len()).map(|_| None).collect();
        let open = |i: usize, mark: &mut Vec<Option<Mark>>| {
            let mut out = Vec::new();
            let depth = edges(&nodes[i], 0, &mut out) + 1;
            mark[i] = Some(Mark::Open);
            Frame {
                node: i,
                edges: out,
                next: 0,
                depth,
            }
        };
        for root in 0..nodes.len() {
            if mark[root].is_some() {
                continue;
            }
            let mut stack = vec![open(root, &mut mark)];
            while let Some(top) = stack.last_mut() {
                if top.next == top.edges.len() {
                    let done = stack.pop().expect("the stack is not empty");
                    mark[done.node] = Some(Mark::Done(done.depth));
                    if let Some(parent) = stack.last_mut() {
                        let e = &parent.edges[parent.next - 1];
                        parent.depth = parent.depth.max(e.nesting + 1 + done.depth);
                    }
                    continue;
                }
                let e = &top.edges[top.next];
                let (from, key, target, span, nesting) = (e.from, e.key, e.to, e.span, e.nesting);
                top.next += 1;
                let Some(&to) = self.index.get(target) else {
                    return Err(self.err(
                        ErrorKind::DanglingReference,
                        format!("reference to undefined node '{target}'"),
                        from,
                        Some(key),
                        span,
                    ));
                };
                match mark[to] {
                    Some(Mark::Done(d)) => top.depth = top.depth.max(nesting + 1 + d),
                    Some(Mark::Open) => {
                        let start = stack.iter().position(|f| f.node == to).unwrap_or(0);
                        let mut cycle: Vec<&str> = stack[start..]
                            .iter()
                            .map(|f| nodes[f.node].name.as_str())
                            .collect();
                        cycle.push(&nodes[to].name);
                        return Err(self.err(
                            ErrorKind::Cycle,
                            format!("reference cycle: {}", cycle.join(" -> ")),
                            from,
                            Some(key),
                            span,
                        ));
                    }
                    None => {
                        let frame = open(to, &mut mark);
                        stack.push(frame);
                    }
                }
            }
        }
        let depth = |i: usize| match mark[i] {
            Some(Mark::Done(d)) => d,
            _ => 0,
        };
        let Some(deepest) = (0..nodes.len()).max_by_key(|&i| (depth(i), std::cmp::Reverse(i)))
        else {
            return Ok(());
        };
        if depth(deepest) <= MAX_DEPTH {
            return Ok(());
        }
        // The chain: from the deepest node, follow the reference to the deepest input.
        let mut chain = vec![nodes[deepest].name.as_str()];
        let mut at = deepest;
        while chain.len() < 4 {
            let mut out = Vec::new();
            edges(&nodes[at], 0, &mut out);
            let Some(next) = out
                .iter()
                .filter_map(|e| self.index.get(e.to).copied())
                .max_by_key(|&i| depth(i))
            else {
                break;
            };
            chain.push(&nodes[next].name);
            at = next;
        }
        let node = &nodes[deepest];
        Err(self.err(
            ErrorKind::LimitExceeded,
            format!(
                "its inputs nest {} nodes deep ({} -> …); the limit is {MAX_DEPTH}",
                depth(deepest),
                chain.join(" -> ")
            ),
            &node.name,
            None,
            &node.span,
        ))
    }
}

impl<'d> Checker<'d> {
    fn err(
        &self,
        kind: ErrorKind,
        msg: String,
        node: &str,
        key: Option<&str>,
        span: &Span,
    ) -> GraphError {
        let mut e = GraphError::new(kind, msg)
            .node(node)
            .at(&self.doc.source, span);
        if let Some(k) = key {
            e = e.key(k);
        }
        e
    }

    fn spec(&self, node: &NodeDef) -> Result<&'static NodeSpec, GraphError> {
        registry::find(&node.node_type).ok_or_else(|| {
            self.err(
                ErrorKind::UnknownNodeType,
                format!(
                    "unknown node type '{}' (valid: {})",
                    node.node_type,
                    registry::names()
                ),
                &node.name,
                Some("type"),
                &node.type_span,
            )
        })
    }

    /// Structure, kinds and ranges of one node (recursing into inline nodes).
    fn check_node(&self, node: &'d NodeDef) -> Result<(), GraphError> {
        let spec = self.spec(node)?;
        for p in &node.params {
            let Some(ps) = spec.param(&p.key) else {
                let valid: Vec<&str> = spec.params.iter().map(|p| p.name).collect();
                return Err(self.err(
                    ErrorKind::UnknownKey,
                    format!(
                        "unknown key '{}' for node type '{}' (valid: {})",
                        p.key,
                        spec.name,
                        valid.join(", ")
                    ),
                    &node.name,
                    Some(&p.key),
                    &p.key_span,
                ));
            };
            self.check_value(node, ps.name, ps.kind, &p.value)?;
        }
        for ps in spec.params {
            if ps.default == DefaultValue::Required && node.param(ps.name).is_none() {
                return Err(self.err(
                    ErrorKind::MissingKey,
                    format!(
                        "missing required key '{}' ({})",
                        ps.name,
                        ps.kind.describe()
                    ),
                    &node.name,
                    Some(ps.name),
                    &node.span,
                ));
            }
        }
        Ok(())
    }

    fn number(
        &self,
        node: &NodeDef,
        key: &str,
        v: &Value,
        min: f64,
        max: f64,
    ) -> Result<f64, GraphError> {
        let Some(x) = v.as_f64() else {
            return Err(self.err(
                ErrorKind::TypeMismatch,
                format!("expected a number, found {}", v.describe()),
                &node.name,
                Some(key),
                v.span(),
            ));
        };
        if !x.is_finite() {
            return Err(self.err(
                ErrorKind::NonFinite,
                format!("value {x} is not finite"),
                &node.name,
                Some(key),
                v.span(),
            ));
        }
        if x < min || x > max {
            return Err(self.err(
                ErrorKind::OutOfRange,
                format!("value {x} is out of range [{min}, {max}]"),
                &node.name,
                Some(key),
                v.span(),
            ));
        }
        Ok(x)
    }

    fn color_constant(&self, node: &NodeDef, key: &str, v: &Value) -> Result<(), GraphError> {
        match v {
            Value::Text(s, span) => parse_hex(s)
                .map(|_| ())
                .map_err(|m| self.err(ErrorKind::InvalidValue, m, &node.name, Some(key), span)),
            Value::List(items, span) if items.len() == 3 => {
                for i in items {
                    self.number(node, key, i, f64::MIN, f64::MAX)?;
                }
                let _ = span;
                Ok(())
            }
            other => Err(self.err(
                ErrorKind::TypeMismatch,
                format!(
                    "expected a colour (\"#rrggbb\" or [r, g, b]), found {}",
                    other.describe()
                ),
                &node.name,
                Some(key),
                other.span(),
            )),
        }
    }

    /// A type mismatch at `key`: `what` was expected, `v` was found.
    fn mismatch(&self, node: &NodeDef, key: &str, v: &Value, what: &str) -> GraphError {
        self.err(
            ErrorKind::TypeMismatch,
            format!("expected {what}, found {}", v.describe()),
            &node.name,
            Some(key),
            v.span(),
        )
    }

    /// Checks the value of parameter `key` against its kind.
    fn check_value(
        &self,
        node: &'d NodeDef,
        key: &str,
        kind: ParamKind,
        v: &'d Value,
    ) -> Result<(), GraphError> {
        let expect = |ok: bool, what: &str| {
            if ok {
                Ok(())
            } else {
                Err(self.mismatch(node, key, v, what))
            }
        };
        match kind {
            ParamKind::Input(it) => self.check_input(node, key, it, v),
            ParamKind::Number { min, max } => self.number(node, key, v, min, max).map(|_| ()),
            ParamKind::Integer { min, max } => match v {
                Value::Integer(i, span) if *i < min || *i > max => Err(self.err(
                    ErrorKind::OutOfRange,
                    format!("value {i} is out of range [{min}, {max}]"),
                    &node.name,
                    Some(key),
                    span,
                )),
                _ => expect(matches!(v, Value::Integer(..)), "an integer"),
            },
            ParamKind::Bool => expect(matches!(v, Value::Bool(..)), "true or false"),
            ParamKind::Text => expect(matches!(v, Value::Text(..)), "a string"),
            ParamKind::Choice(choices) => self.check_choice(node, key, choices, v),
            ParamKind::Vector {
                len,
                min,
                max,
                broadcast,
            } => self.check_vector(node, key, (len, min, max, broadcast), v),
            ParamKind::VectorList => self.check_vector_list(node, key, v),
            ParamKind::Stops => self.check_stops(node, key, v),
        }
    }

    /// An input: a number, a colour constant (where colours are accepted), a reference to a
    /// defined node or an inline node.
    fn check_input(
        &self,
        node: &'d NodeDef,
        key: &str,
        it: InputType,
        v: &'d Value,
    ) -> Result<(), GraphError> {
        match v {
            Value::Integer(..) | Value::Number(..) => {
                self.number(node, key, v, f64::MIN, f64::MAX).map(|_| ())
            }
            Value::Text(..) | Value::List(..) if it != InputType::Scalar => {
                self.color_constant(node, key, v)
            }
            Value::Text(..) | Value::List(..) => Err(self.err(
                ErrorKind::TypeMismatch,
                "expects a scalar, but a colour constant was given".into(),
                &node.name,
                Some(key),
                v.span(),
            )),
            Value::Ref(name, span) => {
                if self.doc.node(name).is_none() {
                    Err(self.err(
                        ErrorKind::DanglingReference,
                        format!("reference to undefined node '{name}'"),
                        &node.name,
                        Some(key),
                        span,
                    ))
                } else {
                    Ok(())
                }
            }
            Value::Node(inner) => self.check_node(inner),
            _ => Err(self.mismatch(
                node,
                key,
                v,
                "a number, a colour, { ref = \"name\" } or an inline node",
            )),
        }
    }

    /// One of the words `choices`.
    fn check_choice(
        &self,
        node: &NodeDef,
        key: &str,
        choices: &[&str],
        v: &Value,
    ) -> Result<(), GraphError> {
        match v {
            Value::Text(s, _) if choices.contains(&s.as_str()) => Ok(()),
            Value::Text(s, span) => Err(self.err(
                ErrorKind::InvalidValue,
                format!("unknown value \"{s}\" (valid: {})", choices.join(", ")),
                &node.name,
                Some(key),
                span,
            )),
            _ => Err(self.mismatch(node, key, v, &format!("one of {}", choices.join(", ")))),
        }
    }

    /// An array of `len` numbers in `[min, max]` (or one number when `broadcast`).
    fn check_vector(
        &self,
        node: &NodeDef,
        key: &str,
        (len, min, max, broadcast): (usize, f64, f64, bool),
        v: &Value,
    ) -> Result<(), GraphError> {
        match v {
            Value::List(items, span) => {
                if items.len() != len {
                    return Err(self.err(
                        ErrorKind::InvalidValue,
                        format!("expected {len} numbers, found {}", items.len()),
                        &node.name,
                        Some(key),
                        span,
                    ));
                }
                for i in items {
                    self.number(node, key, i, min, max)?;
                }
                Ok(())
            }
            Value::Integer(..) | Value::Number(..) if broadcast => {
                self.number(node, key, v, min, max).map(|_| ())
            }
            _ => Err(self.mismatch(node, key, v, &format!("an array of {len} numbers"))),
        }
    }

    /// A list of `[x, y, z]` or `[x, y, z, t]` vectors.
    fn check_vector_list(&self, node: &NodeDef, key: &str, v: &Value) -> Result<(), GraphError> {
        let Value::List(items, _) = v else {
            return Err(self.mismatch(node, key, v, "a list of vectors"));
        };
        for it in items {
            match it {
                Value::List(c, _) if c.len() == 3 || c.len() == 4 => {
                    for x in c {
                        self.number(node, key, x, f64::MIN, f64::MAX)?;
                    }
                }
                _ => return Err(self.mismatch(node, key, it, "[x, y, z] or [x, y, z, t]")),
            }
        }
        Ok(())
    }

    /// A non-empty list of colour-ramp stops whose positions do not decrease.
    fn check_stops(&self, node: &NodeDef, key: &str, v: &Value) -> Result<(), GraphError> {
        let Value::List(items, span) = v else {
            return Err(self.mismatch(node, key, v, "a list of stops"));
        };
        if items.is_empty() {
            return Err(self.err(
                ErrorKind::InvalidValue,
                "a colour ramp needs at least one stop".into(),
                &node.name,
                Some(key),
                span,
            ));
        }
        let mut last = f64::MIN;
        for it in items {
            let (at, tspan) = self.check_stop(node, key, it)?;
            if at < last {
                return Err(self.err(
                    ErrorKind::InvalidValue,
                    format!("stop positions must not decrease ({at} comes after {last})"),
                    &node.name,
                    Some(key),
                    tspan,
                ));
            }
            last = at;
        }
        Ok(())
    }

    /// One stop `{ at = …, color = … }`: its position and span.
    fn check_stop<'v>(
        &self,
        node: &NodeDef,
        key: &str,
        it: &'v Value,
    ) -> Result<(f64, &'v Span), GraphError> {
        let Value::Table(entries, tspan) = it else {
            return Err(self.mismatch(node, key, it, "a stop { at = ..., color = ... }"));
        };
        let mut at = None;
        let mut color = false;
        for (k, val) in entries {
            match k.as_str() {
                "at" => at = Some(self.number(node, key, val, f64::MIN, f64::MAX)?),
                "color" => {
                    self.color_constant(node, key, val)?;
                    color = true;
                }
                _ => {
                    return Err(self.err(
                        ErrorKind::UnknownKey,
                        format!("unknown key '{k}' in a stop (valid: at, color)"),
                        &node.name,
                        Some(key),
                        val.span(),
                    ))
                }
            }
        }
        match (at, color) {
            (Some(at), true) => Ok((at, tspan)),
            _ => Err(self.err(
                ErrorKind::MissingKey,
                "a stop needs both 'at' and 'color'".into(),
                &node.name,
                Some(key),
                tspan,
            )),
        }
    }

    /// The output type of a named node, detecting cycles.
    fn named_type(
        &mut self,
        name: &'d str,
        from: (&str, &str, &Span),
    ) -> Result<ValueType, GraphError> {
        match self.state.get(name) {
            Some(Some(t)) => return Ok(*t),
            Some(None) => {
                let start = self.stack.iter().position(|n| *n == name).unwrap_or(0);
                let mut cycle: Vec<&str> = self.stack[start..].to_vec();
                cycle.push(name);
                return Err(self.err(
                    ErrorKind::Cycle,
                    format!("reference cycle: {}", cycle.join(" -> ")),
                    from.0,
                    Some(from.1),
                    from.2,
                ));
            }
            None => {}
        }
        let node = self
            .index
            .get(name)
            .map(|&i| &self.doc.nodes[i])
            .ok_or_else(|| {
                self.err(
                    ErrorKind::DanglingReference,
                    format!("reference to undefined node '{name}'"),
                    from.0,
                    Some(from.1),
                    from.2,
                )
            })?;
        self.state.insert(name, None);
        self.stack.push(name);
        let t = self.node_type(node)?;
        self.stack.pop();
        self.state.insert(name, Some(t));
        Ok(t)
    }

    fn node_type(&mut self, node: &'d NodeDef) -> Result<ValueType, GraphError> {
        let spec = self.spec(node)?;
        let mut widest = ValueType::Scalar;
        for ps in spec.params {
            let ParamKind::Input(it) = ps.kind else {
                continue;
            };
            let Some(p) = node.param(ps.name) else {
                continue;
            };
            let t = match &p.value {
                Value::Integer(..) | Value::Number(..) => ValueType::Scalar,
                Value::Text(..) | Value::List(..) => ValueType::Color,
                Value::Ref(r, span) => self.named_type(r, (&node.name, ps.name, span))?,
                Value::Node(inner) => self.node_type(inner)?,
                _ => ValueType::Scalar,
            };
            if it == InputType::Scalar && t == ValueType::Color {
                let what = match &p.value {
                    Value::Ref(r, _) => format!("node '{r}' gives a colour"),
                    Value::Node(n) => format!("the inline '{}' node gives a colour", n.node_type),
                    _ => "a colour was given".into(),
                };
                return Err(self.err(
                    ErrorKind::TypeMismatch,
                    format!("type mismatch: expects a scalar, but {what}"),
                    &node.name,
                    Some(ps.name),
                    p.value.span(),
                ));
            }
            if it == InputType::Any && t == ValueType::Color {
                widest = ValueType::Color;
            }
        }
        Ok(match spec.output {
            OutputRule::Scalar => ValueType::Scalar,
            OutputRule::Color => ValueType::Color,
            OutputRule::Widest => widest,
        })
    }
}

/// Validates a document; returns the output type of every named node.
pub fn validate(doc: &Document) -> Result<HashMap<String, ValueType>, GraphError> {
    let mut c = Checker {
        doc,
        index: doc.node_index(),
        state: HashMap::new(),
        stack: Vec::new(),
    };
    for n in &doc.nodes {
        c.check_node(n)?;
    }
    c.structure()?;
    for n in &doc.nodes {
        c.named_type(&n.name, (&n.name, "type", &n.span))?;
    }
    for o in &doc.outputs {
        if !c.index.contains_key(o.node.as_str()) {
            return Err(GraphError::new(
                ErrorKind::DanglingReference,
                format!("output '{}' names undefined node '{}'", o.name, o.node),
            )
            .key(&format!("outputs.{}", o.name))
            .at(&doc.source, &o.node_span));
        }
    }
    for b in &doc.material {
        let key = format!("material.{}", b.role.key());
        let Some(o) = doc.output(&b.output) else {
            let valid: Vec<&str> = doc.outputs.iter().map(|o| o.name.as_str()).collect();
            return Err(GraphError::new(
                ErrorKind::UnknownOutput,
                format!(
                    "material role '{}' names undefined output '{}' (valid: {})",
                    b.role.key(),
                    b.output,
                    valid.join(", ")
                ),
            )
            .key(&key)
            .at(&doc.source, &b.span));
        };
        if let Some(Some(t)) = c.state.get(o.node.as_str()) {
            let need = b.role.value_type();
            if *t != need {
                return Err(GraphError::new(
                    ErrorKind::TypeMismatch,
                    format!(
                        "material role '{}' needs a {} output; output '{}' is a {}",
                        b.role.key(),
                        need.name(),
                        o.name,
                        t.name()
                    ),
                )
                .key(&key)
                .at(&doc.source, &b.span));
            }
        }
        if doc.material.iter().filter(|m| m.role == b.role).count() > 1 {
            return Err(GraphError::new(
                ErrorKind::Structure,
                format!("material role '{}' is bound twice", b.role.key()),
            )
            .key(&key)
            .at(&doc.source, &b.span));
        }
    }
    Ok(c.state
        .into_iter()
        .filter_map(|(k, v)| v.map(|t| (k.to_string(), t)))
        .collect())
}
