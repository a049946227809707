//! One job lifecycle for learning runs and experiments: stored `queued`, driven by one task of
//! this process at a time (a second driver is refused as busy), cancelled by its owner (the
//! store first, then the driver's token), resumed after a restart when a stopped process left it
//! queued or running. The per-user caps on them and on sessions are checked where their rows
//! are inserted (`store::jobs::check_cap`, in the insert's own transaction); [`Caps`] holds them.
//!
//! A drive, one of its parts (a run's kind, an experiment's cell) and a work item stop early
//! with one [`Stop`], mapped once to the state they leave and announce ([`Stop::end`], an
//! [`End`]); [`settle`] stores a job's final state, [`resume_with`] queues a stopped job again.

use std::collections::HashMap;
use std::sync::Arc;

use parking_lot::Mutex;
use tokio_util::sync::CancellationToken;

use crate::store::jobs::{Jobs, RunState};
use crate::store::{Store, StoreError};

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

/// Why a job's drive, one of its parts (a learning run's kind, an experiment's cell) or a work
/// item stopped before its end. `E` is the use case's own error, for a failure of the service
/// itself.
#[derive(Debug)]
pub enum Stop<E> {
    /// Its token was cancelled: by its owner, who stored `cancelled` first, or by this process
    /// letting go of it (a lost lease, a shutdown), which leaves it to be driven again.
    Cancelled,
    /// A failure worth reporting (the LLM, a domain or dataset that does not fit): the job is
    /// `failed` and a resume tries again.
    Failed(String),
    /// The token budget cannot hold the next request (nothing was sent); the message says how
    /// to go on.
    Budget(String),
    /// A later attempt holds this drive's work item: its writes are refused (`store::work`).
    Superseded(String),
    /// The service itself failed (the store, a task that panicked).
    Service(E),
}

impl<E: From<StoreError>> From<StoreError> for Stop<E> {
    fn from(e: StoreError) -> Stop<E> {
        match e {
            StoreError::Superseded(message) => Stop::Superseded(message),
            e => Stop::Service(e.into()),
        }
    }
}

/// How a job or one of its parts ended: the state it is stored and announced in, with its error.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct End {
    pub state: RunState,
    pub error: Option<String>,
}

impl End {
    /// A job or part that ran to its end.
    pub const SUCCEEDED: End = End {
        state: RunState::Succeeded,
        error: None,
    };
}

impl<E: std::fmt::Display> Stop<E> {
    /// The one mapping from a stop to the state it leaves: `cancelled`, `failed` (a failure, or
    /// the service's, its error saying so), `budget_exhausted`, and `queued` for a superseded
    /// attempt (the item is another's now).
    pub fn end(&self) -> End {
        let (state, error) = match self {
            Stop::Cancelled => (RunState::Cancelled, None),
            Stop::Failed(message) => (RunState::Failed, Some(message.clone())),
            Stop::Budget(message) => (RunState::BudgetExhausted, Some(message.clone())),
            Stop::Superseded(message) => (RunState::Queued, Some(message.clone())),
            Stop::Service(e) => (RunState::Failed, Some(format!("service error: {e}"))),
        };
        End { state, error }
    }

    /// How a work item's attempt ended: [`Stop::end`], except that an attempt cancelled here (a
    /// lost lease, a shutdown) is `queued` again, to be claimed anew.
    pub fn item_end(stopped: Result<(), Stop<E>>) -> End {
        match stopped {
            Ok(()) => End::SUCCEEDED,
            Err(Stop::Cancelled) => End {
                state: RunState::Queued,
                error: None,
            },
            Err(stop) => stop.end(),
        }
    }
}

/// Stores how the drive of job `id` ended, once for every kind of job: `succeeded`, or its
/// stop's [`End`]; a cancelled drive stores nothing (its owner stored `cancelled`; a process
/// letting go leaves it queued or running, to be driven again). The end to announce, if any.
/// A service failure stores `failed` and is returned; a final state that cannot be stored is
/// logged with the job's id and returned, never dropped.
pub async fn settle<E: From<StoreError> + std::fmt::Display>(
    store: &Store,
    jobs: Jobs,
    id: &str,
    stopped: Result<(), Stop<E>>,
) -> Result<Option<End>, E> {
    let end = match &stopped {
        Ok(()) => End::SUCCEEDED,
        Err(Stop::Cancelled) => return Ok(None),
        Err(stop) => stop.end(),
    };
    let service = match stopped {
        Err(Stop::Service(e)) => Some(e),
        _ => None,
    };
    let stored = store
        .set_job_state(jobs, id, end.state, end.error.as_deref())
        .await;
    if let Err(e) = &stored {
        tracing::error!(job = %id, table = jobs.table(), state = %end.state, error = %e,
            "the job's final state could not be stored");
    }
    match (service, stored) {
        (Some(e), _) => Err(e),
        (None, Err(e)) => Err(e.into()),
        (None, Ok(())) => Ok(Some(end)),
    }
}

/// Why a stopped job was not queued again.
#[derive(Debug, thiserror::Error)]
pub enum Refused {
    /// It is not stopped at its token budget or by a failure.
    #[error("{noun} {id} is {state}; only one stopped at its budget or by a failure resumes")]
    NotStopped {
        noun: &'static str,
        id: String,
        state: RunState,
    },
    /// The new budget is out of the job's bounds (the field at fault, then the message).
    #[error("{1}")]
    Invalid(&'static str, String),
    /// The new budget does not pass what the job has spent (the `max_tokens` field's fault).
    #[error("the {noun} has spent {spent} tokens; a budget to go on must exceed it, not {max}")]
    Spent {
        noun: &'static str,
        spent: i64,
        max: i64,
    },
    /// Its state changed between the check and the write.
    #[error("{noun} {id} changed state meanwhile")]
    Changed { noun: &'static str, id: String },
    #[error(transparent)]
    Store(#[from] StoreError),
}

/// A job's stored settings that carry its token budget.
pub trait Budgeted: serde::Serialize {
    /// Sets the budget to `max` tokens, or says which field is out of bounds and why.
    fn set_max_tokens(&mut self, max: i64) -> Result<(), (&'static str, String)>;
}

/// A stopped job as a resume reads it: which it is, its state and its stored settings.
pub struct Stopped<'a, S> {
    pub jobs: Jobs,
    pub user_id: &'a str,
    pub id: &'a str,
    pub state: RunState,
    pub settings: S,
}

/// Queues `job` again after it stopped at its token budget or by a failure, once for every
/// kind of job: with `max_tokens` as its new budget when given, which must pass what `spent`
/// (awaited only then) says the job has spent; counted against `cap` where the state is
/// written.
pub async fn resume_with<S: Budgeted>(
    store: &Store,
    job: Stopped<'_, S>,
    max_tokens: Option<i64>,
    spent: impl std::future::Future<Output = Result<i64, StoreError>>,
    cap: Option<usize>,
) -> Result<(), Refused> {
    let noun = job.jobs.noun();
    if !matches!(job.state, RunState::BudgetExhausted | RunState::Failed) {
        return Err(Refused::NotStopped {
            noun,
            id: job.id.to_string(),
            state: job.state,
        });
    }
    let mut settings = job.settings;
    if let Some(max) = max_tokens {
        settings
            .set_max_tokens(max)
            .map_err(|(field, message)| Refused::Invalid(field, message))?;
        let spent = spent.await?;
        if max <= spent {
            return Err(Refused::Spent { noun, spent, max });
        }
    }
    let json = serde_json::to_string(&settings).expect("settings serialize");
    if !store
        .requeue_job(job.jobs, job.user_id, job.id, &json, cap)
        .await?
    {
        return Err(Refused::Changed {
            noun,
            id: job.id.to_string(),
        });
    }
    Ok(())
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
