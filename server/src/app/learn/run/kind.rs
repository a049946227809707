//! One kind's loop: its tree rebuilt from the stored nodes, the next node chosen by Thompson
//! sampling, proposed or refined through keyed exchanges (an answer stored under its key is
//! reused, never asked again), the reply read, built, scored and inserted with its parent's
//! update, until the stop rule says the kind is done. The joint tree (`all`) runs the same
//! loop: its candidates define the four functions and are scored by their evidence.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicI64, AtomicUsize, Ordering};

use rand::SeedableRng;

use super::{
    budget, emit, fitting, json_column, node_of_row, node_seed, reply, score, Arc, Ask, ChaCha8Rng,
    Counterexample, Data, Draw, Effort, ExchangeRow, HashMap, KindCtx, LearnError, LearnEvent,
    Message, ModelKind, Next, NodeRow, Prompts, Purpose, ReadingChanges, RunState, Score, Stop,
    StoreError, Target, Tree, BUDGET, MAX_FIXES, MAX_REASKS, SHOWN_INITIAL,
};
use crate::app::fit::FitReport;
use crate::guest::builder::Outcome;

/// What a node needs from its parent: its program, counterexamples and, in a run with `fit`,
/// its fitted values beside the LLM's (one line a site).
#[derive(Clone)]
struct Parent {
    source: String,
    counterexamples: Vec<Counterexample>,
    fitted: Vec<String>,
}

/// A node built: its final program (if any), outcome and score.
struct Built {
    source: Option<String>,
    explanation: String,
    outcome: Outcome,
    diagnostics: String,
    scored: Option<score::Scored>,
    attempts: usize,
    /// What reading the reply that gave `source` changed.
    reading: Vec<reply::Change>,
    /// The fit that made `source`'s numbers (a run with `fit`).
    fit: Option<FitReport>,
}

/// Grows kind `ctx.target`'s tree until the stop rule says it is done: its best node's
/// sequence, or why it stopped early.
pub(super) async fn learn_kind(ctx: &Arc<KindCtx>) -> Result<usize, Stop> {
    let store = &ctx.shared.learner.inner.store;
    let kind = ctx.target;
    let run_id = &ctx.shared.run.id;
    store
        .set_kind_state(run_id, kind.name(), RunState::Running, None, None)
        .await?;
    let rows = store.nodes(run_id, Some(kind.name())).await?;
    let mut k = kind_state(ctx, &rows)?;
    // Online learning: the continued run's tree, re-scored on this run's data, node by node
    // (a kill while carrying goes on with the next one).
    if let Some(previous) = &ctx.shared.settings.continue_from {
        if rows.iter().all(|r| r.carried) {
            carry(ctx, &mut k, previous, rows.len()).await?;
        }
    }
    let exchanges = store.exchanges(run_id, Some(kind.name())).await?;
    let (counters, answered) = answered_so_far(exchanges, k.tree.next_sequence() as i64);
    match grow(ctx, &mut k, counters, answered).await? {
        Grown::Cancelled => return Err(Stop::Cancelled),
        Grown::BudgetExhausted => return Err(Stop::Budget(BUDGET.into())),
        Grown::Stopped => {}
    }
    match k.tree.best() {
        Some(best) => Ok(best.sequence),
        None => Err(Stop::Failed("no node was built".into())),
    }
}

/// The kind's tree as stored, with each node's source and counterexamples for refining it.
fn kind_state(ctx: &KindCtx, rows: &[NodeRow]) -> Result<KindState, Stop> {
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
                let fitted = fitted_lines(r)?;
                Ok(r.source.clone().map(|source| Parent {
                    source,
                    counterexamples,
                    fitted,
                }))
            })
            .collect::<Result<_, StoreError>>()?,
        tree: Tree::from_nodes(
            rows.iter().map(node_of_row).collect(),
            ctx.shared.settings.smoothing,
            ctx.shared.settings.budget,
        ),
    };
    k.tree.carried = rows.iter().filter(|r| r.carried).count();
    Ok(k)
}

/// Carries run `previous`'s nodes of this kind past the first `have` into this run's tree,
/// each re-fitted (with `fit`) and re-scored on this run's data.
async fn carry(ctx: &KindCtx, k: &mut KindState, previous: &str, have: usize) -> Result<(), Stop> {
    let store = &ctx.shared.learner.inner.store;
    let earlier = store.nodes(previous, Some(ctx.target.name())).await?;
    for p in earlier.iter().skip(have) {
        let mut built = Built {
            source: p.source.clone(),
            explanation: p.explanation.clone(),
            outcome: p.outcome,
            diagnostics: p.diagnostics.clone(),
            scored: None,
            attempts: 0,
            reading: p.reading.0.clone(),
            fit: None,
        };
        if let Some(source) = &p.source {
            let sequence = k.tree.next_sequence();
            let (source, fit) = fitting::fit_candidate(ctx, source).await?;
            built.source = Some(source.clone());
            built.fit = fit;
            match build_and_score(ctx, &source, sequence).await? {
                Ok(scored) => {
                    built.outcome = Outcome::Ok;
                    built.diagnostics = String::new();
                    built.scored = Some(scored);
                }
                Err((_, outcome, diagnostics)) => {
                    built.outcome = outcome;
                    built.diagnostics = diagnostics;
                }
            }
        }
        let parent = p.parent.map(|x| x as usize);
        insert_built(ctx, k, parent, built, true, 0).await?;
        k.tree.carried += 1;
    }
    Ok(())
}

/// What the kind's stored exchanges already answered: the counters as they stood before node
/// `next`, and each answered (node, attempt)'s exchange, which a resumed run reuses.
fn answered_so_far(exchanges: Vec<ExchangeRow>, next: i64) -> (Arc<Counters>, Arc<Answered>) {
    let counters = Arc::new(Counters {
        ordinal: AtomicUsize::new(
            exchanges
                .iter()
                .filter(|e| e.response.is_some() && e.sequence < next)
                .count(),
        ),
        tokens: AtomicI64::new(
            exchanges
                .iter()
                .map(|e| e.prompt_tokens.unwrap_or(0) + e.completion_tokens.unwrap_or(0))
                .sum(),
        ),
    });
    let answered = exchanges
        .into_iter()
        .filter(|e| e.response.is_some())
        .map(|e| ((e.sequence as usize, e.attempt as usize), e))
        .collect();
    (counters, Arc::new(answered))
}

/// A kind's answered exchanges by (node, attempt).
type Answered = HashMap<(usize, usize), ExchangeRow>;

/// How growing a tree ended.
enum Grown {
    /// The tree said stop (or had nothing left to wait for).
    Stopped,
    Cancelled,
    /// The token budget stopped new requests; those already out were answered and kept.
    BudgetExhausted,
}

/// Grows the tree until it stops, is cancelled or its budget runs out, with up to
/// `parallel` nodes in flight. Node n is chosen from the tree of the nodes before
/// n + 1 − parallel (the ones in between are in flight, their parents known) and nodes are
/// inserted in sequence order, so every choice is a function of the replies alone, however
/// they arrive: a resumed run chooses its in-flight nodes as it did, and parallel 1 is the
/// sequential loop.
async fn grow(
    ctx: &Arc<KindCtx>,
    k: &mut KindState,
    counters: Arc<Counters>,
    answered: Arc<Answered>,
) -> Result<Grown, Stop> {
    let store = &ctx.shared.learner.inner.store;
    let parallel = ctx.shared.settings.parallel.max(1);
    let start = k.tree.carried;
    // Each node in flight is a task of its own, so it goes on while this loop waits on the
    // store (and holds no connection a suspended future would keep); dropping the set, on a
    // failure or a cancel, stops them.
    let mut flight = tokio::task::JoinSet::new();
    let mut parents_out: BTreeMap<usize, Option<usize>> = BTreeMap::new();
    let mut finished: BTreeMap<usize, Built> = BTreeMap::new();
    let mut launched = k.tree.next_sequence();
    let (mut done, mut exhausted) = (false, false);
    loop {
        while !done && !exhausted && launched < k.tree.nodes.len() + parallel {
            if ctx.shared.token.is_cancelled() {
                return Ok(Grown::Cancelled);
            }
            if let Some(run) = store.run_any(&ctx.shared.run.id).await? {
                if run.state == RunState::Cancelled {
                    return Ok(Grown::Cancelled);
                }
            }
            let n = launched;
            let Some(parent) = choose(ctx, k, n, start, &parents_out) else {
                done = true;
                break;
            };
            parents_out.insert(n, parent);
            let from = parent.and_then(|p| k.parents[p].clone());
            let (ctx, answered, counters) = (ctx.clone(), answered.clone(), counters.clone());
            let owner = ctx.shared.run.user_id.clone();
            flight.spawn(crate::guest::fair::as_user(owner, async move {
                let built = build_node(&ctx, n, from.as_ref(), &answered, &counters).await;
                (n, built)
            }));
            launched += 1;
        }
        // Finished nodes go in in order; one waits for those before it.
        if let Some(built) = finished.remove(&k.tree.next_sequence()) {
            let sequence = k.tree.next_sequence();
            let parent = parents_out.remove(&sequence).flatten();
            insert_built(ctx, k, parent, built, false, counters.tokens()).await?;
            continue;
        }
        let Some(joined) = flight.join_next().await else {
            break;
        };
        let (n, built) = joined
            .map_err(|e| Stop::Service(LearnError::Service(format!("a node's task: {e}"))))?;
        match built {
            Ok(built) => {
                finished.insert(n, built);
            }
            // The budget stops new requests; those already out are answered and kept.
            Err(Stop::Budget(_)) => exhausted = true,
            Err(stop) => return Err(stop),
        }
    }
    Ok(match exhausted {
        true => Grown::BudgetExhausted,
        false => Grown::Stopped,
    })
}

/// Node `n`'s parent by Thompson sampling over the tree it is chosen from (see [`grow`]):
/// `Some(None)` a fresh proposal, `Some(Some(p))` a refinement of node p, `None` the tree
/// stops.
fn choose(
    ctx: &KindCtx,
    k: &KindState,
    n: usize,
    start: usize,
    parents_out: &BTreeMap<usize, Option<usize>>,
) -> Option<Option<usize>> {
    let parallel = ctx.shared.settings.parallel.max(1);
    let seen = start.max((n + 1).saturating_sub(parallel));
    let replayed;
    let tree = if seen < k.tree.nodes.len() {
        replayed = k.tree.prefix(seen);
        &replayed
    } else {
        &k.tree
    };
    let pending: Vec<Option<usize>> = (seen..n)
        .map(|s| match k.tree.nodes.get(s) {
            Some(node) => node.parent,
            None => parents_out[&s],
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(node_seed(
        ctx.shared.settings.seed,
        ctx.target,
        n,
        Draw::Propose,
    ));
    // A proposer that cannot refine (the tabular table) answers the same again: one node.
    let refines = ctx.shared.settings.refines && ctx.shared.proposer.refines();
    let next = if !refines && (!tree.nodes.is_empty() || !pending.is_empty()) {
        Next::Stop
    } else {
        tree.next_with_pending(&mut rng, &pending)
    };
    match next {
        Next::Stop => None,
        Next::Propose => Some(None),
        Next::Refine(p) => Some(Some(p)),
    }
}

/// What a kind's nodes in flight count together: exchanges answered (the scripted proposer's
/// position) and tokens spent.
struct Counters {
    ordinal: AtomicUsize,
    tokens: AtomicI64,
}

impl Counters {
    fn tokens(&self) -> i64 {
        self.tokens.load(Ordering::Relaxed)
    }
}

/// A kind's tree with what its nodes' refinements need.
struct KindState {
    tree: Tree,
    parents: Vec<Option<Parent>>,
}

/// Inserts `built` under `parent` into the tree and the store (with the parent's new Beta),
/// and tells the subscribers.
async fn insert_built(
    ctx: &KindCtx,
    k: &mut KindState,
    parent: Option<usize>,
    built: Built,
    carried: bool,
    tokens: i64,
) -> Result<(), Stop> {
    let kind = ctx.target;
    let run_id = &ctx.shared.run.id;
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
        outcome: built.outcome,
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
        fit: built
            .fit
            .as_ref()
            .map(|f| serde_json::to_string(f).expect("a fit serializes")),
    };
    ctx.shared
        .learner
        .inner
        .store
        .insert_node(&row, parent_beta)
        .await?;
    let fitted = built
        .fit
        .as_ref()
        .map(FitReport::site_lines)
        .unwrap_or_default();
    k.parents.push(built.source.map(|source| Parent {
        source,
        counterexamples,
        fitted,
    }));
    let best = k.tree.best().map(|b| b.score.clone());
    tracing::info!(run_id = %run_id, %kind, sequence, outcome = %built.outcome, coverage = ?node.score.coverage, carried, "node inserted");
    emit(
        &ctx.shared.learner,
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
            tokens,
        },
    );
    Ok(())
}

/// Why a candidate has no score: the stage that failed (`compile` or `run`), its outcome and
/// diagnostics.
type BuildOrRunFailure = (&'static str, Outcome, String);

/// Builds `source` and scores it on the kind's data: the score, or the failure.
async fn build_and_score(
    ctx: &KindCtx,
    source: &str,
    sequence: usize,
) -> Result<Result<score::Scored, BuildOrRunFailure>, Stop> {
    // A kind learned with the others given is built into the model set it makes with them.
    let (built, kinds) = match (&ctx.shared.given, ctx.target) {
        (Some(given), Target::Kind(kind)) => {
            let parts: Vec<(ModelKind, &str)> = given
                .iter()
                .map(|(k, s)| (*k, if *k == kind { source } else { s.as_str() }))
                .collect();
            match crate::guest::modelset::combine(&parts) {
                Ok(combined) => (combined, &ModelKind::ALL[..]),
                Err(e) => return Ok(Err(("compile", Outcome::Rejected, e))),
            }
        }
        _ => (source.to_string(), ctx.target.kinds()),
    };
    let program = ctx
        .shared
        .learner
        .inner
        .programs
        .build(&ctx.shared.domain.api, &built, kinds)
        .await
        .map_err(|e| Stop::Service(LearnError::Service(e.to_string())))?;
    let program = match program.program {
        Err(failure) => return Ok(Err(("compile", failure.outcome(), failure.diagnostics()))),
        Ok(program) => program,
    };
    let (codec, data) = (ctx.shared.codec.clone(), ctx.data.clone());
    let paths = ctx
        .shared
        .learner
        .inner
        .programs
        .sandbox
        .limits()
        .enumeration_paths;
    let (samples, seed) = match ctx.target {
        Target::Kind(kind) => (
            ctx.shared.domain.samples_for(kind) as u32,
            ctx.shared.settings.seed,
        ),
        Target::All => (0, 0),
    };
    let effort = Effort {
        paths,
        samples,
        seed,
    };
    let seed = node_seed(ctx.shared.settings.seed, ctx.target, sequence, Draw::Score);
    let pool = &ctx.shared.learner.inner.programs.pool;
    let scored = pool
        .run(None, move || match &*data {
            Data::Kind(data) => score::score(&program, &codec, data, effort, seed),
            Data::Seen(data) => score::score_seen(&program, &codec, data, paths),
        })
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
    answered: &Answered,
    counters: &Counters,
) -> Result<Built, Stop> {
    let prompts = match &*ctx.data {
        Data::Seen(_) => Prompts::new(&ctx.shared.domain, ctx.target).seen(),
        Data::Kind(_) => Prompts::new(&ctx.shared.domain, ctx.target),
    };
    let shown = node_seed(ctx.shared.settings.seed, ctx.target, sequence, Draw::Shown);
    let (mut messages, mut purpose) = match parent {
        None => (
            match &*ctx.data {
                Data::Kind(data) => prompts.initial(&data.shown_samples(SHOWN_INITIAL, shown)),
                Data::Seen(data) => prompts.initial_all(&data.shown_episodes(shown)),
            },
            Purpose::Initial,
        ),
        Some(p) => (
            prompts.refine_fitted(&p.source, &p.counterexamples, &p.fitted),
            Purpose::Refine,
        ),
    };
    let mut built = Built {
        source: None,
        explanation: String::new(),
        outcome: Outcome::NoCode,
        diagnostics: String::new(),
        scored: None,
        attempts: 0,
        reading: Vec::new(),
        fit: None,
    };
    let (mut reasks, mut fixes) = (0, 0);
    loop {
        let attempt = built.attempts;
        let text = exchange(
            ctx, sequence, attempt, purpose, &messages, answered, counters,
        )
        .await?;
        built.attempts += 1;
        let reading = read_reply(ctx, text.clone(), sequence, attempt).await?;
        let proposal = match reading.proposal {
            Ok(p) => p,
            Err(problem) => {
                built.outcome = problem.outcome();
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
        // In a run with `fit`, the candidate's numbers are fitted before it is scored.
        let (source, fit) = fitting::fit_candidate(ctx, &proposal.source).await?;
        built.source = Some(source.clone());
        built.fit = fit;
        built.explanation = proposal.explanation;
        built.reading = reading.changes;
        let (stage, outcome, diagnostics) = match build_and_score(ctx, &source, sequence).await? {
            Ok(scored) => {
                built.outcome = Outcome::Ok;
                built.diagnostics = String::new();
                built.scored = Some(scored);
                return Ok(built);
            }
            Err(failure) => failure,
        };
        built.outcome = outcome;
        built.diagnostics = diagnostics.clone();
        if fixes == MAX_FIXES {
            return Ok(built);
        }
        fixes += 1;
        let notes: Vec<String> = built.reading.iter().map(|c| c.to_string()).collect();
        messages = prompts.fix(&source, stage, &diagnostics, &notes);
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
    let kind = ctx.target;
    let (reader, api) = (ctx.shared.settings.reading, ctx.shared.api.clone());
    let pool = &ctx.shared.learner.inner.programs.pool;
    let reading = pool
        .run(None, move || match kind {
            Target::Kind(kind) => reader.read(&text, kind, &api),
            // A joint reply is read as submitted source is: it must define the four functions.
            Target::All => reply::read_program(&text, &ModelKind::ALL, &api),
        })
        .await
        .map_err(|e| Stop::Service(LearnError::Service(format!("reading a reply: {e}"))))?;
    ctx.shared
        .learner
        .inner
        .store
        .set_exchange_reading(
            (
                &ctx.shared.run.id,
                kind.name(),
                sequence as i64,
                attempt as i64,
            ),
            &ReadingChanges(reading.changes.clone()),
        )
        .await?;
    Ok(reading)
}

/// One exchange: the stored answer under (sequence, attempt) if there is one, else the
/// proposer's, stored before it is returned. A proposer failure is stored and ends the kind; a
/// request the token budget cannot hold is not sent.
async fn exchange(
    ctx: &KindCtx,
    sequence: usize,
    attempt: usize,
    purpose: Purpose,
    messages: &[Message],
    answered: &Answered,
    counters: &Counters,
) -> Result<String, Stop> {
    let kind = ctx.target;
    let run_id = &ctx.shared.run.id;
    let told = |purpose, tokens, latency_ms, reused, error| {
        emit(
            &ctx.shared.learner,
            LearnEvent::Exchange {
                run_id: run_id.clone(),
                kind,
                sequence,
                attempt,
                purpose,
                tokens,
                latency_ms,
                reused,
                error,
            },
        )
    };
    if let Some(row) = answered.get(&(sequence, attempt)) {
        told(row.purpose, None, row.latency_ms, true, None);
        counters.ordinal.fetch_add(1, Ordering::Relaxed);
        return Ok(row.response.clone().unwrap_or_default());
    }
    let prompt = serde_json::to_string(messages).expect("messages serialize");
    let reservations = tokio::select! {
        r = budget::reserve_all(&ctx.shared.budgets, prompt.len()) => r.ok_or_else(|| Stop::Budget(BUDGET.into()))?,
        _ = ctx.shared.token.cancelled() => return Err(Stop::Cancelled),
    };
    let ordinal = counters.ordinal.fetch_add(1, Ordering::Relaxed);
    let ask = Ask {
        target: kind,
        sequence,
        attempt,
        ordinal,
        purpose,
        messages,
        train: match &*ctx.data {
            Data::Kind(data) => &data.train,
            Data::Seen(_) => &[],
        },
    };
    let result = tokio::select! {
        r = ctx.shared.proposer.answer(ask) => r,
        _ = ctx.shared.token.cancelled() => return Err(Stop::Cancelled),
    };
    let mut row = unanswered(ctx, sequence, attempt, purpose, prompt);
    match result {
        Ok(answer) => {
            row.response = Some(answer.text.clone());
            row.model = answer.model;
            row.prompt_tokens = answer.prompt_tokens;
            row.completion_tokens = answer.completion_tokens;
            row.latency_ms = answer.latency.as_millis() as i64;
            ctx.shared.learner.inner.store.put_exchange(&row).await?;
            let spent = answer.prompt_tokens.unwrap_or(0) + answer.completion_tokens.unwrap_or(0);
            counters.tokens.fetch_add(spent, Ordering::Relaxed);
            let counted = budget::exchange_tokens(
                answer.prompt_tokens,
                answer.completion_tokens,
                row.prompt.len(),
                answer.text.len(),
            );
            for reservation in reservations {
                reservation.settle(counted);
            }
            told(purpose, Some(spent), row.latency_ms, false, None);
            Ok(answer.text)
        }
        Err(e) => {
            let message = e.to_string();
            row.error = Some(message.clone());
            ctx.shared.learner.inner.store.put_exchange(&row).await?;
            told(purpose, None, 0, false, Some(message.clone()));
            Err(Stop::Failed(format!(
                "node {sequence}, exchange {attempt}: {message}"
            )))
        }
    }
}

/// Exchange (`sequence`, `attempt`) of the kind's tree as stored before its answer is known.
fn unanswered(
    ctx: &KindCtx,
    sequence: usize,
    attempt: usize,
    purpose: Purpose,
    prompt: String,
) -> ExchangeRow {
    ExchangeRow {
        run_id: ctx.shared.run.id.clone(),
        kind: ctx.target.name().into(),
        sequence: sequence as i64,
        attempt: attempt as i64,
        purpose,
        prompt,
        response: None,
        error: None,
        proposer: ctx.shared.proposer.label(),
        model: String::new(),
        prompt_tokens: None,
        completion_tokens: None,
        latency_ms: 0,
        created_at: String::new(),
        reading: ReadingChanges::default(),
    }
}

/// A stored node's fitted values beside the LLM's, one line a site (none without a fit).
fn fitted_lines(row: &NodeRow) -> Result<Vec<String>, StoreError> {
    let Some(text) = &row.fit else {
        return Ok(Vec::new());
    };
    let key = format!("{} {} {}", row.run_id, row.kind, row.sequence);
    let report: FitReport = json_column("learning_nodes", &key, "fit", text)?;
    Ok(report.site_lines())
}
