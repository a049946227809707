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
//! blocking pool. The cache is bounded by an estimate of the bytes its sessions hold (their
//! guests' memories, beliefs and histories): past the budget the least recently used are dropped,
//! and restored from the store on their next request as after a restart. What every session of
//! one model set computes alike, the exact distributions of its conditions (what the planners
//! and the filter ask most), is held once per program ([`SharedAnswers`], bounded by bytes) while
//! some live session uses it.

mod live;
pub mod spec;

use std::collections::HashMap;
use std::sync::{Arc, Weak};

use parking_lot::Mutex;

use crate::domain::registry::Registry;
use crate::domain::Domain;
use crate::guest::builder::ProgramBuilder;
use crate::guest::modelset::{ModelSetError, Models};
use crate::guest::pool::Interrupted;
use crate::guest::sandbox::{Program, RunFailure};
use crate::logic::plan::SharedAnswers;
use crate::logic::settings::SettingError;
use crate::store::sessions::SessionRow;
use crate::store::{Store, StoreError};

pub use live::{
    BeliefSummary, FilterReport, PlanAnswer, SessionView, StepAnswer, StepInput, StepRecord,
};
use live::{Live, StoredStep};
pub use spec::CreateSession;

/// What a cache entry of a session not loaded costs in the estimate (its slot, its id).
const EMPTY_SLOT_BYTES: usize = 256;

/// Why a session operation did not happen.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error("no session `{0}`")]
    NotFound(String),
    /// The session has no step with this number (the session, then the step).
    #[error("session `{0}` has no step {1}")]
    NoStep(String, u64),
    /// The step was stored before beliefs were kept with steps (the session, then the step).
    #[error("session `{0}` kept no belief with step {1}: the step was stored by an older server")]
    BeliefNotKept(String, u64),
    /// A request that cannot apply (the field, then the message).
    #[error("{1}")]
    Invalid(&'static str, String),
    /// A planner, belief or step setting out of bounds.
    #[error(transparent)]
    Setting(#[from] SettingError),
    #[error("{0}")]
    Conflict(String),
    /// The model set failed to build or run: the session cannot go on with it.
    #[error("the model set failed: {0}")]
    Model(String),
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("the session's worker failed: {0}")]
    Internal(String),
    /// The operation's sandbox work stopped before its end (its budget ran out, its caller
    /// went away); nothing of it was stored.
    #[error(transparent)]
    Interrupted(#[from] Interrupted),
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

/// A cached session: its slot, when it was last used, and the bytes it was estimated to hold.
struct Cached {
    slot: Slot,
    used: u64,
    bytes: usize,
}

/// The live-session cache: sessions by id, and the sum of their estimated bytes.
#[derive(Default)]
struct LiveCache {
    sessions: HashMap<String, Cached>,
    bytes: usize,
}

impl LiveCache {
    /// Records `bytes` as what session `id` holds now, if it is still cached.
    fn set_bytes(&mut self, id: &str, bytes: usize) {
        if let Some(cached) = self.sessions.get_mut(id) {
            self.bytes = self.bytes - cached.bytes + bytes;
            cached.bytes = bytes;
        }
    }

    fn remove(&mut self, id: &str) -> Option<Cached> {
        let removed = self.sessions.remove(id)?;
        self.bytes -= removed.bytes;
        Some(removed)
    }

    /// Drops the least recently used sessions, other than `keep`, until the estimate is within
    /// `budget`; returns how many were dropped.
    fn evict_to(&mut self, budget: usize, keep: &str) -> usize {
        let mut evicted = 0;
        while self.bytes > budget {
            let oldest = self
                .sessions
                .iter()
                // A session a request holds is not dropped under it.
                .filter(|(id, c)| id.as_str() != keep && Arc::strong_count(&c.slot) == 1)
                .min_by_key(|(_, c)| c.used)
                .map(|(id, _)| id.clone());
            let Some(oldest) = oldest else { break };
            self.remove(&oldest);
            evicted += 1;
        }
        evicted
    }
}

/// The sessions of every user.
pub struct Sessions {
    store: Store,
    programs: Arc<ProgramBuilder>,
    registry: Arc<Registry>,
    live: Mutex<LiveCache>,
    cache_budget: usize,
    /// The wall-clock budget of one request's sandbox work.
    budget: Option<std::time::Duration>,
    /// The shared answers of each model-set program some live session uses. The weak
    /// program keeps its allocation, so an address is never reused while its entry exists.
    answers: Mutex<Vec<(Weak<Program>, Weak<SharedAnswers>)>>,
    clock: std::sync::atomic::AtomicU64,
}

impl Sessions {
    /// The sessions over the store and programs, finding domains in `registry`, the live ones
    /// kept in memory within `cache_bytes` (an estimate; past it the least recently used are
    /// dropped and restored from the store when next asked), each request's sandbox work
    /// within `budget` of wall-clock time.
    pub fn new(
        store: Store,
        programs: Arc<ProgramBuilder>,
        registry: Arc<Registry>,
        cache_bytes: usize,
        budget: Option<std::time::Duration>,
    ) -> Sessions {
        Sessions {
            store,
            programs,
            registry,
            live: Mutex::new(LiveCache::default()),
            cache_budget: cache_bytes,
            budget,
            answers: Mutex::new(Vec::new()),
            clock: Default::default(),
        }
    }

    /// Runs `user_id`'s blocking work (guest calls) on the sandbox pool, within the request's
    /// budget.
    pub async fn run<T: Send + 'static>(
        &self,
        user_id: &str,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Result<T, SessionError> {
        Ok(self.programs.pool.run_for(user_id, self.budget, f).await?)
    }

    /// The answers shared by every live session of `program` (made on first use).
    fn answers_of(&self, program: &Arc<Program>) -> Arc<SharedAnswers> {
        let mut all = self.answers.lock();
        all.retain(|(p, d)| p.strong_count() > 0 && d.strong_count() > 0);
        let known = all
            .iter()
            .find(|(p, _)| std::ptr::eq(p.as_ptr(), Arc::as_ptr(program)))
            .and_then(|(_, d)| d.upgrade());
        known.unwrap_or_else(|| {
            let shared = Arc::new(SharedAnswers::default());
            all.push((Arc::downgrade(program), Arc::downgrade(&shared)));
            shared
        })
    }

    /// The estimated bytes of the answers the live sessions' programs share now.
    pub fn shared_answer_bytes(&self) -> usize {
        let all = self.answers.lock();
        all.iter()
            .filter_map(|(_, answers)| answers.upgrade())
            .map(|answers| answers.current().bytes())
            .sum()
    }

    /// The model set program named by `models`: `"oracle"`, or one of `user_id`'s model sets
    /// (learned, or assembled from programs), a kind it lacks taken from the domain's oracle.
    pub async fn models(
        &self,
        user_id: &str,
        domain: &Domain,
        models: &Models,
    ) -> Result<Arc<Program>, SessionError> {
        let set = match models.set_id() {
            None => None,
            Some(id) => Some(self.store.model_set(user_id, id).await?.ok_or_else(|| {
                SessionError::Invalid(
                    "models",
                    format!(
                        "no model set `{id}` (use \"oracle\" or the id of one of your model sets)"
                    ),
                )
            })?),
        };
        // Built (when not cached) in the user's fair share of the compile slots.
        let built = crate::guest::fair::as_user(user_id, async {
            match &set {
                None => crate::domain::oracle::program(&self.programs, domain).await,
                Some(set) => crate::app::modelsets::program(&self.programs, domain, set).await,
            }
        })
        .await;
        built.map_err(|e| match e {
            ModelSetError::Unusable(m) if set.is_none() => SessionError::Invalid("domain", m),
            ModelSetError::Unusable(m) => SessionError::Invalid("models", m),
            ModelSetError::Build(m) => SessionError::Model(m),
            ModelSetError::Service(e) => SessionError::Model(e.to_string()),
            ModelSetError::Unreadable(m) => SessionError::Internal(m),
        })
    }

    /// The program a session's world runs: [`Sessions::models`], a refusal naming `world.models`.
    async fn world_models(
        &self,
        user_id: &str,
        domain: &Domain,
        models: &Models,
    ) -> Result<Arc<Program>, SessionError> {
        self.models(user_id, domain, models)
            .await
            .map_err(|e| match e {
                SessionError::Invalid("models", m) => SessionError::Invalid("world.models", m),
                other => other,
            })
    }

    /// Creates a session of `user_id`; it is stored before this returns. With `cap`, refused
    /// ([`StoreError::LimitReached`]) when the user has that many sessions not ended: checked
    /// first, so that a refused request builds nothing, and again where the row is inserted,
    /// so that no number of concurrent creates passes it.
    pub async fn create(
        &self,
        user_id: &str,
        domain: Arc<Domain>,
        request: CreateSession,
        cap: Option<usize>,
    ) -> Result<SessionView, SessionError> {
        let spec = request.settings(&domain)?;
        if let Some(cap) = cap {
            self.store.check_session_cap(user_id, cap).await?;
        }
        let models = self.models(user_id, &domain, &request.models).await?;
        let world = match &request.world {
            Some(w) => Some(self.world_models(user_id, &domain, &w.models).await?),
            None => None,
        };
        let answers = self.answers_of(&models);
        let id = crate::store::new_id();
        let seed = request.seed.unwrap_or_else(rand::random::<u32>) as u64;
        let owner = user_id.to_string();
        let models_name = request.models.clone();
        let (live, row) = self
            .run(user_id, move || {
                let _timed = Timed::start("create");
                Live::create(
                    id,
                    owner,
                    domain,
                    spec,
                    seed,
                    request.world.as_ref(),
                    models_name,
                    &models,
                    answers,
                    world.as_deref(),
                )
            })
            .await??;
        let stored = self.store.insert_session(&row, cap).await?;
        let mut live = live;
        live.set_row(stored);
        let view = self
            .run(user_id, move || {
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
        let bytes = live.estimated_bytes();
        let cached = Cached {
            slot: Arc::new(tokio::sync::Mutex::new(Some(live))),
            used: self.tick(),
            bytes,
        };
        let evicted = {
            let mut cache = self.live.lock();
            cache.bytes += bytes;
            if let Some(old) = cache.sessions.insert(id.clone(), cached) {
                cache.bytes -= old.bytes;
            }
            cache.evict_to(self.cache_budget, &id)
        };
        if evicted > 0 {
            give_back_memory();
        }
    }

    /// Records what session `id` holds after an operation, and evicts past the budget.
    fn account(&self, id: &str, bytes: usize) {
        let evicted = {
            let mut cache = self.live.lock();
            cache.set_bytes(id, bytes);
            cache.evict_to(self.cache_budget, id)
        };
        if evicted > 0 {
            give_back_memory();
        }
    }

    fn tick(&self) -> u64 {
        self.clock
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    }

    /// The cache slot of session `id` if it belongs to `user_id`, with the steps its stored row
    /// has taken (read on every request, so a server sees what another one stored).
    async fn slot(&self, user_id: &str, id: &str) -> Result<(Slot, i64), SessionError> {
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
            let mut cache = self.live.lock();
            let cache = &mut *cache;
            let entry = cache.sessions.entry(id.to_string()).or_insert_with(|| {
                cache.bytes += EMPTY_SLOT_BYTES;
                Cached {
                    slot: Arc::new(tokio::sync::Mutex::new(None)),
                    used: tick,
                    bytes: EMPTY_SLOT_BYTES,
                }
            });
            entry.used = tick;
            entry.slot.clone()
        };
        Ok((slot, row.steps))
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
        let (slot, stored_steps) = self.slot(user_id, id).await?;
        let mut guard = slot.lock().await;
        // A live session behind its stored row was stepped by another server on the same
        // database since this one held it: it is rebuilt from the store, as after a restart.
        // (One ahead of the row read above was stepped here meanwhile, and is current.)
        let live = match guard.take() {
            Some(live) if live.steps() >= stored_steps => live,
            _ => self.restore(user_id, id).await?,
        };
        let (live, result, bytes) = self
            .run(user_id, move || {
                let _timed = Timed::start(operation);
                let mut live = live;
                let result = f(&mut live);
                let bytes = live.estimated_bytes();
                (live, result, bytes)
            })
            .await?;
        // On failure the live session is dropped: the next request restores it from the store.
        let (value, persist) = match result {
            Ok(ok) => ok,
            Err(e) => {
                if !matches!(e, SessionError::Model(_) | SessionError::Internal(_)) {
                    *guard = Some(live);
                    drop(guard);
                    self.account(id, bytes);
                } else {
                    self.account(id, EMPTY_SLOT_BYTES);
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
        if live.ended() {
            // An ended session takes no more steps: it is read back from the store if asked
            // for, and what it held is given back now, not when it is evicted.
            drop(live);
            drop(guard);
            if let Some(cached) = self.live.lock().remove(id) {
                drop(cached);
            }
            give_back_memory();
        } else {
            *guard = Some(live);
            drop(guard);
            self.account(id, bytes);
        }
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
        let spec = row.settings;
        let models = self.models(user_id, &domain, &row.models).await?;
        let answers = self.answers_of(&models);
        let world = match row.world_seed {
            Some(_) => {
                let models = Models::of_set(row.world_models.clone());
                Some(self.world_models(user_id, &domain, &models).await?)
            }
            None => None,
        };
        self.run(user_id, move || {
            let _timed = Timed::start("restore");
            Live::restore(row, spec, steps, domain, &models, answers, world.as_deref())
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

    /// The belief step `step` of session `id` left (as stored with the step), summarized with
    /// the session's model.
    pub async fn step_belief(
        &self,
        user_id: &str,
        id: &str,
        step: u64,
        top: usize,
    ) -> Result<BeliefSummary, SessionError> {
        let row = self
            .store
            .session(user_id, id)
            .await?
            .ok_or_else(|| SessionError::NotFound(id.to_string()))?;
        if row.closed_at.is_some() {
            return Err(SessionError::NotFound(id.to_string()));
        }
        let position =
            i64::try_from(step).map_err(|_| SessionError::NoStep(id.to_string(), step))?;
        let bytes = self
            .store
            .session_step_belief(id, position)
            .await?
            .ok_or_else(|| SessionError::NoStep(id.to_string(), step))?
            .ok_or_else(|| SessionError::BeliefNotKept(id.to_string(), step))?;
        self.with_live(user_id, id, "step_belief", move |live| {
            Ok((live.stored_belief_summary(&bytes, top)?, None))
        })
        .await
    }

    /// Closes session `id`: it answers 404 from then on; its record stays in the store.
    pub async fn close(&self, user_id: &str, id: &str) -> Result<(), SessionError> {
        if !self.store.close_session(user_id, id).await? {
            return Err(SessionError::NotFound(id.to_string()));
        }
        let removed = self.live.lock().remove(id);
        if let Some(cached) = removed {
            // Dropped here unless a request still holds it (then when that request ends).
            drop(cached);
            give_back_memory();
        }
        Ok(())
    }

    /// The sessions of `user_id` (open ones), newest first, without belief and history.
    pub async fn list(&self, user_id: &str) -> Result<Vec<SessionView>, SessionError> {
        let rows = self.store.sessions(user_id).await?;
        rows.iter().map(SessionView::of_row).collect()
    }
}

/// Hands memory freed by dropped sessions back to the system. glibc's allocator keeps freed
/// chunks in its per-thread arenas, so without a trim the resident size stays at its peak after
/// sessions close. One trim a second at most, on the blocking pool (a trim walks every
/// arena): the first close trims at once, later ones within the second share one trim at its end.
fn give_back_memory() {
    use std::sync::atomic::{AtomicBool, Ordering};
    static PENDING: AtomicBool = AtomicBool::new(false);
    if PENDING.swap(true, Ordering::AcqRel) {
        return;
    }
    let Ok(runtime) = tokio::runtime::Handle::try_current() else {
        PENDING.store(false, Ordering::Release);
        return;
    };
    runtime.spawn(async {
        let trim = || {
            #[cfg(all(target_os = "linux", target_env = "gnu"))]
            // SAFETY: malloc_trim only returns free pages of the allocator's own heaps.
            unsafe {
                libc::malloc_trim(0);
            }
        };
        let _ = tokio::task::spawn_blocking(trim).await;
        tokio::time::sleep(std::time::Duration::from_secs(1)).await;
        PENDING.store(false, Ordering::Release);
        // What closed during the second is given back too.
        let _ = tokio::task::spawn_blocking(trim).await;
    });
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
        crate::app::metrics::metrics().session_operation(self.operation, self.start.elapsed());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cache_of(sessions: &[(&str, u64, usize)]) -> LiveCache {
        let mut cache = LiveCache::default();
        for &(id, used, bytes) in sessions {
            cache.sessions.insert(
                id.to_string(),
                Cached {
                    slot: Arc::new(tokio::sync::Mutex::new(None)),
                    used,
                    bytes,
                },
            );
            cache.bytes += bytes;
        }
        cache
    }

    #[test]
    fn the_least_recently_used_go_first_until_the_estimate_fits() {
        let mut cache = cache_of(&[("a", 3, 100), ("b", 1, 100), ("c", 2, 100), ("d", 4, 100)]);
        assert_eq!(cache.evict_to(250, "d"), 2);
        let mut left: Vec<&String> = cache.sessions.keys().collect();
        left.sort();
        assert_eq!(left, ["a", "d"]);
        assert_eq!(cache.bytes, 200);
        // The session being answered stays even alone over the budget.
        assert_eq!(cache.evict_to(0, "d"), 1);
        assert_eq!(cache.sessions.len(), 1);
        assert_eq!(cache.bytes, 100);
    }

    #[test]
    fn a_session_a_request_holds_is_not_evicted_and_sizes_are_kept_in_sum() {
        let mut cache = cache_of(&[("a", 1, 100), ("b", 2, 100), ("c", 3, 100)]);
        let held = cache.sessions["a"].slot.clone();
        assert_eq!(cache.evict_to(150, "c"), 1);
        assert!(cache.sessions.contains_key("a") && !cache.sessions.contains_key("b"));
        drop(held);
        cache.set_bytes("c", 40);
        cache.set_bytes("gone", 1000);
        assert_eq!(cache.bytes, 140);
        assert!(cache.remove("a").is_some());
        assert_eq!(cache.bytes, 40);
    }
}
