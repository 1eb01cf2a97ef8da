//! Resolving a graph argument: `-` (stdin), a file, or a preset.

use std::io::Read;
use std::path::Path;

use proctex::presets;
use proctex::Document;

use super::GraphArgs;
use super::{CliError, CliResult};

/// Loads and validates the graph named by `arg`, applying a seed override.
pub(crate) fn load(arg: &str, seed: Option<u64>) -> CliResult<Document> {
    let (text, name) = if arg == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| CliError::io(format!("cannot read stdin: {e}")))?;
        (s, "<stdin>".to_string())
    } else if Path::new(arg).is_file() {
        let s = std::fs::read_to_string(arg)
            .map_err(|e| CliError::io(format!("cannot read '{arg}': {e}")))?;
        (s, arg.to_string())
    } else if let Some(p) = presets::find(arg) {
        (p.text.to_string(), format!("preset:{}", p.name))
    } else {
        return Err(CliError::input(format!(
            "no preset or file named '{arg}' (presets: {}; see `proctex presets`)",
            presets::names()
        )));
    };
    let mut doc = proctex::graph::load(&text, Some(&name))?;
    if let Some(s) = seed {
        doc.seed = s;
    }
    Ok(doc)
}

/// Loads, compiles and picks the output of a graph argument.
pub(crate) fn compile(args: &GraphArgs) -> CliResult<(proctex::Graph, String)> {
    let (graph, name, _) = compile_with_doc(args)?;
    Ok((graph, name))
}

/// [`compile`], also returning the document.
pub(crate) fn compile_with_doc(args: &GraphArgs) -> CliResult<(proctex::Graph, String, Document)> {
    let doc = load(&args.graph, args.seed)?;
    let options = proctex::graph::CompileOptions {
        tileable: args.tileable,
        budget: super::budget(),
        ..Default::default()
    };
    let graph = proctex::Graph::compile_with(&doc, &options)?;
    let name = graph.output(args.output.as_deref())?.name.clone();
    Ok((graph, name, doc))
}

/// Compiles `doc` with this run's work limits.
pub(crate) fn compile_doc(doc: &Document) -> CliResult<proctex::Graph> {
    let options = proctex::graph::CompileOptions {
        budget: super::budget(),
        ..Default::default()
    };
    proctex::Graph::compile_with(doc, &options).map_err(CliError::from)
}
