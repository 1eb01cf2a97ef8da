//! The command line's errors: one line to print and an exit status per class.
//!
//! | status | class |
//! | --- | --- |
//! | 0 | success |
//! | 1 | bad input: a document, an option value, an image or mesh that does not parse or validate |
//! | 2 | usage: unknown command or flag, a missing or malformed argument (clap's own status) |
//! | 3 | I/O: a file or folder that cannot be read or written, a port that cannot be bound |
//! | 4 | a resource limit: the work budget, the memory of a render, the camera samples |
//!
//! Library errors convert with `?`: each `From` below decides the class from the error's
//! variant, so the class never depends on the wording of a message.

use std::fmt;

use proctex::graph::{ErrorKind, GraphError};
use proctex::preview::PreviewError;
use proctex::render::caustics::CausticsError;
use proctex::render::render::RenderError;
use proctex::render::scene_file::SceneError;
use proctex::tables::anim::AnimError;
use proctex::tables::load::LoadError;
use proctex::tables::write::WriteError;

/// What went wrong, by class.
#[derive(Debug)]
pub(crate) enum CliError {
    /// Bad input (status 1).
    Input(String),
    /// A file, folder, stream or socket (status 3).
    Io(String),
    /// A resource limit (status 4).
    Limit(String),
}

/// The result of a command.
pub(crate) type CliResult<T = ()> = Result<T, CliError>;

impl CliError {
    /// Bad input from a message.
    pub(crate) fn input(m: impl Into<String>) -> Self {
        CliError::Input(m.into())
    }
    /// An I/O failure from a message.
    pub(crate) fn io(m: impl Into<String>) -> Self {
        CliError::Io(m.into())
    }
    /// The same class with `prefix: ` before the message.
    pub(crate) fn context(self, prefix: &str) -> Self {
        match self {
            CliError::Input(m) => CliError::Input(format!("{prefix}: {m}")),
            CliError::Io(m) => CliError::Io(format!("{prefix}: {m}")),
            CliError::Limit(m) => CliError::Limit(format!("{prefix}: {m}")),
        }
    }
    /// The process exit status of the class.
    pub(crate) fn status(&self) -> u8 {
        match self {
            CliError::Input(_) => 1,
            CliError::Io(_) => 3,
            CliError::Limit(_) => 4,
        }
    }
    /// The message.
    pub(crate) fn message(&self) -> &str {
        match self {
            CliError::Input(m) | CliError::Io(m) | CliError::Limit(m) => m,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

/// The hint after an error over a limit that `--budget` scales.
const BUDGET_HINT: &str = "(--budget N multiplies the limits by N)";

impl From<GraphError> for CliError {
    fn from(e: GraphError) -> Self {
        match e.kind {
            // The work budget's errors quote it; the node-count and depth bounds are fixed.
            ErrorKind::LimitExceeded if e.message.contains("the budget is") => {
                CliError::Limit(format!("{e} {BUDGET_HINT}"))
            }
            ErrorKind::LimitExceeded => CliError::Limit(e.to_string()),
            _ => CliError::Input(e.to_string()),
        }
    }
}

impl From<WriteError> for CliError {
    fn from(e: WriteError) -> Self {
        match e {
            WriteError::UnsupportedFormat { .. } | WriteError::Shape(_) => {
                CliError::Input(e.to_string())
            }
            WriteError::Io { .. } | WriteError::Encode { .. } => CliError::Io(e.to_string()),
        }
    }
}

impl From<LoadError> for CliError {
    fn from(e: LoadError) -> Self {
        match e {
            LoadError::Io { .. } => CliError::Io(e.to_string()),
            LoadError::TooLarge { .. } => CliError::Limit(e.to_string()),
            _ => CliError::Input(e.to_string()),
        }
    }
}

impl From<AnimError> for CliError {
    fn from(e: AnimError) -> Self {
        match e {
            AnimError::Io(_) => CliError::Io(e.to_string()),
            _ => CliError::Input(e.to_string()),
        }
    }
}

impl From<proctex::output::Error> for CliError {
    fn from(e: proctex::output::Error) -> Self {
        use proctex::output::Error;
        match e {
            Error::Graph(g) => g.into(),
            Error::Write(w) => w.into(),
            Error::Size(m) => CliError::Input(m),
            Error::Limit(m) | Error::Threads(m) => CliError::Limit(m),
        }
    }
}

impl From<proctex::analyze::Error> for CliError {
    fn from(e: proctex::analyze::Error) -> Self {
        use proctex::analyze::Error;
        match e {
            Error::Load(l) => l.into(),
            Error::Render(r) => r.into(),
            Error::Write(w) => w.into(),
            Error::Analysis(_) | Error::Plot(_) => CliError::Input(e.to_string()),
        }
    }
}

impl From<RenderError> for CliError {
    fn from(e: RenderError) -> Self {
        match e {
            RenderError::BadSize { .. } => CliError::Input(e.to_string()),
            RenderError::ThreadPool(_) => CliError::Limit(e.to_string()),
        }
    }
}

impl From<CausticsError> for CliError {
    fn from(e: CausticsError) -> Self {
        match e {
            CausticsError::BadParameter { .. } => CliError::Input(e.to_string()),
            CausticsError::ThreadPool(_) => CliError::Limit(e.to_string()),
        }
    }
}

impl From<SceneError> for CliError {
    fn from(e: SceneError) -> Self {
        match e {
            SceneError::Io { .. } => CliError::Io(e.to_string()),
            _ => CliError::Input(e.to_string()),
        }
    }
}

impl From<PreviewError> for CliError {
    fn from(e: PreviewError) -> Self {
        match e {
            PreviewError::Scene(s) => s.into(),
            PreviewError::Render(r) => r.into(),
            PreviewError::Caustics(c) => c.into(),
            PreviewError::Write(w) => w.into(),
            PreviewError::TooManySamples { .. } => CliError::Limit(format!("{e} {BUDGET_HINT}")),
            _ => CliError::Input(e.to_string()),
        }
    }
}

impl From<proctex::textures::reaction_diffusion::RdError> for CliError {
    fn from(e: proctex::textures::reaction_diffusion::RdError) -> Self {
        CliError::Input(e.to_string())
    }
}

impl From<proctex::resample::ResampleError> for CliError {
    fn from(e: proctex::resample::ResampleError) -> Self {
        CliError::Input(e.to_string())
    }
}
