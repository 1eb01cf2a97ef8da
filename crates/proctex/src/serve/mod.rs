//! `proctex serve`: the playground — an HTTP API over the engine and the page that uses it,
//! on axum and tokio.
//!
//! The page (`web/`, built into `web/dist/` and embedded in the binary) and the API are
//! described in `docs/playground.md`. Every request body is a graph document treated as hostile:
//!
//! - the body, the image size, the samples per pixel and the render time of one request are
//!   bounded ([`Limits`]); over them the answer is a 4xx or 503 with a JSON message, before
//!   any large allocation;
//! - graphs compile under the default work budget ([`proctex_graph::limits`]), and `image`
//!   nodes read only below the assets folder ([`FileAccess::Under`]; none without one);
//! - renders run on a bounded number of workers ([`Limits::workers`]); a request waits at
//!   most [`Limits::queue_wait`] for one, then gets 503;
//! - a render checks between bands of rows whether it is still wanted: when its client
//!   disconnects, or a newer request with the same `client` key arrives (a slider being
//!   dragged), it stops;
//! - a panic inside a request becomes a 500 with a JSON message; the server goes on.

mod api;
mod assets;
mod jobs;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use proctex_graph::FileAccess;

pub use jobs::Stats;

/// The bounds of one request.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// The largest request body, in bytes.
    pub max_body: usize,
    /// The largest width or height of a render or analysis.
    pub max_side: usize,
    /// The most pixels of one render.
    pub max_pixels: usize,
    /// The most camera samples (width · height · spp) of one 3D preview.
    pub max_preview_samples: u64,
    /// The most samples per pixel of a 3D preview.
    pub max_spp: usize,
    /// The largest side of a baked material set.
    pub max_bake: usize,
    /// The longest a render may run before it is stopped with 503.
    pub max_time: Duration,
    /// The longest a request waits for a free worker before 503.
    pub queue_wait: Duration,
    /// Renders running at once.
    pub workers: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_body: 256 << 10,
            max_side: 4096,
            max_pixels: 2048 * 2048,
            max_preview_samples: 1 << 22,
            max_spp: 64,
            max_bake: 1024,
            max_time: Duration::from_secs(20),
            queue_wait: Duration::from_secs(10),
            workers: 2,
        }
    }
}

/// How to serve.
#[derive(Clone, Debug)]
pub struct Config {
    /// The folder `image` nodes may read below (`None`: no file access).
    pub assets: Option<PathBuf>,
    /// The bounds of one request.
    pub limits: Limits,
}

impl Config {
    /// The file policy of posted documents.
    #[must_use]
    pub fn files(&self) -> FileAccess {
        match &self.assets {
            Some(d) => FileAccess::Under(d.clone()),
            None => FileAccess::Denied,
        }
    }
}

/// The playground's router: the page, its assets and the API.
pub fn router(config: Config) -> axum::Router {
    let state = Arc::new(api::State::new(config));
    api::routes(state)
}

/// Serves `router(config)` on `listener` until the process ends.
///
/// # Errors
/// The I/O error that stopped the server.
pub async fn serve(listener: tokio::net::TcpListener, config: Config) -> std::io::Result<()> {
    axum::serve(listener, router(config)).await
}

/// Binds `addr` and serves on a new multi-threaded runtime, calling `ready` with the bound
/// address once it accepts connections; returns when the server stops.
///
/// # Errors
/// The I/O error of binding or serving.
pub fn run(
    addr: SocketAddr,
    config: Config,
    ready: impl FnOnce(SocketAddr),
) -> std::io::Result<()> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind(addr).await?;
        ready(listener.local_addr()?);
        serve(listener, config).await
    })
}
