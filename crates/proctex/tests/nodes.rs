//! The node reference: every node type's example renders, and `docs/nodes.md` with its
//! pictures is what the registry generates today.

mod common;
use common::{proctex, proctex_with_stdin, stderr};

use std::path::Path;

fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// `proctex nodes TYPE --example` is a complete document that renders, for every node type.
#[test]
fn every_node_types_example_renders() {
    let dir = tempfile::tempdir().unwrap();
    // The `image` node's example reads `texture.png` from the working folder.
    let texture = dir.path().join("texture.png");
    let o = proctex(&[
        "render",
        "marble",
        "-o",
        texture.to_str().unwrap(),
        "--size",
        "16",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for spec in proctex::graph::registry::all() {
        let o = proctex(&["nodes", spec.name, "--example"]);
        assert!(o.status.success(), "{}: {}", spec.name, stderr(&o));
        assert_eq!(
            String::from_utf8(o.stdout.clone()).unwrap(),
            proctex::graph::example::document(spec)
        );
        let out = dir.path().join(format!("{}.png", spec.name));
        let r = proctex_with_stdin(
            &[
                "render",
                "-",
                "-o",
                out.to_str().unwrap(),
                "--size",
                "16",
                "-q",
            ],
            &o.stdout,
            Some(dir.path()),
        );
        assert!(r.status.success(), "{}: {}", spec.name, stderr(&r));
        assert!(out.is_file(), "{}", spec.name);
    }
}

/// `docs/nodes.md` and `docs/img/nodes/` are current: regenerate them with
/// `proctex nodes --markdown > docs/nodes.md` and `proctex nodes --pictures docs/img/nodes`.
#[test]
fn the_node_reference_and_its_pictures_are_current() {
    let md = std::fs::read_to_string(repo().join("docs/nodes.md")).unwrap();
    assert!(
        md == proctex::graph::example::markdown(),
        "docs/nodes.md is out of date: run `proctex nodes --markdown > docs/nodes.md`"
    );
    let dir = tempfile::tempdir().unwrap();
    let o = proctex(&["nodes", "--pictures", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for spec in proctex::graph::registry::all() {
        let name = format!("{}.png", spec.name);
        let fresh = std::fs::read(dir.path().join(&name)).unwrap();
        let committed = std::fs::read(repo().join("docs/img/nodes").join(&name))
            .unwrap_or_else(|e| panic!("docs/img/nodes/{name}: {e}"));
        assert!(
            fresh == committed,
            "docs/img/nodes/{name} is out of date: run `proctex nodes --pictures docs/img/nodes`"
        );
    }
}
