//! A complete example document for every node type, and the node reference in Markdown,
//! both generated from the registry's declarations (`proctex nodes TYPE --example`,
//! `docs/nodes.md`).
//!
//! The example of a node type holds one node of that type, named `example`, with every
//! required parameter given (inputs from small source nodes, colour stops, a file name) and
//! every other parameter at its default (but `frequency = 4`, a few cells across the unit
//! square), and one output `out` showing it. It validates,
//! compiles and renders (tested for every type; the `image` node's example reads the file
//! `texture.png` from the working folder).

use std::fmt::Write as _;

use crate::registry::{self, DefaultValue, InputType, NodeSpec, ParamKind, ParamSpec};

/// The source nodes that examples draw their inputs from, in order: name and TOML body.
const SOURCES: [(&str, &str); 3] = [
    ("noise", "type = \"perlin\"\nfrequency = 4.0\n"),
    (
        "rings",
        "type = \"stripes\"\nfrequency = 3.0\nprofile = \"triangle\"\n",
    ),
    ("ramp", "type = \"linear_gradient\"\n"),
];

/// The file the `image` node's example reads.
pub const EXAMPLE_IMAGE: &str = "texture.png";

/// A complete document using one node of type `spec`.
#[must_use]
pub fn document(spec: &NodeSpec) -> String {
    let mut node = String::new();
    let mut used = 0;
    for p in spec.params {
        if p.default != DefaultValue::Required {
            continue;
        }
        let value = match p.kind {
            ParamKind::Input(InputType::Color) => "\"#c08040\"".to_string(),
            ParamKind::Input(_) => {
                let (name, _) = SOURCES[used % SOURCES.len()];
                used += 1;
                format!("{{ ref = \"{name}\" }}")
            }
            ParamKind::Stops => {
                "[\n    { at = 0.0, color = \"#1a2a4a\" },\n    { at = 0.5, color = \
                                 \"#c06030\" },\n    { at = 1.0, color = \"#f0e0b0\" },\n]"
                    .to_string()
            }
            ParamKind::Text => format!("\"{EXAMPLE_IMAGE}\""),
            ParamKind::Number { min, max } => fmt_number(mid(min, max)),
            ParamKind::Integer { min, .. } => min.to_string(),
            ParamKind::Bool => "false".into(),
            ParamKind::Choice(c) => format!("\"{}\"", c.first().copied().unwrap_or_default()),
            ParamKind::Vector { len, min, max, .. } => {
                let v = fmt_number(mid(min, max));
                format!("[{}]", vec![v; len].join(", "))
            }
            ParamKind::VectorList => "[[0.0, 0.0, 0.0]]".into(),
        };
        let _ = writeln!(node, "{} = {value}", p.name);
    }
    // A few lattice cells across the unit square the picture shows.
    if let Some(ParamSpec {
        kind: ParamKind::Number { min, max },
        ..
    }) = spec.param("frequency")
    {
        if (*min..=*max).contains(&4.0) {
            node.push_str("frequency = 4.0\n");
        }
    }
    let mut doc = format!(
        "format = \"proctex/1\"\ndescription = \"{}: {}\"\nseed = 1\n\n[nodes.example]\ntype = \"{}\"\n{node}",
        spec.name,
        spec.summary.replace('"', "'"),
        spec.name
    );
    for (name, body) in SOURCES.iter().take(used.min(SOURCES.len())) {
        let _ = write!(doc, "\n[nodes.{name}]\n{body}");
    }
    doc.push_str("\n[outputs.out]\nnode = \"example\"\n");
    doc
}

/// A number between the bounds of a range, preferring 1 (or 0) when the range holds it.
fn mid(min: f64, max: f64) -> f64 {
    if (min..=max).contains(&1.0) {
        1.0
    } else if (min..=max).contains(&0.0) {
        0.0
    } else {
        0.5 * (min + max)
    }
}

/// A TOML float.
fn fmt_number(v: f64) -> String {
    let s = format!("{v}");
    if s.contains(['.', 'e', 'i', 'N']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// The node reference: every node type with its summary, formula and source, parameters,
/// example document and its picture (`img/nodes/TYPE.png`, made by
/// `proctex nodes --pictures docs/img/nodes`).
#[must_use]
pub fn markdown() -> String {
    let mut s = String::from(
        "# Node reference\n\nEvery node type of the graph format, generated from the node \
         registry (`proctex nodes --markdown > docs/nodes.md`; a test checks that this file \
         is current). Each example is a complete document (`proctex nodes TYPE --example`); \
         its picture is that document rendered at 64 × 64 (`proctex nodes --pictures \
         docs/img/nodes`).\n\n",
    );
    let mut family = "";
    for spec in registry::all() {
        if spec.family != family {
            family = spec.family;
            let _ = writeln!(s, "## {family}\n");
        }
        let _ = writeln!(s, "### `{}`\n", spec.name);
        let _ = writeln!(
            s,
            "![{0}](img/nodes/{0}.png)\n\n{1}.\n\n{2}\n",
            spec.name, spec.summary, spec.doc
        );
        if !spec.params.is_empty() {
            s.push_str("| parameter | type and range | default | |\n| --- | --- | --- | --- |\n");
            for p in spec.params {
                let _ = writeln!(
                    s,
                    "| `{}` | {} | {} | {} |",
                    p.name,
                    p.kind.describe().replace('|', "\\|"),
                    p.default.describe(),
                    p.doc.replace('|', "\\|")
                );
            }
            s.push('\n');
        }
        let _ = writeln!(s, "```toml\n{}```\n", document(spec));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_validates_and_compiles() {
        for spec in registry::all() {
            let text = document(spec);
            let doc =
                crate::parse(&text, None).unwrap_or_else(|e| panic!("{}: {e}\n{text}", spec.name));
            if spec.name == "image" {
                // Reads a file: compiled by the CLI test, which provides one.
                continue;
            }
            crate::Graph::compile(&doc).unwrap_or_else(|e| panic!("{}: {e}\n{text}", spec.name));
        }
    }

    #[test]
    fn the_reference_names_every_node_and_parameter() {
        let md = markdown();
        for spec in registry::all() {
            assert!(md.contains(&format!("### `{}`", spec.name)));
            for p in spec.params {
                assert!(md.contains(&format!("| `{}` |", p.name)), "{}", p.name);
            }
        }
    }
}
