//! Driving a run: the data, the proposer, one task per kind, the model set at the end. A run
//! on an observation-only dataset has one task, the joint tree (`all`), scored by evidence; its
//! best candidate is every kind of the model set.
//!
//! A kind's loop rebuilds its tree from the stored nodes and goes on from the next sequence.
//! Building a node is a conversation of exchanges keyed (sequence, attempt): each answer is
//! stored before it is read, and an answer already stored under its key is reused instead of
//! asked again, so a process killed at any point resumes without losing or repeating work.
//! Everything random is seeded from (run seed, kind, sequence), so a resumed or replayed run
//! makes the same choices.

use std::collections::HashMap;
use std::sync::Arc;

use guest_sdk::ModelKind;
use rand_chacha::ChaCha8Rng;
use tokio_util::sync::CancellationToken;
use tracing::Instrument;

use super::budget::{self, TokenBudget};
use super::prompts::{Counterexample, Prompts};
use super::score::{self, KindData, SeenData};
use super::ProposerSpec;
use super::{LearnError, LearnEvent, Learner, RunSettings, RunSummary};
use crate::app::jobs;
use crate::domain::dataset;
use crate::domain::observed;
use crate::domain::Domain;
use crate::guest::modelset::Models;
use crate::guest::outcomes::Effort;
use crate::guest::sandbox::{GuestInstance, Program};
use crate::guest::source::reply;
use crate::llm::{self, Ask, Message, Proposer, Purpose, Recorded, Script};
use crate::logic::evidence::EvidenceSettings;
use crate::logic::seeds::{self, Draw};
use crate::logic::tree::{Next, Node, Score, Target, Tree};
use crate::store::jobs::{Jobs, RunState};
use crate::store::learning::{
    ExchangeRow, ModelSetProgram, ModelSetPrograms, NodeRow, ReadingChanges, RunRow,
};
use crate::store::{json_column, StoreError};

mod fitting;
mod kind;
use kind::learn_kind;

/// Re-asks allowed per node after replies with no usable code (the released code's 5).
pub const MAX_REASKS: usize = 5;
/// Bug-fix prompts allowed per node after a compile error or a failure while running.
pub const MAX_FIXES: usize = 5;
/// Training samples shown by the initial prompt (the paper's ND).
pub const SHOWN_INITIAL: usize = 5;

/// Why building a node, a kind's loop or the run stopped early (the one job lifecycle's).
type Stop = jobs::Stop<LearnError>;

/// Why a run or a kind stopped at its token budget.
const BUDGET: &str = "the token budget cannot hold the next request; resume with a larger \
                      `max_tokens` to go on";

/// What a tree learns from: a kind's samples, or episodes seen without states.
enum Data {
    Kind(KindData),
    Seen(SeenData),
}

/// A run's data as loaded: full episodes in wire bytes and JSON, or a joint run's.
enum Loaded {
    Full(Vec<Vec<dataset::WireStep>>, Vec<dataset::Episode>),
    Seen(Arc<Data>),
}

/// What one kind's task needs: what every tree of the run shares, its target and its data.
struct KindCtx {
    shared: Arc<RunCtx>,
    target: Target,
    data: Arc<Data>,
}

/// The seed of node `sequence` of `kind`'s tree for `draw` (`Propose`, `Shown`, `Score`): the
/// run's seed for the kind, then the node's. A function of the node alone, so a resumed run
/// draws for a node what it would have drawn. (Before this used `seeds::derive` the loop had a
/// weaker mixer of its own: a run started before that and resumed after it draws its remaining
/// nodes differently from how it would have.)
fn node_seed(seed: u64, target: Target, sequence: usize, draw: Draw) -> u64 {
    seeds::derive(
        seeds::derive(seed, target.index(), Draw::LearnKind),
        sequence,
        draw,
    )
}

fn emit(learner: &Learner, event: LearnEvent) {
    learner.emit(event);
}

pub(super) async fn drive(
    learner: &Learner,
    run_id: &str,
    shared: &[Arc<TokenBudget>],
) -> Result<RunSummary, LearnError> {
    let store = &learner.inner.store;
    let run = store
        .run_any(run_id)
        .await?
        .ok_or_else(|| LearnError::NotFound(format!("no learning run {run_id}")))?;
    if run.state.is_settled() {
        return learner.summary(&run).await;
    }
    let claim = learner
        .inner
        .running
        .claim(run_id)
        .ok_or_else(|| LearnError::Busy(run_id.to_string()))?;
    let span = tracing::info_span!("learning_run", run_id = %run_id);
    let stopped = drive_registered(learner, &run, claim.token.clone(), shared)
        .instrument(span)
        .await;
    if let Some(end) = jobs::settle(store, Jobs::LearningRuns, run_id, stopped).await? {
        emit(
            learner,
            LearnEvent::Run {
                run_id: run_id.to_string(),
                state: end.state,
                error: end.error,
            },
        );
    }
    let run = store
        .run_any(run_id)
        .await?
        .ok_or_else(|| LearnError::NotFound(format!("no learning run {run_id}")))?;
    learner.summary(&run).await
}

async fn drive_registered(
    learner: &Learner,
    run: &RunRow,
    token: CancellationToken,
    shared: &[Arc<TokenBudget>],
) -> Result<(), Stop> {
    let inner = &learner.inner;
    let store = &inner.store;
    store
        .set_job_state(Jobs::LearningRuns, &run.id, RunState::Running, None)
        .await?;
    emit(
        learner,
        LearnEvent::Run {
            run_id: run.id.clone(),
            state: RunState::Running,
            error: None,
        },
    );
    let settings = run.settings.clone();
    let domain = learner
        .domain(&run.user_id, &run.domain)
        .map_err(|e| Stop::Failed(e.to_string()))?;
    let codec = inner
        .programs
        .codec(&domain.api)
        .await
        .map_err(|e| Stop::Service(LearnError::Service(e.to_string())))?;
    let loaded = load_data(learner, run, &settings, &codec).await?;
    let proposer = proposer(learner, &settings).await?;
    let api = {
        let source = domain.api.source.clone();
        tokio::task::spawn_blocking(move || reply::Api::of(&source))
            .await
            .map_err(|e| Stop::Service(LearnError::Service(format!("reading the API: {e}"))))?
    };
    let given = match &settings.given {
        Some(g) => Some(Arc::new(given_sources(learner, run, &domain, g).await?)),
        None => None,
    };
    let mut budgets = shared.to_vec();
    if let Some(limit) = settings.max_tokens {
        let exchanges = store.exchanges(&run.id, None).await?;
        budgets.push(TokenBudget::new(limit, budget::answered(&exchanges)));
    }
    let base = Arc::new(RunCtx {
        learner: learner.clone(),
        run: run.clone(),
        settings: settings.clone(),
        domain,
        codec,
        proposer,
        token,
        api,
        given,
        budgets,
    });
    let tasks = spawn_kinds(&base, &loaded).await?;
    join_kinds(learner, run, tasks).await?;
    finish(learner, run, &settings).await
}

/// The run's data: the dataset's first `episodes` episodes, as they were at creation, encoded
/// (full steps, or steps seen without states).
async fn load_data(
    learner: &Learner,
    run: &RunRow,
    settings: &RunSettings,
    codec: &Arc<Program>,
) -> Result<Loaded, Stop> {
    let (store, pool) = (&learner.inner.store, &learner.inner.programs.pool);
    if settings.from_episodes_seen() {
        let stored = store.observed_episodes(&run.dataset_id).await?;
        let (steps, episodes) = encoded(pool, run, codec, stored, observed::encode).await?;
        return Ok(Loaded::Seen(Arc::new(Data::Seen(SeenData {
            steps,
            episodes,
            settings: EvidenceSettings {
                floor: settings.floor,
                ..EvidenceSettings::default()
            },
        }))));
    }
    let stored = store.episodes(&run.dataset_id).await?;
    let (wire, episodes) = encoded(pool, run, codec, stored, dataset::encode).await?;
    Ok(Loaded::Full(wire, episodes))
}

/// What a kind's task ended as.
type KindTasks = tokio::task::JoinSet<(Target, Result<usize, Stop>)>;

/// What every tree's task of a run shares (each [`KindCtx`] holds it).
struct RunCtx {
    learner: Learner,
    run: RunRow,
    settings: RunSettings,
    domain: Arc<Domain>,
    codec: Arc<Program>,
    proposer: Arc<dyn Proposer>,
    token: CancellationToken,
    api: reply::Api,
    given: Option<Arc<Vec<(ModelKind, String)>>>,
    budgets: Vec<Arc<TokenBudget>>,
}

/// Starts a task for each tree of the run not yet succeeded (a kind's, or the joint one), each
/// with `base`'s context, its own target and data.
async fn spawn_kinds(base: &Arc<RunCtx>, loaded: &Loaded) -> Result<KindTasks, Stop> {
    let run = &base.run;
    let done: HashMap<String, RunState> = base
        .learner
        .inner
        .store
        .run_kinds(&run.id)
        .await?
        .into_iter()
        .map(|k| (k.kind, k.state))
        .collect();
    let targets: Vec<Target> = if base.settings.joint {
        vec![Target::All]
    } else {
        run.model_kinds().into_iter().map(Target::Kind).collect()
    };
    let mut tasks = tokio::task::JoinSet::new();
    for target in targets {
        if done.get(target.name()) == Some(&RunState::Succeeded) {
            continue;
        }
        let data = match (loaded, target) {
            (Loaded::Full(wire, episodes), Target::Kind(kind)) => Arc::new(Data::Kind(
                KindData::new(kind, dataset::samples(kind, wire), episodes.clone()),
            )),
            (Loaded::Seen(seen), _) => seen.clone(),
            (Loaded::Full(..), Target::All) => {
                unreachable!("a joint tree learns from a joint run's data")
            }
        };
        let ctx = Arc::new(KindCtx {
            shared: base.clone(),
            target,
            data,
        });
        // The kind's compiles take the run owner's share of the compile slots.
        let owner = run.user_id.clone();
        tasks.spawn(crate::guest::fair::as_user(owner, async move {
            let end = learn_kind(&ctx).await;
            (target, end)
        }));
    }
    Ok(tasks)
}

/// Waits for every kind's task, storing and announcing each kind's end as it comes; the run
/// stops as its kinds did together (a failure first, then a cancel, then the budget).
async fn join_kinds(learner: &Learner, run: &RunRow, mut tasks: KindTasks) -> Result<(), Stop> {
    let mut failures = Vec::new();
    let (mut cancelled, mut exhausted) = (false, false);
    while let Some(joined) = tasks.join_next().await {
        let (kind, ended) =
            joined.map_err(|e| Stop::Service(LearnError::Service(format!("kind task: {e}"))))?;
        let (best, end) = match ended {
            Ok(best) => (Some(best as i64), jobs::End::SUCCEEDED),
            Err(stop @ (Stop::Service(_) | Stop::Superseded(_))) => return Err(stop),
            Err(stop) => (None, stop.end()),
        };
        match end.state {
            RunState::Failed => failures.push(format!(
                "{kind}: {}",
                end.error.as_deref().unwrap_or_default()
            )),
            RunState::Cancelled => cancelled = true,
            RunState::BudgetExhausted => exhausted = true,
            _ => {}
        }
        learner
            .inner
            .store
            .set_kind_state(&run.id, kind.name(), end.state, best, end.error.as_deref())
            .await?;
        emit(
            learner,
            LearnEvent::Kind {
                run_id: run.id.clone(),
                kind,
                state: end.state,
                best_node: best.map(|b| b as usize),
                error: end.error,
            },
        );
    }
    match (failures.is_empty(), cancelled, exhausted) {
        (false, _, _) => Err(Stop::Failed(failures.join("; "))),
        (true, true, _) => Err(Stop::Cancelled),
        (true, false, true) => Err(Stop::Budget(BUDGET.into())),
        (true, false, false) => Ok(()),
    }
}

/// Ends a run whose every kind succeeded: its model set is each kind's best node (the joint
/// tree's best for every kind, its figures predictive probabilities rather than coverage), with
/// a given model set's other kinds.
async fn finish(learner: &Learner, run: &RunRow, settings: &RunSettings) -> Result<(), Stop> {
    let store = &learner.inner.store;
    let nodes = store.nodes(&run.id, None).await?;
    let mut programs = ModelSetPrograms::default();
    for k in store.run_kinds(&run.id).await? {
        let best = nodes
            .iter()
            .find(|n| n.kind == k.kind && Some(n.sequence) == k.best_sequence);
        let Some(n) = best else { continue };
        let kinds = Target::parse(&k.kind).map_or(&[][..], Target::kinds);
        for kind in kinds {
            programs.0.insert(
                kind.name().to_string(),
                ModelSetProgram {
                    sequence: Some(n.sequence),
                    program_id: None,
                    source: n.source.clone(),
                    outcome: Some(n.outcome),
                    coverage: n.coverage,
                    train_coverage: n.train_coverage,
                    test_coverage: n.test_coverage,
                },
            );
        }
    }
    // The given model set's other kinds go into this run's (the oracle's need not: a kind a set
    // lacks is the oracle's).
    if let Some(id) = settings.given.as_ref().and_then(Models::set_id) {
        if let Some(set) = store.model_set(&run.user_id, id).await? {
            for (kind, program) in set.programs.0 {
                programs.0.entry(kind).or_insert(program);
            }
        }
    }
    store.finish_run(run, &programs).await?;
    Ok(())
}

/// Encodes function of a dataset's kind: full steps, or steps seen without states.
type Encode<T, W> =
    fn(&mut GuestInstance, &[Vec<T>], &[usize]) -> Result<Vec<Vec<W>>, dataset::DataError>;

/// The run's data: the first `run.episodes` of the dataset's `stored` episodes (as they were at
/// the run's creation), encoded in the domain's codec off the executor, with the episodes.
async fn encoded<T: Send + 'static, W: Send + 'static>(
    pool: &crate::guest::pool::SandboxPool,
    run: &RunRow,
    codec: &Arc<Program>,
    mut stored: Vec<Vec<T>>,
    encode: Encode<T, W>,
) -> Result<(Vec<Vec<W>>, Vec<Vec<T>>), Stop> {
    if (stored.len() as i64) < run.episodes {
        return Err(Stop::Failed(format!(
            "dataset {} has {} episodes, fewer than the {} this run learns from",
            run.dataset_id,
            stored.len(),
            run.episodes
        )));
    }
    stored.truncate(run.episodes as usize);
    let codec = codec.clone();
    pool.run(None, move || {
        let mut instance = codec.instantiate(0).map_err(|e| e.to_string())?;
        encode(&mut instance, &stored, &[])
            .map(|wire| (wire, stored))
            .map_err(|e| e.to_string())
    })
    .await
    .map_err(|e| Stop::Service(LearnError::Service(e.to_string())))?
    .map_err(|e| Stop::Failed(format!("the dataset does not fit the domain: {e}")))
}

/// Every kind's source of the model set `given` names (`oracle`, or a model set id of the run's
/// owner; a kind the set lacks is the oracle's).
async fn given_sources(
    learner: &Learner,
    run: &RunRow,
    domain: &Domain,
    given: &Models,
) -> Result<Vec<(ModelKind, String)>, Stop> {
    let oracle = domain
        .oracle_source()
        .map_err(|e| Stop::Failed(e.to_string()))?;
    let set = match given {
        Models::Oracle => None,
        Models::Set(id) => Some(
            learner
                .inner
                .store
                .model_set(&run.user_id, id)
                .await?
                .ok_or_else(|| Stop::Failed(format!("the given model set {id} is gone")))?,
        ),
    };
    ModelKind::ALL
        .iter()
        .map(|&kind| {
            let own = set.as_ref().and_then(|s| s.programs.source(kind));
            match (own, &oracle) {
                (Some(source), _) => Ok((kind, source.to_string())),
                (None, Some(o)) => Ok((kind, o.clone())),
                (None, None) => Err(Stop::Failed(format!(
                    "the given model set has no {kind} model and the domain no oracle"
                ))),
            }
        })
        .collect()
}

async fn proposer(learner: &Learner, settings: &RunSettings) -> Result<Arc<dyn Proposer>, Stop> {
    Ok(match &settings.proposer {
        ProposerSpec::Openai => {
            let client = learner.inner.llm.clone().ok_or_else(|| {
                Stop::Failed(
                    "no LLM is configured: set LLM_BASE_URL and LLM_MODEL to resume this run"
                        .into(),
                )
            })?;
            Arc::new(llm::OpenAi { client })
        }
        ProposerSpec::Tabular => Arc::new(llm::tabular::Tabular),
        ProposerSpec::Scripted(text) => Arc::new(llm::Scripted {
            script: Script::parse(text).map_err(Stop::Failed)?,
        }),
        ProposerSpec::Replay(source) => {
            let mut recorded = std::collections::BTreeMap::new();
            for e in learner.inner.store.exchanges(source, None).await? {
                let (Some(kind), Some(response)) = (Target::parse(&e.kind), e.response) else {
                    continue;
                };
                let messages: Vec<Message> = serde_json::from_str(&e.prompt).map_err(|err| {
                    Stop::Failed(format!("run {source} has an unreadable prompt: {err}"))
                })?;
                recorded.insert(
                    (kind, e.sequence as usize, e.attempt as usize),
                    Recorded {
                        messages,
                        response,
                        model: e.model,
                        prompt_tokens: e.prompt_tokens,
                        completion_tokens: e.completion_tokens,
                    },
                );
            }
            Arc::new(llm::Replay {
                run_id: source.clone(),
                recorded,
            })
        }
    })
}

fn node_of_row(row: &NodeRow) -> Node {
    Node {
        sequence: row.sequence as usize,
        parent: row.parent.map(|p| p as usize),
        score: Score {
            coverage: row.coverage,
            train_coverage: row.train_coverage,
            test_coverage: row.test_coverage,
            test_log_likelihood: row.test_log_likelihood,
        },
        alpha: row.alpha,
        beta: row.beta,
    }
}

/// The best of stored nodes of one kind, as the tree ranks them.
pub(super) fn best_row<'a>(rows: &[&'a NodeRow]) -> Option<&'a NodeRow> {
    let tree = Tree::from_nodes(rows.iter().map(|r| node_of_row(r)).collect(), 1.0, 0);
    let best = tree.best()?.sequence;
    rows.iter().find(|r| r.sequence as usize == best).copied()
}
