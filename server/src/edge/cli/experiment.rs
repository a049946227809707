//! `pomdp-coder experiment`: the paper's experiments from the command line, a thin door onto
//! `experiments::Experiments` (the same use case `POST /v1/experiments` calls).
//!
//! It parses the flags into an `ExperimentRequest`, stores the experiment under the local user
//! in the data folder, drives it with a live progress bar on stderr (plain lines when stderr is
//! not a terminal), writes every output file into `--out`, and prints the summary (`--json`: as
//! one JSON object on stdout). `--resume ID` goes on with a stored experiment.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use anyhow::anyhow;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use super::{print_json, read_file};
use crate::app::experiments::results::SummaryRow;
use crate::app::experiments::{
    CellState, ExperimentError, ExperimentEvent, ExperimentRequest, ExperimentStatus, Experiments,
    ProposerChoice,
};
use crate::app::learn::{Learner, RunState};
use crate::domain::Domain;
use crate::edge::config::Config;
use crate::guest::builder::ProgramBuilder;
use crate::llm::{ChatClient, LlmConfig};
use crate::store::users::LOCAL_USER;
use crate::store::Store;

/// `pomdp-coder experiment`.
#[derive(Args)]
pub struct ExperimentArgs {
    /// Domains, comma-separated: built-in names or the local user's registered domains.
    #[arg(long, value_delimiter = ',')]
    domains: Vec<String>,
    /// A domain folder of your own (repeatable); its domain joins `--domains`.
    #[arg(long = "domain-dir")]
    domain_dirs: Vec<PathBuf>,
    /// Methods, comma-separated: oracle, random, behavior-cloning, tabular, direct-llm, ours,
    /// ours-offline, ours-online, uniform-prior; or `all` (the default) or `llm-free`.
    #[arg(long, value_delimiter = ',')]
    methods: Vec<String>,
    /// Learning seeds 0 to N − 1 (default 5).
    #[arg(long)]
    seeds: Option<usize>,
    /// Episodes per seed (default 10).
    #[arg(long)]
    episodes: Option<usize>,
    /// Who answers the methods that ask: `openai` (LLM_BASE_URL, LLM_MODEL, LLM_API_KEY),
    /// `replay:EXPERIMENT` or `scripted:FILE`.
    #[arg(long)]
    proposer: Option<String>,
    /// Particles for the belief and each planner expansion (each domain's by default).
    #[arg(long)]
    particles: Option<usize>,
    /// The planner's budget of expansions (each domain's by default).
    #[arg(long)]
    expansions: Option<usize>,
    /// M, the most refinements per kind in each learning run.
    #[arg(long)]
    budget: Option<usize>,
    /// C, the Thompson smoothing constant.
    #[arg(long)]
    smoothing: Option<f64>,
    /// Cells working on the CPU at once (default: the number of cores); a cell waiting on the
    /// LLM holds none.
    #[arg(long)]
    jobs: Option<usize>,
    /// Candidates of a kind in flight at once in each learning run (default 1).
    #[arg(long)]
    parallel: Option<usize>,
    /// The most tokens the experiment's LLM requests may spend together; with `--resume`, the
    /// new budget of an experiment that stopped at its own.
    #[arg(long)]
    max_tokens: Option<i64>,

    /// Demonstrations to record of a domain whose folder has no demos.jsonl (default 10, with
    /// its expert.rs, else its planner on the true state).
    #[arg(long)]
    demos: Option<usize>,
    /// Where the output files go (default `results/EXPERIMENT_ID`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the status and summary as one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Go on with a stored experiment (after a stop or a kill) instead of starting one.
    #[arg(long, value_name = "ID", conflicts_with_all = [
        "domains", "domain_dirs", "methods", "seeds", "episodes", "proposer", "particles",
        "expansions", "budget", "smoothing", "demos"
    ])]
    resume: Option<String>,
    /// The data folder (SQLite store and caches).
    #[arg(
        long = "data",
        alias = "data-dir",
        env = "POMDP_CODER_DATA",
        default_value = "./data"
    )]
    data: PathBuf,
    /// On a PostgreSQL database (`POMDP_CODER_DATABASE_URL`), queue the cells for workers
    /// (`pomdp-coder worker`) and exit, printing the experiment's id; `--resume ID` later
    /// writes its outputs.
    #[arg(long)]
    queue_only: bool,
}

/// What `--json` prints.
#[derive(Serialize)]
struct JsonSummary<'a> {
    experiment: &'a ExperimentStatus,
    summary: &'a [SummaryRow],
    out: String,
    files: Vec<String>,
}

fn parse_proposer(text: &str) -> anyhow::Result<ProposerChoice> {
    match text.split_once(':') {
        None if text == "openai" => Ok(ProposerChoice::Openai),
        Some(("scripted", file)) => Ok(ProposerChoice::Scripted(read_file(
            &PathBuf::from(file),
            "script",
        )?)),
        Some(("replay", id)) if !id.is_empty() => Ok(ProposerChoice::Replay(id.to_string())),
        _ => Err(anyhow!(
            "unknown proposer `{text}` (openai, replay:EXPERIMENT or scripted:FILE)"
        )),
    }
}

/// The command line as typed, each argument quoted for a POSIX shell where it needs to be.
fn command_line() -> String {
    std::env::args()
        .enumerate()
        .map(|(i, a)| {
            let a = if i == 0 { "pomdp-coder".to_string() } else { a };
            let plain = !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_./:=,@+-".contains(c));
            if plain {
                a
            } else {
                format!("'{}'", a.replace('\'', r"'\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

pub(super) fn experiments(config: &Config, store: Store) -> anyhow::Result<Experiments> {
    let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
    let llm = match LlmConfig::from_env() {
        Some(c) => Some(Arc::new(ChatClient::new(c).map_err(|e| anyhow!("{e}"))?)),
        None => None,
    };
    let registry = Arc::new(config.registry());
    let learner = Learner::new(
        store.clone(),
        programs.clone(),
        registry.clone(),
        llm.clone(),
    );
    Ok(Experiments::new(
        store,
        programs,
        learner,
        registry,
        llm,
        config.project_dir.clone(),
    ))
}

/// Runs `experiment`.
pub fn experiment(args: ExperimentArgs) -> anyhow::Result<()> {
    let config = Config::new(args.data.clone());
    let rt = super::runtime()?;
    rt.block_on(async {
        let store = config.open_store().await?;
        let user = store.ensure_user(LOCAL_USER).await?;
        let experiments = experiments(&config, store.clone())?;
        let id = match &args.resume {
            Some(id) => resume(&args, &config, &experiments, &store, &user.id, id).await?,
            None => create(&args, &experiments, &user.id).await?,
        };
        if args.queue_only {
            experiments.queue_only(&id).await?;
            println!("{id}");
            return Ok(());
        }
        eprintln!("experiment {id}");
        let status = drive_with_bar(&experiments, &user.id, &id, args.jobs).await?;
        report(&args, &experiments, &user.id, &id, &status).await?;
        match status.state {
            RunState::Succeeded => Ok(()),
            state => Err(anyhow!(
                "experiment {id} {}: {}{}",
                state.as_str(),
                status.error.clone().unwrap_or_default(),
                if state == RunState::Failed {
                    format!(" (go on with: pomdp-coder experiment --resume {id})")
                } else {
                    String::new()
                }
            )),
        }
    })
}

/// An experiment's refusal of a request as its message alone; any other error as it is.
fn refusal(e: ExperimentError) -> anyhow::Error {
    match e {
        ExperimentError::BadRequest { message, .. } => anyhow!(message),
        e => e.into(),
    }
}

/// `--resume ID`: the stored experiment `id` (not a cancelled one), its token budget raised
/// first if it stopped at it (or a new one given).
async fn resume(
    args: &ExperimentArgs,
    config: &Config,
    experiments: &Experiments,
    store: &Store,
    user_id: &str,
    id: &str,
) -> anyhow::Result<String> {
    let row = store
        .experiment(user_id, id)
        .await?
        .ok_or_else(|| anyhow!("no experiment {id} in {}", config.data_dir.display()))?;
    if row.state == RunState::Cancelled {
        return Err(anyhow!(
            "experiment {id} was cancelled; it cannot be resumed"
        ));
    }
    // One stopped at its budget goes on with the larger one given.
    if row.state == RunState::BudgetExhausted || args.max_tokens.is_some() {
        experiments
            .resume_with(user_id, id, args.max_tokens, None)
            .await
            .map_err(refusal)?;
    }
    Ok(id.to_string())
}

/// A new experiment from the flags (each `--domain-dir` folder's domain joining the grid): its
/// id.
async fn create(
    args: &ExperimentArgs,
    experiments: &Experiments,
    user_id: &str,
) -> anyhow::Result<String> {
    let mut domains = args.domains.clone();
    let mut dirs = BTreeMap::new();
    for dir in &args.domain_dirs {
        let domain = Domain::load(dir)?;
        let name = domain.name().to_string();
        if !domains.contains(&name) {
            domains.push(name.clone());
        }
        dirs.insert(name, dir.clone());
    }
    let proposer = args.proposer.as_deref().map(parse_proposer).transpose()?;
    let request = ExperimentRequest {
        domains,
        methods: (!args.methods.is_empty()).then(|| args.methods.clone()),
        seeds: args.seeds,
        episodes: args.episodes,
        proposer,
        particles: args.particles,
        expansions: args.expansions,
        budget: args.budget,
        smoothing: args.smoothing,
        jobs: args.jobs,
        parallel: args.parallel,
        max_tokens: args.max_tokens,
        demos: args.demos,
    };
    let row = experiments
        .create(user_id, request, dirs, &command_line(), None)
        .await
        .map_err(refusal)?;
    Ok(row.id)
}

/// Drives experiment `id` to its end with a progress bar fed by its events: its status.
async fn drive_with_bar(
    experiments: &Experiments,
    user_id: &str,
    id: &str,
    jobs: Option<usize>,
) -> anyhow::Result<ExperimentStatus> {
    let status = experiments
        .status(user_id, id)
        .await?
        .ok_or_else(|| anyhow!("the experiment vanished"))?;
    let bar = progress_bar(&status);
    let printer = {
        let mut events = experiments.subscribe();
        let bar = bar.clone();
        let id = id.to_string();
        let mut status = status.clone();
        tokio::spawn(async move {
            loop {
                match events.recv().await {
                    Ok(event) if event.experiment_id() == id => show(&bar, &mut status, &event),
                    Ok(_) => {}
                    Err(tokio::sync::broadcast::error::RecvError::Lagged(_)) => continue,
                    Err(_) => break,
                }
            }
        })
    };
    let driven = experiments.drive(id, jobs).await;
    tokio::time::sleep(Duration::from_millis(50)).await;
    printer.abort();
    bar.finish_and_clear();
    Ok(driven?)
}

/// Writes experiment `id`'s output files into `--out` and prints its summary (as JSON with
/// `--json`).
async fn report(
    args: &ExperimentArgs,
    experiments: &Experiments,
    user_id: &str,
    id: &str,
    status: &ExperimentStatus,
) -> anyhow::Result<()> {
    let outputs = experiments
        .outputs(user_id, id)
        .await?
        .ok_or_else(|| anyhow!("the experiment vanished"))?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(id));
    let files = outputs
        .write(&out)
        .map_err(|e| anyhow!("cannot write the outputs into {}: {e}", out.display()))?;
    if args.json {
        print_json(&serde_json::to_value(JsonSummary {
            experiment: status,
            summary: &outputs.document.summary,
            out: out.display().to_string(),
            files: files.iter().map(|f| f.display().to_string()).collect(),
        })?);
    } else {
        print_summary(status, &outputs.document.summary, &out);
    }
    Ok(())
}

fn progress_bar(status: &ExperimentStatus) -> ProgressBar {
    let bar = ProgressBar::new(status.episodes_total as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30.cyan/blue}] {pos}/{len} episodes · {msg} · ETA {eta}",
        )
        .expect("the template parses")
        .progress_chars("=> "),
    );
    bar.set_position(status.episodes_done as u64);
    bar.set_message(message(status));
    bar.enable_steady_tick(Duration::from_millis(500));
    bar
}

fn message(status: &ExperimentStatus) -> String {
    format!(
        "cells {}/{} · {} LLM tokens",
        status.cells_done, status.cells_total, status.tokens
    )
}

/// Moves the bar (or, when stderr is no terminal, prints a line) for one event.
fn show(bar: &ProgressBar, status: &mut ExperimentStatus, event: &ExperimentEvent) {
    let line = match event {
        ExperimentEvent::Episode {
            domain,
            method,
            seed,
            episode,
            discounted_return,
            success,
            tokens,
            ..
        } => {
            status.episodes_done += 1;
            status.tokens += tokens;
            bar.inc(1);
            format!(
                "{domain} / {method} / seed {seed}: episode {episode} {} (discounted return {discounted_return:.4})",
                if *success { "succeeded" } else { "failed" }
            )
        }
        ExperimentEvent::Cell {
            domain,
            method,
            seed,
            state,
            error,
            ..
        } => {
            if *state == CellState::Done {
                status.cells_done += 1;
            }
            format!(
                "{domain} / {method} / seed {seed}: {}{}",
                state.as_str(),
                error.as_ref().map(|e| format!(": {e}")).unwrap_or_default()
            )
        }
        ExperimentEvent::Learning {
            domain,
            seed,
            role,
            after,
            run_id,
            state,
            ..
        } => format!(
            "{domain} / seed {seed}: learning run {run_id} ({role}{}) {}",
            if *after >= 0 {
                format!(" after episode {after}")
            } else {
                String::new()
            },
            state.as_str()
        ),
        ExperimentEvent::State { state, error, .. } => format!(
            "experiment {}{}",
            state.as_str(),
            error.as_ref().map(|e| format!(": {e}")).unwrap_or_default()
        ),
    };
    bar.set_message(message(status));
    if bar.is_hidden() {
        eprintln!("{line}");
    } else if !matches!(event, ExperimentEvent::Episode { .. }) {
        bar.println(line);
    }
}

fn print_summary(status: &ExperimentStatus, summary: &[SummaryRow], out: &std::path::Path) {
    println!(
        "experiment {} {} ({}): {} of {} episodes, {:.1} s",
        status.id,
        status.state,
        status.proposer_label,
        status.episodes_done,
        status.episodes_total,
        status.wall_seconds
    );
    println!(
        "{:<22} {:<18} {:>18} {:>9} {:>8}",
        "domain", "method", "normalized ± s.e.", "success", "episodes"
    );
    for s in summary {
        let normalized = match (s.mean_normalized_return, s.standard_error) {
            (Some(m), Some(e)) => format!("{m:.3} ± {e:.3}"),
            (Some(m), None) => format!("{m:.3}"),
            _ => "-".into(),
        };
        println!(
            "{:<22} {:<18} {:>18} {:>8.0}% {:>8}",
            s.domain,
            s.method.name(),
            normalized,
            100.0 * s.success_rate,
            s.episodes
        );
    }
    println!("outputs in {}", out.display());
}
