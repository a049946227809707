//! Planning sessions, stored: a domain, a model set, a particle-filter belief, a planner and its
//! settings, the history, and optionally a simulated world (the domain's oracle run from a seed).
//!
//! A use case over the store, the sandbox and the planning core. Everything random in step k is
//! seeded from (the session's seed, k), so the stored row (belief, world state, counters) plus the
//! stored steps is the whole session: after a restart it is rebuilt and behaves exactly as it
//! would have. A step is acknowledged only after its transaction commits.
//!
//! Live sessions (instantiated guests) are cached in memory, each behind its own async mutex so
//! that steps of one session run one at a time while different sessions run in parallel on the
//! blocking pool.

mod live;
pub mod spec;

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use crate::domain::Domain;
use crate::modelset::{self, ModelSetError};
use crate::programs::Programs;
use crate::registry::Registry;
use crate::sandbox::{Program, RunFailure};
use crate::store::sessions::SessionRow;
use crate::store::{Store, StoreError};

pub use live::{
    BeliefSummary, FilterReport, PlanAnswer, SessionView, StepAnswer, StepInput, StepRecord,
};
use live::{Live, StoredStep};
pub use spec::{CreateSession, PlannerRequest, SessionSpec};

/// Live sessions kept in memory before the least recently used are dropped (they reload from
/// the store on their next request).
const LIVE_CACHE: usize = 512;

/// Why a session operation did not happen.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error("no session `{0}`")]
    NotFound(String),
    /// A request that cannot apply (the field, then the message).
    #[error("{1}")]
    Invalid(&'static str, String),
    #[error("{0}")]
    Conflict(String),
    /// The model set failed to build or run: the session cannot go on with it.
    #[error("the model set failed: {0}")]
    Model(String),
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("the session's worker failed: {0}")]
    Internal(String),
}

impl From<RunFailure> for SessionError {
    fn from(f: RunFailure) -> SessionError {
        match f {
            RunFailure::BadInput(m) => SessionError::Invalid("body", m),
            other => SessionError::Model(format!("{}: {}", other.outcome(), other)),
        }
    }
}

type Slot = Arc<tokio::sync::Mutex<Option<Live>>>;

/// The sessions of every user.
pub struct Sessions {
    store: Store,
    programs: Arc<Programs>,
    registry: Arc<Registry>,
    live: Mutex<HashMap<String, (Slot, u64)>>,
    clock: std::sync::atomic::AtomicU64,
}

impl Sessions {
    pub fn new(store: Store, programs: Arc<Programs>, registry: Arc<Registry>) -> Sessions {
        Sessions {
            store,
            programs,
            registry,
            live: Mutex::new(HashMap::new()),
            clock: Default::default(),
        }
    }

    /// The model set program named by `models`: `"oracle"`, or one of `user_id`'s model sets
    /// (learned, or assembled from programs), a kind it lacks taken from the domain's oracle.
    async fn models(
        &self,
        user_id: &str,
        domain: &Domain,
        models: &str,
    ) -> Result<Arc<Program>, SessionError> {
        let set = if models == "oracle" {
            None
        } else {
            Some(self.store.model_set(user_id, models).await?.ok_or_else(|| {
                SessionError::Invalid("models", format!("no model set `{models}` (use \"oracle\" or the id of one of your model sets)"))
            })?)
        };
        let built = match &set {
            None => modelset::oracle(&self.programs, domain).await,
            Some(set) => modelset::program(&self.programs, domain, set).await,
        };
        built.map_err(|e| match e {
            ModelSetError::Unusable(m) if set.is_none() => SessionError::Invalid("domain", m),
            ModelSetError::Unusable(m) => SessionError::Invalid("models", m),
            ModelSetError::Build(m) => SessionError::Model(m),
            ModelSetError::Service(e) => SessionError::Model(e.to_string()),
        })
    }

    /// Creates a session of `user_id`; it is stored before this returns.
    pub async fn create(
        &self,
        user_id: &str,
        domain: Arc<Domain>,
        request: CreateSession,
    ) -> Result<SessionView, SessionError> {
        let spec = SessionSpec::resolve(&domain, &request)?;
        let models = self.models(user_id, &domain, &request.models).await?;
        let world = match &request.world {
            Some(_) => Some(self.models(user_id, &domain, "oracle").await?),
            None => None,
        };
        let id = crate::store::new_id();
        let seed = request.seed.unwrap_or_else(rand::random::<u32>) as u64;
        let world_seed = request.world.as_ref().map(|w| w.seed);
        let owner = user_id.to_string();
        let models_name = request.models.clone();
        let (live, row) = run_blocking(move || {
            let _timed = Timed::start("create");
            Live::create(
                id,
                owner,
                domain,
                spec,
                seed,
                world_seed,
                models_name,
                &models,
                world.as_deref(),
            )
        })
        .await??;
        let stored = self.store.insert_session(&row).await?;
        let mut live = live;
        live.set_row(stored);
        let view = run_blocking(move || {
            let view = live.view_without_history();
            (live, view)
        })
        .await?;
        let (live, view) = view;
        self.insert_live(live);
        view
    }

    fn insert_live(&self, live: Live) {
        let id = live.id.clone();
        let tick = self.tick();
        let mut map = self.live.lock().expect("session cache");
        if map.len() >= LIVE_CACHE {
            if let Some(oldest) = map
                .iter()
                .min_by_key(|(_, (_, t))| *t)
                .map(|(k, _)| k.clone())
            {
                map.remove(&oldest);
            }
        }
        map.insert(id, (Arc::new(tokio::sync::Mutex::new(Some(live))), tick));
    }

    fn tick(&self) -> u64 {
        self.clock
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    }

    /// The slot of session `id` if it belongs to `user_id` (loading it from the store if needed).
    async fn slot(&self, user_id: &str, id: &str) -> Result<Slot, SessionError> {
        let row = self
            .store
            .session(user_id, id)
            .await?
            .ok_or_else(|| SessionError::NotFound(id.to_string()))?;
        if row.closed_at.is_some() {
            return Err(SessionError::NotFound(id.to_string()));
        }
        let tick = self.tick();
        let slot = {
            let mut map = self.live.lock().expect("session cache");
            let entry = map
                .entry(id.to_string())
                .or_insert_with(|| (Arc::new(tokio::sync::Mutex::new(None)), tick));
            entry.1 = tick;
            entry.0.clone()
        };
        Ok(slot)
    }

    async fn domain_of(&self, row: &SessionRow) -> Result<Arc<Domain>, SessionError> {
        self.registry
            .find(&row.user_id, &row.domain)
            .map_err(|e| SessionError::Model(format!("the session's domain: {e}")))
    }

    /// Runs `f` on the live session `id` (restoring it first if needed), then persists what it
    /// returns to store, all under the session's lock.
    async fn with_live<T: Send + 'static>(
        &self,
        user_id: &str,
        id: &str,
        operation: &'static str,
        f: impl FnOnce(&mut Live) -> Result<(T, Option<live::Persist>), SessionError> + Send + 'static,
    ) -> Result<T, SessionError> {
        let slot = self.slot(user_id, id).await?;
        let mut guard = slot.lock().await;
        let live = match guard.take() {
            Some(live) => live,
            None => self.restore(user_id, id).await?,
        };
        let (live, result) = run_blocking(move || {
            let _timed = Timed::start(operation);
            let mut live = live;
            let result = f(&mut live);
            (live, result)
        })
        .await?;
        // On failure the live session is dropped: the next request restores it from the store.
        let (value, persist) = match result {
            Ok(ok) => ok,
            Err(e) => {
                if !matches!(e, SessionError::Model(_) | SessionError::Internal(_)) {
                    *guard = Some(live);
                }
                return Err(e);
            }
        };
        if let Some(persist) = persist {
            let record = serde_json::to_value(&persist.record)
                .map_err(|e| SessionError::Internal(format!("a step record: {e}")))?;
            self.store
                .record_session_step(&persist.row, persist.step_position, &record)
                .await?;
        }
        *guard = Some(live);
        Ok(value)
    }

    /// Rebuilds session `id` from the store (read again under the session's lock, so it is the
    /// latest committed state).
    async fn restore(&self, user_id: &str, id: &str) -> Result<Live, SessionError> {
        let row = self
            .store
            .session(user_id, id)
            .await?
            .ok_or_else(|| SessionError::NotFound(id.to_string()))?;
        let domain = self.domain_of(&row).await?;
        let steps = self.store.session_steps(id).await?;
        let spec: SessionSpec = serde_json::from_str(&row.settings)
            .map_err(|e| SessionError::Internal(format!("stored settings of {id}: {e}")))?;
        let models = self.models(user_id, &domain, &row.models).await?;
        let world = match row.world_seed {
            Some(_) => Some(self.models(user_id, &domain, "oracle").await?),
            None => None,
        };
        run_blocking(move || {
            let _timed = Timed::start("restore");
            Live::restore(row, spec, steps, domain, &models, world.as_deref())
        })
        .await?
    }

    /// The next action the planner proposes (nothing is stored).
    pub async fn plan(&self, user_id: &str, id: &str) -> Result<PlanAnswer, SessionError> {
        self.with_live(user_id, id, "plan", |live| Ok((live.plan()?, None)))
            .await
    }

    /// Takes one step and stores it.
    pub async fn step(
        &self,
        user_id: &str,
        id: &str,
        input: StepInput,
    ) -> Result<StepAnswer, SessionError> {
        self.with_live(user_id, id, "step", move |live| {
            let (answer, persist) = live.step(input)?;
            Ok((answer, Some(persist)))
        })
        .await
    }

    /// The session with its belief and history.
    pub async fn show(&self, user_id: &str, id: &str) -> Result<SessionView, SessionError> {
        let mut view = self
            .with_live(user_id, id, "show", |live| {
                Ok((live.view_without_history()?, None))
            })
            .await?;
        // Read after `with_live` checked the session is the caller's. A step committed in
        // between would show in the history but not in the view.
        let history = self.store.session_steps(id).await?;
        view.history = Some(
            history
                .into_iter()
                .map(|(position, record)| {
                    StoredStep::read(id, position, record).map(|stored| stored.record)
                })
                .collect::<Result<_, _>>()?,
        );
        Ok(view)
    }

    /// The belief summary with its picture.
    pub async fn belief(
        &self,
        user_id: &str,
        id: &str,
        top: usize,
    ) -> Result<BeliefSummary, SessionError> {
        self.with_live(user_id, id, "belief", move |live| {
            Ok((live.belief_summary(top)?, None))
        })
        .await
    }

    /// Closes session `id`: it answers 404 from then on; its record stays in the store.
    pub async fn close(&self, user_id: &str, id: &str) -> Result<(), SessionError> {
        if !self.store.close_session(user_id, id).await? {
            return Err(SessionError::NotFound(id.to_string()));
        }
        self.live.lock().expect("session cache").remove(id);
        Ok(())
    }

    /// The sessions of `user_id` (open ones), newest first, without belief and history.
    pub async fn list(&self, user_id: &str) -> Result<Vec<SessionView>, SessionError> {
        let rows = self.store.sessions(user_id).await?;
        rows.iter().map(SessionView::of_row).collect()
    }
}

/// Times a session operation's sandboxed work into `session_operation_seconds` when dropped
/// (so a failed operation is timed too).
struct Timed {
    operation: &'static str,
    start: std::time::Instant,
}

impl Timed {
    fn start(operation: &'static str) -> Timed {
        Timed {
            operation,
            start: std::time::Instant::now(),
        }
    }
}

impl Drop for Timed {
    fn drop(&mut self) {
        crate::telemetry::metrics().session_operation(self.operation, self.start.elapsed());
    }
}

/// Runs blocking work (guest calls) on tokio's blocking pool, carrying the current span.
pub async fn run_blocking<T: Send + 'static>(
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, SessionError> {
    let span = tracing::Span::current();
    tokio::task::spawn_blocking(move || span.in_scope(f))
        .await
        .map_err(|e| SessionError::Internal(e.to_string()))
}
