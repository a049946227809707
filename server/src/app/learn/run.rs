//! Driving a run: the data, the proposer, one task per kind, the model set at the end.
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
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tokio_util::sync::CancellationToken;
use tracing::Instrument;

use super::prompts::{Counterexample, Prompts};
use super::score::{self, KindData};
use super::ProposerSpec;
use super::{
    parse_kinds, parse_settings, LearnError, LearnEvent, Learner, RunSettings, RunSummary,
};
use crate::domain::dataset;
use crate::domain::Domain;
use crate::guest::outcomes::Effort;
use crate::guest::sandbox::Program;
use crate::guest::source::reply;
use crate::llm::{self, Ask, Message, Proposer, Purpose, Recorded, Script};
use crate::logic::seeds::{self, Draw};
use crate::logic::tree::{Next, Node, Score, Tree};
use crate::store::jobs::{Jobs, RunState};
use crate::store::learning::{ExchangeRow, NodeRow, ReadingChanges, RunRow};
use crate::store::{json_column, StoreError};

/// Re-asks allowed per node after replies with no usable code (the released code's 5).
pub const MAX_REASKS: usize = 5;
/// Bug-fix prompts allowed per node after a compile error or a failure while running.
pub const MAX_FIXES: usize = 5;
/// Training samples shown by the initial prompt (the paper's ND).
pub const SHOWN_INITIAL: usize = 5;

/// How a kind's loop ended.
enum End {
    Succeeded(usize),
    Failed(String),
    Cancelled,
}

/// Why building a node stopped early.
enum Stop {
    Failed(String),
    Cancelled,
    Service(LearnError),
}

impl From<crate::store::StoreError> for Stop {
    fn from(e: crate::store::StoreError) -> Stop {
        Stop::Service(e.into())
    }
}

/// What one kind's task needs.
struct KindCtx {
    learner: Learner,
    run: RunRow,
    settings: RunSettings,
    domain: Arc<Domain>,
    data: KindData,
    codec: Arc<Program>,
    proposer: Arc<dyn Proposer>,
    token: CancellationToken,
    /// The names the domain's API defines, which replies must not restate.
    api: reply::Api,
}

/// The seed of node `sequence` of `kind`'s tree for `draw` (`Propose`, `Shown`, `Score`): the
/// run's seed for the kind, then the node's. A function of the node alone, so a resumed run
/// draws for a node what it would have drawn. (Before this used `seeds::derive` the loop had a
/// weaker mixer of its own: a run started before that and resumed after it draws its remaining
/// nodes differently from how it would have.)
fn node_seed(seed: u64, kind: ModelKind, sequence: usize, draw: Draw) -> u64 {
    seeds::derive(
        seeds::derive(seed, kind as usize, Draw::LearnKind),
        sequence,
        draw,
    )
}

fn emit(learner: &Learner, event: LearnEvent) {
    let _ = learner.inner.events.send(event);
}

pub(super) async fn drive(learner: &Learner, run_id: &str) -> Result<RunSummary, LearnError> {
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
    match drive_registered(learner, &run, claim.token.clone())
        .instrument(span)
        .await
    {
        Ok(()) => {}
        Err(Stop::Failed(message)) => {
            store
                .set_job_state(Jobs::LearningRuns, run_id, RunState::Failed, Some(&message))
                .await?;
            emit(
                learner,
                LearnEvent::Run {
                    run_id: run_id.to_string(),
                    state: RunState::Failed,
                    error: Some(message),
                },
            );
        }
        Err(Stop::Cancelled) => {}
        Err(Stop::Service(e)) => {
            let _ = store
                .set_job_state(
                    Jobs::LearningRuns,
                    run_id,
                    RunState::Failed,
                    Some(&format!("service error: {e}")),
                )
                .await;
            return Err(e);
        }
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
    let settings = parse_settings(run)?;
    let kinds = parse_kinds(run)?;
    let domain = learner
        .domain(&run.user_id, &run.domain)
        .map_err(|e| Stop::Failed(e.to_string()))?;

    // The run's data: the dataset's first `episodes` episodes, as they were at creation.
    let mut episodes = store.episodes(&run.dataset_id).await?;
    if (episodes.len() as i64) < run.episodes {
        return Err(Stop::Failed(format!(
            "dataset {} has {} episodes, fewer than the {} this run learns from",
            run.dataset_id,
            episodes.len(),
            run.episodes
        )));
    }
    episodes.truncate(run.episodes as usize);
    let codec = inner
        .programs
        .codec(&domain.api)
        .await
        .map_err(|e| Stop::Service(LearnError::Service(e.to_string())))?;
    let wire = {
        let codec = codec.clone();
        let episodes = episodes.clone();
        tokio::task::spawn_blocking(move || {
            let mut instance = codec.instantiate(0).map_err(|e| e.to_string())?;
            dataset::encode(&mut instance, &episodes, &[]).map_err(|e| e.to_string())
        })
        .await
        .map_err(|e| Stop::Service(LearnError::Service(e.to_string())))?
        .map_err(|e| Stop::Failed(format!("the dataset does not fit the domain: {e}")))?
    };
    let proposer = proposer(learner, run, &settings).await?;
    let api = {
        let source = domain.api.source.clone();
        tokio::task::spawn_blocking(move || reply::Api::of(&source))
            .await
            .map_err(|e| Stop::Service(LearnError::Service(format!("reading the API: {e}"))))?
    };

    let done: HashMap<String, RunState> = store
        .run_kinds(&run.id)
        .await?
        .into_iter()
        .map(|k| (k.kind, k.state))
        .collect();
    let mut tasks = tokio::task::JoinSet::new();
    for kind in kinds {
        if done.get(kind.name()) == Some(&RunState::Succeeded) {
            continue;
        }
        let ctx = Arc::new(KindCtx {
            learner: learner.clone(),
            run: run.clone(),
            settings: settings.clone(),
            domain: domain.clone(),
            data: KindData::new(kind, dataset::samples(kind, &wire), episodes.clone()),
            codec: codec.clone(),
            proposer: proposer.clone(),
            token: token.clone(),
            api: api.clone(),
        });
        // The kind's compiles take the run owner's share of the compile slots.
        let owner = run.user_id.clone();
        tasks.spawn(crate::guest::compile::fair::as_user(owner, async move {
            let end = learn_kind(&ctx).await;
            (kind, end)
        }));
    }
    let mut failures = Vec::new();
    let mut cancelled = false;
    while let Some(joined) = tasks.join_next().await {
        let (kind, end) =
            joined.map_err(|e| Stop::Service(LearnError::Service(format!("kind task: {e}"))))?;
        let (state, best, error) = match end {
            Ok(End::Succeeded(best)) => (RunState::Succeeded, Some(best as i64), None),
            Ok(End::Failed(message)) => {
                failures.push(format!("{kind}: {message}"));
                (RunState::Failed, None, Some(message))
            }
            Ok(End::Cancelled) => {
                cancelled = true;
                (RunState::Cancelled, None, None)
            }
            Err(e) => return Err(Stop::Service(e)),
        };
        store
            .set_kind_state(&run.id, kind.name(), state, best, error.as_deref())
            .await?;
        emit(
            learner,
            LearnEvent::Kind {
                run_id: run.id.clone(),
                kind,
                state,
                best_node: best.map(|b| b as usize),
                error,
            },
        );
    }
    if !failures.is_empty() {
        return Err(Stop::Failed(failures.join("; ")));
    }
    if cancelled {
        store
            .set_job_state(
                Jobs::LearningRuns,
                &run.id,
                RunState::Cancelled,
                Some("cancelled by its owner"),
            )
            .await?;
        emit(
            learner,
            LearnEvent::Run {
                run_id: run.id.clone(),
                state: RunState::Cancelled,
                error: None,
            },
        );
        return Err(Stop::Cancelled);
    }
    // Every kind succeeded: the model set is each kind's best node.
    let nodes = store.nodes(&run.id, None).await?;
    let mut programs = serde_json::Map::new();
    for k in store.run_kinds(&run.id).await? {
        let best = nodes
            .iter()
            .find(|n| n.kind == k.kind && Some(n.sequence) == k.best_sequence);
        if let Some(n) = best {
            programs.insert(
                k.kind.clone(),
                serde_json::json!({
                    "sequence": n.sequence,
                    "source": n.source,
                    "outcome": n.outcome,
                    "coverage": n.coverage,
                    "train_coverage": n.train_coverage,
                    "test_coverage": n.test_coverage,
                }),
            );
        }
    }
    store
        .finish_run(run, &serde_json::Value::Object(programs))
        .await?;
    emit(
        learner,
        LearnEvent::Run {
            run_id: run.id.clone(),
            state: RunState::Succeeded,
            error: None,
        },
    );
    Ok(())
}

async fn proposer(
    learner: &Learner,
    run: &RunRow,
    settings: &RunSettings,
) -> Result<Arc<dyn Proposer>, Stop> {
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
                let (Some(kind), Some(response)) = (ModelKind::parse(&e.kind), e.response) else {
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
            let _ = run;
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

/// What a node needs from its parent: its program and counterexamples.
struct Parent {
    source: String,
    counterexamples: Vec<Counterexample>,
}

/// A node built: its final program (if any), outcome and score.
struct Built {
    source: Option<String>,
    explanation: String,
    outcome: String,
    diagnostics: String,
    scored: Option<score::Scored>,
    attempts: usize,
    /// What reading the reply that gave `source` changed.
    reading: Vec<reply::Change>,
}

async fn learn_kind(ctx: &KindCtx) -> Result<End, LearnError> {
    match learn_kind_inner(ctx).await {
        Ok(end) => Ok(end),
        Err(Stop::Failed(m)) => Ok(End::Failed(m)),
        Err(Stop::Cancelled) => Ok(End::Cancelled),
        Err(Stop::Service(e)) => Err(e),
    }
}

async fn learn_kind_inner(ctx: &KindCtx) -> Result<End, Stop> {
    let store = &ctx.learner.inner.store;
    let kind = ctx.data.kind;
    let run_id = &ctx.run.id;
    store
        .set_kind_state(run_id, kind.name(), RunState::Running, None, None)
        .await?;
    let rows = store.nodes(run_id, Some(kind.name())).await?;
    let mut k = KindState {
        parents: rows
            .iter()
            .map(|r| {
                let counterexamples = json_column(
                    "learning_nodes",
                    &format!("{} {} {}", r.run_id, r.kind, r.sequence),
                    "counterexamples",
                    &r.counterexamples,
                )?;
                Ok(r.source.clone().map(|source| Parent {
                    source,
                    counterexamples,
                }))
            })
            .collect::<Result<_, StoreError>>()?,
        tree: Tree::from_nodes(
            rows.iter().map(node_of_row).collect(),
            ctx.settings.smoothing,
            ctx.settings.budget,
        ),
        tokens: 0,
    };
    k.tree.carried = rows.iter().filter(|r| r.carried).count();

    // Online learning: the continued run's tree, re-scored on this run's data, node by node
    // (a kill while carrying goes on with the next one).
    if let Some(previous) = &ctx.settings.continue_from {
        if rows.iter().all(|r| r.carried) {
            let earlier = store.nodes(previous, Some(kind.name())).await?;
            for p in earlier.iter().skip(rows.len()) {
                let mut built = Built {
                    source: p.source.clone(),
                    explanation: p.explanation.clone(),
                    outcome: p.outcome.clone(),
                    diagnostics: p.diagnostics.clone(),
                    scored: None,
                    attempts: 0,
                    reading: p.reading.0.clone(),
                };
                if let Some(source) = &p.source {
                    let sequence = k.tree.next_sequence();
                    match build_and_score(ctx, source, sequence).await? {
                        Ok(scored) => {
                            built.outcome = "ok".into();
                            built.diagnostics = String::new();
                            built.scored = Some(scored);
                        }
                        Err((_, outcome, diagnostics)) => {
                            built.outcome = outcome.into();
                            built.diagnostics = diagnostics;
                        }
                    }
                }
                insert_built(ctx, &mut k, p.parent.map(|x| x as usize), built, true).await?;
                k.tree.carried += 1;
            }
        }
    }

    let exchanges = store.exchanges(run_id, Some(kind.name())).await?;
    let next = k.tree.next_sequence() as i64;
    let mut ordinal = exchanges
        .iter()
        .filter(|e| e.response.is_some() && e.sequence < next)
        .count();
    k.tokens = exchanges
        .iter()
        .map(|e| e.prompt_tokens.unwrap_or(0) + e.completion_tokens.unwrap_or(0))
        .sum();
    let answered: HashMap<(usize, usize), ExchangeRow> = exchanges
        .into_iter()
        .filter(|e| e.response.is_some())
        .map(|e| ((e.sequence as usize, e.attempt as usize), e))
        .collect();
    loop {
        if ctx.token.is_cancelled() {
            return Ok(End::Cancelled);
        }
        if let Some(run) = store.run_any(run_id).await? {
            if run.state == RunState::Cancelled {
                return Ok(End::Cancelled);
            }
        }
        let sequence = k.tree.next_sequence();
        let mut rng =
            ChaCha8Rng::seed_from_u64(node_seed(ctx.settings.seed, kind, sequence, Draw::Propose));
        let refines = ctx.settings.refines && ctx.proposer.refines();
        // A proposer that cannot refine (the tabular table) answers the same again: one node.
        let next = if !refines && !k.tree.nodes.is_empty() {
            Next::Stop
        } else {
            k.tree.next(&mut rng)
        };
        let parent = match next {
            Next::Stop => break,
            Next::Propose => None,
            Next::Refine(p) => Some(p),
        };
        let built = build_node(
            ctx,
            sequence,
            parent.and_then(|p| k.parents[p].as_ref()),
            &answered,
            &mut ordinal,
            &mut k.tokens,
        )
        .await?;
        insert_built(ctx, &mut k, parent, built, false).await?;
    }
    match k.tree.best() {
        Some(best) => Ok(End::Succeeded(best.sequence)),
        None => Ok(End::Failed("no node was built".into())),
    }
}

/// A kind's tree with what its nodes' refinements need, and the tokens spent.
struct KindState {
    tree: Tree,
    parents: Vec<Option<Parent>>,
    tokens: i64,
}

/// Inserts `built` under `parent` into the tree and the store (with the parent's new Beta),
/// and tells the subscribers.
async fn insert_built(
    ctx: &KindCtx,
    k: &mut KindState,
    parent: Option<usize>,
    built: Built,
    carried: bool,
) -> Result<(), Stop> {
    let kind = ctx.data.kind;
    let run_id = &ctx.run.id;
    let sequence = k.tree.next_sequence();
    let score = built
        .scored
        .as_ref()
        .map(|s| s.score.clone())
        .unwrap_or_else(Score::failed);
    let node = k.tree.insert(parent, score).clone();
    let parent_beta = parent.map(|p| (k.tree.nodes[p].alpha, k.tree.nodes[p].beta));
    let counterexamples = built
        .scored
        .as_ref()
        .map(|s| s.counterexamples.clone())
        .unwrap_or_default();
    let row = NodeRow {
        run_id: run_id.clone(),
        kind: kind.name().into(),
        sequence: sequence as i64,
        parent: parent.map(|p| p as i64),
        source: built.source.clone(),
        explanation: built.explanation.clone(),
        outcome: built.outcome.clone(),
        diagnostics: built.diagnostics.clone(),
        coverage: node.score.coverage,
        train_coverage: node.score.train_coverage,
        test_coverage: node.score.test_coverage,
        test_log_likelihood: node.score.test_log_likelihood,
        exact: built.scored.as_ref().is_some_and(|s| s.exact),
        alpha: node.alpha,
        beta: node.beta,
        counterexamples: serde_json::to_string(&counterexamples).expect("serializes"),
        attempts: built.attempts as i64,
        carried,
        created_at: String::new(),
        reading: ReadingChanges(built.reading.clone()),
    };
    ctx.learner
        .inner
        .store
        .insert_node(&row, parent_beta)
        .await?;
    k.parents.push(built.source.map(|source| Parent {
        source,
        counterexamples,
    }));
    let best = k.tree.best().map(|b| b.score.clone());
    tracing::info!(run_id = %run_id, %kind, sequence, outcome = %built.outcome, coverage = ?node.score.coverage, carried, "node inserted");
    emit(
        &ctx.learner,
        LearnEvent::Node {
            run_id: run_id.clone(),
            kind,
            sequence,
            parent,
            outcome: built.outcome,
            coverage: node.score.coverage,
            train_coverage: node.score.train_coverage,
            test_coverage: node.score.test_coverage,
            best_train_coverage: best.as_ref().and_then(|b| b.train_coverage),
            best_test_coverage: best.as_ref().and_then(|b| b.test_coverage),
            iteration: k.tree.iterations(),
            budget: k.tree.budget,
            tokens: k.tokens,
        },
    );
    Ok(())
}

/// Builds `source` and scores it on the kind's data: the score, or the failure's stage
/// (`compile` or `run`), outcome and diagnostics.
async fn build_and_score(
    ctx: &KindCtx,
    source: &str,
    sequence: usize,
) -> Result<Result<score::Scored, (&'static str, &'static str, String)>, Stop> {
    let kind = ctx.data.kind;
    let program = ctx
        .learner
        .inner
        .programs
        .build(&ctx.domain.api, source, &[kind])
        .await
        .map_err(|e| Stop::Service(LearnError::Service(e.to_string())))?;
    let program = match program.program {
        Err(failure) => return Ok(Err(("compile", failure.outcome(), failure.diagnostics()))),
        Ok(program) => program,
    };
    let (codec, data) = (ctx.codec.clone(), ctx.data.clone());
    let effort = Effort {
        paths: ctx
            .learner
            .inner
            .programs
            .sandbox
            .limits()
            .enumeration_paths,
        samples: ctx.domain.samples_for(kind) as u32,
        seed: ctx.settings.seed,
    };
    let seed = node_seed(ctx.settings.seed, kind, sequence, Draw::Score);
    let scored =
        tokio::task::spawn_blocking(move || score::score(&program, &codec, &data, effort, seed))
            .await
            .map_err(|e| Stop::Service(LearnError::Service(format!("scoring task: {e}"))))?;
    Ok(scored.map_err(|failure| ("run", failure.outcome(), failure.to_string())))
}

/// Builds node `sequence`: the first prompt (initial or refinement), then re-asks and bug
/// fixes until a program scores or the allowances run out.
async fn build_node(
    ctx: &KindCtx,
    sequence: usize,
    parent: Option<&Parent>,
    answered: &HashMap<(usize, usize), ExchangeRow>,
    ordinal: &mut usize,
    tokens: &mut i64,
) -> Result<Built, Stop> {
    let kind = ctx.data.kind;
    let prompts = Prompts::new(&ctx.domain, kind);
    let (mut messages, mut purpose) = match parent {
        None => (
            prompts.initial(&ctx.data.shown_samples(
                SHOWN_INITIAL,
                node_seed(ctx.settings.seed, kind, sequence, Draw::Shown),
            )),
            Purpose::Initial,
        ),
        Some(p) => (
            prompts.refine(&p.source, &p.counterexamples),
            Purpose::Refine,
        ),
    };
    let mut built = Built {
        source: None,
        explanation: String::new(),
        outcome: "no_code".into(),
        diagnostics: String::new(),
        scored: None,
        attempts: 0,
        reading: Vec::new(),
    };
    let (mut reasks, mut fixes) = (0, 0);
    loop {
        let attempt = built.attempts;
        let text = exchange(
            ctx, sequence, attempt, purpose, &messages, answered, *ordinal, tokens,
        )
        .await?;
        built.attempts += 1;
        *ordinal += 1;
        let reading = read_reply(ctx, text.clone(), sequence, attempt).await?;
        let proposal = match reading.proposal {
            Ok(p) => p,
            Err(problem) => {
                built.outcome = problem.outcome().into();
                built.diagnostics = problem.to_string();
                if reasks == MAX_REASKS {
                    return Ok(built);
                }
                reasks += 1;
                let mut said = problem.to_string();
                if !reading.changes.is_empty() {
                    let notes: Vec<String> =
                        reading.changes.iter().map(|c| c.to_string()).collect();
                    said = format!("{said} (reading it: {})", notes.join("; "));
                }
                messages = prompts.reask(&messages, &text, &said);
                purpose = Purpose::Reask;
                continue;
            }
        };
        built.source = Some(proposal.source.clone());
        built.explanation = proposal.explanation;
        built.reading = reading.changes;
        let (stage, outcome, diagnostics) =
            match build_and_score(ctx, &proposal.source, sequence).await? {
                Ok(scored) => {
                    built.outcome = "ok".into();
                    built.diagnostics = String::new();
                    built.scored = Some(scored);
                    return Ok(built);
                }
                Err(failure) => failure,
            };
        built.outcome = outcome.into();
        built.diagnostics = diagnostics.clone();
        if fixes == MAX_FIXES {
            return Ok(built);
        }
        fixes += 1;
        let notes: Vec<String> = built.reading.iter().map(|c| c.to_string()).collect();
        messages = prompts.fix(&proposal.source, stage, &diagnostics, &notes);
        purpose = Purpose::Fix;
    }
}

/// Reads exchange (sequence, attempt)'s reply with the run's reading and records what the
/// reading changed on the exchange (off the async executor: it parses untrusted text).
async fn read_reply(
    ctx: &KindCtx,
    text: String,
    sequence: usize,
    attempt: usize,
) -> Result<reply::Reading, Stop> {
    let kind = ctx.data.kind;
    let (reader, api) = (ctx.settings.reading, ctx.api.clone());
    let reading = tokio::task::spawn_blocking(move || reader.read(&text, kind, &api))
        .await
        .map_err(|e| Stop::Service(LearnError::Service(format!("reading a reply: {e}"))))?;
    ctx.learner
        .inner
        .store
        .set_exchange_reading(
            (&ctx.run.id, kind.name(), sequence as i64, attempt as i64),
            &ReadingChanges(reading.changes.clone()),
        )
        .await?;
    Ok(reading)
}

/// One exchange: the stored answer under (sequence, attempt) if there is one, else the
/// proposer's, stored before it is returned. A proposer failure is stored and ends the kind.
#[allow(clippy::too_many_arguments)]
async fn exchange(
    ctx: &KindCtx,
    sequence: usize,
    attempt: usize,
    purpose: Purpose,
    messages: &[Message],
    answered: &HashMap<(usize, usize), ExchangeRow>,
    ordinal: usize,
    tokens: &mut i64,
) -> Result<String, Stop> {
    let kind = ctx.data.kind;
    let run_id = &ctx.run.id;
    if let Some(row) = answered.get(&(sequence, attempt)) {
        emit(
            &ctx.learner,
            LearnEvent::Exchange {
                run_id: run_id.clone(),
                kind,
                sequence,
                attempt,
                purpose: row.purpose.clone(),
                tokens: None,
                latency_ms: row.latency_ms,
                reused: true,
                error: None,
            },
        );
        return Ok(row.response.clone().unwrap_or_default());
    }
    let ask = Ask {
        kind,
        sequence,
        attempt,
        ordinal,
        purpose,
        messages,
        train: &ctx.data.train,
    };
    let result = tokio::select! {
        r = ctx.proposer.answer(ask) => r,
        _ = ctx.token.cancelled() => return Err(Stop::Cancelled),
    };
    let prompt = serde_json::to_string(messages).expect("messages serialize");
    let mut row = ExchangeRow {
        run_id: run_id.clone(),
        kind: kind.name().into(),
        sequence: sequence as i64,
        attempt: attempt as i64,
        purpose: purpose.name().into(),
        prompt,
        response: None,
        error: None,
        proposer: ctx.proposer.label(),
        model: String::new(),
        prompt_tokens: None,
        completion_tokens: None,
        latency_ms: 0,
        created_at: String::new(),
        reading: ReadingChanges::default(),
    };
    match result {
        Ok(answer) => {
            row.response = Some(answer.text.clone());
            row.model = answer.model;
            row.prompt_tokens = answer.prompt_tokens;
            row.completion_tokens = answer.completion_tokens;
            row.latency_ms = answer.latency.as_millis() as i64;
            ctx.learner.inner.store.put_exchange(&row).await?;
            let spent = answer.prompt_tokens.unwrap_or(0) + answer.completion_tokens.unwrap_or(0);
            *tokens += spent;
            emit(
                &ctx.learner,
                LearnEvent::Exchange {
                    run_id: run_id.clone(),
                    kind,
                    sequence,
                    attempt,
                    purpose: purpose.name().into(),
                    tokens: Some(spent),
                    latency_ms: row.latency_ms,
                    reused: false,
                    error: None,
                },
            );
            Ok(answer.text)
        }
        Err(e) => {
            let message = e.to_string();
            row.error = Some(message.clone());
            ctx.learner.inner.store.put_exchange(&row).await?;
            emit(
                &ctx.learner,
                LearnEvent::Exchange {
                    run_id: run_id.clone(),
                    kind,
                    sequence,
                    attempt,
                    purpose: purpose.name().into(),
                    tokens: None,
                    latency_ms: 0,
                    reused: false,
                    error: Some(message.clone()),
                },
            );
            Err(Stop::Failed(format!(
                "node {sequence}, exchange {attempt}: {message}"
            )))
        }
    }
}
