//! The texture-graph document: a versioned, flat list of named nodes and named outputs.
//!
//! ```toml
//! format = "proctex/1"          # required, the format version
//! seed = 7                      # optional document seed (default 0)
//! description = "..."           # optional one-line description
//!
//! [nodes.base]                  # a node, by name
//! type = "perlin"               # its node type (see `proctex nodes`)
//! frequency = 4.0               # parameters
//!
//! [nodes.rough]
//! type = "fractal"
//! source = { ref = "base" }     # an input: a constant, { ref = "name" } or an inline node
//!
//! [outputs.color]               # one or more named outputs
//! node = "rough"
//! range = [-1.0, 1.0]           # optional: the scalar range mapped to black..white
//!
//! [material]                    # optional: material roles played by outputs
//! height = "color"              # (see `crate::material`)
//! ```
//!
//! This module turns the raw tree into a [`Document`] (checking the document's own
//! structure) and writes a document back to TOML; node-level checks live in
//! [`crate::validate`].

use crate::error::{ErrorKind, GraphError, Source, Span};
use crate::material::{Role, RoleBinding};
use crate::source::{Raw, RawKind};

/// The format version this build reads and writes.
pub const FORMAT: &str = "proctex/1";

/// A parsed texture-graph document.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    /// The one-line description (may be empty).
    pub description: String,
    /// The document seed; per-node seeds derive from it and the node names.
    pub seed: u64,
    /// The named nodes, in document order.
    pub nodes: Vec<NodeDef>,
    /// The named outputs, in document order.
    pub outputs: Vec<OutputDef>,
    /// The `[material]` table: roles bound to outputs, in document order.
    pub material: Vec<RoleBinding>,
    /// The text it came from (ignored by equality).
    pub source: Source,
}

/// One node: a type and its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeDef {
    /// The node's name (for an inline node, its path, e.g. `rough.source`).
    pub name: String,
    /// The node type.
    pub node_type: String,
    /// Where the `type` value stands.
    pub type_span: Span,
    /// Parameters other than `type`, in document order.
    pub params: Vec<Param>,
    /// Where the node's table stands.
    pub span: Span,
    /// True for a node written inline inside another node's parameter.
    pub inline: bool,
}

/// One `key = value` of a node.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The key.
    pub key: String,
    /// Where the key stands.
    pub key_span: Span,
    /// The value.
    pub value: Value,
}

/// A parameter value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// An integer literal.
    Integer(i64, Span),
    /// A float literal.
    Number(f64, Span),
    /// A boolean.
    Bool(bool, Span),
    /// A string.
    Text(String, Span),
    /// An array.
    List(Vec<Value>, Span),
    /// A table that is neither a reference nor a node.
    Table(Vec<(String, Value)>, Span),
    /// `{ ref = "name" }`: the output of a named node.
    Ref(String, Span),
    /// An inline node.
    Node(Box<NodeDef>),
}

impl Value {
    /// The value's span.
    #[must_use]
    pub fn span(&self) -> &Span {
        match self {
            Value::Integer(_, s)
            | Value::Number(_, s)
            | Value::Bool(_, s)
            | Value::Text(_, s)
            | Value::List(_, s)
            | Value::Table(_, s)
            | Value::Ref(_, s) => s,
            Value::Node(n) => &n.span,
        }
    }
    /// The value as a float, for integer and float literals.
    #[must_use]
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Integer(i, _) => Some(*i as f64),
            Value::Number(v, _) => Some(*v),
            _ => None,
        }
    }
    /// A word naming the kind, for messages.
    #[must_use]
    pub fn describe(&self) -> &'static str {
        match self {
            Value::Integer(..) => "an integer",
            Value::Number(..) => "a number",
            Value::Bool(..) => "a boolean",
            Value::Text(..) => "a string",
            Value::List(..) => "an array",
            Value::Table(..) => "a table",
            Value::Ref(..) => "a reference",
            Value::Node(..) => "a node",
        }
    }
}

/// One named output.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputDef {
    /// The output's name.
    pub name: String,
    /// The node it shows.
    pub node: String,
    /// Where the node name stands.
    pub node_span: Span,
    /// For scalar outputs written to images: the value range mapped to `[0, 1]`.
    pub range: Option<[f64; 2]>,
    /// Where the output's table stands.
    pub span: Span,
}

impl NodeDef {
    /// The parameter `key`, if given.
    #[must_use]
    pub fn param(&self, key: &str) -> Option<&Param> {
        self.params.iter().find(|p| p.key == key)
    }
}

impl Document {
    /// The node called `name`.
    #[must_use]
    pub fn node(&self, name: &str) -> Option<&NodeDef> {
        self.nodes.iter().find(|n| n.name == name)
    }
    /// The position in [`Document::nodes`] of every named node, by name (the first of a
    /// repeated name, as [`Document::node`] finds): lookups in constant time, for walks over
    /// large documents.
    #[must_use]
    pub fn node_index(&self) -> std::collections::HashMap<&str, usize> {
        let mut index = std::collections::HashMap::with_capacity(self.nodes.len());
        for (i, n) in self.nodes.iter().enumerate() {
            index.entry(n.name.as_str()).or_insert(i);
        }
        index
    }
    /// The output called `name`.
    #[must_use]
    pub fn output(&self, name: &str) -> Option<&OutputDef> {
        self.outputs.iter().find(|o| o.name == name)
    }
}

fn structure(source: &Source, span: &Span, msg: String) -> GraphError {
    GraphError::new(ErrorKind::Structure, msg).at(source, span)
}

fn table<'a>(
    source: &Source,
    raw: &'a Raw,
    what: &str,
) -> Result<&'a [(String, Span, Raw)], GraphError> {
    match &raw.kind {
        RawKind::Table(t) => Ok(t),
        k => Err(structure(
            source,
            &raw.span,
            format!("{what} must be a table, found {}", k.describe()),
        )),
    }
}

fn convert_value(source: &Source, raw: &Raw, path: &str) -> Result<Value, GraphError> {
    let span = raw.span.clone();
    Ok(match &raw.kind {
        RawKind::Int(i) => Value::Integer(*i, span),
        RawKind::Float(f) => Value::Number(*f, span),
        RawKind::Bool(b) => Value::Bool(*b, span),
        RawKind::Str(s) => Value::Text(s.clone(), span),
        RawKind::Array(a) => Value::List(
            a.iter()
                .enumerate()
                .map(|(i, r)| convert_value(source, r, &format!("{path}[{i}]")))
                .collect::<Result<_, _>>()?,
            span,
        ),
        RawKind::Table(entries) => {
            if entries.iter().any(|(k, _, _)| k == "type") {
                Value::Node(Box::new(convert_node(source, raw, path, true)?))
            } else if entries.iter().any(|(k, _, _)| k == "ref") {
                if entries.len() != 1 {
                    let (k, ks, _) = entries
                        .iter()
                        .find(|(k, _, _)| k != "ref")
                        .expect("len > 1");
                    return Err(GraphError::new(
                        ErrorKind::UnknownKey,
                        format!("unknown key '{k}' in a reference (a reference is {{ ref = \"name\" }})"),
                    )
                    .at(source, ks));
                }
                match &entries[0].2.kind {
                    RawKind::Str(s) => Value::Ref(s.clone(), span),
                    k => {
                        return Err(GraphError::new(
                            ErrorKind::TypeMismatch,
                            format!("'ref' must name a node as a string, found {}", k.describe()),
                        )
                        .at(source, &entries[0].2.span))
                    }
                }
            } else {
                Value::Table(
                    entries
                        .iter()
                        .map(|(k, _, r)| {
                            Ok((k.clone(), convert_value(source, r, &format!("{path}.{k}"))?))
                        })
                        .collect::<Result<_, GraphError>>()?,
                    span,
                )
            }
        }
    })
}

fn convert_node(
    source: &Source,
    raw: &Raw,
    name: &str,
    inline: bool,
) -> Result<NodeDef, GraphError> {
    let entries = table(source, raw, &format!("node '{name}'"))?;
    let mut node_type = None;
    let mut params = Vec::new();
    for (k, ks, v) in entries {
        if k == "type" {
            match &v.kind {
                RawKind::Str(s) => node_type = Some((s.clone(), v.span.clone())),
                other => {
                    return Err(GraphError::new(
                        ErrorKind::TypeMismatch,
                        format!("'type' must be a string, found {}", other.describe()),
                    )
                    .node(name)
                    .key("type")
                    .at(source, &v.span))
                }
            }
        } else {
            let value = convert_value(source, v, &format!("{name}.{k}"))?;
            params.push(Param {
                key: k.clone(),
                key_span: ks.clone(),
                value,
            });
        }
    }
    let Some((node_type, type_span)) = node_type else {
        return Err(GraphError::new(
            ErrorKind::MissingKey,
            "missing 'type' (see `proctex nodes`)",
        )
        .node(name)
        .key("type")
        .at(source, &raw.span));
    };
    Ok(NodeDef {
        name: name.to_string(),
        node_type,
        type_span,
        params,
        span: raw.span.clone(),
        inline,
    })
}

fn convert_output(source: &Source, name: &str, raw: &Raw) -> Result<OutputDef, GraphError> {
    let err = |kind, msg: String, span: &Span| {
        Err(GraphError::new(kind, msg)
            .key(&format!("outputs.{name}"))
            .at(source, span))
    };
    let entries = table(source, raw, &format!("output '{name}'"))?;
    let mut node = None;
    let mut range = None;
    for (k, ks, v) in entries {
        match (k.as_str(), &v.kind) {
            ("node", RawKind::Str(s)) => node = Some((s.clone(), v.span.clone())),
            ("node", other) => {
                return err(
                    ErrorKind::TypeMismatch,
                    format!(
                        "'node' must name a node as a string, found {}",
                        other.describe()
                    ),
                    &v.span,
                )
            }
            ("range", RawKind::Array(a)) if a.len() == 2 => {
                let num = |r: &Raw| match r.kind {
                    RawKind::Int(i) => Some(i as f64),
                    RawKind::Float(f) => Some(f),
                    _ => None,
                };
                match (num(&a[0]), num(&a[1])) {
                    (Some(lo), Some(hi)) if lo.is_finite() && hi.is_finite() && lo != hi => {
                        range = Some([lo, hi]);
                    }
                    _ => {
                        return err(
                            ErrorKind::InvalidValue,
                            "'range' must be two different finite numbers [low, high]".into(),
                            &v.span,
                        )
                    }
                }
            }
            ("range", _) => {
                return err(
                    ErrorKind::TypeMismatch,
                    "'range' must be an array of two numbers [low, high]".into(),
                    &v.span,
                )
            }
            _ => {
                return err(
                    ErrorKind::UnknownKey,
                    format!("unknown key '{k}' (valid: node, range)"),
                    ks,
                )
            }
        }
    }
    let Some((node, node_span)) = node else {
        return err(ErrorKind::MissingKey, "missing 'node'".into(), &raw.span);
    };
    Ok(OutputDef {
        name: name.to_string(),
        node,
        node_span,
        range,
        span: raw.span.clone(),
    })
}

fn convert_material(source: &Source, raw: &Raw) -> Result<Vec<RoleBinding>, GraphError> {
    let mut roles: Vec<RoleBinding> = Vec::new();
    for (k, ks, v) in table(source, raw, "'material'")? {
        let key = format!("material.{k}");
        let Some(role) = Role::from_key(k) else {
            return Err(GraphError::new(
                ErrorKind::UnknownKey,
                format!(
                    "unknown material role '{k}' (valid: {})",
                    Role::valid_keys()
                ),
            )
            .key(&key)
            .at(source, ks));
        };
        let RawKind::Str(output) = &v.kind else {
            return Err(GraphError::new(
                ErrorKind::TypeMismatch,
                format!(
                    "material role '{k}' must name an output as a string, found {}",
                    v.kind.describe()
                ),
            )
            .key(&key)
            .at(source, &v.span));
        };
        roles.push(RoleBinding {
            role,
            output: output.clone(),
            span: v.span.clone(),
        });
    }
    Ok(roles)
}

/// Builds a document from a raw tree, checking the document-level structure.
pub fn from_raw(source: Source, raw: &Raw) -> Result<Document, GraphError> {
    let top = table(&source, raw, "the document")?;
    let mut format = None;
    let mut seed = 0u64;
    let mut description = String::new();
    let mut nodes = Vec::new();
    let mut outputs = Vec::new();
    let mut material = Vec::new();
    for (k, ks, v) in top {
        match k.as_str() {
            "format" => match &v.kind {
                RawKind::Str(s) if s == FORMAT => format = Some(()),
                RawKind::Str(s) => {
                    return Err(structure(
                        &source,
                        &v.span,
                        format!("unsupported format '{s}' (this build reads \"{FORMAT}\")"),
                    ))
                }
                other => {
                    return Err(GraphError::new(
                        ErrorKind::TypeMismatch,
                        format!(
                            "'format' must be the string \"{FORMAT}\", found {}",
                            other.describe()
                        ),
                    )
                    .key("format")
                    .at(&source, &v.span))
                }
            },
            "seed" => match v.kind {
                RawKind::Int(i) if i >= 0 => seed = i as u64,
                RawKind::Int(i) => {
                    return Err(GraphError::new(
                        ErrorKind::OutOfRange,
                        format!("seed {i} is negative (valid: 0 to {})", i64::MAX),
                    )
                    .key("seed")
                    .at(&source, &v.span))
                }
                ref other => {
                    return Err(GraphError::new(
                        ErrorKind::TypeMismatch,
                        format!("'seed' must be an integer, found {}", other.describe()),
                    )
                    .key("seed")
                    .at(&source, &v.span))
                }
            },
            "description" => match &v.kind {
                RawKind::Str(s) => description = s.clone(),
                other => {
                    return Err(GraphError::new(
                        ErrorKind::TypeMismatch,
                        format!("'description' must be a string, found {}", other.describe()),
                    )
                    .key("description")
                    .at(&source, &v.span))
                }
            },
            "nodes" => {
                for (name, _, n) in table(&source, v, "'nodes'")? {
                    nodes.push(convert_node(&source, n, name, false)?);
                }
            }
            "outputs" => {
                for (name, _, o) in table(&source, v, "'outputs'")? {
                    outputs.push(convert_output(&source, name, o)?);
                }
            }
            "material" => material = convert_material(&source, v)?,
            _ => {
                return Err(GraphError::new(
                    ErrorKind::UnknownKey,
                    format!("unknown key '{k}' (valid: format, seed, description, nodes, outputs, material)"),
                )
                .key(k)
                .at(&source, ks))
            }
        }
    }
    if format.is_none() {
        return Err(structure(
            &source,
            &Span(Some(0..0)),
            format!("missing 'format = \"{FORMAT}\"'"),
        ));
    }
    if outputs.is_empty() {
        return Err(GraphError::new(
            ErrorKind::MissingKey,
            "the document defines no output (add [outputs.NAME] with node = \"...\")",
        )
        .at(&source, &Span(None)));
    }
    Ok(Document {
        description,
        seed,
        nodes,
        outputs,
        material,
        source,
    })
}

// ---------------------------------------------------------------------------------------
// Writing.

fn write_value(v: &Value) -> toml_edit::Value {
    use toml_edit::{Array, InlineTable, Value as T};
    match v {
        Value::Integer(i, _) => T::from(*i),
        Value::Number(f, _) => T::from(*f),
        Value::Bool(b, _) => T::from(*b),
        Value::Text(s, _) => T::from(s.as_str()),
        Value::List(items, _) => {
            let mut a = Array::new();
            for i in items {
                a.push(write_value(i));
            }
            T::Array(a)
        }
        Value::Table(entries, _) => {
            let mut t = InlineTable::new();
            for (k, v) in entries {
                t.insert(k, write_value(v));
            }
            T::InlineTable(t)
        }
        Value::Ref(name, _) => {
            let mut t = InlineTable::new();
            t.insert("ref", T::from(name.as_str()));
            T::InlineTable(t)
        }
        Value::Node(n) => {
            let mut t = InlineTable::new();
            t.insert("type", T::from(n.node_type.as_str()));
            for p in &n.params {
                t.insert(&p.key, write_value(&p.value));
            }
            T::InlineTable(t)
        }
    }
}

impl Document {
    /// Writes the document as TOML; parsing the result gives an equal document.
    #[must_use]
    pub fn to_toml(&self) -> String {
        use toml_edit::{value, DocumentMut, Item, Table};
        let mut doc = DocumentMut::new();
        doc["format"] = value(FORMAT);
        if !self.description.is_empty() {
            doc["description"] = value(self.description.as_str());
        }
        doc["seed"] = value(self.seed as i64);
        let mut nodes = Table::new();
        nodes.set_implicit(true);
        for n in &self.nodes {
            let mut t = Table::new();
            t["type"] = value(n.node_type.as_str());
            for p in &n.params {
                t[p.key.as_str()] = Item::Value(write_value(&p.value));
            }
            nodes[n.name.as_str()] = Item::Table(t);
        }
        doc["nodes"] = Item::Table(nodes);
        let mut outputs = Table::new();
        outputs.set_implicit(true);
        for o in &self.outputs {
            let mut t = Table::new();
            t["node"] = value(o.node.as_str());
            if let Some([lo, hi]) = o.range {
                let mut a = toml_edit::Array::new();
                a.push(lo);
                a.push(hi);
                t["range"] = value(a);
            }
            outputs[o.name.as_str()] = Item::Table(t);
        }
        doc["outputs"] = Item::Table(outputs);
        if !self.material.is_empty() {
            let mut t = Table::new();
            for b in &self.material {
                t[b.role.key()] = value(b.output.as_str());
            }
            doc["material"] = Item::Table(t);
        }
        doc.to_string()
    }
}
