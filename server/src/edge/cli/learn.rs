//! `pomdp-coder learn`: a learning run over a dataset file, with progress lines (and, for
//! `episode --relearn`, one turn of learning again from a new episode).
//!
//! Runs are stored in the data folder's SQLite store under the local user, so `tree`, a later
//! `learn --resume RUN` and the service all see them.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use anyhow::anyhow;
use clap::Args;
use guest_sdk::ModelKind;

use super::{print_json, read_file, DomainArg};
use crate::app::learn::continuation::KeepLearning;
use crate::app::learn::RunState;
use crate::app::learn::{LearnEvent, Learner, ProposerSpec, RunRequest, RunSummary};
use crate::domain::dataset;
use crate::domain::registry::Registry;
use crate::domain::Domain;
use crate::edge::config::Config;
use crate::guest::builder::ProgramBuilder;
use crate::llm::{ChatClient, LlmConfig};
use crate::store::users::LOCAL_USER;
use crate::store::Store;

/// `pomdp-coder learn`.
#[derive(Args)]
pub struct LearnArgs {
    /// The domain (not needed with `--resume`, `--continue` or `--proposer replay:RUN_ID`,
    /// unless it is a folder: then name it again with `--domain-dir`).
    #[command(flatten)]
    domain: DomainArg,
    /// The dataset (JSON lines of episodes); the domain's demos.jsonl by default.
    #[arg(long = "dataset", value_name = "FILE")]
    dataset: Option<PathBuf>,
    /// A kind to learn (repeatable), or `all`; the domain's kinds by default.
    #[arg(long = "kind", alias = "kinds", value_delimiter = ',')]
    kinds: Vec<String>,
    /// `openai` (LLM_BASE_URL, LLM_MODEL, LLM_API_KEY), `tabular`, `scripted:FILE` or
    /// `replay:RUN_ID`.
    #[arg(long, default_value = "openai")]
    proposer: String,
    /// M, the most refinements per kind.
    #[arg(long)]
    budget: Option<usize>,
    /// C, the Thompson smoothing constant.
    #[arg(long)]
    smoothing: Option<f64>,
    #[arg(long)]
    seed: Option<u64>,
    /// Online learning: start from this earlier run's trees, re-scored; `--data FILE` then adds
    /// its episodes to that run's dataset (without it, the dataset as it is now is used).
    #[arg(long = "continue", value_name = "RUN_ID", conflicts_with = "resume")]
    continue_from: Option<String>,
    /// Resume (or re-drive) a stored run instead of starting one.
    #[arg(long, conflicts_with_all = ["dataset", "kinds", "budget", "smoothing", "seed"])]
    resume: Option<String>,
    /// The dataset holds what the agent saw (`{action, observation, reward, done}` steps; a
    /// full file's states are dropped): the four kinds are learned jointly, scored by their
    /// evidence.
    #[arg(long, conflicts_with_all = ["resume", "continue_from"])]
    observation_only: bool,
    /// With `--observation-only`: the probability a step a candidate cannot explain counts, in
    /// (0, 1) (default: none, the candidate's reward is then 0).
    #[arg(long)]
    floor: Option<f64>,
    /// With `--observation-only`: learn only the kinds named by `--kind`, each in its own
    /// tree, the others taken from this model set (an id) or `oracle`.
    #[arg(long, value_name = "MODEL_SET_ID|oracle")]
    given: Option<crate::guest::modelset::Models>,
    /// Candidates of a kind in flight at once (default 1, the paper's sequential loop).
    #[arg(long)]
    parallel: Option<usize>,
    /// The most tokens (prompt and completion) the run may spend; with `--resume`, the new
    /// budget of a run that exhausted its own.
    #[arg(long)]
    max_tokens: Option<i64>,
    /// Fit every candidate that compiles before it is scored: its probabilities set to the
    /// training data's maximum-likelihood values (off by default: the paper's method).
    #[arg(long, conflicts_with = "resume")]
    fit: bool,
    /// Print the run's summary as one JSON object on stdout (progress goes to stderr).
    #[arg(long)]
    json: bool,
    /// The data folder (SQLite store and caches).
    #[arg(
        long = "data",
        alias = "data-dir",
        env = "POMDP_CODER_DATA",
        default_value = "./data",
        value_parser = super::data_folder
    )]
    data_dir: PathBuf,
}

fn parse_proposer(text: &str) -> anyhow::Result<ProposerSpec> {
    Ok(match text.split_once(':') {
        None if text == "openai" => ProposerSpec::Openai,
        None if text == "tabular" => ProposerSpec::Tabular,
        Some(("scripted", file)) => {
            let text = read_file(&PathBuf::from(file), "script")?;
            crate::llm::Script::parse(&text).map_err(|e| anyhow!("{file}: {e}"))?;
            ProposerSpec::Scripted(text)
        }
        Some(("replay", run)) => ProposerSpec::Replay(run.to_string()),
        _ => {
            return Err(anyhow!(
                "unknown proposer `{text}` (openai, tabular, scripted:FILE or replay:RUN_ID)"
            ))
        }
    })
}

fn parse_kinds(names: &[String]) -> anyhow::Result<Option<Vec<ModelKind>>> {
    if names.is_empty() || names.iter().any(|n| n == "all") {
        return Ok(None);
    }
    names
        .iter()
        .map(|n| super::parse_kind(n).map_err(|e| anyhow!(e)))
        .collect::<anyhow::Result<Vec<_>>>()
        .map(Some)
}

/// A learner over the local store, finding domains in `registry` (where the command's
/// `--domain-dir` folder is attached).
pub(super) fn learner(
    store: Store,
    registry: &Arc<Registry>,
    programs: &Arc<ProgramBuilder>,
) -> anyhow::Result<Learner> {
    let llm = match LlmConfig::from_env() {
        Some(c) => Some(Arc::new(ChatClient::new(c).map_err(|e| anyhow!("{e}"))?)),
        None => None,
    };
    Ok(Learner::new(store, programs.clone(), registry.clone(), llm))
}

/// Runs `learn`.
pub fn learn(args: LearnArgs) -> anyhow::Result<()> {
    let config = Config::new(args.data_dir.clone());
    let rt = super::runtime()?;
    let registry = Arc::new(config.registry());
    let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
    // A folder is attached first, so that the run finds it by name while it learns.
    let named = match args.domain.given() {
        true => Some(args.domain.resolve(&registry, &config, &rt)?),
        false => None,
    };
    rt.block_on(async {
        let store = config.open_store().await?;
        let user = store.ensure_user(LOCAL_USER).await?;
        let learner = learner(store.clone(), &registry, &programs)?;
        let run_id = match &args.resume {
            Some(id) => resume_run(&args, &config, &learner, &store, &user.id, id).await?,
            None => start_run(&args, named, &learner, &store, &user.id).await?,
        };
        let summary = drive_with_progress(&learner, &store, &user.id, &run_id, args.json).await?;
        if args.json {
            print_json(&serde_json::to_value(&summary)?);
        } else {
            print_summary(&summary);
        }
        succeeded(summary).map(|_| ())
    })
}

/// `--resume RUN`: the stored run `id`, its token budget raised first if it stopped at it (or
/// a new one given).
async fn resume_run(
    args: &LearnArgs,
    config: &Config,
    learner: &Learner,
    store: &Store,
    user_id: &str,
    id: &str,
) -> anyhow::Result<String> {
    let run = store
        .run(user_id, id)
        .await?
        .ok_or_else(|| anyhow!("no learning run {id} in {}", config.data_dir.display()))?;
    // A run stopped at its budget goes on with the larger one given.
    if run.state == RunState::BudgetExhausted || args.max_tokens.is_some() {
        learner
            .resume_with(user_id, id, args.max_tokens, None)
            .await?;
    }
    Ok(id.to_string())
}

/// A new run, as the arguments say: learning again from an earlier run's trees (`--continue`),
/// or from a dataset uploaded from the file (none for a replay, which takes its run's).
async fn start_run(
    args: &LearnArgs,
    named: Option<Arc<Domain>>,
    learner: &Learner,
    store: &Store,
    user_id: &str,
) -> anyhow::Result<String> {
    let proposer = parse_proposer(&args.proposer)?;
    if let (Some(from), false) = (
        &args.continue_from,
        matches!(proposer, ProposerSpec::Replay(_)),
    ) {
        return continue_run(args, proposer, from, learner, user_id).await;
    }
    let dataset_id = match &proposer {
        ProposerSpec::Replay(_) => None,
        _ => {
            let domain = named
                .ok_or_else(|| anyhow!("name a domain with --domain NAME or --domain-dir PATH"))?;
            Some(upload_dataset(args, &domain, store, user_id).await?)
        }
    };
    let request = RunRequest {
        dataset_id,
        kinds: parse_kinds(&args.kinds)?,
        proposer,
        budget: args.budget,
        smoothing: args.smoothing,
        seed: args.seed,
        continue_from: args.continue_from.clone(),
        record: None,
        floor: args.floor,
        given: args.given.clone(),
        parallel: args.parallel,
        max_tokens: args.max_tokens,
        fit: args.fit.then_some(true),
    };
    Ok(learner.create_run(user_id, request).await?.id)
}

/// `--continue RUN`: learning again from run `from`'s trees, with the new episodes of the
/// dataset file (if one is named) added to its dataset.
async fn continue_run(
    args: &LearnArgs,
    proposer: ProposerSpec,
    from: &str,
    learner: &Learner,
    user_id: &str,
) -> anyhow::Result<String> {
    // Learning again from new episodes (the file's, if one is named).
    let episodes = match &args.dataset {
        Some(path) => dataset::parse_jsonl(&read_file(path, "dataset")?)
            .map_err(|e| anyhow!("{}: {e}", path.display()))?,
        None => Vec::new(),
    };
    let turn = KeepLearning {
        proposer: Some(proposer),
        kinds: parse_kinds(&args.kinds)?,
        budget: args.budget,
        smoothing: args.smoothing,
        seed: args.seed,
        ..KeepLearning::after(from, &episodes, "upload")
    };
    let run = learner.keep_learning(user_id, turn).await?;
    if !episodes.is_empty() {
        progress(
            args.json,
            &format!(
                "added {} episodes to dataset {}",
                episodes.len(),
                run.dataset_id
            ),
        );
    }
    Ok(run.id)
}

/// Stores the dataset file (the domain's demonstrations by default) as a dataset of `domain`:
/// full episodes, or with `--observation-only` what the agent saw. Its id.
async fn upload_dataset(
    args: &LearnArgs,
    domain: &Domain,
    store: &Store,
    user_id: &str,
) -> anyhow::Result<String> {
    let path = args.dataset.clone().unwrap_or_else(|| domain.demos_path());
    let text = read_file(&path, "dataset")?;
    let name = path.display().to_string();
    let row = if args.observation_only {
        let (episodes, _) = crate::domain::observed::parse_jsonl(&text)
            .map_err(|e| anyhow!("{}: {e}", path.display()))?;
        let seen: Vec<Vec<_>> = episodes
            .into_iter()
            .map(|e| {
                e.into_iter()
                    .map(crate::domain::observed::ObservedStep::without_states)
                    .collect()
            })
            .collect();
        store
            .create_observed_dataset(user_id, domain.name(), &name, &seen, "upload")
            .await?
    } else {
        let episodes =
            dataset::parse_jsonl(&text).map_err(|e| anyhow!("{}: {e}", path.display()))?;
        store
            .create_dataset(user_id, domain.name(), &name, &episodes, "upload")
            .await?
    };
    Ok(row.id)
}

/// Drives run `run_id` to its end, printing a line naming it and one per event as it goes:
/// its summary.
async fn drive_with_progress(
    learner: &Learner,
    store: &Store,
    user_id: &str,
    run_id: &str,
    json: bool,
) -> anyhow::Result<RunSummary> {
    let run = store
        .run(user_id, run_id)
        .await?
        .ok_or_else(|| anyhow!("the run vanished"))?;
    let line = format!(
        "run {run_id}: domain {}, kinds {}, proposer {}",
        run.domain,
        serde_json::to_string(&run.kinds).expect("targets serialize"),
        run.proposer_label
    );
    progress(json, &line);
    let mut events = learner.subscribe();
    let printer = tokio::spawn(async move {
        loop {
            match events.recv().await {
                Ok(event) => {
                    if let Some(line) = event_line(&event) {
                        progress(json, &line);
                    }
                }
                Err(tokio::sync::broadcast::error::RecvError::Lagged(_)) => continue,
                Err(_) => break,
            }
        }
    });
    let summary = learner.drive(run_id).await;
    // Let the printer catch up, then stop it.
    tokio::time::sleep(Duration::from_millis(50)).await;
    printer.abort();
    Ok(summary?)
}

/// `summary`, if its run succeeded; else why it did not, as an error.
fn succeeded(summary: RunSummary) -> anyhow::Result<RunSummary> {
    match summary.state {
        RunState::Succeeded => Ok(summary),
        state => Err(anyhow!(
            "run {} {}: {}",
            summary.id,
            serde_json::to_value(state)?.as_str().unwrap_or("?"),
            summary.error.clone().unwrap_or_default()
        )),
    }
}

/// One turn of the paper's outer loop: adds `episode` to the dataset of the local user's run
/// `run_id` and learns again from that run's trees, with its proposer, kinds and settings (as
/// `learn --continue` does). The new run's summary, once it succeeded.
pub(crate) async fn relearn(
    config: &Config,
    registry: &Arc<Registry>,
    programs: &Arc<ProgramBuilder>,
    run_id: &str,
    episode: &dataset::Episode,
    parallel: Option<usize>,
    json: bool,
) -> anyhow::Result<RunSummary> {
    let store = config.open_store().await?;
    let user = store.ensure_user(LOCAL_USER).await?;
    let learner = learner(store, registry, programs)?;
    let episodes = std::slice::from_ref(episode);
    let turn = KeepLearning {
        parallel,
        ..KeepLearning::after(run_id, episodes, "online")
    };
    let run = learner.keep_learning(&user.id, turn).await?;
    progress(
        json,
        &format!(
            "added the episode to dataset {}; run {}: learning again from run {run_id}",
            run.dataset_id, run.id
        ),
    );
    succeeded(learner.drive(&run.id).await?)
}

/// A progress line: on stdout, or on stderr when stdout carries the JSON (a closed pipe is
/// not an error worth a panic).
fn progress(json: bool, line: &str) {
    use std::io::Write;
    let _ = if json {
        writeln!(std::io::stderr(), "{line}")
    } else {
        writeln!(std::io::stdout(), "{line}")
    };
}

pub(super) fn pct(v: Option<f64>) -> String {
    v.map(|c| format!("{:.3}", c)).unwrap_or_else(|| "-".into())
}

fn event_line(event: &LearnEvent) -> Option<String> {
    Some(match event {
        LearnEvent::Run { state, error, .. } => match error {
            Some(e) => format!("run {state}: {e}"),
            None => format!("run {state}"),
        },
        LearnEvent::Exchange {
            kind,
            sequence,
            attempt,
            purpose,
            tokens,
            latency_ms,
            reused,
            error,
            ..
        } => {
            let what = match (error, reused) {
                (Some(e), _) => format!("failed: {e}"),
                (None, true) => "answered before (stored)".into(),
                (None, false) => format!(
                    "answered in {latency_ms} ms{}",
                    tokens
                        .filter(|t| *t > 0)
                        .map(|t| format!(", {t} tokens"))
                        .unwrap_or_default()
                ),
            };
            format!("[{kind}] node {sequence} exchange {attempt} ({purpose}): {what}")
        }
        LearnEvent::Node {
            kind,
            sequence,
            parent,
            outcome,
            coverage,
            train_coverage,
            test_coverage,
            best_train_coverage,
            best_test_coverage,
            iteration,
            budget,
            tokens,
            ..
        } => format!(
            "[{kind}] node {sequence}{}: {outcome}, {} {} (train {}, test {}); best train {} test {}; iteration {iteration}/{budget}; {tokens} tokens",
            parent.map(|p| format!(" (refines {p})")).unwrap_or_else(|| " (fresh)".into()),
            score_name(*kind),
            pct(*coverage),
            pct(*train_coverage),
            pct(*test_coverage),
            pct(*best_train_coverage),
            pct(*best_test_coverage),
        ),
        LearnEvent::Kind {
            kind,
            state,
            best_node,
            error,
            ..
        } => format!(
            "[{kind}] {state}{}{}",
            best_node.map(|b| format!(", best node {b}")).unwrap_or_default(),
            error.as_ref().map(|e| format!(": {e}")).unwrap_or_default()
        ),
    })
}

/// What a tree's score is called: a kind's coverage, or the joint tree's mean predictive
/// probability (the geometric mean over the steps of what the candidate gave them).
fn score_name(target: crate::logic::tree::Target) -> &'static str {
    match target {
        crate::logic::tree::Target::All => "mean predictive",
        crate::logic::tree::Target::Kind(_) => "coverage",
    }
}

fn print_summary(s: &RunSummary) {
    println!(
        "run {} {} ({}){}",
        s.id,
        RunState::as_str(s.state),
        s.proposer_label,
        s.model_set_id
            .as_ref()
            .map(|m| format!(", model set {m}"))
            .unwrap_or_default()
    );
    for (kind, k) in &s.kinds {
        println!(
            "  {kind}: {}, best node {}, {} {} (train {}, test {}), {} nodes, {} exchanges, {} tokens",
            RunState::as_str(k.state),
            k.best_node.map(|b| b.to_string()).unwrap_or_else(|| "-".into()),
            score_name(*kind),
            pct(k.coverage),
            pct(k.train_coverage),
            pct(k.test_coverage),
            k.nodes,
            k.llm_calls,
            k.tokens
        );
    }
    let u = &s.usage;
    println!(
        "  tokens: {} ({} prompt, {} completion){}{}",
        u.tokens,
        u.prompt_tokens,
        u.completion_tokens,
        s.settings
            .max_tokens
            .map(|m| format!(" of a budget of {m}"))
            .unwrap_or_default(),
        u.cost
            .map(|c| format!(", cost {c:.4} at LLM_PRICE_PROMPT/LLM_PRICE_COMPLETION"))
            .unwrap_or_default()
    );
}
