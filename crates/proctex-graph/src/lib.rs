//! # proctex-graph — the texture-graph front end
//!
//! Parse → validate → compile. A TOML (or JSON) document of named nodes and outputs becomes
//! a [`Graph`]: one block [`Program`](program::Program) per output, evaluated over
//! structure-of-arrays point blocks and rendered in parallel tiles.
//!
//! ```
//! let doc = proctex_graph::parse(r#"
//! format = "proctex/1"
//! seed = 7
//!
//! [nodes.base]
//! type = "perlin"
//! frequency = 4.0
//!
//! [nodes.rough]
//! type = "fractal"
//! source = { ref = "base" }
//! octaves = 5
//!
//! [outputs.color]
//! node = "rough"
//! "#, None).unwrap();
//! let graph = proctex_graph::Graph::compile(&doc).unwrap();
//! let color = graph.output(Some("color")).unwrap();
//! let v = color.program.eval_point([0.3, 0.6, 0.0, 0.0]);
//! assert_eq!(v.len(), 1);
//! assert!(v[0].abs() < 2.0);
//! ```

// Kernels index several per-axis arrays in lock step; range loops say that best.
#![allow(clippy::needless_range_loop)]
// Graph errors carry file, line, column, node and key; they are built once per failed load,
// never on a hot path, so their size does not matter.
#![allow(clippy::result_large_err)]

pub mod compile;
pub mod document;
pub mod error;
pub mod example;
pub mod limits;
pub mod material;
mod nodes;
pub mod program;
pub mod registry;
pub mod render;
pub mod schema;
pub mod source;
pub mod validate;

pub use compile::{CompileOptions, CompiledOutput, FileAccess, Graph};
pub use document::Document;
pub use error::{ErrorKind, GraphError, Source};
pub use limits::Budget;
pub use material::Role;

/// Parses a document from TOML or JSON text (JSON when the first non-blank character is
/// `{`). `file` names the file in error messages.
pub fn parse(text: &str, file: Option<&str>) -> Result<Document, GraphError> {
    let source = Source {
        name: file.map(str::to_string),
        text: text.to_string(),
    };
    let raw = if text.trim_start().starts_with('{') {
        source::parse_json(&source)?
    } else {
        source::parse_toml(&source)?
    };
    document::from_raw(source, &raw)
}

/// Parses and validates a document.
pub fn load(text: &str, file: Option<&str>) -> Result<Document, GraphError> {
    let doc = parse(text, file)?;
    validate::validate(&doc)?;
    Ok(doc)
}
