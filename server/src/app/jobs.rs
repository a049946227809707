//! One job lifecycle for learning runs and experiments: stored `queued`, driven by one task of
//! this process at a time (a second driver is refused as busy), cancelled by its owner (the
//! store first, then the driver's token), resumed after a restart when a stopped process left it
//! queued or running. The per-user caps on them and on sessions are checked where their rows
//! are inserted (`store::jobs::check_cap`, in the insert's own transaction); [`Caps`] holds them.

use std::collections::HashMap;
use std::sync::Arc;

use parking_lot::Mutex;
use tokio_util::sync::CancellationToken;

/// What one user may have going at once on a shared server. The edges that answer several
/// users (HTTP) pass these to the use cases; the command line, one machine's owner, passes none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Caps {
    /// Open sessions (not ended) per user.
    pub sessions: usize,
    /// Learning runs queued or running per user.
    pub runs: usize,
    /// Experiments queued or running per user.
    pub experiments: usize,
    /// Domains one user may register.
    pub domains: usize,
}

impl Default for Caps {
    fn default() -> Caps {
        Caps {
            sessions: 200,
            runs: 2,
            experiments: 2,
            domains: 100,
        }
    }
}

/// The jobs this process drives, by id, with their cancellation tokens.
#[derive(Debug, Default)]
pub struct Running {
    jobs: Mutex<HashMap<String, CancellationToken>>,
}

/// A job registered as driven here: its token, and its entry, removed when this drops (however
/// the driver ends: done, failed, cancelled or unwound by a panic).
#[derive(Debug)]
pub struct Claim {
    running: Arc<Running>,
    id: String,
    pub token: CancellationToken,
}

impl Running {
    /// Registers job `id` as driven here, or `None` when a task of this process already drives
    /// it.
    pub fn claim(self: &Arc<Running>, id: &str) -> Option<Claim> {
        let mut jobs = self.jobs.lock();
        if jobs.contains_key(id) {
            return None;
        }
        let token = CancellationToken::new();
        jobs.insert(id.to_string(), token.clone());
        Some(Claim {
            running: self.clone(),
            id: id.to_string(),
            token,
        })
    }

    /// Stops job `id`'s driver here at its next check, if it is driven here.
    pub fn cancel(&self, id: &str) {
        if let Some(token) = self.jobs.lock().get(id) {
            token.cancel();
        }
    }

    /// Whether job `id` is driven here.
    pub fn contains(&self, id: &str) -> bool {
        self.jobs.lock().contains_key(id)
    }
}

impl Drop for Claim {
    fn drop(&mut self) {
        self.running.jobs.lock().remove(&self.id);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_job_is_driven_once_at_a_time_and_freed_however_its_driver_ends() {
        let running = Arc::new(Running::default());
        let claim = running.claim("a").expect("free");
        assert!(running.claim("a").is_none(), "busy while claimed");
        running.cancel("a");
        assert!(claim.token.is_cancelled());
        let unwound = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let _claim = claim;
            panic!("the driver panicked");
        }));
        assert!(unwound.is_err());
        assert!(!running.contains("a"));
        assert!(running.claim("a").is_some(), "free again after the panic");
    }
}
