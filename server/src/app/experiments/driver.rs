//! Driving an experiment: every cell (domain, method, seed) plays its episodes in order, cells
//! run at once up to `jobs`, and each episode is stored when it has finished.
//!
//! A cell starts from the first episode the store lacks, so a resumed experiment repeats no
//! finished episode. The learning runs a cell needs are found by their role (`offline` for ours
//! and ours-offline, `ours` / `ours-online` after each episode) before they are made; a run
//! made by a process that stopped before recording it is found again by its dataset, proposer
//! and the run it continues. Datasets are found the same way, by role and then by name. Every
//! learning run is the `Learner`'s: created with `create_run` (online learning with
//! `continue_from`, a replay with the replayed run's id) and driven with `drive`. The tabular
//! baseline is no run: its tables are counted from the demonstrations once per domain. Every
//! planned episode is `episode::run_episode_on`, and the episodes that plan with one program
//! share its exact answers.

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use parking_lot::Mutex;
use std::time::{Duration, Instant};

use futures_util::stream::{self, StreamExt};
use guest_sdk::ModelKind;
use sha2::Sha256;
use tokio::sync::OnceCell;
use tokio_util::sync::CancellationToken;

use super::direct_llm::{ActionSource, DirectLlm, DirectPrompt, ExchangeKey};
use super::policy::{
    run_policy_episode, BehaviorCloning, Policy, PolicyEpisodeError, PolicyError, RandomPolicy,
};
use super::spec::{split_script, Cell, ExperimentSpec, Method, ProposerChoice};
use super::UNIFORM_PRIOR_FILE;

mod models;
mod policies;
use super::{
    parse_spec, CellState, ExperimentError, ExperimentEvent, ExperimentStatus, Experiments,
};
use crate::app::episode::{self, EpisodeResult};
use crate::app::jobs;
use crate::app::learn::continuation::{KeepLearning, NewEpisodes};
use crate::app::learn::{LearnError, ProposerSpec, RunRequest, RunState, RunSummary};
use crate::domain::dataset::Episode;
use crate::domain::world::SeededWorld;
use crate::domain::Domain;
use crate::guest::model::SandboxModel;
use crate::guest::modelset::ModelSetError;
use crate::guest::sandbox::{Program, RunFailure};
use crate::guest::table::TableModels;
use crate::logic::plan::SharedAnswers;
use crate::logic::settings::EpisodeSettings;
use crate::store::experiments::{EpisodeRow, ExperimentRow, ExperimentRunRow};
use crate::store::jobs::Jobs;
use crate::store::work::Fence;
use crate::store::StoreError;
use models::{Models, Shared};
pub(super) use policies::spent;

use super::turns;
use crate::app::learn::budget::{self, TokenBudget};

/// Why a drive, a cell or a work item's attempt stopped early (the one job lifecycle's).
type Stop = jobs::Stop<ExperimentError>;

/// The learning runs an experiment makes, by the role they play for a (domain, seed).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Role {
    /// From the demonstrations, with the experiment's proposer (ours' first model set, and
    /// ours-offline's only one).
    Offline,
    /// Ours after an episode: the demonstrations and ours' episodes so far.
    Ours,
    /// Ours-online after an episode: its episodes so far.
    OursOnline,
    /// From the demonstrations with their states removed, jointly (ours-observations).
    Observations,
    /// From the demonstrations, candidates fitted (ours-fitted's first model set).
    OfflineFitted,
    /// Ours-fitted after an episode: the demonstrations and its episodes so far, fitted.
    OursFitted,
}

impl Role {
    fn name(self) -> &'static str {
        match self {
            Role::Offline => "offline",
            Role::Ours => "ours",
            Role::OursOnline => "ours-online",
            Role::Observations => "ours-observations",
            Role::OfflineFitted => "offline-fitted",
            Role::OursFitted => "ours-fitted",
        }
    }
}

/// A learning run's model set, built.
struct Learned {
    run_id: String,
    model_set_id: String,
    /// `Err`: the model set does not build: each episode that would plan with it counts as
    /// failed, with the reason.
    program: Result<Shared, String>,
    /// Names the model set by its programs, the same in a replay.
    digest: String,
    llm_calls: i64,
    tokens: i64,
}

/// What one domain needs while its cells run.
struct DomainCtx {
    domain: Arc<Domain>,
    oracle: Arc<Program>,
    /// The oracle's answers, shared by every episode that plans with it.
    oracle_answers: Arc<SharedAnswers>,
    settings: EpisodeSettings,
    /// The domain's demonstrations (empty when no method reads them).
    demos: Vec<Episode>,
    cloning: Option<Arc<BehaviorCloning>>,
}

/// How a missing learning run is made.
enum RunPlan {
    New {
        dataset_id: String,
        proposer: ProposerSpec,
        continue_from: Option<String>,
        /// The run fits its candidates (ours-fitted's); a continuation keeps its run's.
        fit: bool,
    },
    /// Learning again from an online cell's episodes (`Learner::keep_learning`): the dataset
    /// brought up to its first `base` episodes and then these, the run continuing
    /// `continue_from`.
    Again {
        dataset_id: String,
        proposer: ProposerSpec,
        continue_from: Option<String>,
        base: usize,
        episodes: Vec<Episode>,
    },
    Replay {
        run_id: String,
    },
}

/// What playing one episode gave.
struct Played {
    /// `Err`: a learned model failed while running (the episode counts with return 0).
    result: Result<EpisodeResult, String>,
    models: String,
    model_set_id: Option<String>,
    llm_calls: i64,
    tokens: i64,
    /// The episode's own wall time (models ready), and its share in planner calls.
    wall: Duration,
    planner: Duration,
}

/// An episode that ran, with its wall time and its time in planner calls.
struct Timed {
    result: EpisodeResult,
    wall: Duration,
    planner: Duration,
}

type Once<T> = Arc<OnceCell<T>>;
/// Computed at most once per drive, by key.
type OnceMap<K, T> = Mutex<HashMap<K, Once<T>>>;
/// A learning run's key: (domain, seed, role, the episode after which it is made).
type RunKey = (String, usize, Role, i64);

/// One drive of one experiment.
struct Drive<'a> {
    x: &'a Experiments,
    row: ExperimentRow,
    spec: ExperimentSpec,
    domains: BTreeMap<String, DomainCtx>,
    token: CancellationToken,
    /// The replayed experiment, for `replay:` experiments.
    original: Option<ExperimentRow>,
    learned: OnceMap<RunKey, Arc<Learned>>,
    /// (domain, seed, role) → dataset id.
    datasets: OnceMap<(String, usize, &'static str), String>,
    uniform: OnceMap<String, Shared>,
    /// Domain → the tabular baseline's tables of its demonstrations.
    tables: OnceMap<String, Arc<TableModels>>,
    /// The experiment's token budget, shared by its learning runs and direct-LLM cells.
    budget: Option<Arc<TokenBudget>>,
    /// The cells of the work item this drive plays (every cell of the spec when `None`).
    only: Option<Vec<Cell>>,
    /// The claimed attempt every episode's insert carries, when driving a work item.
    fence: Option<Fence>,
}

/// Forgets an experiment's live cells when its drive ends, however it ends.
struct LiveCellsOf<'a> {
    x: &'a Experiments,
    id: String,
}

impl Drop for LiveCellsOf<'_> {
    fn drop(&mut self) {
        self.x.inner.cells.lock().remove(&self.id);
    }
}

fn once<K: std::hash::Hash + Eq + Clone, T>(map: &OnceMap<K, T>, key: &K) -> Once<T> {
    map.lock().entry(key.clone()).or_default().clone()
}

/// Drives experiment `row` (claimed by this process, stopped by `token`) here, every cell in
/// this process.
pub(super) async fn drive(
    x: &Experiments,
    row: ExperimentRow,
    jobs: Option<usize>,
    token: CancellationToken,
) -> Result<ExperimentStatus, ExperimentError> {
    let store = &x.inner.store;
    let id = &row.id.clone();
    let _cells = LiveCellsOf {
        x,
        id: id.to_string(),
    };
    let start = Instant::now();
    store
        .set_job_state(Jobs::Experiments, id, RunState::Running, None)
        .await?;
    x.emit(ExperimentEvent::State {
        experiment_id: id.to_string(),
        state: RunState::Running,
        error: None,
    });
    let outcome = match Drive::prepare(x, row, token.clone(), None, None).await {
        Ok(d) => d.run_cells(jobs).await,
        Err(stop) => Err(stop),
    };
    store
        .add_experiment_wall(id, start.elapsed().as_millis() as i64)
        .await?;
    // Cells stopped by the token end quietly: the drive stopped, whatever they say.
    let stopped = outcome.and_then(|()| match token.is_cancelled() {
        true => Err(Stop::Cancelled),
        false => Ok(()),
    });
    if let Some(end) = jobs::settle(store, Jobs::Experiments, id, stopped).await? {
        x.emit(ExperimentEvent::State {
            experiment_id: id.to_string(),
            state: end.state,
            error: end.error,
        });
    }
    x.status_of(&x.row(id).await?, true).await
}

/// Plays the cells of one claimed work item of experiment `row` on one CPU turn, every episode
/// stored under `fence`; how the attempt ended, as its item's state and error (`queued`: it
/// was stopped before its end, to be claimed again).
pub(super) async fn drive_item(
    x: &Experiments,
    row: ExperimentRow,
    cells: Vec<Cell>,
    fence: Fence,
    token: CancellationToken,
) -> (RunState, Option<String>) {
    let owner = row.user_id.clone();
    let outcome = match Drive::prepare(x, row, token, Some(cells), Some(fence)).await {
        Ok(d) => crate::guest::fair::as_user(owner, d.run_cells(Some(1))).await,
        Err(stop) => Err(stop),
    };
    let end = Stop::item_end(outcome);
    (end.state, end.error)
}

impl<'a> Drive<'a> {
    /// Resolves the domains (of the cells `only`, when given), builds their oracles and reads
    /// what the methods need.
    async fn prepare(
        x: &'a Experiments,
        row: ExperimentRow,
        token: CancellationToken,
        only: Option<Vec<Cell>>,
        fence: Option<Fence>,
    ) -> Result<Drive<'a>, Stop> {
        let spec = parse_spec(&row)?;
        let store = &x.inner.store;
        let original = match &spec.proposer {
            Some(ProposerChoice::Replay(original)) => Some(
                store
                    .experiment(&row.user_id, original)
                    .await?
                    .ok_or_else(|| {
                        Stop::Failed(format!("the replayed experiment {original} is gone"))
                    })?,
            ),
            _ => None,
        };
        let mut domains = BTreeMap::new();
        let wanted = |domain: &str| {
            only.as_ref()
                .is_none_or(|c| c.iter().any(|c| c.domain == domain))
        };
        for dm in spec.grid.iter().filter(|dm| wanted(&dm.domain)) {
            let domain = x
                .resolve_domain(&row.user_id, &dm.domain, &spec.domain_dirs)
                .map_err(|e| Stop::Failed(e.to_string()))?;
            let oracle = crate::domain::oracle::program(&x.inner.programs, &domain)
                .await
                .map_err(|e| Stop::Failed(format!("{}: {e}", dm.domain)))?;
            let settings = spec
                .episode_settings(&domain)
                .map_err(|e| Stop::Failed(format!("{}: {e}", dm.domain)))?;
            let reads_demos = dm.methods.iter().any(|m| {
                matches!(
                    m,
                    Method::BehaviorCloning
                        | Method::DirectLlm
                        | Method::Tabular
                        | Method::Ours
                        | Method::OursFitted
                        | Method::OursOffline
                        | Method::OursObservations
                )
            });
            let demos = if reads_demos {
                x.demonstrations(&row, &spec, &domain)
                    .await
                    .map_err(Stop::Failed)?
            } else {
                Vec::new()
            };
            let cloning = if dm.methods.contains(&Method::BehaviorCloning) {
                Some(Arc::new(
                    BehaviorCloning::train(&demos, &domain.spec.actions)
                        .map_err(|e| Stop::Failed(format!("{}: {e}", dm.domain)))?,
                ))
            } else {
                None
            };
            domains.insert(
                dm.domain.clone(),
                DomainCtx {
                    domain,
                    oracle,
                    oracle_answers: Arc::new(SharedAnswers::default()),
                    settings,
                    demos,
                    cloning,
                },
            );
        }
        let budget = match spec.max_tokens {
            Some(limit) => Some(policies::spent_budget(store, &row.id, limit).await?),
            None => None,
        };
        Ok(Drive {
            x,
            row,
            spec,
            domains,
            token,
            original,
            learned: Mutex::default(),
            datasets: Mutex::default(),
            uniform: Mutex::default(),
            tables: Mutex::default(),
            budget,
            only,
            fence,
        })
    }

    fn id(&self) -> &str {
        &self.row.id
    }

    fn user(&self) -> &str {
        &self.row.user_id
    }

    async fn run_cells(&self, jobs: Option<usize>) -> Result<(), Stop> {
        // Every cell at once, `jobs` of them on the CPU: a cell waiting on the LLM gives its
        // turn back (`turns`).
        let jobs = jobs.unwrap_or(self.spec.jobs).max(1);
        let cells = self.only.clone().unwrap_or_else(|| self.spec.cells());
        let total = cells.len();
        let slots = Arc::new(tokio::sync::Semaphore::new(jobs));
        let slots = &slots;
        let results: Vec<(Cell, Result<(), Stop>)> = stream::iter(cells)
            .map(|cell| async move {
                let owner = self.user().to_string();
                let result =
                    crate::guest::fair::as_user(owner, turns::on_cpu(slots, self.run_cell(&cell)))
                        .await;
                (cell, result)
            })
            .buffer_unordered(total.max(1))
            .collect()
            .await;
        let mut failures = Vec::new();
        let (mut cancelled, mut exhausted) = (false, None);
        for (cell, result) in results {
            match result {
                Ok(()) => {}
                Err(Stop::Cancelled) => cancelled = true,
                Err(Stop::Budget(message)) => exhausted = Some(message),
                Err(Stop::Failed(message)) => failures.push(format!("{cell}: {message}")),
                Err(Stop::Service(e)) => return Err(Stop::Service(e)),
                Err(Stop::Superseded(message)) => return Err(Stop::Superseded(message)),
            }
        }
        if let Some(first) = failures.first() {
            return Err(Stop::Failed(format!(
                "{} of {total} cells failed (resume to try again); {first}",
                failures.len()
            )));
        }
        if cancelled {
            return Err(Stop::Cancelled);
        }
        if let Some(message) = exhausted {
            return Err(Stop::Budget(message));
        }
        Ok(())
    }

    fn mark(&self, cell: &Cell, state: CellState, error: Option<String>) {
        {
            let mut cells = self.x.inner.cells.lock();
            let live = cells.entry(self.id().to_string()).or_default();
            if state == CellState::Done {
                live.remove(cell);
            } else {
                live.insert(cell.clone(), (state, error.clone()));
            }
        }
        self.x.emit(ExperimentEvent::Cell {
            experiment_id: self.id().to_string(),
            domain: cell.domain.clone(),
            method: cell.method,
            seed: cell.seed,
            state,
            error,
        });
    }

    async fn run_cell(&self, cell: &Cell) -> Result<(), Stop> {
        let store = &self.x.inner.store;
        let done = store
            .cell_episodes(
                self.id(),
                &cell.domain,
                cell.method.name(),
                cell.seed as i64,
            )
            .await?
            .len();
        if done >= self.spec.episodes {
            return Ok(());
        }
        self.mark(cell, CellState::Running, None);
        let result = self.episodes(cell, done).await;
        match &result {
            Ok(()) => self.mark(cell, CellState::Done, None),
            Err(Stop::Failed(message)) => self.mark(cell, CellState::Failed, Some(message.clone())),
            Err(Stop::Cancelled) => self.mark(cell, CellState::Cancelled, None),
            Err(Stop::Budget(message)) => {
                self.mark(cell, CellState::BudgetExhausted, Some(message.clone()))
            }
            Err(Stop::Service(e)) => self.mark(cell, CellState::Failed, Some(e.to_string())),
            Err(Stop::Superseded(message)) => {
                self.mark(cell, CellState::Pending, Some(message.clone()))
            }
        }
        result
    }

    async fn episodes(&self, cell: &Cell, first: usize) -> Result<(), Stop> {
        let store = &self.x.inner.store;
        let dc = &self.domains[&cell.domain];
        for k in first..self.spec.episodes {
            if self.token.is_cancelled() {
                return Err(Stop::Cancelled);
            }
            let ws = crate::logic::seeds::experiment_world(cell.seed, k);
            let played = self.play(cell, dc, k, ws).await?;
            let keeps_trajectory = matches!(
                cell.method,
                Method::Ours | Method::OursFitted | Method::OursOnline
            );
            let (result, failure) = match played.result {
                Ok(r) => (r, None),
                Err(f) => (EpisodeResult::new(), Some(f)),
            };
            let initial_state = match result.trajectory.first() {
                Some(step) => step.state.clone(),
                None => self.initial_state(dc, ws).await?,
            };
            let row = EpisodeRow {
                experiment_id: self.id().to_string(),
                domain: cell.domain.clone(),
                method: cell.method.name().to_string(),
                seed: cell.seed as i64,
                episode: k as i64,
                world_seed: ws as i64,
                total_return: result.total_return,
                discounted_return: result.discounted_return,
                steps: result.steps as i64,
                success: result.success,
                random_actions: result.random_actions as i64,
                models: played.models,
                model_set_id: played.model_set_id,
                llm_calls: played.llm_calls,
                tokens: played.tokens,
                failure,
                initial_state: initial_state.to_string(),
                trajectory: (keeps_trajectory && !result.trajectory.is_empty())
                    .then(|| serde_json::to_string(&result.trajectory).expect("steps serialize")),
                wall_ms: played.wall.as_millis() as i64,
                planner_ms: played.planner.as_millis() as i64,
                created_at: String::new(),
            };
            store
                .insert_experiment_episode(&row, self.fence.as_ref())
                .await?;
            self.x.emit(ExperimentEvent::Episode {
                experiment_id: self.id().to_string(),
                domain: cell.domain.clone(),
                method: cell.method,
                seed: cell.seed,
                episode: k,
                world_seed: ws,
                discounted_return: result.discounted_return,
                success: result.success,
                steps: result.steps,
                llm_calls: row.llm_calls,
                tokens: row.tokens,
            });
        }
        Ok(())
    }

    /// The world's first state, for an episode that left no trajectory.
    async fn initial_state(&self, dc: &DomainCtx, ws: u64) -> Result<serde_json::Value, Stop> {
        let oracle = dc.oracle.clone();
        let pool = &self.x.inner.programs.pool;
        pool.run(None, move || SeededWorld::start(&oracle, ws)?.state_json())
            .await
            .map_err(|e| Stop::Service(ExperimentError::Service(e.to_string())))?
            .map_err(|f| Stop::Failed(format!("the world failed while running: {f}")))
    }

    async fn play(&self, cell: &Cell, dc: &DomainCtx, k: usize, ws: u64) -> Result<Played, Stop> {
        let named = |ran: Timed, models: &str| Played {
            result: Ok(ran.result),
            models: models.to_string(),
            model_set_id: None,
            llm_calls: 0,
            tokens: 0,
            wall: ran.wall,
            planner: ran.planner,
        };
        Ok(match cell.method {
            Method::Oracle => {
                let result = self
                    .plan(
                        dc,
                        Models::Program(Shared {
                            program: dc.oracle.clone(),
                            answers: dc.oracle_answers.clone(),
                        }),
                        ws,
                    )
                    .await?
                    .map_err(|f| Stop::Failed(format!("the oracle failed while running: {f}")))?;
                named(result, "oracle")
            }
            Method::UniformPrior => {
                let program = self.uniform_prior(dc).await?;
                let result = self
                    .plan(dc, Models::Program(program), ws)
                    .await?
                    .map_err(|f| {
                        Stop::Failed(format!("the uniform prior failed while running: {f}"))
                    })?;
                named(result, "uniform-prior")
            }
            Method::Random => named(self.act(dc, ws, RandomPolicy).await?.0, "random"),
            Method::BehaviorCloning => {
                let table = dc
                    .cloning
                    .as_ref()
                    .expect("prepared for behavior cloning")
                    .as_ref()
                    .clone();
                named(self.act(dc, ws, table).await?.0, "behavior-cloning")
            }
            Method::DirectLlm => {
                let (ran, calls, tokens) = self.direct(cell, dc, k, ws).await?;
                Played {
                    llm_calls: calls,
                    tokens,
                    ..named(ran, "direct-llm")
                }
            }
            Method::Tabular => {
                let tables = self.tables(dc).await?;
                let start = Instant::now();
                let ran = self.plan(dc, Models::Tables(tables.clone()), ws).await?;
                let (result, wall, planner) = outcome(ran, start);
                Played {
                    result,
                    models: tables.digest().to_string(),
                    model_set_id: None,
                    llm_calls: 0,
                    tokens: 0,
                    wall,
                    planner,
                }
            }
            Method::OursOffline => {
                let learned = self.offline(&cell.domain, cell.seed).await?;
                self.planned(dc, &learned, ws, k == 0, true).await?
            }
            Method::OursObservations => {
                let learned = self.observations(&cell.domain, cell.seed).await?;
                self.planned(dc, &learned, ws, k == 0, true).await?
            }
            Method::Ours => {
                let learned = match k {
                    0 => self.offline(&cell.domain, cell.seed).await?,
                    _ => self.online(cell, dc, Role::Ours, k - 1).await?,
                };
                self.planned(dc, &learned, ws, true, true).await?
            }
            Method::OursFitted => {
                let learned = match k {
                    0 => self.offline_fitted(&cell.domain, cell.seed).await?,
                    _ => self.online(cell, dc, Role::OursFitted, k - 1).await?,
                };
                self.planned(dc, &learned, ws, true, true).await?
            }
            Method::OursOnline => match k {
                // No model exists yet: the first episode acts at random.
                0 => named(self.act(dc, ws, RandomPolicy).await?.0, "random"),
                _ => {
                    let learned = self.online(cell, dc, Role::OursOnline, k - 1).await?;
                    self.planned(dc, &learned, ws, true, true).await?
                }
            },
        })
    }

    /// An episode planned with a learned model set; its learning run's LLM calls are counted on
    /// the first episode that used it (`counted`), and only for an LLM's run (`asks`).
    async fn planned(
        &self,
        dc: &DomainCtx,
        learned: &Learned,
        ws: u64,
        counted: bool,
        asks: bool,
    ) -> Result<Played, Stop> {
        let start = Instant::now();
        let (result, wall, planner) = match &learned.program {
            Ok(shared) => outcome(
                self.plan(dc, Models::Program(shared.clone()), ws).await?,
                start,
            ),
            Err(e) => (Err(e.clone()), Duration::ZERO, Duration::ZERO),
        };
        let (llm_calls, tokens) = if counted && asks {
            (learned.llm_calls, learned.tokens)
        } else {
            (0, 0)
        };
        Ok(Played {
            result,
            models: learned.digest.clone(),
            model_set_id: Some(learned.model_set_id.clone()),
            llm_calls,
            tokens,
            wall,
            planner,
        })
    }

    /// One episode planned with `models` in the domain's world, and its time in planner calls
    /// (`episode::run_episode_on`, seeded as `episode::run_episode_with` seeds it).
    async fn plan(
        &self,
        dc: &DomainCtx,
        models: Models,
        ws: u64,
    ) -> Result<Result<Timed, RunFailure>, Stop> {
        let (domain, world, settings) = (dc.domain.clone(), dc.oracle.clone(), dc.settings);
        let pool = &self.x.inner.programs.pool;
        pool.run(None, move || {
            let start = Instant::now();
            let mut planner = Duration::ZERO;
            // The episode reseeds the model before every draw.
            let result = match &models {
                Models::Program(shared) => episode::run_episode_on(
                    &domain,
                    &world,
                    &mut SandboxModel::instantiate_sharing(
                        &shared.program,
                        0,
                        shared.answers.clone(),
                    )?,
                    &mut shared.program.instantiate(0)?,
                    &settings,
                    ws,
                    |_| {},
                    |d| planner += d,
                )?,
                Models::Tables(tables) => episode::run_episode_on(
                    &domain,
                    &world,
                    &mut tables.model(0),
                    &mut world.instantiate(0)?,
                    &settings,
                    ws,
                    |_| {},
                    |d| planner += d,
                )?,
            };
            Ok(Timed {
                result,
                wall: start.elapsed(),
                planner,
            })
        })
        .await
        .map_err(|e| Stop::Service(ExperimentError::Service(e.to_string())))
    }
}

/// An episode's result, wall time and planner time from how its models ran (a failure counts as
/// an episode with return 0, with the reason).
fn outcome(
    ran: Result<Timed, RunFailure>,
    start: Instant,
) -> (Result<EpisodeResult, String>, Duration, Duration) {
    match ran {
        Ok(ran) => (Ok(ran.result), ran.wall, ran.planner),
        Err(f) => (
            Err(format!("the learned models failed while running: {f}")),
            start.elapsed(),
            Duration::ZERO,
        ),
    }
}
