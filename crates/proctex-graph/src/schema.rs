//! The node registry as JSON, and a JSON Schema (draft 2020-12) of the graph format, both
//! generated from the same declarations validation uses ([`crate::registry`]).
//!
//! The schema describes the document's shape — `format`, `seed`, `description`, the
//! `nodes` table (each a node of one of the registered types with its own parameters,
//! ranges and choice words), `outputs` and `material` — so editors (VS Code with Taplo or
//! its JSON support, the playground) can complete and check it. Validation proper (types
//! flowing between nodes, references, cycles, limits) stays with [`crate::validate`].

use serde_json::{json, Map, Value};

use crate::material::Role;
use crate::registry::{self, DefaultValue, InputType, NodeSpec, OutputRule, ParamKind, ParamSpec};

fn input_type(t: InputType) -> &'static str {
    match t {
        InputType::Scalar => "scalar",
        InputType::Color => "colour",
        InputType::Any => "any",
    }
}

fn default_json(d: &DefaultValue) -> Value {
    match d {
        DefaultValue::Required | DefaultValue::Absent => Value::Null,
        DefaultValue::Number(v) => json!(v),
        DefaultValue::Integer(v) => json!(v),
        DefaultValue::Bool(v) => json!(v),
        DefaultValue::Choice(v) => json!(v),
        DefaultValue::Vector(v) => json!(v),
    }
}

fn param_json(p: &ParamSpec) -> Value {
    let mut o = json!({
        "name": p.name,
        "doc": p.doc,
        "required": matches!(p.default, DefaultValue::Required),
        "default": default_json(&p.default),
    });
    let kind = match p.kind {
        ParamKind::Input(t) => json!({ "type": "input", "accepts": input_type(t) }),
        ParamKind::Number { min, max } => json!({ "type": "number", "min": min, "max": max }),
        ParamKind::Integer { min, max } => json!({ "type": "integer", "min": min, "max": max }),
        ParamKind::Bool => json!({ "type": "bool" }),
        ParamKind::Choice(words) => json!({ "type": "choice", "choices": words }),
        ParamKind::Vector {
            len,
            min,
            max,
            broadcast,
        } => {
            json!({ "type": "vector", "len": len, "min": min, "max": max, "broadcast": broadcast })
        }
        ParamKind::VectorList => json!({ "type": "vector_list" }),
        ParamKind::Stops => json!({ "type": "stops" }),
        ParamKind::Text => json!({ "type": "text" }),
    };
    if let (Value::Object(o), Value::Object(k)) = (&mut o, kind) {
        o.extend(k);
    }
    o
}

/// One node type as JSON: `name`, `family`, `summary`, `doc`, `output` (scalar, colour or
/// widest) and `params` (each with `name`, `type`, range or choices, `default`,
/// `required`, `doc`).
#[must_use]
pub fn node_json(spec: &NodeSpec) -> Value {
    json!({
        "name": spec.name,
        "family": spec.family,
        "summary": spec.summary,
        "doc": spec.doc,
        "output": match spec.output {
            OutputRule::Scalar => "scalar",
            OutputRule::Color => "colour",
            OutputRule::Widest => "widest",
        },
        "params": spec.params.iter().map(param_json).collect::<Vec<_>>(),
    })
}

/// Every node type ([`node_json`]) in listing order, with the material roles.
#[must_use]
pub fn registry_json() -> Value {
    json!({
        "format": crate::document::FORMAT,
        "nodes": registry::all().iter().map(|s| node_json(s)).collect::<Vec<_>>(),
        "material_roles": Role::ALL.iter().map(|r| json!({
            "name": r.key(),
            "kind": r.value_type().name(),
        })).collect::<Vec<_>>(),
    })
}

fn number(min: f64, max: f64) -> Value {
    let mut v = json!({ "type": "number" });
    if min.is_finite() {
        v["minimum"] = json!(min);
    }
    if max.is_finite() {
        v["maximum"] = json!(max);
    }
    v
}

fn param_schema(p: &ParamSpec) -> Value {
    let mut s = match p.kind {
        ParamKind::Input(_) => json!({ "$ref": "#/$defs/input" }),
        ParamKind::Number { min, max } => number(min, max),
        ParamKind::Integer { min, max } => {
            let mut v = json!({ "type": "integer" });
            v["minimum"] = json!(min);
            v["maximum"] = json!(max);
            v
        }
        ParamKind::Bool => json!({ "type": "boolean" }),
        ParamKind::Choice(words) => json!({ "enum": words }),
        ParamKind::Vector {
            len,
            min,
            max,
            broadcast,
        } => {
            let arr = json!({ "type": "array", "items": number(min, max), "minItems": len, "maxItems": len });
            if broadcast {
                json!({ "anyOf": [number(min, max), arr] })
            } else {
                arr
            }
        }
        ParamKind::VectorList => json!({
            "type": "array",
            "items": { "type": "array", "items": { "type": "number" }, "minItems": 3, "maxItems": 4 }
        }),
        ParamKind::Stops => json!({
            "type": "array",
            "items": {
                "type": "object",
                "properties": { "at": { "type": "number" }, "color": { "$ref": "#/$defs/colour" } },
                "required": ["at", "color"],
                "additionalProperties": false
            }
        }),
        ParamKind::Text => json!({ "type": "string" }),
    };
    s["description"] = json!(p.doc);
    let d = default_json(&p.default);
    if !d.is_null() {
        s["default"] = d;
    }
    s
}

fn node_schema(spec: &NodeSpec) -> Value {
    let mut props = Map::new();
    props.insert("type".into(), json!({ "const": spec.name }));
    for p in spec.params {
        props.insert(p.name.into(), param_schema(p));
    }
    let mut required = vec![json!("type")];
    required.extend(
        spec.params
            .iter()
            .filter(|p| matches!(p.default, DefaultValue::Required))
            .map(|p| json!(p.name)),
    );
    json!({
        "type": "object",
        "description": spec.summary,
        "properties": props,
        "required": required,
        "additionalProperties": false
    })
}

/// The JSON Schema of the graph format (see the module doc).
#[must_use]
pub fn schema() -> Value {
    let mut defs = Map::new();
    let mut any = Vec::new();
    for spec in registry::all() {
        defs.insert(format!("node_{}", spec.name), node_schema(spec));
        any.push(json!({ "$ref": format!("#/$defs/node_{}", spec.name) }));
    }
    defs.insert("node".into(), json!({ "oneOf": any }));
    defs.insert(
        "colour".into(),
        json!({ "anyOf": [
            { "type": "string", "pattern": "^#[0-9a-fA-F]{6}$" },
            { "type": "array", "items": { "type": "number" }, "minItems": 3, "maxItems": 3 }
        ] }),
    );
    defs.insert(
        "input".into(),
        json!({ "anyOf": [
            { "type": "number" },
            { "$ref": "#/$defs/colour" },
            { "type": "object", "properties": { "ref": { "type": "string" } }, "required": ["ref"], "additionalProperties": false },
            { "$ref": "#/$defs/node" }
        ] }),
    );
    let roles: Map<String, Value> = Role::ALL
        .iter()
        .map(|r| {
            (
                r.key().to_string(),
                json!({ "type": "string", "description": format!("the output playing the {} role ({})", r.key(), r.value_type().name()) }),
            )
        })
        .collect();
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://proctex.invalid/schema/proctex-1.json",
        "title": "proctex texture graph",
        "type": "object",
        "properties": {
            "format": { "const": crate::document::FORMAT },
            "seed": { "type": "integer", "minimum": 0, "maximum": i64::MAX },
            "description": { "type": "string" },
            "nodes": { "type": "object", "additionalProperties": { "$ref": "#/$defs/node" } },
            "outputs": {
                "type": "object",
                "minProperties": 1,
                "additionalProperties": {
                    "type": "object",
                    "properties": {
                        "node": { "type": "string" },
                        "range": { "type": "array", "items": { "type": "number" }, "minItems": 2, "maxItems": 2 }
                    },
                    "required": ["node"],
                    "additionalProperties": false
                }
            },
            "material": { "type": "object", "properties": roles, "additionalProperties": false }
        },
        "required": ["format", "outputs"],
        "additionalProperties": false,
        "$defs": defs
    })
}
