//! The `[material]` table: roles bound to outputs, their errors with line and column, the
//! fallback to output names, and the round trip through TOML and JSON.

use proctex_graph::material::Role;
use proctex_graph::{load, parse, ErrorKind, Graph, GraphError};

const BODY: &str = r##"format = "proctex/1"

[nodes.n]
type = "perlin"

[nodes.paint]
type = "color_ramp"
input = { ref = "n" }
stops = [{ at = 0.0, color = "#000000" }, { at = 1.0, color = "#ffffff" }]

[outputs.paint]
node = "paint"

[outputs.bumps]
node = "n"

[outputs.height]
node = "n"
"##;

fn err(text: &str) -> GraphError {
    match load(text, Some("m.toml")) {
        Ok(doc) => Graph::compile(&doc).expect_err("document should be rejected"),
        Err(e) => e,
    }
}

#[test]
fn bindings_win_over_names_and_names_fill_the_rest() {
    let text = format!("{BODY}\n[material]\nheight = \"bumps\"\n");
    let g = Graph::compile(&load(&text, None).unwrap()).unwrap();
    assert_eq!(g.role(Role::Height).unwrap().name, "bumps");
    // No `color` output: the first colour output is the base colour.
    assert_eq!(g.role(Role::BaseColor).unwrap().name, "paint");
    assert!(g.role(Role::Metallic).is_none());
    // Without the table, the output named `height` plays the role.
    let g = Graph::compile(&load(BODY, None).unwrap()).unwrap();
    assert_eq!(g.role(Role::Height).unwrap().name, "height");
}

#[test]
fn the_table_survives_toml_and_json() {
    let text = format!("{BODY}\n[material]\nbase_color = \"paint\"\nroughness = \"bumps\"\n");
    let doc = load(&text, None).unwrap();
    assert_eq!(doc.material.len(), 2);
    let again = load(&doc.to_toml(), None).unwrap();
    assert_eq!(doc, again);
    let json = r##"{"format": "proctex/1", "nodes": {"n": {"type": "perlin"}},
        "outputs": {"o": {"node": "n"}}, "material": {"metallic": "o"}}"##;
    let doc = load(json, None).unwrap();
    assert_eq!(doc.material[0].role, Role::Metallic);
    assert_eq!(doc.material[0].output, "o");
}

#[test]
fn an_unknown_role_lists_the_valid_ones() {
    let text = format!("{BODY}\n[material]\nmetalness = \"bumps\"\n");
    let e = err(&text);
    assert_eq!(e.kind, ErrorKind::UnknownKey);
    assert_eq!(e.key.as_deref(), Some("material.metalness"));
    assert_eq!((e.line, e.column), (Some(21), Some(1)));
    assert!(
        e.message.contains("unknown material role 'metalness'"),
        "{e}"
    );
    for r in Role::ALL {
        assert!(e.message.contains(r.key()), "{e}");
    }
}

#[test]
fn a_role_naming_a_missing_output_or_the_wrong_kind_is_refused_where_it_stands() {
    let e = err(&format!("{BODY}\n[material]\nroughness = \"rough\"\n"));
    assert_eq!(e.kind, ErrorKind::UnknownOutput);
    assert_eq!((e.line, e.column), (Some(21), Some(13)));
    assert!(
        e.message
            .contains("material role 'roughness' names undefined output 'rough' (valid: paint, bumps, height)"),
        "{e}"
    );
    let e = err(&format!("{BODY}\n[material]\nmetallic = \"paint\"\n"));
    assert_eq!(e.kind, ErrorKind::TypeMismatch);
    assert!(
        e.message
            .contains("material role 'metallic' needs a scalar output; output 'paint' is a colour"),
        "{e}"
    );
    let e = err(&format!("{BODY}\n[material]\nbase_color = \"bumps\"\n"));
    assert!(e.message.contains("needs a colour output"), "{e}");
    let e = err(&format!("{BODY}\n[material]\nheight = 3\n"));
    assert_eq!(e.kind, ErrorKind::TypeMismatch);
    assert!(e.message.contains("must name an output as a string"), "{e}");
    assert!(parse(&format!("{BODY}\nmaterial = 1\n"), None).is_err());
}
