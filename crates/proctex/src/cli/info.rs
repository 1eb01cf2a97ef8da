//! `proctex presets`, `show`, `validate` and `nodes`.

use proctex::graph::registry;
use proctex::presets::{self, PRESETS};

use super::input;
use super::{CliError, CliResult};

pub(crate) fn presets() {
    for p in PRESETS {
        let desc = p.document().map(|d| d.description).unwrap_or_default();
        println!("{:<10} {desc}", p.name);
    }
}

pub(crate) fn show(name: &str) -> CliResult<()> {
    let p = presets::find(name).ok_or_else(|| {
        CliError::input(format!(
            "no preset named '{name}' (presets: {})",
            presets::names()
        ))
    })?;
    print!("{}", p.text);
    Ok(())
}

pub(crate) fn validate(arg: &str) -> CliResult<()> {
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

/// Arguments of `proctex nodes`.
#[derive(Debug, clap::Args)]
pub(crate) struct NodesArgs {
    /// A node type: its parameters, ranges, defaults, formula and source.
    node_type: Option<String>,
    /// With a node type: print a complete graph document using it instead (it renders:
    /// `proctex nodes fractal --example | proctex render - -o f.png`).
    #[arg(long, requires = "node_type")]
    example: bool,
    /// Print the reference of every node type in Markdown (`docs/nodes.md`).
    #[arg(long, conflicts_with_all = ["node_type", "pictures"])]
    markdown: bool,
    /// Render every node type's example into this folder as TYPE.png (64 × 64), the
    /// pictures of `docs/nodes.md`.
    #[arg(long, value_name = "DIR", conflicts_with = "node_type")]
    pictures: Option<std::path::PathBuf>,
}

pub(crate) fn nodes(args: &NodesArgs) -> CliResult<()> {
    if args.markdown {
        print!("{}", proctex::graph::example::markdown());
        return Ok(());
    }
    if let Some(dir) = &args.pictures {
        let written = proctex::gallery::write_node_pictures(dir, 64)?;
        println!("wrote {written} pictures into {}", dir.display());
        return Ok(());
    }
    match args.node_type.as_deref() {
        None => {
            for s in registry::all() {
                println!("{:<20} {:<13} {}", s.name, s.family, s.summary);
            }
            Ok(())
        }
        Some(name) => {
            let s = registry::find(name).ok_or_else(|| {
                CliError::input(format!(
                    "unknown node type '{name}' (valid: {})",
                    registry::names()
                ))
            })?;
            if args.example {
                print!("{}", proctex::graph::example::document(s));
                return Ok(());
            }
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
            println!("\nExample: proctex nodes {} --example", s.name);
            Ok(())
        }
    }
}
