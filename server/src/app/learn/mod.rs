//! Learning runs: the paper's LearnModel per model kind, stored and resumable. On a dataset of
//! what the agent saw (no states), the four kinds are learned jointly in one tree (`all`), or
//! the kinds named each in its own tree with the others given, candidates scored by evidence.
//!
//! - `tree/`: the pure candidate tree and Thompson sampling (no IO, no async);
//! - `create.rs`: a run request checked and stored (a joint run on an observation-only
//!   dataset);
//! - `prompts.rs`: the templates of `prompts/` rendered for a domain and kind;
//! - `score.rs`: coverage, held-out log-likelihood and counterexamples of a candidate (its
//!   evidence, and the steps it explains worst, on episodes without states);
//! - `run.rs`: the async loop of one kind (ask, build, fix, score, insert), every exchange
//!   stored before it is used and every node stored with its parent's Beta update;
//! - `views.rs`: runs, nodes, exchanges and model sets as the API and the command line show
//!   them, each stored JSON column read back into its type;
//! - this file: [`Learner`], the use case the command line and the HTTP layer call.
//!
//! Depends on `store`, `programs`, `llm`, `dataset`, `domain`; nothing here writes SQL.

pub mod budget;
pub mod continuation;
mod create;
pub mod prompts;
pub mod record;
mod run;
pub use run::{MAX_FIXES, MAX_REASKS};
pub mod score;
pub mod views;

use std::collections::BTreeMap;
use std::sync::Arc;

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};
use tokio::sync::broadcast;
use utoipa::ToSchema;

use crate::app::jobs::Running;
use crate::app::relay::Relay;
use crate::domain::registry::Registry;
use crate::domain::{Domain, DomainError};
use crate::guest::builder::Outcome;
use crate::guest::builder::ProgramBuilder;
use crate::guest::modelset::Models;
use crate::llm::ChatClient;
use crate::logic::schema::ModelKindSchema;
use crate::logic::tree::Purpose;
use crate::logic::tree::Target;
use crate::store::jobs::Jobs;
use crate::store::learning::{NodeRow, RunRow};
pub use crate::store::run_settings::{ProposerSpec, RunSettings};
use crate::store::{Store, StoreError};
pub use views::RunState;

/// What starts a run. JSON:
/// `{"dataset_id": "…", "kinds": ["observation"], "proposer": "openai", "budget": 25,
///   "smoothing": 25.0, "seed": 0, "continue_from": null}`; everything but `dataset_id` is
/// optional (a replay needs no dataset: it takes the replayed run's data, kinds, budget,
/// smoothing and seed; a continuation defaults to the continued run's dataset and kinds).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RunRequest {
    #[serde(default)]
    pub dataset_id: Option<String>,
    /// The kinds to learn; the domain's own list when absent.
    #[serde(default)]
    #[schema(value_type = Option<Vec<ModelKindSchema>>)]
    pub kinds: Option<Vec<ModelKind>>,
    #[serde(default = "default_proposer")]
    pub proposer: ProposerSpec,
    /// M, the most refinements per kind (default 25).
    #[serde(default)]
    pub budget: Option<usize>,
    /// C, the Thompson smoothing constant (default 25).
    #[serde(default)]
    pub smoothing: Option<f64>,
    #[serde(default)]
    pub seed: Option<u64>,
    /// Online learning: an earlier run of the same user and domain whose trees this run starts
    /// from, every node re-scored on this run's data (typically the same dataset with more
    /// episodes). A kind whose best carried node still covers everything is not refined.
    #[serde(default)]
    pub continue_from: Option<String>,
    /// Instead of `dataset_id`: demonstrations recorded for this run in a domain's world,
    /// stored as a new dataset of the caller's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub record: Option<record::RunRecording>,
    /// On an observation-only dataset: the probability a step the candidate cannot explain
    /// counts, in (0, 1) (default: none, so such a step makes the candidate's reward 0). A
    /// floor gives a candidate that is deterministic and wrong at one step partial credit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor: Option<f64>,
    /// On an observation-only dataset: where the kinds the run does not learn come from, a
    /// model set of yours (its id) or `oracle` (the domain's). Each kind named in `kinds` (the
    /// domain's by default) then has its own tree, a candidate scored by the evidence of the
    /// model set it makes with the given kinds. Without it such a dataset's four kinds are
    /// learned jointly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<String>)]
    pub given: Option<Models>,
    /// Candidates of a kind in flight at once (default 1, the paper's sequential loop; at most
    /// 64): each chosen by Thompson sampling with the ones in flight accounted for, parents
    /// drawn without replacement within a batch. On a replay it is the replayed run's unless
    /// given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parallel: Option<usize>,
    /// The most tokens (prompt and completion, every kind together) the run may spend. When the
    /// next request's estimate would pass it, the run stops in state `budget_exhausted`, with
    /// everything done kept; `POST /v1/learning-runs/{id}/resume` with a larger budget goes on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_tokens: Option<i64>,
    /// Fit every candidate that compiles before it is scored: its probabilities set to the
    /// training data's maximum-likelihood values by EM over its enumerated choice paths (the
    /// node keeps the fitted source and the fit's record; the refinement prompt shows the fitted
    /// values beside the LLM's). Off by default, so the paper's method stays the paper's. On an
    /// observation-only dataset a candidate is fitted to the episodes' evidence (Baum–Welch over
    /// their exact beliefs). A continuation keeps the continued run's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<bool>,
}

fn default_proposer() -> ProposerSpec {
    ProposerSpec::Openai
}

/// Something that happened in a run, for progress lines and server-sent events.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum LearnEvent {
    /// The run's state changed (`running`, `succeeded`, `failed`, `cancelled`).
    Run {
        run_id: String,
        state: RunState,
        error: Option<String>,
    },
    /// A proposer answered (or failed); `reused` when the answer came from the store.
    Exchange {
        run_id: String,
        /// A kind, or `all` for a joint tree.
        kind: Target,
        sequence: usize,
        attempt: usize,
        purpose: Purpose,
        tokens: Option<i64>,
        latency_ms: i64,
        reused: bool,
        error: Option<String>,
    },
    /// A node was inserted into a kind's tree.
    Node {
        run_id: String,
        /// A kind, or `all` for a joint tree.
        kind: Target,
        sequence: usize,
        parent: Option<usize>,
        outcome: Outcome,
        coverage: Option<f64>,
        train_coverage: Option<f64>,
        test_coverage: Option<f64>,
        /// The best node's so far.
        best_train_coverage: Option<f64>,
        best_test_coverage: Option<f64>,
        iteration: usize,
        budget: usize,
        /// Tokens spent by this kind so far.
        tokens: i64,
    },
    /// A kind's loop ended.
    Kind {
        run_id: String,
        /// A kind, or `all` for a joint tree.
        kind: Target,
        state: RunState,
        best_node: Option<usize>,
        error: Option<String>,
    },
}

/// One kind of a run, summarized.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct KindSummary {
    pub state: RunState,
    pub best_node: Option<usize>,
    pub coverage: Option<f64>,
    pub train_coverage: Option<f64>,
    pub test_coverage: Option<f64>,
    pub nodes: usize,
    pub llm_calls: usize,
    pub tokens: i64,
    pub error: Option<String>,
}

/// A learning run as the API and the command line show it (the list and the show alike): what
/// `drive` returns and `status` answers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct RunSummary {
    pub id: String,
    pub domain: String,
    pub dataset_id: String,
    /// The dataset's first `episodes` episodes, fixed when the run was created.
    pub episodes: i64,
    /// `openai`, `tabular`, `scripted` or `replay`.
    pub proposer: String,
    /// Who proposed, in words (a scripted proposer says "hand-written (scripted)").
    pub proposer_label: String,
    pub state: RunState,
    pub error: Option<String>,
    /// Each kind's best program, once the run succeeded.
    pub model_set_id: Option<String>,
    pub settings: RunSettings,
    /// Kind (or `all`, a joint run's one tree) → its loop's progress.
    #[schema(value_type = BTreeMap<String, KindSummary>)]
    pub kinds: BTreeMap<Target, KindSummary>,
    /// The tokens every exchange of the run spent, as the endpoint reported them.
    pub usage: TokenUsage,
    pub created_at: String,
    pub updated_at: String,
}

/// Tokens spent, and what they cost.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct TokenUsage {
    pub prompt_tokens: i64,
    pub completion_tokens: i64,
    pub tokens: i64,
    /// At `LLM_PRICE_PROMPT` and `LLM_PRICE_COMPLETION` (per million tokens); absent when
    /// neither is set.
    pub cost: Option<f64>,
}

/// Why a learning request failed (candidates failing is data, never this).
#[derive(Debug, thiserror::Error)]
pub enum LearnError {
    #[error("{0}")]
    NotFound(String),
    #[error("{0}")]
    BadRequest(String),
    /// A setting out of its bounds (the field, then the message).
    #[error("{1}")]
    Invalid(&'static str, String),
    /// The run's domain is not one the user can reach (404 `unknown_domain` over HTTP).
    #[error(transparent)]
    Domain(#[from] DomainError),
    #[error("run {0} is already being driven by this process")]
    Busy(String),
    /// The demonstrations a request's `record` asks for cannot be recorded.
    #[error(transparent)]
    Demo(#[from] crate::domain::demos::DemoError),
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("{0}")]
    Service(String),
}

impl From<crate::app::jobs::Refused> for LearnError {
    fn from(e: crate::app::jobs::Refused) -> LearnError {
        use crate::app::jobs::Refused;
        match e {
            Refused::Store(s) => LearnError::Store(s),
            Refused::Invalid(field, message) => LearnError::Invalid(field, message),
            e @ Refused::Spent { .. } => LearnError::Invalid("max_tokens", e.to_string()),
            e => LearnError::Busy(e.to_string()),
        }
    }
}

/// The learning use case: create, drive, inspect and cancel runs.
#[derive(Clone)]
pub struct Learner {
    pub(crate) inner: Arc<Inner>,
}

pub(crate) struct Inner {
    pub store: Store,
    pub programs: Arc<ProgramBuilder>,
    pub registry: Arc<Registry>,
    pub llm: Option<Arc<ChatClient>>,
    pub events: broadcast::Sender<LearnEvent>,
    /// The events published for other processes, and theirs received (a shared database).
    pub relay: Relay,
    /// Runs being driven in this process.
    pub running: Arc<Running>,
}

impl std::fmt::Debug for Learner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Learner")
            .field(
                "llm",
                &self.inner.llm.as_ref().map(|c| c.model().to_string()),
            )
            .finish_non_exhaustive()
    }
}

impl Learner {
    /// A learner over the store and programs, finding domains in `registry`; `llm` is the chat
    /// client for `openai` runs (`None`: such runs are refused).
    pub fn new(
        store: Store,
        programs: Arc<ProgramBuilder>,
        registry: Arc<Registry>,
        llm: Option<Arc<ChatClient>>,
    ) -> Learner {
        let (events, _) = broadcast::channel(1024);
        Learner {
            inner: Arc::new(Inner {
                relay: Relay::new(store.clone(), "pomdp_coder_learning"),
                store,
                programs,
                registry,
                llm,
                events,
                running: Arc::default(),
            }),
        }
    }

    pub fn store(&self) -> &Store {
        &self.inner.store
    }

    /// Sends `event` to this process's subscribers and, on a shared database, to the other
    /// processes'.
    pub(crate) fn emit(&self, event: LearnEvent) {
        self.inner.relay.publish(&event);
        let _ = self.inner.events.send(event);
    }

    /// Passes the events of runs driven by other processes to this one's subscribers (on a
    /// shared database; a server calls it once).
    pub fn relay_events(&self) {
        self.inner.relay.listen(self.inner.events.clone());
    }

    /// Progress events of every run driven by this process (filter by `run_id`), and on a
    /// shared database of those driven elsewhere once [`Learner::relay_events`] is called.
    pub fn subscribe(&self) -> broadcast::Receiver<LearnEvent> {
        self.inner.events.subscribe()
    }

    /// Checks and stores a new run of `user_id`, state `queued`; nothing is asked yet.
    pub async fn create_run(
        &self,
        user_id: &str,
        request: RunRequest,
    ) -> Result<RunRow, LearnError> {
        self.create_run_within(user_id, request, None).await
    }

    /// [`Learner::create_run`], refused with [`StoreError::LimitReached`] when `user_id` already
    /// has `max_active` runs queued or running (counted in the insert's own transaction, so
    /// concurrent requests cannot pass the limit together).
    pub async fn create_run_within(
        &self,
        user_id: &str,
        request: RunRequest,
        max_active: Option<usize>,
    ) -> Result<RunRow, LearnError> {
        self.create_run_on_recording(user_id, request, max_active)
            .await
    }

    /// The domain `name` as `user_id` sees it (built in, attached, or the user's own).
    pub(crate) fn domain(&self, user_id: &str, name: &str) -> Result<Arc<Domain>, LearnError> {
        Ok(self.inner.registry.find(user_id, name)?)
    }

    /// Runs (or resumes) run `run_id` to its end: every kind's loop, then the model set.
    /// Idempotent: driving a finished run returns its summary; a failed one is retried from
    /// where it stopped. Returns when the run ends, is cancelled, or fails.
    pub async fn drive(&self, run_id: &str) -> Result<RunSummary, LearnError> {
        self.drive_within(run_id, &[]).await
    }

    /// [`Learner::drive`] with every request also reserved against `budgets` (an
    /// experiment's, shared by its runs and cells), besides the run's own `max_tokens`.
    pub async fn drive_within(
        &self,
        run_id: &str,
        budgets: &[Arc<budget::TokenBudget>],
    ) -> Result<RunSummary, LearnError> {
        let _running = crate::app::metrics::metrics().running_learning_run();
        self.failing_on_panic(run_id, run::drive(self, run_id, budgets))
            .await
    }

    /// Awaits `drive` (of run `run_id`); a panic inside it marks the run `failed` with the
    /// panic's message, where it would otherwise stay `running` until a restart resumed it.
    async fn failing_on_panic(
        &self,
        run_id: &str,
        drive: impl std::future::Future<Output = Result<RunSummary, LearnError>>,
    ) -> Result<RunSummary, LearnError> {
        use futures_util::FutureExt;
        let panic = match std::panic::AssertUnwindSafe(drive).catch_unwind().await {
            Ok(result) => return result,
            Err(panic) => panic,
        };
        let message = panic
            .downcast_ref::<&str>()
            .map(|m| m.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".into());
        let error = format!("the learning task panicked: {message}");
        tracing::error!(run_id, %error, "learning run failed");
        let failed = Err(crate::app::jobs::Stop::<LearnError>::Failed(error.clone()));
        let store = &self.inner.store;
        if let Some(end) =
            crate::app::jobs::settle(store, Jobs::LearningRuns, run_id, failed).await?
        {
            self.emit(LearnEvent::Run {
                run_id: run_id.to_string(),
                state: end.state,
                error: end.error,
            });
        }
        Err(LearnError::Service(error))
    }

    /// The summary of run `run_id` of `user_id`.
    pub async fn status(
        &self,
        user_id: &str,
        run_id: &str,
    ) -> Result<Option<RunSummary>, LearnError> {
        match self.inner.store.run(user_id, run_id).await? {
            Some(run) => Ok(Some(self.summary(&run).await?)),
            None => Ok(None),
        }
    }

    /// The runs of `user_id`, newest first.
    pub async fn runs(&self, user_id: &str) -> Result<Vec<RunSummary>, LearnError> {
        let mut summaries = Vec::new();
        for run in self.inner.store.runs(user_id).await? {
            summaries.push(self.summary(&run).await?);
        }
        Ok(summaries)
    }

    /// The model set `id` of `user_id`: `programs` is a JSON object, kind ->
    /// `{sequence, source, outcome, coverage, train_coverage, test_coverage}`.
    pub async fn model_set(
        &self,
        user_id: &str,
        id: &str,
    ) -> Result<Option<crate::store::learning::ModelSetRow>, LearnError> {
        Ok(self.inner.store.model_set(user_id, id).await?)
    }

    /// The nodes of run `run_id` of `user_id`, by kind and sequence.
    pub async fn nodes(
        &self,
        user_id: &str,
        run_id: &str,
    ) -> Result<Option<Vec<views::NodeView>>, LearnError> {
        if self.inner.store.run(user_id, run_id).await?.is_none() {
            return Ok(None);
        }
        let rows = self.inner.store.nodes(run_id, None).await?;
        Ok(Some(
            rows.iter()
                .map(views::NodeView::of)
                .collect::<Result<_, _>>()?,
        ))
    }

    /// The exchanges of run `run_id` of `user_id`, by kind, node and attempt.
    pub async fn exchanges(
        &self,
        user_id: &str,
        run_id: &str,
    ) -> Result<Option<Vec<views::ExchangeView>>, LearnError> {
        if self.inner.store.run(user_id, run_id).await?.is_none() {
            return Ok(None);
        }
        let rows = self.inner.store.exchanges(run_id, None).await?;
        Ok(Some(
            rows.iter()
                .map(views::ExchangeView::of)
                .collect::<Result<_, _>>()?,
        ))
    }

    /// Cancels run `run_id` of `user_id`: marks it cancelled and stops its loops here (a
    /// process driving it elsewhere stops at its next node). `None`: no such run; `Some(false)`:
    /// it had already finished.
    pub async fn cancel(&self, user_id: &str, run_id: &str) -> Result<Option<bool>, LearnError> {
        if self.inner.store.run(user_id, run_id).await?.is_none() {
            return Ok(None);
        }
        let cancelled = self
            .inner
            .store
            .cancel_job(Jobs::LearningRuns, user_id, run_id)
            .await?;
        self.inner.running.cancel(run_id);
        if cancelled {
            // The store holds the run's end; a driver stopped by the token stores nothing.
            self.emit(LearnEvent::Run {
                run_id: run_id.to_string(),
                state: RunState::Cancelled,
                error: Some("cancelled by its owner".into()),
            });
        }
        Ok(Some(cancelled))
    }

    /// Stops run `run_id`'s loops in this process, at their next node, leaving its state as it
    /// is (its lease was lost: another process drives it now).
    pub fn stop_here(&self, run_id: &str) {
        self.inner.running.cancel(run_id);
    }

    /// Runs left queued or running by a process that stopped: drive each after a restart.
    pub async fn resumable_runs(&self) -> Result<Vec<String>, LearnError> {
        Ok(self
            .inner
            .store
            .unfinished_jobs(Jobs::LearningRuns)
            .await?
            .into_iter()
            .filter(|id| !self.inner.running.contains(id))
            .collect())
    }

    pub(crate) async fn summary(&self, run: &RunRow) -> Result<RunSummary, LearnError> {
        let store = &self.inner.store;
        let settings = run.settings.clone();
        let nodes = store.nodes(&run.id, None).await?;
        let exchanges = store.exchanges(&run.id, None).await?;
        let mut kinds = BTreeMap::new();
        let mut usage = TokenUsage::default();
        for k in store.run_kinds(&run.id).await? {
            let kind = Target::parse(&k.kind)
                .ok_or_else(|| StoreError::Corrupt(format!("kind `{}`", k.kind)))?;
            let kind_nodes: Vec<&NodeRow> = nodes.iter().filter(|n| n.kind == k.kind).collect();
            let best = match k.best_sequence {
                Some(s) => kind_nodes.iter().find(|n| n.sequence == s).copied(),
                None => run::best_row(&kind_nodes),
            };
            let kind_exchanges = exchanges.iter().filter(|e| e.kind == k.kind);
            let (mut calls, mut tokens) = (0, 0);
            for e in kind_exchanges {
                calls += 1;
                tokens += e.prompt_tokens.unwrap_or(0) + e.completion_tokens.unwrap_or(0);
                usage.prompt_tokens += e.prompt_tokens.unwrap_or(0);
                usage.completion_tokens += e.completion_tokens.unwrap_or(0);
            }
            kinds.insert(
                kind,
                KindSummary {
                    state: k.state,
                    best_node: best.map(|n| n.sequence as usize),
                    coverage: best.and_then(|n| n.coverage),
                    train_coverage: best.and_then(|n| n.train_coverage),
                    test_coverage: best.and_then(|n| n.test_coverage),
                    nodes: kind_nodes.len(),
                    llm_calls: calls,
                    tokens,
                    error: k.error,
                },
            );
        }
        usage.tokens = usage.prompt_tokens + usage.completion_tokens;
        usage.cost =
            crate::llm::Prices::from_env().cost(usage.prompt_tokens, usage.completion_tokens);
        Ok(RunSummary {
            usage,
            id: run.id.clone(),
            domain: run.domain.clone(),
            dataset_id: run.dataset_id.clone(),
            episodes: run.episodes,
            proposer: run.proposer.clone(),
            proposer_label: run.proposer_label.clone(),
            state: run.state,
            error: run.error.clone(),
            model_set_id: run.model_set_id.clone(),
            settings,
            kinds,
            created_at: run.created_at.clone(),
            updated_at: run.updated_at.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::learning::NewRun;

    #[test]
    fn run_requests_read_from_json() {
        let r: RunRequest = serde_json::from_str(
            r#"{"dataset_id": "d1", "kinds": ["observation", "reward"], "proposer": {"scripted": "=== reward\nx"}, "budget": 3, "seed": 7}"#,
        )
        .unwrap();
        assert_eq!(
            r.kinds,
            Some(vec![ModelKind::Observation, ModelKind::Reward])
        );
        assert_eq!(r.proposer, ProposerSpec::Scripted("=== reward\nx".into()));
        assert_eq!((r.budget, r.seed, r.smoothing), (Some(3), Some(7), None));
        let r: RunRequest = serde_json::from_str(r#"{"dataset_id": "d1"}"#).unwrap();
        assert_eq!(r.proposer, ProposerSpec::Openai);
        let r: RunRequest = serde_json::from_str(r#"{"proposer": {"replay": "r1"}}"#).unwrap();
        assert_eq!(r.proposer, ProposerSpec::Replay("r1".into()));
        let r: RunRequest =
            serde_json::from_str(r#"{"dataset_id": "d", "proposer": "tabular"}"#).unwrap();
        assert_eq!(r.proposer, ProposerSpec::Tabular);
        assert!(serde_json::from_str::<RunRequest>(r#"{"dataset": "d"}"#).is_err());
        let event = LearnEvent::Run {
            run_id: "r".into(),
            state: RunState::Running,
            error: None,
        };
        assert_eq!(
            serde_json::to_value(&event).unwrap(),
            serde_json::json!({"event": "run", "run_id": "r", "state": "running", "error": null})
        );
    }

    #[tokio::test]
    async fn a_panic_while_driving_marks_the_run_failed_with_its_message() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path()).await.unwrap();
        let programs = Arc::new(
            ProgramBuilder::new(&crate::guest::setup::GuestSetup::for_tests(dir.path())).unwrap(),
        );
        let registry = Arc::new(Registry::of_checkout());
        let learner = Learner::new(store.clone(), programs, registry, None);
        let (user, _) = store.create_user("pat", false).await.unwrap();
        let dataset = store
            .create_dataset(&user.id, "tiger", "d", &[], "test")
            .await
            .unwrap();
        let run = store
            .create_run(NewRun {
                user_id: &user.id,
                dataset_id: &dataset.id,
                episodes: 0,
                domain: "tiger",
                kinds: &[Target::Kind(ModelKind::Observation)],
                proposer: "tabular",
                proposer_label: "tabular",
                settings: &serde_json::from_value(serde_json::json!({
                    "budget": 1, "smoothing": 1.0, "seed": 0, "proposer": "tabular"
                }))
                .unwrap(),
                max_active: None,
            })
            .await
            .unwrap();
        store
            .set_job_state(Jobs::LearningRuns, &run.id, RunState::Running, None)
            .await
            .unwrap();
        async fn a_drive_that_panics() -> Result<RunSummary, LearnError> {
            panic!("the tree lost node {}", 7)
        }
        let mut events = learner.subscribe();
        let result = learner
            .failing_on_panic(&run.id, a_drive_that_panics())
            .await;
        let error = result.expect_err("a panic is an error").to_string();
        assert!(error.contains("the tree lost node 7"), "{error}");
        let stored = store.run_any(&run.id).await.unwrap().unwrap();
        assert_eq!(stored.state, RunState::Failed);
        assert_eq!(
            stored.error.as_deref(),
            Some("the learning task panicked: the tree lost node 7")
        );
        match events.try_recv().unwrap() {
            LearnEvent::Run { state, error, .. } => {
                assert_eq!((state, error.is_some()), (RunState::Failed, true))
            }
            other => panic!("{other:?}"),
        }
    }
}
