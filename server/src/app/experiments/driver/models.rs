//! The models an experiment's cells plan with, provided by role: the oracle with the domain's
//! hand-made initial model (`uniform-prior`), the tabular baseline's tables of the
//! demonstrations (counted natively, once per domain), the learning runs of each role (`offline`
//! for ours and ours-offline, `offline-fitted` for ours-fitted, whose candidates are fitted;
//! `ours`, `ours-fitted` and `ours-online` after each episode, learning again from the cell's
//! episodes through `Learner::keep_learning`), found by role before they are made
//! (a run made by a process that stopped before recording it is found again by its dataset,
//! proposer and the run it continues), each driven to its end and built into a model set.

use sha2::Digest;

use super::{
    once, split_script, Arc, Cell, DomainCtx, Drive, Duration, Episode, ExperimentError,
    ExperimentEvent, ExperimentRunRow, Instant, KeepLearning, LearnError, Learned, ModelKind,
    ModelSetError, NewEpisodes, Program, ProposerChoice, ProposerSpec, Role, RunPlan, RunRequest,
    RunState, RunSummary, Sha256, SharedAnswers, Stop, StoreError, TableModels, UNIFORM_PRIOR_FILE,
};
use crate::domain::dataset;
use crate::domain::observed::ObservedStep;
use crate::logic::coverage::{self, Distribution, Split};
use crate::store::experiments::ExperimentTableRow;
use crate::store::learning::ModelSetPrograms;

/// What an episode plans and filters with: a built program, or the tabular baseline's tables
/// (evaluated natively, with the domain's oracle as the codec).
#[derive(Clone)]
pub(super) enum Models {
    Program(Shared),
    Tables(Arc<TableModels>),
}

/// A built program with the exact answers every episode planning with it shares (plans never
/// depend on what is kept, only their cost does: an oracle enumerates each condition once a
/// drive, not once an episode).
#[derive(Clone)]
pub(super) struct Shared {
    pub(super) program: Arc<Program>,
    pub(super) answers: Arc<SharedAnswers>,
}

impl Shared {
    pub(super) fn new(program: Arc<Program>) -> Shared {
        Shared {
            program,
            answers: Arc::new(SharedAnswers::default()),
        }
    }
}

impl Drive<'_> {
    /// The oracle with the domain's hand-made initial model, built once per drive.
    pub(super) async fn uniform_prior(&self, dc: &DomainCtx) -> Result<Shared, Stop> {
        let cell = once(&self.uniform, &dc.domain.name().to_string());
        cell.get_or_try_init(|| async {
            let read = |name: &str| {
                std::fs::read_to_string(dc.domain.dir.join(name))
                    .map_err(|e| Stop::Failed(format!("{}: {name}: {e}", dc.domain.name())))
            };
            let prior = read(UNIFORM_PRIOR_FILE)?;
            let oracle = read("oracle.rs")?;
            let combined = crate::guest::modelset::combine(&[
                (ModelKind::Initial, &prior),
                (ModelKind::Transition, &oracle),
                (ModelKind::Observation, &oracle),
                (ModelKind::Reward, &oracle),
            ])
            .map_err(|e| {
                Stop::Failed(format!("{}: {UNIFORM_PRIOR_FILE}: {e}", dc.domain.name()))
            })?;
            let built = self
                .x
                .inner
                .programs
                .build(&dc.domain.api, &combined, &ModelKind::ALL)
                .await
                .map_err(|e| Stop::Service(ExperimentError::Service(e.to_string())))?;
            built.program.map(Shared::new).map_err(|f| {
                Stop::Failed(format!(
                    "{}: {UNIFORM_PRIOR_FILE} does not build ({}): {}",
                    dc.domain.name(),
                    f.outcome(),
                    f.diagnostics()
                ))
            })
        })
        .await
        .cloned()
    }

    /// The proposer of the experiment's own learning runs (a replay has none: it replays runs).
    fn learning_proposer(&self) -> Result<ProposerSpec, Stop> {
        match &self.spec.proposer {
            Some(ProposerChoice::Openai) => Ok(ProposerSpec::Openai),
            Some(ProposerChoice::Scripted(text)) => {
                Ok(ProposerSpec::Scripted(split_script(text).0))
            }
            _ => Err(Stop::Failed("learning needs a proposer".into())),
        }
    }

    /// The replayed experiment's run under the same role, for a replay.
    async fn original_run(
        &self,
        domain: &str,
        seed: usize,
        role: Role,
        after: i64,
    ) -> Result<Option<RunPlan>, Stop> {
        let Some(original) = &self.original else {
            return Ok(None);
        };
        let run_id = self
            .x
            .inner
            .store
            .experiment_run(&original.id, domain, seed as i64, role.name(), after)
            .await?
            .ok_or_else(|| {
                Stop::Failed(format!(
                    "the replayed experiment {} made no {} run for {domain} seed {seed} after episode {after}",
                    original.id,
                    role.name()
                ))
            })?;
        Ok(Some(RunPlan::Replay { run_id }))
    }

    pub(super) async fn offline(&self, domain: &str, seed: usize) -> Result<Arc<Learned>, Stop> {
        let plan = match self.original_run(domain, seed, Role::Offline, -1).await? {
            Some(plan) => plan,
            None => RunPlan::New {
                dataset_id: self.dataset(domain, seed, "demos").await?,
                proposer: self.learning_proposer()?,
                continue_from: None,
                fit: false,
            },
        };
        self.learned(domain, seed, Role::Offline, -1, plan).await
    }

    /// ours-fitted's first model set: learned from the demonstrations with every candidate
    /// fitted before it is scored.
    pub(super) async fn offline_fitted(
        &self,
        domain: &str,
        seed: usize,
    ) -> Result<Arc<Learned>, Stop> {
        let plan = match self
            .original_run(domain, seed, Role::OfflineFitted, -1)
            .await?
        {
            Some(plan) => plan,
            None => RunPlan::New {
                dataset_id: self.dataset(domain, seed, "demos").await?,
                proposer: self.learning_proposer()?,
                continue_from: None,
                fit: true,
            },
        };
        self.learned(domain, seed, Role::OfflineFitted, -1, plan)
            .await
    }

    /// ours-observations' model set: learned jointly from the demonstrations with their states
    /// removed (an observation-only dataset of the same episodes).
    pub(super) async fn observations(
        &self,
        domain: &str,
        seed: usize,
    ) -> Result<Arc<Learned>, Stop> {
        let plan = match self
            .original_run(domain, seed, Role::Observations, -1)
            .await?
        {
            Some(plan) => plan,
            None => RunPlan::New {
                dataset_id: self
                    .dataset(domain, seed, Role::Observations.name())
                    .await?,
                proposer: self.learning_proposer()?,
                continue_from: None,
                fit: false,
            },
        };
        self.learned(domain, seed, Role::Observations, -1, plan)
            .await
    }

    /// The tabular baseline's tables of the domain's demonstrations (the training half of each
    /// kind's samples, as the tabular proposer counts them), counted once per drive and recorded
    /// with their sizes and coverage.
    pub(super) async fn tables(&self, dc: &DomainCtx) -> Result<Arc<TableModels>, Stop> {
        let domain = dc.domain.name().to_string();
        let cell = once(&self.tables, &domain);
        cell.get_or_try_init(|| async {
            let start = Instant::now();
            let (oracle, demos) = (dc.oracle.clone(), dc.demos.clone());
            let pool = &self.x.inner.programs.pool;
            let counted = pool
                .run(None, move || count_tables(&oracle, &demos))
                .await
                .map_err(|e| Stop::Service(ExperimentError::Service(e.to_string())))?
                .map_err(|e| Stop::Failed(format!("{domain}: the demonstrations: {e}")))?;
            let (tables, coverage) = counted;
            let wall_ms = start.elapsed().as_millis() as i64;
            let rows: Vec<ExperimentTableRow> = tables
                .sizes()
                .into_iter()
                .zip(coverage)
                .map(|((kind, size), (train, test))| ExperimentTableRow {
                    experiment_id: self.id().to_string(),
                    domain: domain.clone(),
                    kind: kind.name().to_string(),
                    digest: tables.digest().to_string(),
                    conditions: size.conditions as i64,
                    entries: size.entries as i64,
                    samples: size.samples as i64,
                    bytes: size.bytes as i64,
                    train_coverage: train,
                    test_coverage: test,
                    wall_ms,
                })
                .collect();
            self.x.inner.store.record_experiment_tables(&rows).await?;
            Ok::<_, Stop>(Arc::new(tables))
        })
        .await
        .cloned()
    }

    /// The run made after episode `after` of an online cell: its dataset brought up to the
    /// cell's episodes so far, learning continued from the run before it.
    pub(super) async fn online(
        &self,
        cell: &Cell,
        dc: &DomainCtx,
        role: Role,
        after: usize,
    ) -> Result<Arc<Learned>, Stop> {
        let (domain, seed) = (cell.domain.as_str(), cell.seed);
        let after_key = after as i64;
        let existing = once(&self.learned, &(domain.to_string(), seed, role, after_key));
        if let Some(learned) = existing.get() {
            return Ok(learned.clone());
        }
        let plan = match self.original_run(domain, seed, role, after_key).await? {
            Some(plan) => plan,
            None => {
                let store = &self.x.inner.store;
                let previous = match (role, after) {
                    (Role::Ours, 0) => Some(self.offline(domain, seed).await?.run_id.clone()),
                    (Role::OursFitted, 0) => {
                        Some(self.offline_fitted(domain, seed).await?.run_id.clone())
                    }
                    (_, 0) => None,
                    _ => Some(
                        store
                            .experiment_run(self.id(), domain, seed as i64, role.name(), after_key - 1)
                            .await?
                            .ok_or_else(|| {
                                Stop::Service(ExperimentError::Store(StoreError::Corrupt(format!(
                                    "experiment {}: episode {after} of {cell} was played without the {} run it planned with",
                                    self.id(),
                                    role.name()
                                ))))
                            })?,
                    ),
                };
                let (dataset_role, base) = match role {
                    Role::Ours => ("ours", dc.demos.len()),
                    Role::OursFitted => ("ours-fitted", dc.demos.len()),
                    _ => ("ours-online", 0),
                };
                RunPlan::Again {
                    dataset_id: self.dataset(domain, seed, dataset_role).await?,
                    proposer: self.learning_proposer()?,
                    continue_from: previous,
                    base,
                    episodes: self.trajectories(cell, after).await?,
                }
            }
        };
        self.learned(domain, seed, role, after_key, plan).await
    }

    /// The trajectories of the cell's finished episodes 0..=`after` (those that left one).
    async fn trajectories(&self, cell: &Cell, after: usize) -> Result<Vec<Episode>, Stop> {
        let store = &self.x.inner.store;
        let mut episodes = Vec::new();
        for row in store
            .cell_episodes(
                self.id(),
                &cell.domain,
                cell.method.name(),
                cell.seed as i64,
            )
            .await?
        {
            if row.episode as usize > after {
                break;
            }
            if let Some(text) = &row.trajectory {
                let steps: Episode = serde_json::from_str(text).map_err(|e| {
                    StoreError::Corrupt(format!(
                        "trajectory of {cell} episode {}: {e}",
                        row.episode
                    ))
                })?;
                episodes.push(steps);
            }
        }
        Ok(episodes)
    }

    /// The dataset of (domain, seed, role): recorded, else found by its name, else made (the
    /// demonstrations, or nothing for `ours-online`) and recorded.
    async fn dataset(&self, domain: &str, seed: usize, role: &'static str) -> Result<String, Stop> {
        let cell = once(&self.datasets, &(domain.to_string(), seed, role));
        cell.get_or_try_init(|| async {
            let store = &self.x.inner.store;
            if let Some(id) = store
                .experiment_dataset(self.id(), domain, seed as i64, role)
                .await?
            {
                return Ok(id);
            }
            let name = format!("experiment {}: {domain}, seed {seed}, {role}", self.id());
            let found = store
                .datasets(self.user())
                .await?
                .into_iter()
                .find(|d| d.name == name && d.domain == domain);
            let id = match found {
                Some(d) => d.id,
                None if role == Role::Observations.name() => {
                    let seen = ObservedStep::episodes(&self.domains[domain].demos);
                    store
                        .create_observed_dataset(self.user(), domain, &name, &seen, "demos")
                        .await?
                        .id
                }
                None => {
                    let episodes: &[Episode] = match role {
                        "ours-online" => &[],
                        _ => &self.domains[domain].demos,
                    };
                    store
                        .create_dataset(self.user(), domain, &name, episodes, "demos")
                        .await?
                        .id
                }
            };
            store
                .record_experiment_dataset(self.id(), domain, seed as i64, role, &id)
                .await?;
            Ok::<_, Stop>(id)
        })
        .await
        .cloned()
    }

    /// The learning run of (domain, seed, role, after), learned to its end and built: recorded,
    /// else found again (made by a process that stopped before recording it), else made with
    /// `plan`; once per drive.
    async fn learned(
        &self,
        domain: &str,
        seed: usize,
        role: Role,
        after: i64,
        plan: RunPlan,
    ) -> Result<Arc<Learned>, Stop> {
        let cell = once(&self.learned, &(domain.to_string(), seed, role, after));
        // Off the cell's CPU turn, both while learning (which waits on the LLM; its compiles take
        // compile slots of their own) and while waiting for another cell learning the same run:
        // a cell holding its turn while it waits for one that needs a turn back to finish would
        // never be answered.
        let learned = cell.get_or_try_init(|| async {
            let start = Instant::now();
            let store = &self.x.inner.store;
            let run_id = match store
                .experiment_run(self.id(), domain, seed as i64, role.name(), after)
                .await?
            {
                Some(id) => id,
                None => {
                    let id = match self.unrecorded_run(&plan).await? {
                        Some(id) => id,
                        None => self.create_run(seed, &plan).await?,
                    };
                    store
                        .record_experiment_run(&ExperimentRunRow {
                            experiment_id: self.id().to_string(),
                            domain: domain.to_string(),
                            seed: seed as i64,
                            role: role.name().to_string(),
                            after,
                            run_id: id.clone(),
                            wall_ms: 0,
                        })
                        .await?;
                    id
                }
            };
            let summary = self.learn_to_end(&run_id).await?;
            self.x.emit(ExperimentEvent::Learning {
                experiment_id: self.id().to_string(),
                domain: domain.to_string(),
                seed,
                role: role.name().to_string(),
                after,
                run_id: run_id.clone(),
                state: summary.state,
            });
            if summary.state == RunState::BudgetExhausted {
                return Err(Stop::Budget(format!(
                    "learning run {run_id} ({} of {domain} seed {seed}) stopped at the token budget; resume with a larger `max_tokens` to go on",
                    role.name()
                )));
            }
            if summary.state != RunState::Succeeded {
                return Err(Stop::Failed(format!(
                    "learning run {run_id} ({} of {domain} seed {seed}) {}: {}",
                    role.name(),
                    summary.state.as_str(),
                    summary.error.clone().unwrap_or_default()
                )));
            }
            let built = self.build(domain, &summary).await.map(Arc::new);
            store
                .add_experiment_run_wall(
                    self.id(),
                    domain,
                    seed as i64,
                    role.name(),
                    after,
                    start.elapsed().as_millis() as i64,
                )
                .await?;
            built
        });
        super::turns::off_cpu(learned).await.cloned()
    }

    /// A run this experiment made for `plan` but did not record (its process stopped between
    /// the two): the same dataset, proposer and continued run, made since the experiment began,
    /// recorded by no experiment.
    async fn unrecorded_run(&self, plan: &RunPlan) -> Result<Option<String>, Stop> {
        let store = &self.x.inner.store;
        for run in store.runs(self.user()).await? {
            if run.created_at < self.row.created_at {
                continue;
            }
            let settings = &run.settings;
            let matches = match plan {
                RunPlan::New {
                    dataset_id,
                    proposer,
                    continue_from,
                    fit,
                } => {
                    &run.dataset_id == dataset_id
                        && &settings.proposer == proposer
                        && &settings.continue_from == continue_from
                        && settings.fit == *fit
                }
                RunPlan::Again {
                    dataset_id,
                    proposer,
                    continue_from,
                    ..
                } => {
                    &run.dataset_id == dataset_id
                        && &settings.proposer == proposer
                        && &settings.continue_from == continue_from
                }
                RunPlan::Replay { run_id } => {
                    settings.proposer == ProposerSpec::Replay(run_id.clone())
                }
            };
            if matches && !store.run_recorded(&run.id).await? {
                return Ok(Some(run.id));
            }
        }
        Ok(None)
    }

    async fn create_run(&self, seed: usize, plan: &RunPlan) -> Result<String, Stop> {
        let request = match plan {
            RunPlan::New {
                dataset_id,
                proposer,
                continue_from,
                fit,
            } => RunRequest {
                dataset_id: Some(dataset_id.clone()),
                kinds: None,
                proposer: proposer.clone(),
                budget: self.spec.budget,
                smoothing: self.spec.smoothing,
                seed: Some(seed as u64),
                continue_from: continue_from.clone(),
                record: None,
                floor: None,
                given: None,
                parallel: self.spec.parallel,
                max_tokens: None,
                fit: fit.then_some(true),
            },
            RunPlan::Replay { run_id } => RunRequest {
                dataset_id: None,
                kinds: None,
                proposer: ProposerSpec::Replay(run_id.clone()),
                budget: None,
                smoothing: None,
                seed: None,
                continue_from: None,
                record: None,
                floor: None,
                given: None,
                parallel: self.spec.parallel,
                max_tokens: None,
                fit: None,
            },
            RunPlan::Again {
                dataset_id,
                proposer,
                continue_from,
                base,
                episodes,
            } => {
                let turn = KeepLearning {
                    from: continue_from.clone(),
                    dataset_id: Some(dataset_id.clone()),
                    episodes: NewEpisodes::Sync {
                        base: *base,
                        episodes,
                    },
                    source: "online",
                    proposer: Some(proposer.clone()),
                    kinds: None,
                    budget: self.spec.budget,
                    smoothing: self.spec.smoothing,
                    seed: Some(seed as u64),
                    parallel: self.spec.parallel,
                };
                return match self.x.inner.learner.keep_learning(self.user(), turn).await {
                    Ok(run) => Ok(run.id),
                    Err(LearnError::Store(e)) => Err(e.into()),
                    Err(e) => Err(Stop::Failed(format!("a learning run could not start: {e}"))),
                };
            }
        };
        match self.x.inner.learner.create_run(self.user(), request).await {
            Ok(run) => Ok(run.id),
            Err(LearnError::Store(e)) => Err(e.into()),
            Err(e) => Err(Stop::Failed(format!("a learning run could not start: {e}"))),
        }
    }

    /// Drives run `run_id` to its end (waiting, if another task of this process drives it).
    async fn learn_to_end(&self, run_id: &str) -> Result<RunSummary, Stop> {
        let learner = &self.x.inner.learner;
        loop {
            if self.token.is_cancelled() {
                return Err(Stop::Cancelled);
            }
            let budgets: Vec<_> = self.budget.iter().cloned().collect();
            match learner.drive_within(run_id, &budgets).await {
                Ok(summary) => return Ok(summary),
                Err(LearnError::Busy(_)) => {
                    tokio::select! {
                        _ = tokio::time::sleep(Duration::from_millis(250)) => {}
                        _ = self.token.cancelled() => return Err(Stop::Cancelled),
                    }
                    if let Some(run) = self.x.inner.store.run_any(run_id).await? {
                        if run.state.is_settled() {
                            return learner
                                .summary(&run)
                                .await
                                .map_err(|e| Stop::Service(e.into()));
                        }
                    }
                }
                Err(LearnError::Store(e)) => return Err(e.into()),
                Err(e) => return Err(Stop::Failed(format!("learning run {run_id}: {e}"))),
            }
        }
    }

    /// A finished run's model set, built, with its digest and its LLM accounting.
    async fn build(&self, domain: &str, summary: &RunSummary) -> Result<Learned, Stop> {
        let store = &self.x.inner.store;
        let set_id = summary.model_set_id.clone().ok_or_else(|| {
            StoreError::Corrupt(format!("run {} succeeded without a model set", summary.id))
        })?;
        let set = store
            .model_set(self.user(), &set_id)
            .await?
            .ok_or_else(|| StoreError::Corrupt(format!("model set {set_id} is gone")))?;
        let dc = &self.domains[domain];
        // A learned kind without a program would be filled in from the oracle: not this method.
        let missing: Vec<&str> = summary
            .kinds
            .keys()
            .filter(|k| {
                k.kinds()
                    .iter()
                    .any(|&kind| set.programs.source(kind).is_none())
            })
            .map(|k| k.name())
            .collect();
        let program = if !missing.is_empty() {
            Err(format!(
                "model set {set_id} has no learned program for {}",
                missing.join(", ")
            ))
        } else {
            match crate::app::modelsets::program(&self.x.inner.programs, &dc.domain, &set).await {
                Ok(program) => Ok(Shared::new(program)),
                Err(ModelSetError::Build(e)) => Err(format!("model set {set_id}: {e}")),
                Err(e) => return Err(Stop::Failed(format!("model set {set_id}: {e}"))),
            }
        };
        Ok(Learned {
            run_id: summary.id.clone(),
            model_set_id: set_id,
            program,
            digest: digest(&set.programs),
            llm_calls: summary.kinds.values().map(|k| k.llm_calls as i64).sum(),
            tokens: summary.kinds.values().map(|k| k.tokens).sum(),
        })
    }
}

/// `sha256:` and the first 16 hex digits of the hash of a model set's sources, kind by kind: the
/// same programs give the same name in any experiment.
fn digest(programs: &ModelSetPrograms) -> String {
    let mut hasher = Sha256::new();
    for kind in ModelKind::ALL {
        hasher.update(kind.name().as_bytes());
        hasher.update([0]);
        if let Some(source) = programs.source(kind) {
            hasher.update(source.as_bytes());
        }
        hasher.update([0]);
    }
    format!("sha256:{}", &hex::encode(hasher.finalize())[..16])
}

/// The tables of `demos` (encoded with the domain's codec, `oracle`), and each kind's coverage of
/// the training and test halves, in `ModelKind::ALL` order.
#[allow(clippy::type_complexity)]
fn count_tables(
    oracle: &Program,
    demos: &[Episode],
) -> Result<(TableModels, Vec<(Option<f64>, Option<f64>)>), String> {
    let mut codec = oracle.instantiate(0).map_err(|e| e.to_string())?;
    let wire = dataset::encode(&mut codec, demos, &[]).map_err(|e| e.to_string())?;
    let samples = ModelKind::ALL.map(|kind| dataset::samples(kind, &wire));
    let tables = TableModels::count(|kind| {
        samples[kind.index()]
            .iter()
            .filter(|s| s.split == Split::Train)
            .cloned()
            .collect()
    });
    let coverage = ModelKind::ALL
        .iter()
        .zip(&samples)
        .map(|(&kind, samples)| {
            let table = tables.table(kind);
            let report = coverage::score(
                samples,
                |condition| {
                    Ok::<_, ()>(match table.distribution(condition) {
                        Some(outcomes) => Distribution::Exact {
                            paths: outcomes.len(),
                            probabilities: outcomes.into_iter().collect(),
                        },
                        None => Distribution::Exact {
                            paths: 0,
                            probabilities: Default::default(),
                        },
                    })
                },
                0,
            )
            .expect("a table always answers");
            (report.train_coverage, report.test_coverage)
        })
        .collect();
    Ok((tables, coverage))
}
