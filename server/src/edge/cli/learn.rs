//! `learn` (a learning run over a dataset file, with progress lines), `tree` (a run's
//! candidate trees) and `bench learning` (one refinement step without the LLM's latency).
//!
//! Runs are stored in the data folder's SQLite store under the local user, so `tree`, a later
//! `learn --resume RUN` and the service all see them.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context};
use clap::Args;
use guest_sdk::ModelKind;

use super::{print_json, read_file, DomainArg};
use crate::app::learn::continuation::KeepLearning;
use crate::app::learn::views::NodeView;
use crate::app::learn::RunState;
use crate::app::learn::{LearnEvent, Learner, ProposerSpec, RunRequest, RunSummary};
use crate::domain::dataset;
use crate::domain::registry::Registry;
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
    #[arg(long = "data")]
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
    /// Print the run's summary as one JSON object on stdout (progress goes to stderr).
    #[arg(long)]
    json: bool,
    /// The data folder (SQLite store and caches).
    #[arg(long = "data-dir", env = "POMDP_CODER_DATA", default_value = "./data")]
    data_dir: PathBuf,
}

/// `pomdp-coder tree`.
#[derive(Args)]
pub struct TreeArgs {
    /// The run's id.
    #[arg(value_name = "RUN_ID", required_unless_present = "run")]
    run_id: Option<String>,
    /// The run's id (same as the positional argument).
    #[arg(long)]
    run: Option<String>,
    /// Print the nodes as JSON.
    #[arg(long)]
    json: bool,
    /// The data folder.
    #[arg(
        long = "data",
        alias = "data-dir",
        env = "POMDP_CODER_DATA",
        default_value = "./data"
    )]
    data: PathBuf,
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
fn learner(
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
        let store = Store::open(&config.data_dir).await?;
        let user = store.ensure_user(LOCAL_USER).await?;
        let learner = learner(store.clone(), &registry, &programs)?;
        let run_id = match &args.resume {
            Some(id) => {
                store.run(&user.id, id).await?.ok_or_else(|| {
                    anyhow!("no learning run {id} in {}", config.data_dir.display())
                })?;
                id.clone()
            }
            None => {
                let proposer = parse_proposer(&args.proposer)?;
                if let (Some(from), false) = (
                    &args.continue_from,
                    matches!(proposer, ProposerSpec::Replay(_)),
                ) {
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
                    let run = learner.keep_learning(&user.id, turn).await?;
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
                    run.id
                } else {
                    let dataset_id = match &proposer {
                        ProposerSpec::Replay(_) => None,
                        _ => {
                            let domain = named.clone().ok_or_else(|| {
                                anyhow!("name a domain with --domain NAME or --domain-dir PATH")
                            })?;
                            let path = args.dataset.clone().unwrap_or_else(|| domain.demos_path());
                            let text = read_file(&path, "dataset")?;
                            let episodes = dataset::parse_jsonl(&text)
                                .map_err(|e| anyhow!("{}: {e}", path.display()))?;
                            let row = store
                                .create_dataset(
                                    &user.id,
                                    domain.name(),
                                    &path.display().to_string(),
                                    &episodes,
                                    "upload",
                                )
                                .await?;
                            Some(row.id)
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
                    };
                    learner.create_run(&user.id, request).await?.id
                }
            }
        };
        let run = store
            .run(&user.id, &run_id)
            .await?
            .ok_or_else(|| anyhow!("the run vanished"))?;
        let line = format!(
            "run {run_id}: domain {}, kinds {}, proposer {}",
            run.domain, run.kinds, run.proposer_label
        );
        progress(args.json, &line);
        let mut events = learner.subscribe();
        let json = args.json;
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
        let summary = learner.drive(&run_id).await;
        // Let the printer catch up, then stop it.
        tokio::time::sleep(Duration::from_millis(50)).await;
        printer.abort();
        let summary = summary?;
        if args.json {
            print_json(&serde_json::to_value(&summary)?);
        } else {
            print_summary(&summary);
        }
        succeeded(summary).map(|_| ())
    })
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
    json: bool,
) -> anyhow::Result<RunSummary> {
    let store = Store::open(&config.data_dir).await?;
    let user = store.ensure_user(LOCAL_USER).await?;
    let learner = learner(store, registry, programs)?;
    let episodes = std::slice::from_ref(episode);
    let run = learner
        .keep_learning(&user.id, KeepLearning::after(run_id, episodes, "online"))
        .await?;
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

fn pct(v: Option<f64>) -> String {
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
            "[{kind}] node {sequence}{}: {outcome}, coverage {} (train {}, test {}); best train {} test {}; iteration {iteration}/{budget}; {tokens} tokens",
            parent.map(|p| format!(" (refines {p})")).unwrap_or_else(|| " (fresh)".into()),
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

fn print_summary(s: &RunSummary) {
    println!(
        "run {} {} ({}){}",
        s.id,
        state_name(s.state),
        s.proposer_label,
        s.model_set_id
            .as_ref()
            .map(|m| format!(", model set {m}"))
            .unwrap_or_default()
    );
    for (kind, k) in &s.kinds {
        println!(
            "  {kind}: {}, best node {}, coverage {} (train {}, test {}), {} nodes, {} exchanges, {} tokens",
            state_name(k.state),
            k.best_node.map(|b| b.to_string()).unwrap_or_else(|| "-".into()),
            pct(k.coverage),
            pct(k.train_coverage),
            pct(k.test_coverage),
            k.nodes,
            k.llm_calls,
            k.tokens
        );
    }
}

/// Runs `tree`.
pub fn tree(args: TreeArgs) -> anyhow::Result<()> {
    let run_id = args
        .run
        .or(args.run_id)
        .ok_or_else(|| anyhow!("name the run: pomdp-coder tree RUN_ID"))?;
    let rt = super::runtime()?;
    rt.block_on(async {
        let store = Store::open(&args.data).await?;
        let user = store.ensure_user(LOCAL_USER).await?;
        let config = Config::new(args.data.clone());
        let registry = Arc::new(config.registry());
        let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
        let learner = learner(store.clone(), &registry, &programs)?;
        let summary = learner
            .status(&user.id, &run_id)
            .await?
            .ok_or_else(|| anyhow!("no learning run {run_id} in {}", args.data.display()))?;
        let nodes = learner.nodes(&user.id, &run_id).await?.unwrap_or_default();
        if args.json {
            print_json(&serde_json::json!({ "run": summary, "nodes": nodes }));
            return Ok(());
        }
        println!(
            "run {} {} ({}), domain {}",
            summary.id,
            state_name(summary.state),
            summary.proposer_label,
            summary.domain
        );
        for (kind, k) in &summary.kinds {
            println!(
                "{kind}: {}{}",
                state_name(k.state),
                k.best_node
                    .map(|b| format!(", best node {b}"))
                    .unwrap_or_default()
            );
            let kind_nodes: Vec<&NodeView> =
                nodes.iter().filter(|n| n.kind == kind.name()).collect();
            print_subtree(&kind_nodes, None, 1, k.best_node);
        }
        Ok(())
    })
}

/// A state's name, as the API spells it.
fn state_name(state: RunState) -> String {
    serde_json::to_value(state)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

fn print_subtree(nodes: &[&NodeView], parent: Option<i64>, depth: usize, best: Option<usize>) {
    for n in nodes.iter().filter(|n| n.parent == parent) {
        let explanation = n
            .explanation
            .lines()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("")
            .trim();
        let mut explanation: String = explanation.chars().take(80).collect();
        if explanation.is_empty() && n.outcome != crate::guest::builder::Outcome::Ok {
            explanation = n.diagnostics.lines().next().unwrap_or("").to_string();
        }
        println!(
            "{}#{} {}parent {}: {}, coverage {} (train {}, test {}), Beta({:.1}, {:.1}), {} exchanges  {}",
            "  ".repeat(depth),
            n.sequence,
            if best == Some(n.sequence as usize) { "[best] " } else { "" },
            n.parent.map(|p| format!("#{p}")).unwrap_or_else(|| "-".into()),
            n.outcome,
            pct(n.coverage),
            pct(n.train_coverage),
            pct(n.test_coverage),
            n.alpha,
            n.beta,
            n.attempts,
            explanation
        );
        for change in &n.reading {
            println!("{}    read: {change}", "  ".repeat(depth));
        }
        print_subtree(nodes, Some(n.sequence), depth + 1, best);
    }
}

/// `pomdp-coder bench learning`: the steps of one refinement of a domain's model (Tiger's
/// observation model by default), the LLM's answer given (render the prompt, parse the reply,
/// validate and compile cold, score on the demos, store the exchange and the node), `steps`
/// times with distinct candidates. The parent and the candidates are the domain's oracle (the
/// candidates each with a distinct comment, so that each compiles cold).
pub fn bench_learning(
    data_dir: PathBuf,
    domain: &DomainArg,
    kind: Option<ModelKind>,
    steps: usize,
    json: bool,
) -> anyhow::Result<()> {
    use crate::app::learn::prompts::Prompts;
    use crate::app::learn::score::{self, KindData};
    use crate::store::learning::{ExchangeRow, NewRun, NodeRow};

    let config = Config::new(data_dir);
    let rt = super::runtime()?;
    let registry = config.registry();
    let domain = match domain.given() {
        true => domain.resolve(&registry, &config, &rt)?,
        false => registry.builtin("tiger")?,
    };
    let programs = ProgramBuilder::new(&config.guest())?;
    let kind = kind.unwrap_or(if domain.spec.kinds.contains(&ModelKind::Observation) {
        ModelKind::Observation
    } else {
        domain.spec.kinds[0]
    });
    let oracle = read_file(&domain.oracle_path(), "oracle")?;
    let episodes = dataset::parse_jsonl(&read_file(&domain.demos_path(), "demos")?)?;
    rt.block_on(async {
        let store = Store::open(&config.data_dir.join("bench-learning")).await?;
        let user = store.ensure_user(LOCAL_USER).await?;
        let ds = store
            .create_dataset(&user.id, domain.name(), "bench", &episodes, "demos")
            .await?;
        let settings = serde_json::json!({"budget": steps, "smoothing": 25.0, "seed": 0, "proposer": "tabular", "refines": true}).to_string();
        let run = store
            .create_run(NewRun {
                user_id: &user.id,
                dataset_id: &ds.id,
                episodes: episodes.len() as i64,
                domain: domain.name(),
                kinds: &[kind.name().to_string()],
                proposer: "bench",
                proposer_label: "bench",
                settings: &settings,
                max_active: None,
            })
            .await?;
        let codec = programs.codec(&domain.api).await?;
        let wire = {
            let mut c = codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
            dataset::encode(&mut c, &episodes, &[])?
        };
        let data = KindData::new(kind, dataset::samples(kind, &wire), episodes.clone());
        let effort = crate::guest::outcomes::Effort {
            paths: config.limits.enumeration_paths,
            samples: domain.samples_for(kind) as u32,
            seed: 0,
        };
        let parent = oracle.clone();
        let built = programs.build(&domain.api, &parent, &[kind]).await?;
        let parent_program = built.program.map_err(|f| anyhow!("{}", f.diagnostics()))?;
        let parent_scored = score::score(&parent_program, &codec, &data, effort, 0)?;
        let nonce = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let api = crate::guest::source::reply::Api::of(&domain.api.source);
        let mut totals = Vec::new();
        let mut stages: [Vec<Duration>; 5] = Default::default();
        for i in 0..steps {
            let start = Instant::now();
            let prompts = Prompts::new(&domain, kind);
            let messages = prompts.refine(&parent, &parent_scored.counterexamples);
            let t_render = start.elapsed();
            let reply = format!(
                "The model, as the data shows it.\n\n```rust\n// candidate {nonce}-{i}\n{oracle}```\n"
            );
            let t0 = Instant::now();
            let proposal = crate::guest::source::reply::read(&reply, kind, &api)
                .proposal
                .map_err(|e| anyhow!("{e}"))?;
            let t_parse = t0.elapsed();
            let t0 = Instant::now();
            let built = programs.build(&domain.api, &proposal.source, &[kind]).await?;
            if built.source != "compiled" {
                return Err(anyhow!("the candidate was not compiled cold ({})", built.source));
            }
            let program = built.program.map_err(|f| anyhow!("{}", f.diagnostics()))?;
            let t_compile = t0.elapsed();
            let t0 = Instant::now();
            let scored = score::score(&program, &codec, &data, effort, i as u64)?;
            let t_score = t0.elapsed();
            let t0 = Instant::now();
            store
                .put_exchange(&ExchangeRow {
                    run_id: run.id.clone(),
                    kind: kind.name().into(),
                    sequence: i as i64,
                    attempt: 0,
                    purpose: "refine".into(),
                    prompt: serde_json::to_string(&messages)?,
                    response: Some(reply.clone()),
                    error: None,
                    proposer: "bench".into(),
                    model: "bench".into(),
                    prompt_tokens: None,
                    completion_tokens: None,
                    latency_ms: 0,
                    created_at: String::new(),
                    reading: Default::default(),
                })
                .await?;
            store
                .insert_node(
                    &NodeRow {
                        run_id: run.id.clone(),
                        kind: kind.name().into(),
                        sequence: i as i64,
                        parent: None,
                        source: Some(proposal.source.clone()),
                        explanation: proposal.explanation.clone(),
                        outcome: "ok".into(),
                        diagnostics: String::new(),
                        coverage: scored.score.coverage,
                        train_coverage: scored.score.train_coverage,
                        test_coverage: scored.score.test_coverage,
                        test_log_likelihood: scored.score.test_log_likelihood,
                        exact: scored.exact,
                        alpha: 26.0,
                        beta: 1.0,
                        counterexamples: serde_json::to_string(&scored.counterexamples)?,
                        attempts: 1,
                        carried: false,
                        created_at: String::new(),
                        reading: Default::default(),
                    },
                    None,
                )
                .await?;
            let t_store = t0.elapsed();
            totals.push(start.elapsed());
            for (s, t) in stages
                .iter_mut()
                .zip([t_render, t_parse, t_compile, t_score, t_store])
            {
                s.push(t);
            }
        }
        let ms = |d: Duration| d.as_secs_f64() * 1000.0;
        let median = |v: &[Duration]| {
            let mut v = v.to_vec();
            v.sort();
            v.get(v.len() / 2).copied().unwrap_or_default()
        };
        let names = ["render_prompt", "parse_reply", "validate_compile_cold", "score", "store"];
        let mut stage_json = serde_json::Map::new();
        for (name, s) in names.iter().zip(&stages) {
            stage_json.insert(format!("{name}_ms"), serde_json::json!(ms(median(s))));
        }
        let value = serde_json::json!({
            "steps": steps,
            "median_ms": ms(median(&totals)),
            "max_ms": ms(totals.iter().copied().max().unwrap_or_default()),
            "stages_median": stage_json,
            "target_ms": 2000.0,
        });
        if json {
            print_json(&value);
        } else {
            println!(
                "one refinement step ({} {kind}, cold compile, LLM latency excluded): median {:.0} ms, max {:.0} ms over {steps} steps (target < 2000 ms)",
                domain.name(),
                ms(median(&totals)),
                ms(totals.iter().copied().max().unwrap_or_default())
            );
            for (name, s) in names.iter().zip(&stages) {
                println!("  {name}: {:.2} ms (median)", ms(median(s)));
            }
        }
        Ok::<_, anyhow::Error>(())
    })
    .context("bench learning")
}
