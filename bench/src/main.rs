//! `pomdp-coder-bench ...`: the benchmarks, a binary of their own on the server's library (the
//! product binary, `pomdp-coder`, carries none of them). Each prints measured figures, as a
//! ratio against a reference measured in the same run where there is one: `sandbox` (guest
//! calls against the same source compiled natively, compiles, loads, memory), `planning`
//! (planner calls and belief updates, beside the native oracle), `learning` (one refinement
//! step without the LLM's latency), `evidence` (the evidence against the coverage pipeline:
//! speed, agreement), `fitting` (planning before and after fitting a mis-specified model,
//! fitting time), `replies` (LLM round trips per usable candidate), `service` (a server process
//! under concurrent clients), `store` (the two backends), `tenants` (one user against another on
//! a shared server), `workers` (an experiment grid by worker processes). `native` holds the
//! built-in oracles compiled natively for those references; it names the domains it compiles
//! (Tiger, MiniGrid Lava), as a benchmark's reference must.
//!
//! The benchmarks that run a server or workers start the product binary: `pomdp-coder` beside
//! this one (`cargo build --release --workspace` builds both), or `POMDP_CODER_BIN`.

mod evidence;
mod fitting;
mod learning;
mod llm_speed;
mod native;
mod planning;
mod replies;
mod sandbox;
pub mod service;
mod tenants;
mod workers;

use std::path::PathBuf;
use std::time::Duration;

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use guest_sdk::ModelKind;

use pomdp_coder::edge::cli::{parse_kind, planner_kind, DataDir, DomainArg};
use pomdp_coder::edge::config::Config;

/// POMDP Coder's benchmarks: each prints measured figures (`--json` for a machine).
#[derive(Parser)]
#[command(name = "pomdp-coder-bench", version)]
struct Cli {
    #[command(subcommand)]
    which: BenchCommand,
}

fn main() -> ExitCode {
    match run(Cli::parse().which) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The product binary the server and worker benchmarks start: `POMDP_CODER_BIN`, or
/// `pomdp-coder` beside this binary.
pub(crate) fn product_binary() -> anyhow::Result<PathBuf> {
    if let Some(path) = std::env::var_os("POMDP_CODER_BIN") {
        return Ok(PathBuf::from(path));
    }
    let here = std::env::current_exe()?;
    let beside = here.with_file_name("pomdp-coder");
    anyhow::ensure!(
        beside.is_file(),
        "this benchmark starts the server, `pomdp-coder`, which is not beside {} (build it with \
         `cargo build --release --workspace`, or name it in POMDP_CODER_BIN)",
        here.display()
    );
    Ok(beside)
}

#[derive(Subcommand)]
pub enum BenchCommand {
    /// The REST service under load (Tiger steps per second, latency percentiles, memory).
    Service(ServiceArgs),
    /// One refinement step without the LLM's latency (prompt, reply, cold compile, score, store).
    Learning(LearningArgs),
    /// LLM round trips per usable candidate over the corpus of replies, with the baseline and
    /// the current reading; compile time of a candidate whose impl on an API type was rewritten.
    Replies(RepliesArgs),
    /// Planner calls on Lava, Corners and Empty, belief updates on Tiger and MiniGrid, each with
    /// a reference measured in the same run.
    Planning(PlanningArgs),
    /// Sandbox overhead against native, compile and cache times, coverage time, memory.
    Sandbox(SandboxArgs),
    /// Fitting a model's probabilities: Tiger and RockSample planning with a mis-specified
    /// observation model, before and after fitting, against the oracle, side by side; and the
    /// time to fit a program of up to ten draw sites.
    Fitting(FittingArgs),
    /// The evidence against the coverage pipeline per domain: the time to score the oracle both
    /// ways on the same episodes, and whether the two rank the oracle and its mutants alike.
    Evidence(EvidenceArgs),
    /// The store's backends against each other: Tiger steps per second and latency through a
    /// server on SQLite, then through one on the PostgreSQL database named, in one run.
    Store(StoreArgs),
    /// One user cannot take the server down: a victim's Tiger sessions alone and while another
    /// user sends fuel-burning distributions, distinct domain registrations, slow headers and
    /// an output-size bomb; peak memory, CPU after the attacker left, every abusive answer.
    Tenants(TenantsArgs),
    /// An LLM-free experiment grid by one process on SQLite, one on PostgreSQL, and 1, 2, 3…
    /// worker processes on PostgreSQL: wall times, speed-ups, and the results compared.
    Workers(WorkersArgs),
}

/// The grid played by workers.
#[derive(Args)]
pub struct WorkersArgs {
    /// The PostgreSQL server (`postgres://…` to any database on it): each run makes a fresh
    /// database of its own there.
    #[arg(long = "postgres", env = "POMDP_CODER_BENCH_POSTGRES")]
    pub postgres: String,
    /// Worker processes, comma-separated counts (one run each).
    #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
    pub workers: Vec<usize>,
    /// The grid's domains, comma-separated.
    #[arg(
        long,
        default_value = "tiger,rocksample,minigrid-empty,minigrid-corners,minigrid-lava,minigrid-unlock,minigrid-rooms,object-search-small,object-search-large"
    )]
    pub domains: String,
    #[arg(long, default_value_t = 2)]
    pub seeds: usize,
    #[arg(long, default_value_t = 3)]
    pub episodes: usize,
    #[command(flatten)]
    pub dir: DataDir,
    #[arg(long)]
    pub json: bool,
}

/// The store's backends against each other.
#[derive(Args)]
pub struct StoreArgs {
    /// The PostgreSQL database to measure (`postgres://…`; an empty one is best: the bench makes
    /// a user and sessions in it).
    #[arg(long = "postgres", env = "POMDP_CODER_BENCH_POSTGRES")]
    pub postgres: String,
    /// Concurrent clients.
    #[arg(long, default_value_t = 20)]
    pub clients: usize,
    /// How long the clients step on each backend.
    #[arg(long, default_value_t = 20)]
    pub seconds: u64,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// The evidence against the coverage pipeline per domain.
#[derive(Args)]
pub struct EvidenceArgs {
    /// The domains (default: every built-in one).
    #[arg(long, value_delimiter = ',')]
    pub domains: Vec<String>,
    /// Mutants of each oracle ranked beside it (one numeric literal changed each).
    #[arg(long, default_value_t = 8)]
    pub mutants: usize,
    /// Timed runs per figure (the median is shown).
    #[arg(long, default_value_t = 3)]
    pub runs: usize,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// A victim user's Tiger sessions alone and under another user's attack.
#[derive(Args)]
pub struct TenantsArgs {
    /// The victim's concurrent clients.
    #[arg(long, default_value_t = 2)]
    pub clients: usize,
    /// How long the victim plays alone, and again under attack.
    #[arg(long, default_value_t = 20)]
    pub seconds: u64,
    /// The server's request budget, in seconds (short, so the budget's errors show in the run).
    #[arg(long, default_value_t = 10)]
    pub budget: u64,
    /// Which attacks, comma-separated: `spin`, `register`, `trickle`, `bomb`, or `all`.
    #[arg(long, value_delimiter = ',', default_value = "all")]
    pub attacks: Vec<String>,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// What fitting a model's probabilities buys a planner, and what it costs.
#[derive(Args)]
pub struct FittingArgs {
    /// Planning episodes per model set (the same worlds for each).
    #[arg(long, default_value_t = 100)]
    pub episodes: usize,
    /// Episodes recorded in the world to fit from (the second half trains).
    #[arg(long, default_value_t = 1000)]
    pub recorded: usize,
    /// Timed fits per program (the median is shown).
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// The REST service under load (Tiger steps per second, latency percentiles, memory).
#[derive(Args)]
pub struct ServiceArgs {
    /// Concurrent clients.
    #[arg(long, default_value_t = 20)]
    pub clients: usize,
    /// How long the clients step.
    #[arg(long, default_value_t = 30)]
    pub seconds: u64,
    /// Sessions left open for the memory figure.
    #[arg(long, default_value_t = 100)]
    pub open: usize,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// One refinement step without the LLM's latency (prompt, reply, cold compile, score, store).
#[derive(Args)]
pub struct LearningArgs {
    /// Refinement steps measured (distinct candidates, each compiled cold).
    #[arg(long, default_value_t = 5)]
    pub steps: usize,
    /// The domain (Tiger by default); its oracle's source is the candidate.
    #[command(flatten)]
    pub domain: DomainArg,
    /// The kind refined (the domain's observation model where it learns one, else its
    /// first kind).
    #[arg(long, value_parser = parse_kind)]
    pub kind: Option<ModelKind>,
    /// Instead: learning against a fake endpoint that answers after each of these delays
    /// (seconds, comma-separated), every kind at once with K candidates in flight for each K
    /// of `--parallel`: wall time against the ideal.
    #[arg(long, value_delimiter = ',')]
    pub delays: Vec<f64>,
    /// With `--delays`: the candidates in flight per kind (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "1,4,8,16")]
    pub parallel: Vec<usize>,
    /// With `--delays`: refinements per kind (15: 16 requests a kind).
    #[arg(long, default_value_t = 15)]
    pub budget: usize,
    /// With `--delays`: the client's LLM_MAX_CONCURRENT.
    #[arg(long, default_value_t = 64)]
    pub concurrency: usize,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// LLM round trips per usable candidate over the corpus of replies, with the baseline and
/// the current reading; compile time of a candidate whose impl on an API type was rewritten.
#[derive(Args)]
pub struct RepliesArgs {
    /// The corpus folder (`tests/replies/` of the project by default).
    #[arg(long)]
    pub corpus: Option<PathBuf>,
    /// Cold compiles timed per candidate for the impl rewrite's cost.
    #[arg(long, default_value_t = 5)]
    pub compiles: usize,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// Planner calls on Lava, Corners and Empty, belief updates on Tiger and MiniGrid, each with
/// a reference measured in the same run.
#[derive(Args)]
pub struct PlanningArgs {
    /// Episodes whose planner calls are timed, per domain.
    #[arg(long, default_value_t = 2)]
    pub episodes: usize,
    /// Time this domain's planner calls instead (no native reference; the Tiger and
    /// MiniGrid figures are left out).
    #[command(flatten)]
    pub domain: DomainArg,
    /// The planner timed: `belief-search`, `pomcp` or `lookahead` (default: each
    /// domain's own).
    #[arg(long)]
    pub planner: Option<String>,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// Sandbox overhead against native, compile and cache times, coverage time, memory.
#[derive(Args)]
pub struct SandboxArgs {
    /// Distinct candidates compiled for the memory check.
    #[arg(long, default_value_t = 20)]
    pub candidates: usize,
    /// Modules loaded, instantiated and run for the memory check.
    #[arg(long, default_value_t = 1000)]
    pub loads: usize,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// Runs the benchmark named.
fn run(which: BenchCommand) -> anyhow::Result<()> {
    match which {
        BenchCommand::Learning(a) if !a.delays.is_empty() => {
            let plan = llm_speed::Plan {
                delays: a.delays,
                parallel: a.parallel,
                budget: a.budget,
                concurrency: a.concurrency.max(1),
            };
            llm_speed::bench_llm_speed(a.dir.data, &a.domain, plan, a.json)
        }
        BenchCommand::Learning(a) => {
            learning::bench_learning(a.dir.data, &a.domain, a.kind, a.steps.max(1), a.json)
        }
        BenchCommand::Service(a) => service::run(
            &a.dir.data,
            a.clients.max(1),
            a.seconds.max(1),
            a.open,
            a.json,
        ),
        BenchCommand::Tenants(a) => tenants::run(
            &a.attacks,
            &a.dir.data,
            &a.dir.config().project_dir,
            a.clients.max(1),
            a.seconds.max(1),
            a.budget.max(1),
            a.json,
        ),
        BenchCommand::Store(a) => service::compare_stores(
            &a.dir.data,
            &a.postgres,
            a.clients.max(1),
            a.seconds.max(1),
            a.json,
        ),
        BenchCommand::Workers(a) => workers::bench_workers(
            &a.dir.data,
            &a.postgres,
            workers::Grid {
                domains: a.domains,
                seeds: a.seeds.max(1),
                episodes: a.episodes.max(1),
                workers: a.workers.into_iter().filter(|&n| n > 0).collect(),
            },
            a.json,
        ),
        BenchCommand::Sandbox(a) => {
            sandbox::sandbox(Config::new(a.dir.data), a.candidates, a.loads, a.json)
        }
        BenchCommand::Replies(a) => {
            replies::run(Config::new(a.dir.data), a.corpus, a.compiles, a.json)
        }
        BenchCommand::Fitting(a) => fitting::bench_fitting(
            Config::new(a.dir.data),
            a.episodes,
            a.recorded,
            a.runs,
            a.json,
        ),
        BenchCommand::Evidence(a) => evidence::bench_evidence(
            Config::new(a.dir.data),
            a.domains,
            a.mutants,
            a.runs,
            a.json,
        ),
        BenchCommand::Planning(a) => {
            let kind = a.planner.as_deref().map(planner_kind).transpose()?;
            planning::planning(Config::new(a.dir.data), &a.domain, kind, a.episodes, a.json)
        }
    }
}

/// Resident memory of this process, in MiB.
pub(crate) fn rss_mib() -> f64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: f64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .unwrap_or(0.0);
    pages * 4096.0 / (1024.0 * 1024.0)
}

pub(crate) fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

pub(crate) fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// Median, 90th percentile and mean of `xs` (ms).
pub(crate) fn spread(xs: &[f64]) -> (f64, f64, f64) {
    let mut sorted = xs.to_vec();
    sorted.sort_by(f64::total_cmp);
    let at = |q: f64| sorted[((sorted.len() - 1) as f64 * q).round() as usize];
    let mean = xs.iter().sum::<f64>() / xs.len().max(1) as f64;
    (at(0.5), at(0.9), mean)
}

pub(crate) type NativeDispatch = fn(u32, &[u8], &mut guest_sdk::Rng) -> guest_sdk::glue::RunResult;
