//! Running renders for requests: a bounded number at once, each stoppable.
//!
//! A job holds a worker permit while it runs on tokio's blocking pool. Its [`Ticket`] says
//! whether it should stop: cancelled (the request was dropped because the client went
//! away, or a newer job with the same client key superseded it) or past its deadline. The
//! guard that cancels on drop lives in the request's future, so a disconnect cancels.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde_json::{json, Value};
use tokio::sync::Semaphore;

use crate::output::Stop;

use super::api::ApiError;

/// Counters of the server's work, for `GET /api/stats`.
#[derive(Debug, Default)]
pub struct Stats {
    /// Jobs started.
    pub started: AtomicU64,
    /// Jobs finished with a result.
    pub finished: AtomicU64,
    /// Jobs stopped because they were no longer wanted.
    pub cancelled: AtomicU64,
    /// Jobs stopped at their deadline.
    pub timed_out: AtomicU64,
    /// Jobs running now.
    pub running: AtomicU64,
}

impl Stats {
    /// The counters as JSON.
    #[must_use]
    pub fn to_json(&self) -> Value {
        let g = |a: &AtomicU64| a.load(Ordering::SeqCst);
        json!({
            "started": g(&self.started),
            "finished": g(&self.finished),
            "cancelled": g(&self.cancelled),
            "timed_out": g(&self.timed_out),
            "running": g(&self.running),
        })
    }
}

/// What a running job asks.
#[derive(Clone, Debug)]
pub(super) struct Ticket {
    cancel: Arc<AtomicBool>,
    deadline: Instant,
}

impl Ticket {
    /// Whether to stop, and why.
    pub(super) fn stop(&self) -> Option<Stop> {
        if self.cancel.load(Ordering::SeqCst) {
            Some(Stop::Cancelled)
        } else if Instant::now() > self.deadline {
            Some(Stop::Deadline)
        } else {
            None
        }
    }
}

/// The running job of each client key: (job id, its cancel flag).
type Clients = Arc<Mutex<HashMap<String, (u64, Arc<AtomicBool>)>>>;

/// Sets the flag when dropped (the request's future was dropped: the client is gone) and
/// forgets the client key's entry if it is still this job's.
struct CancelOnDrop {
    cancel: Arc<AtomicBool>,
    key: Option<(String, u64)>,
    clients: Clients,
}

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::SeqCst);
        if let Some((key, id)) = &self.key {
            if let Ok(mut c) = self.clients.lock() {
                if c.get(key).is_some_and(|(j, _)| j == id) {
                    c.remove(key);
                }
            }
        }
    }
}

/// The job runner.
#[derive(Debug)]
pub(super) struct Jobs {
    permits: Arc<Semaphore>,
    clients: Clients,
    next: AtomicU64,
    /// The counters.
    pub(super) stats: Arc<Stats>,
    max_time: Duration,
    queue_wait: Duration,
}

impl Jobs {
    /// A runner of `workers` jobs at once.
    pub(super) fn new(workers: usize, max_time: Duration, queue_wait: Duration) -> Self {
        Jobs {
            permits: Arc::new(Semaphore::new(workers.max(1))),
            clients: Arc::new(Mutex::new(HashMap::new())),
            next: AtomicU64::new(1),
            stats: Arc::new(Stats::default()),
            max_time,
            queue_wait,
        }
    }

    /// Runs `work` on the blocking pool once a worker is free. A job with a `client` key
    /// cancels the running job of the same key. Errors: 503 when no worker frees up in
    /// time or the deadline passes, 409 when superseded, 500 when the work panics.
    pub(super) async fn run<T, F>(&self, client: Option<String>, work: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce(&Ticket) -> Result<T, ApiError> + Send + 'static,
    {
        let id = self.next.fetch_add(1, Ordering::SeqCst);
        let cancel = Arc::new(AtomicBool::new(false));
        if let Some(key) = &client {
            if let Ok(mut c) = self.clients.lock() {
                if let Some((_, old)) = c.insert(key.clone(), (id, cancel.clone())) {
                    old.store(true, Ordering::SeqCst);
                }
            }
        }
        let _guard = CancelOnDrop {
            cancel: cancel.clone(),
            key: client.map(|k| (k, id)),
            clients: self.clients.clone(),
        };
        let permit = tokio::time::timeout(self.queue_wait, self.permits.clone().acquire_owned())
            .await
            .map_err(|_| {
                ApiError::busy(format!(
                    "every worker is busy; try again (waited {} s)",
                    self.queue_wait.as_secs()
                ))
            })?
            .map_err(|_| ApiError::busy("the server is shutting down".into()))?;
        if cancel.load(Ordering::SeqCst) {
            self.stats.cancelled.fetch_add(1, Ordering::SeqCst);
            return Err(ApiError::superseded());
        }
        let ticket = Ticket {
            cancel,
            deadline: Instant::now() + self.max_time,
        };
        let stats = self.stats.clone();
        let max_time = self.max_time;
        stats.started.fetch_add(1, Ordering::SeqCst);
        stats.running.fetch_add(1, Ordering::SeqCst);
        let handle = tokio::task::spawn_blocking(move || {
            let _permit = permit;
            let result = work(&ticket);
            stats.running.fetch_sub(1, Ordering::SeqCst);
            match &result {
                Ok(_) => stats.finished.fetch_add(1, Ordering::SeqCst),
                Err(e) if e.is_stop(Stop::Deadline) => {
                    stats.timed_out.fetch_add(1, Ordering::SeqCst)
                }
                Err(e) if e.is_stop(Stop::Cancelled) => {
                    stats.cancelled.fetch_add(1, Ordering::SeqCst)
                }
                Err(_) => stats.finished.fetch_add(1, Ordering::SeqCst),
            };
            result
        });
        match handle.await {
            Ok(r) => r.map_err(|e| e.with_time(max_time)),
            Err(e) => {
                self.stats.running.fetch_sub(1, Ordering::SeqCst);
                Err(ApiError::internal(if e.is_panic() {
                    "the request failed inside the engine (a bug: please report the document)"
                        .into()
                } else {
                    format!("the request was stopped: {e}")
                }))
            }
        }
    }
}
