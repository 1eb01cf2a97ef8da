//! `proctex presets`, `show`, `validate` and `nodes`.

use proctex::graph::registry;
use proctex::presets::{self, PRESETS};

use super::input;

pub(crate) fn presets() {
    for p in PRESETS {
        let desc = p.document().map(|d| d.description).unwrap_or_default();
        println!("{:<10} {desc}", p.name);
    }
}

pub(crate) fn show(name: &str) -> Result<(), String> {
    let p = presets::find(name)
        .ok_or_else(|| format!("no preset named '{name}' (presets: {})", presets::names()))?;
    print!("{}", p.text);
    Ok(())
}

pub(crate) fn validate(arg: &str) -> Result<(), String> {
    let doc = input::load(arg, None)?;
    input::compile_doc(&doc)?;
    let outputs: Vec<&str> = doc.outputs.iter().map(|o| o.name.as_str()).collect();
    println!(
        "ok: {arg}: {} nodes, outputs: {}",
        doc.nodes.len(),
        outputs.join(", ")
    );
    Ok(())
}

pub(crate) fn nodes(which: Option<&str>) -> Result<(), String> {
    match which {
        None => {
            for s in registry::all() {
                println!("{:<20} {:<13} {}", s.name, s.family, s.summary);
            }
            Ok(())
        }
        Some(name) => {
            let s = registry::find(name).ok_or_else(|| {
                format!("unknown node type '{name}' (valid: {})", registry::names())
            })?;
            println!("{} ({}): {}\n", s.name, s.family, s.summary);
            println!("{}\n", s.doc);
            println!(
                "{:<14} {:<44} {:<16} doc",
                "parameter", "type and range", "default"
            );
            for p in s.params {
                println!(
                    "{:<14} {:<44} {:<16} {}",
                    p.name,
                    p.kind.describe(),
                    p.default.describe(),
                    p.doc
                );
            }
            Ok(())
        }
    }
}
