//! Graph errors: one type, carrying the cause, the file, line and column where the parser
//! knows them, and the node name and key.

use std::fmt;
use std::ops::Range;

/// What went wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// The text is not valid TOML or JSON.
    Syntax,
    /// The document's structure is wrong (missing `format`, wrong version, a node that is not
    /// a table, …).
    Structure,
    /// A node's `type` names no registered node type.
    UnknownNodeType,
    /// A key that the node type (or the document) does not have.
    UnknownKey,
    /// A required key is absent.
    MissingKey,
    /// A reference names no node.
    DanglingReference,
    /// References form a cycle.
    Cycle,
    /// A value of the wrong type (a colour where a scalar is needed, a string for a number…).
    TypeMismatch,
    /// A number outside its documented range.
    OutOfRange,
    /// NaN or infinity.
    NonFinite,
    /// Any other invalid value (an unknown choice, a bad colour string…).
    InvalidValue,
    /// An output name that the document does not define.
    UnknownOutput,
    /// The document is over one of the bounds of [`crate::limits`]: too many nodes, inputs
    /// nested too deep, or more work per sample or while compiling than the budget allows.
    LimitExceeded,
    /// A file the compile's [`crate::compile::FileAccess`] does not allow (an absolute path,
    /// `..`, a link out of the assets folder, or any file where none may be read).
    Forbidden,
}

/// A graph error with its location.
#[derive(Clone, Debug, PartialEq)]
pub struct GraphError {
    /// The cause.
    pub kind: ErrorKind,
    /// A sentence describing the problem.
    pub message: String,
    /// The file name, where known.
    pub file: Option<String>,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// 1-based column (in characters), where known.
    pub column: Option<usize>,
    /// The node the error is about.
    pub node: Option<String>,
    /// The key the error is about.
    pub key: Option<String>,
}

impl GraphError {
    /// An error without location.
    #[must_use]
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        GraphError {
            kind,
            message: message.into(),
            file: None,
            line: None,
            column: None,
            node: None,
            key: None,
        }
    }
    /// Sets the node name.
    #[must_use]
    pub fn node(mut self, node: &str) -> Self {
        self.node = Some(node.to_string());
        self
    }
    /// Sets the key.
    #[must_use]
    pub fn key(mut self, key: &str) -> Self {
        self.key = Some(key.to_string());
        self
    }
    /// Sets line and column from a byte span of `source`.
    #[must_use]
    pub fn at(mut self, source: &Source, span: &Span) -> Self {
        self.file = source.name.clone();
        if let Some(r) = &span.0 {
            let (l, c) = source.line_column(r.start);
            self.line = Some(l);
            self.column = Some(c);
        }
        self
    }
}

impl fmt::Display for GraphError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.file, self.line, self.column) {
            (Some(file), Some(l), Some(c)) => write!(f, "{file}:{l}:{c}: ")?,
            (None, Some(l), Some(c)) => write!(f, "line {l}, column {c}: ")?,
            (Some(file), _, _) => write!(f, "{file}: ")?,
            _ => {}
        }
        match (&self.node, &self.key) {
            (Some(n), Some(k)) => write!(f, "node '{n}', key '{k}': ")?,
            (Some(n), None) => write!(f, "node '{n}': ")?,
            (None, Some(k)) => write!(f, "key '{k}': ")?,
            _ => {}
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for GraphError {}

/// A byte range in the source text, where known. Spans never take part in equality, so
/// documents compare by content (the parse → write → parse round trip is the identity).
#[derive(Clone, Debug, Default)]
pub struct Span(pub Option<Range<usize>>);

impl PartialEq for Span {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

/// The text a document was parsed from, to turn byte offsets into lines and columns.
#[derive(Clone, Debug, Default)]
pub struct Source {
    /// File name shown in messages (`None` for text from a string).
    pub name: Option<String>,
    /// The text.
    pub text: String,
}

impl PartialEq for Source {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

impl Source {
    /// 1-based line and column (in characters) of byte offset `at`.
    #[must_use]
    pub fn line_column(&self, at: usize) -> (usize, usize) {
        let mut at = at.min(self.text.len());
        while !self.text.is_char_boundary(at) {
            at -= 1;
        }
        let before = &self.text[..at];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, col)
    }
}
