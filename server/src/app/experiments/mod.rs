//! Experiments: the paper's protocol end to end, as one use case the command line
//! (`pomdp-coder experiment`) and the HTTP layer (`/v1/experiments`) both call.
//!
//! An experiment is a grid of domains × methods × learning seeds × episodes (`spec.rs`). Each
//! cell (domain, method, seed) plays its episodes in order (`driver.rs`): planning with the
//! oracle, a hand-made prior or learned model sets (through `episode::run_episode_on`, and the
//! `Learner` for every learning run), or acting with a policy (`policy.rs`: random, behavior
//! cloning; `direct_llm.rs`: the LLM picks the actions). Episode k of seed s plays the same world
//! for every method (`spec::world_seed`); returns are normalized by the oracle's mean on the same
//! worlds (`results.rs`), and the outputs are data first (JSON, CSV), then the paper's figure
//! (`figure.rs`, SVG) and tables and a report (`outputs.rs`).
//!
//! Everything is stored before it counts (`store::experiments`): a finished episode, a dataset
//! or learning run under its role, a direct-LLM exchange before its answer is used. So driving an
//! experiment again after any stop repeats no finished episode and asks nothing already
//! answered, and `replay:EXPERIMENT` serves an earlier experiment's exchanges again.
//!
//! Depends on `store`, `learn`, `programs`, `modelset`, `session`, `world`, `registry`, `llm`;
//! nothing here writes SQL or knows a domain by its name.

mod create;
pub mod demos;
pub mod direct_llm;
mod driver;
pub mod figure;
pub mod outputs;
pub mod policy;
pub mod results;
pub mod spec;
mod turns;
pub mod work;

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::sync::Arc;

use parking_lot::Mutex;

use serde::{Deserialize, Serialize};
use tokio::sync::broadcast;
use utoipa::ToSchema;

use crate::app::jobs::{self, Running};
use crate::app::learn::{LearnError, Learner, RunState};
use crate::app::relay::Relay;
use crate::domain::registry::Registry;
use crate::domain::{Domain, DomainError};
use crate::guest::builder::ProgramBuilder;
use crate::llm::ChatClient;
use crate::store::experiments::{EpisodeRow, ExperimentRow};
use crate::store::jobs::Jobs;
use crate::store::work::WorkRow;
use crate::store::{Store, StoreError};
pub use spec::{Cell, DomainMethods, ExperimentRequest, ExperimentSpec, Method, ProposerChoice};

/// The file in a domain's folder that holds the hand-made initial model `uniform-prior` plans
/// with (an `initial_func`); a domain without it cannot run that method.
pub const UNIFORM_PRIOR_FILE: &str = "uniform_prior.rs";

/// Why an experiment request or drive failed (a learned model failing is data, never this).
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    #[error("{0}")]
    NotFound(String),
    /// Bad input, named by the request field at fault.
    #[error("{message}")]
    BadRequest {
        field: &'static str,
        message: String,
    },
    #[error("experiment {0} is already being driven by this process")]
    Busy(String),
    /// The experiment's state does not allow what was asked.
    #[error("{0}")]
    Conflict(String),
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("{0}")]
    Service(String),
}

impl ExperimentError {
    fn bad(field: &'static str, message: impl Into<String>) -> ExperimentError {
        ExperimentError::BadRequest {
            field,
            message: message.into(),
        }
    }
}

impl From<jobs::Refused> for ExperimentError {
    fn from(e: jobs::Refused) -> ExperimentError {
        match e {
            jobs::Refused::Store(s) => ExperimentError::Store(s),
            jobs::Refused::Invalid(field, message) => ExperimentError::bad(field, message),
            e @ jobs::Refused::Spent { .. } => ExperimentError::bad("max_tokens", e.to_string()),
            e => ExperimentError::Conflict(e.to_string()),
        }
    }
}

impl jobs::Budgeted for ExperimentSpec {
    fn set_max_tokens(&mut self, max: i64) -> Result<(), (&'static str, String)> {
        self.max_tokens = Some(max);
        Ok(())
    }
}

impl From<LearnError> for ExperimentError {
    fn from(e: LearnError) -> ExperimentError {
        match e {
            LearnError::Store(s) => ExperimentError::Store(s),
            other => ExperimentError::Service(other.to_string()),
        }
    }
}

/// Something that happened in an experiment, for the progress bar and server-sent events.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum ExperimentEvent {
    /// The experiment's state changed (`running`, `succeeded`, `failed`, `cancelled`).
    State {
        experiment_id: String,
        state: RunState,
        error: Option<String>,
    },
    /// A cell started, finished or failed.
    Cell {
        experiment_id: String,
        domain: String,
        method: Method,
        seed: usize,
        state: CellState,
        error: Option<String>,
    },
    /// A learning run of the experiment ended (`role`: offline, tabular, ours, ours-online).
    Learning {
        experiment_id: String,
        domain: String,
        seed: usize,
        role: String,
        after: i64,
        run_id: String,
        state: RunState,
    },
    /// An episode finished and was stored.
    Episode {
        experiment_id: String,
        domain: String,
        method: Method,
        seed: usize,
        episode: usize,
        world_seed: u64,
        discounted_return: f64,
        success: bool,
        steps: usize,
        llm_calls: i64,
        tokens: i64,
    },
}

impl ExperimentEvent {
    pub fn experiment_id(&self) -> &str {
        match self {
            ExperimentEvent::State { experiment_id, .. }
            | ExperimentEvent::Cell { experiment_id, .. }
            | ExperimentEvent::Learning { experiment_id, .. }
            | ExperimentEvent::Episode { experiment_id, .. } => experiment_id,
        }
    }

    /// The event's name in a server-sent stream.
    pub fn name(&self) -> &'static str {
        match self {
            ExperimentEvent::State { .. } => "state",
            ExperimentEvent::Cell { .. } => "cell",
            ExperimentEvent::Learning { .. } => "learning",
            ExperimentEvent::Episode { .. } => "episode",
        }
    }
}

/// Where one cell (domain, method, seed) of an experiment is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum CellState {
    /// Not started in this drive (or not since the last stop).
    Pending,
    Running,
    /// Every episode stored.
    Done,
    /// Stopped by a failure (the `error` says which); a resume tries again.
    Failed,
    Cancelled,
    /// Stopped before a request the experiment's token budget could not hold.
    BudgetExhausted,
}

impl CellState {
    /// The state as the API spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            CellState::Pending => "pending",
            CellState::Running => "running",
            CellState::Done => "done",
            CellState::Failed => "failed",
            CellState::Cancelled => "cancelled",
            CellState::BudgetExhausted => "budget_exhausted",
        }
    }
}

/// One cell's progress.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CellStatus {
    pub domain: String,
    pub method: Method,
    pub seed: usize,
    pub state: CellState,
    pub episodes_done: usize,
    pub episodes: usize,
    pub error: Option<String>,
}

/// A learning run the experiment made, under its role.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct RunLink {
    pub domain: String,
    pub seed: usize,
    /// `offline` (ours and ours-offline), `tabular`, `ours` or `ours-online`.
    pub role: String,
    /// The episode after which it was made; -1 before the first.
    pub after: i64,
    pub run_id: String,
}

/// An experiment's state and progress.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ExperimentStatus {
    pub id: String,
    pub state: RunState,
    pub error: Option<String>,
    /// `openai`, `scripted`, `replay` or `none`.
    pub proposer: String,
    /// Who answered, as every output names it (e.g. `hand-written (scripted)`).
    pub proposer_label: String,
    pub command: String,
    pub grid: Vec<DomainMethods>,
    pub seeds: usize,
    pub episodes: usize,
    pub jobs: usize,
    pub cells_done: usize,
    pub cells_total: usize,
    pub episodes_done: usize,
    pub episodes_total: usize,
    pub llm_calls: i64,
    pub tokens: i64,
    pub wall_seconds: f64,
    /// Every cell (left empty in listings).
    pub cells: Vec<CellStatus>,
    /// Every learning run made so far (left empty in listings).
    pub runs: Vec<RunLink>,
    /// On a shared database, the work items its cells are claimed as: who holds each, its
    /// attempts, lease renewals, lapsed leases and refused writes (left empty in listings, and
    /// on SQLite, where one process drives the experiment).
    pub work: Vec<WorkRow>,
    pub created_at: String,
    pub updated_at: String,
}

/// The experiments use case: create, drive, inspect, cancel, and the outputs.
#[derive(Clone)]
pub struct Experiments {
    pub(crate) inner: Arc<Inner>,
}

/// The cells of one experiment running or failed here: state and error.
pub(crate) type LiveCells = BTreeMap<Cell, (CellState, Option<String>)>;

pub(crate) struct Inner {
    pub store: Store,
    pub programs: Arc<ProgramBuilder>,
    pub learner: Learner,
    pub registry: Arc<Registry>,
    pub llm: Option<Arc<ChatClient>>,
    /// The project's checkout, whose git commit an experiment records.
    pub project_dir: PathBuf,
    pub events: broadcast::Sender<ExperimentEvent>,
    /// The events published for other processes, and theirs received (a shared database).
    pub relay: Relay,
    /// Experiments being driven in this process.
    pub running: Arc<Running>,
    /// Per experiment driven here, the cells running or failed (the rest is in the store).
    pub cells: Mutex<HashMap<String, LiveCells>>,
    /// How this process works on queued items (on a shared database).
    pub work: Mutex<work::WorkSettings>,
    /// The heartbeat renewing this process's leases, once it holds one.
    pub heartbeat: Mutex<Option<Arc<work::Heartbeat>>>,
}

impl std::fmt::Debug for Experiments {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Experiments").finish_non_exhaustive()
    }
}

impl Experiments {
    /// The use case over the store, the programs, the learner (which runs every learning run)
    /// and the registry (which finds domains); `llm` answers direct-LLM prompts of `openai`
    /// experiments (`None`: such experiments are refused).
    pub fn new(
        store: Store,
        programs: Arc<ProgramBuilder>,
        learner: Learner,
        registry: Arc<Registry>,
        llm: Option<Arc<ChatClient>>,
        project_dir: PathBuf,
    ) -> Experiments {
        let (events, _) = broadcast::channel(4096);
        Experiments {
            inner: Arc::new(Inner {
                relay: Relay::new(store.clone(), "pomdp_coder_experiments"),
                store,
                programs,
                learner,
                registry,
                llm,
                project_dir,
                events,
                running: Arc::default(),
                cells: Mutex::new(HashMap::new()),
                work: Mutex::new(work::WorkSettings::default()),
                heartbeat: Mutex::new(None),
            }),
        }
    }

    pub fn store(&self) -> &Store {
        &self.inner.store
    }

    pub fn learner(&self) -> &Learner {
        &self.inner.learner
    }

    /// What this use case builds programs with.
    pub fn programs(&self) -> &Arc<ProgramBuilder> {
        &self.inner.programs
    }

    /// Where this use case finds domains.
    pub fn registry(&self) -> &Arc<Registry> {
        &self.inner.registry
    }

    /// Progress events of every experiment driven by this process (filter by id), and on a
    /// shared database of those played elsewhere once [`Experiments::relay_events`] is called.
    pub fn subscribe(&self) -> broadcast::Receiver<ExperimentEvent> {
        self.inner.events.subscribe()
    }

    pub(crate) fn emit(&self, event: ExperimentEvent) {
        self.inner.relay.publish(&event);
        let _ = self.inner.events.send(event);
    }

    /// Passes the events of experiments played by other processes to this one's subscribers
    /// (on a shared database; a server calls it once).
    pub fn relay_events(&self) {
        self.inner.relay.listen(self.inner.events.clone());
    }

    /// The domain `name` as `user_id` sees it: from a folder named on the command line
    /// (`dirs`), else built in or the user's own (the registry).
    pub fn resolve_domain(
        &self,
        user_id: &str,
        name: &str,
        dirs: &BTreeMap<String, PathBuf>,
    ) -> Result<Arc<Domain>, DomainError> {
        match dirs.get(name) {
            // Attached to the registry the learner shares, so that learning runs find it too.
            Some(dir) => self.inner.registry.attach(dir),
            None => self.inner.registry.find(user_id, name),
        }
    }

    /// Runs (or resumes) experiment `id` to its end with up to `jobs` cells at once (its own
    /// setting when `None`). Idempotent: a finished experiment returns its status; a failed one
    /// goes on from where it stopped; one this process drives already is busy.
    pub async fn drive(
        &self,
        id: &str,
        jobs: Option<usize>,
    ) -> Result<ExperimentStatus, ExperimentError> {
        let row = self.row(id).await?;
        if row.state.is_settled() {
            return self.status_of(&row, true).await;
        }
        let claim = self
            .inner
            .running
            .claim(id)
            .ok_or_else(|| ExperimentError::Busy(id.to_string()))?;
        let token = claim.token.clone();
        if self.inner.store.postgres_url().is_some() {
            // On a shared database the cells are work items that any process may claim.
            work::drive_queued(self, row, jobs, token).await
        } else {
            driver::drive(self, row, jobs, token).await
        }
    }

    /// Experiment `id`, whoever owns it (what drives and workers read).
    pub(crate) async fn row(&self, id: &str) -> Result<ExperimentRow, ExperimentError> {
        self.inner
            .store
            .experiment_any(id)
            .await?
            .ok_or_else(|| ExperimentError::NotFound(format!("no experiment {id}")))
    }

    /// The status of experiment `id` of `user_id`, with every cell.
    pub async fn status(
        &self,
        user_id: &str,
        id: &str,
    ) -> Result<Option<ExperimentStatus>, ExperimentError> {
        match self.inner.store.experiment(user_id, id).await? {
            Some(row) => Ok(Some(self.status_of(&row, true).await?)),
            None => Ok(None),
        }
    }

    /// The experiments of `user_id`, newest first (without their cells and runs).
    pub async fn list(&self, user_id: &str) -> Result<Vec<ExperimentStatus>, ExperimentError> {
        let mut out = Vec::new();
        for row in self.inner.store.experiments(user_id).await? {
            out.push(self.status_of(&row, false).await?);
        }
        Ok(out)
    }

    /// The status of `row`; `detailed` adds every cell, the learning runs and the work items.
    pub(crate) async fn status_of(
        &self,
        row: &ExperimentRow,
        detailed: bool,
    ) -> Result<ExperimentStatus, ExperimentError> {
        let spec = parse_spec(row)?;
        let store = &self.inner.store;
        let episodes = store.experiment_episodes(&row.id, false).await?;
        let tally = EpisodeTally::of(row, &episodes)?;
        let mut live = self
            .inner
            .cells
            .lock()
            .get(&row.id)
            .cloned()
            .unwrap_or_default();
        let work = if detailed {
            store.experiment_work(&row.id).await?
        } else {
            Vec::new()
        };
        // Queued cells are where their items are, whichever process holds them.
        add_work_items(&mut live, &work);
        let (cells, cells_done) = cell_statuses(&spec, &tally.done, &live, detailed);
        let runs = if detailed {
            self.run_links(&row.id).await?
        } else {
            Vec::new()
        };
        Ok(ExperimentStatus {
            id: row.id.clone(),
            state: row.state,
            error: row.error.clone(),
            proposer: row.proposer.clone(),
            proposer_label: row.proposer_label.clone(),
            command: row.command.clone(),
            grid: spec.grid.clone(),
            seeds: spec.seeds,
            episodes: spec.episodes,
            jobs: spec.jobs,
            cells_done,
            cells_total: spec.cells().len(),
            episodes_done: episodes.len(),
            episodes_total: spec.total_episodes(),
            llm_calls: tally.llm_calls,
            tokens: tally.tokens,
            wall_seconds: row.wall_ms as f64 / 1000.0,
            cells,
            runs,
            work,
            created_at: row.created_at.clone(),
            updated_at: row.updated_at.clone(),
        })
    }

    /// The learning runs experiment `id` made, as links.
    async fn run_links(&self, id: &str) -> Result<Vec<RunLink>, ExperimentError> {
        Ok(self
            .inner
            .store
            .experiment_runs(id)
            .await?
            .into_iter()
            .map(|r| RunLink {
                domain: r.domain,
                seed: r.seed as usize,
                role: r.role,
                after: r.after,
                run_id: r.run_id,
            })
            .collect())
    }

    /// Cancels experiment `id` of `user_id`: marks it cancelled, stops its cells here at their
    /// next episode and cancels its unfinished learning runs. `None`: no such experiment;
    /// `Some(false)`: it had already finished.
    pub async fn cancel(&self, user_id: &str, id: &str) -> Result<Option<bool>, ExperimentError> {
        let store = &self.inner.store;
        if store.experiment(user_id, id).await?.is_none() {
            return Ok(None);
        }
        let cancelled = store.cancel_job(Jobs::Experiments, user_id, id).await?;
        if cancelled {
            self.inner.running.cancel(id);
            for run in store.experiment_runs(id).await? {
                self.inner.learner.cancel(user_id, &run.run_id).await?;
            }
            self.emit(ExperimentEvent::State {
                experiment_id: id.to_string(),
                state: RunState::Cancelled,
                error: Some("cancelled by its owner".into()),
            });
        }
        Ok(Some(cancelled))
    }

    /// Queues experiment `id` of `user_id` again after it stopped at its token budget (or
    /// failed), with `max_tokens` as its new budget when given (it must then exceed what the
    /// experiment has spent). `None`: no such experiment. The caller drives it.
    pub async fn resume_with(
        &self,
        user_id: &str,
        id: &str,
        max_tokens: Option<i64>,
        cap: Option<usize>,
    ) -> Result<Option<ExperimentRow>, ExperimentError> {
        let store = &self.inner.store;
        let Some(row) = store.experiment(user_id, id).await? else {
            return Ok(None);
        };
        let stopped = jobs::Stopped {
            jobs: Jobs::Experiments,
            user_id,
            id,
            state: row.state,
            settings: parse_spec(&row)?,
        };
        jobs::resume_with(store, stopped, max_tokens, driver::spent(store, id), cap).await?;
        Ok(store.experiment(user_id, id).await?)
    }

    /// Experiments left queued or running by a process that stopped: drive each after a
    /// restart.
    pub async fn resumable(&self) -> Result<Vec<String>, ExperimentError> {
        Ok(self
            .inner
            .store
            .unfinished_jobs(Jobs::Experiments)
            .await?
            .into_iter()
            .filter(|id| !self.inner.running.contains(id))
            .collect())
    }
}

/// The stored spec of an experiment.
pub(crate) fn parse_spec(row: &ExperimentRow) -> Result<ExperimentSpec, StoreError> {
    serde_json::from_str(&row.spec)
        .map_err(|e| StoreError::Corrupt(format!("spec of experiment {}: {e}", row.id)))
}

/// What an experiment's stored episodes add up to: the episodes done per (domain, method,
/// seed) and the LLM exchanges and tokens they cost.
struct EpisodeTally {
    done: HashMap<(String, Method, usize), usize>,
    llm_calls: i64,
    tokens: i64,
}

impl EpisodeTally {
    /// The tally of `episodes`, the stored episodes of experiment `row`.
    fn of(row: &ExperimentRow, episodes: &[EpisodeRow]) -> Result<EpisodeTally, StoreError> {
        let mut done: HashMap<(String, Method, usize), usize> = HashMap::new();
        let (mut llm_calls, mut tokens) = (0, 0);
        for e in episodes {
            let method = Method::parse(&e.method).ok_or_else(|| {
                StoreError::Corrupt(format!("method `{}` of experiment {}", e.method, row.id))
            })?;
            *done
                .entry((e.domain.clone(), method, e.seed as usize))
                .or_default() += 1;
            llm_calls += e.llm_calls;
            tokens += e.tokens;
        }
        Ok(EpisodeTally {
            done,
            llm_calls,
            tokens,
        })
    }
}

/// Sets each cell of a work item to the item's state (and error).
fn add_work_items(live: &mut LiveCells, work: &[WorkRow]) {
    for item in work {
        let state = match item.state {
            RunState::Queued => CellState::Pending,
            RunState::Running => CellState::Running,
            RunState::Succeeded => CellState::Done,
            RunState::Failed => CellState::Failed,
            RunState::Cancelled => CellState::Cancelled,
            RunState::BudgetExhausted => CellState::BudgetExhausted,
        };
        for method in item.methods.split(',').filter_map(Method::parse) {
            let cell = Cell {
                domain: item.domain.clone(),
                method,
                seed: item.seed as usize,
            };
            live.insert(cell, (state, item.error.clone()));
        }
    }
}

/// Each cell of `spec`'s status (when `detailed`; none otherwise) and how many are done: a cell
/// with all its episodes is done, any other is in its live state, else pending.
fn cell_statuses(
    spec: &ExperimentSpec,
    done: &HashMap<(String, Method, usize), usize>,
    live: &LiveCells,
    detailed: bool,
) -> (Vec<CellStatus>, usize) {
    let mut cells = Vec::new();
    let mut cells_done = 0;
    for cell in spec.cells() {
        let n = done
            .get(&(cell.domain.clone(), cell.method, cell.seed))
            .copied()
            .unwrap_or(0);
        let (state, error) = if n >= spec.episodes {
            cells_done += 1;
            (CellState::Done, None)
        } else {
            match live.get(&cell) {
                Some((state, error)) => (*state, error.clone()),
                None => (CellState::Pending, None),
            }
        };
        if detailed {
            cells.push(CellStatus {
                domain: cell.domain.clone(),
                method: cell.method,
                seed: cell.seed,
                state,
                episodes_done: n,
                episodes: spec.episodes,
                error,
            });
        }
    }
    (cells, cells_done)
}

/// Cells at once by default: the machine's cores.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
