//! The command line: `serve`, `worker`, `admin`, `coverage`, `fit`, `sample`, `evidence`,
//! `demos`, `play`, `episode`, `domains`, `openapi`, `render`, `learn`, `tree`, `experiment`,
//! `prepare` (the benchmarks are the `pomdp-coder-bench` binary of the `bench/` crate). This
//! file holds the parser (each command's arguments are a clap `Args` struct in the command's
//! own file, used as parsed) and what the commands share; each command's body is in its own
//! file.
//!
//! Every command shares the data folder (`--data DIR`, `POMDP_CODER_DATA`, default `./data`);
//! a dataset file is always `--dataset FILE`. `--json` prints one JSON object on stdout. Usage errors (an unknown domain or kind, a missing file, an
//! empty or malformed dataset) print one sentence on stderr and exit with status 1; a candidate
//! that fails to build or run is a result, printed with its outcome, and exits 0.
//!
//! Every command finds its domain through the data folder's [`Registry`]: `--domain NAME` names a
//! built-in domain or one the local user registered, `--domain-dir PATH` attaches a folder.

mod admin;
mod coverage;
mod demos;
mod domains;
mod episode;
mod evidence;
mod experiment;
mod fit;
mod learn;
mod play;
mod prepare;
mod render;
mod sample;
mod serve;
mod tree;
mod worker;

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{anyhow, Context};
use clap::{Args, Parser, Subcommand};
use guest_sdk::ModelKind;

use crate::app::evaluate::{CoverageAnswer, DistributionAnswer};
use crate::app::jobs::Caps;
use crate::domain::dataset;
use crate::domain::registry::Registry;
use crate::domain::Domain;
use crate::edge::config::{Config, ServiceLimits};
use crate::guest::builder::Outcome;
use crate::guest::builder::ProgramBuilder;
use crate::guest::outcomes::Effort;

#[derive(Parser)]
#[command(
    name = "pomdp-coder",
    version,
    about = "Learn POMDP models as probabilistic programs, run them sandboxed, plan with them."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The data folder, for commands where `--data` means it.
#[derive(Args, Clone)]
pub struct DataDir {
    /// The data folder (SQLite database and caches).
    #[arg(
        long = "data",
        alias = "data-dir",
        env = "POMDP_CODER_DATA",
        default_value = "./data",
        value_parser = data_folder,
        global = true
    )]
    pub data: PathBuf,
    /// A PostgreSQL database to keep everything in instead of the data folder's SQLite file
    /// (`postgres://user:password@host:port/name`); the caches stay in the data folder.
    #[arg(long = "database", env = "POMDP_CODER_DATABASE_URL", global = true)]
    database: Option<String>,
}

impl DataDir {
    /// The configuration of this data folder and database.
    pub fn config(&self) -> Config {
        let mut config = Config::new(self.data.clone());
        if let Some(url) = &self.database {
            config.database_url = Some(url.clone());
        }
        config
    }
}

/// Which domain: a built-in one or one the local user registered, by name, or a domain folder.
#[derive(Args, Clone, Default)]
#[group(multiple = false)]
pub struct DomainArg {
    /// A domain by name: a built-in one (a folder under `domains/`) or one registered over HTTP
    /// by the local user.
    #[arg(long)]
    domain: Option<String>,
    /// A domain folder of your own (`domain.toml`, `api.rs`, optional `oracle.rs` and
    /// `expert.rs`).
    #[arg(long = "domain-dir")]
    domain_dir: Option<PathBuf>,
}

impl DomainArg {
    /// Whether a domain was named at all.
    pub fn given(&self) -> bool {
        self.domain.is_some() || self.domain_dir.is_some()
    }

    /// The domain, through `registry` (a folder is attached to it, so that later lookups by
    /// name, e.g. a learning run's, find it too).
    pub fn resolve(
        &self,
        registry: &Registry,
        config: &Config,
        rt: &tokio::runtime::Runtime,
    ) -> anyhow::Result<Arc<Domain>> {
        match (&self.domain, &self.domain_dir) {
            (_, Some(dir)) => Ok(registry.attach(dir)?),
            (Some(name), None) => {
                let user = if registry.is_builtin(name) {
                    None
                } else {
                    local_user_id(config, rt)?
                };
                Ok(registry.find(user.as_deref().unwrap_or(""), name)?)
            }
            (None, None) => Err(anyhow!(
                "name a domain with --domain NAME or --domain-dir PATH"
            )),
        }
    }
}

/// The local user's id in the data folder's store, where there is a store (the command line
/// acts as that user; `serve --local` serves it).
fn local_user_id(config: &Config, rt: &tokio::runtime::Runtime) -> anyhow::Result<Option<String>> {
    if !config.store_exists() {
        return Ok(None);
    }
    rt.block_on(async {
        let store = config.open_store().await?;
        Ok(store
            .user_by_name(crate::store::users::LOCAL_USER)
            .await?
            .map(|u| u.id))
    })
}

/// The program a command runs: its domain, its model kind and its source file.
#[derive(Args, Clone)]
pub struct ProgramArgs {
    #[command(flatten)]
    domain: DomainArg,
    /// initial, transition, observation or reward.
    #[arg(long, value_parser = parse_kind)]
    kind: ModelKind,
    /// The program's Rust source file.
    #[arg(long)]
    program: PathBuf,
}

#[derive(Subcommand)]
enum Command {
    /// Start the HTTP service.
    Serve(serve::ServeArgs),
    /// Play queued experiment cells from a shared PostgreSQL database (a lab's extra machines).
    Worker(worker::WorkerArgs),
    /// Users and tokens (run on the server's machine, against its data folder).
    Admin(admin::AdminArgs),
    /// Score a program's coverage of a dataset.
    Coverage(coverage::CoverageArgs),
    /// Fit a program's probabilities to a dataset by exact maximum likelihood (EM over its
    /// enumerated choice paths) and write the fitted source.
    Fit(fit::FitArgs),
    /// Print a program's outcome distribution for one condition.
    Sample(sample::SampleArgs),
    /// The exact evidence of a model set over episodes seen without their states.
    Evidence(evidence::EvidenceArgs),
    /// Record demonstrations in the domain's simulated world (prints JSON lines).
    Demos(demos::DemosArgs),
    /// Play the domain's simulated world in the terminal and record the episodes (the demos
    /// format, appended to --out), as the paper's demonstrations were recorded by hand.
    Play(play::PlayArgs),
    /// Run planning episodes in the domain's simulated world (the oracle run as the world).
    Episode(episode::EpisodeArgs),
    /// List the domains (built in, and those the local user registered) with their model
    /// kinds, actions and hyperparameters.
    Domains(domains::DomainsArgs),
    /// Print the REST API's OpenAPI document (what `/v1/openapi.json` serves; the Python client
    /// in `clients/python/` is generated from it).
    Openapi,
    /// Print a text picture of a state (JSON).
    Render(render::RenderArgs),
    /// Learn model programs for a domain from a dataset (a stored, resumable learning run).
    Learn(learn::LearnArgs),
    /// Print a learning run's candidate trees.
    Tree(tree::TreeArgs),
    /// The paper's experiments: domains × methods × learning seeds × episodes, with every
    /// baseline, normalized returns, the figure and the tables (stored, resumable).
    Experiment(experiment::ExperimentArgs),
    /// Build the guest SDK and the built-in domain libraries now (the first compile does it too).
    Prepare(prepare::PrepareArgs),
}

/// The data folder a `--data` names: a file there is a dataset given to the wrong flag.
pub fn data_folder(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    if path.is_file() {
        return Err(format!(
            "`{text}` is a file: `--data` names the data folder; a dataset file is `--dataset FILE`"
        ));
    }
    Ok(path)
}

pub fn parse_kind(text: &str) -> Result<ModelKind, String> {
    ModelKind::parse(text).ok_or_else(|| {
        format!("unknown model kind `{text}` (one of initial, transition, observation, reward)")
    })
}

/// Runs the command line and returns the process status.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

pub fn runtime() -> anyhow::Result<tokio::runtime::Runtime> {
    Ok(tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?)
}

fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Serve(args) => serve::run(args),
        Command::Worker(args) => worker::run(args),
        Command::Admin(args) => admin::run(args),
        Command::Coverage(args) => coverage::run(args),
        Command::Fit(args) => fit::run(args),
        Command::Sample(args) => sample::run(args),
        Command::Evidence(args) => evidence::run(args),
        Command::Demos(args) => demos::run(args),
        Command::Play(args) => play::play(args),
        Command::Episode(args) => episode::run(args),
        Command::Domains(args) => domains::run(args),
        Command::Openapi => {
            print_json(&serde_json::to_value(crate::edge::http::openapi())?);
            Ok(())
        }
        Command::Render(args) => render::run(args),
        Command::Learn(args) => learn::learn(args),
        Command::Tree(args) => tree::run(args),
        Command::Experiment(args) => experiment::experiment(args),
        Command::Prepare(args) => prepare::run(args),
    }
}

/// What every program command needs: the config, the registry, the domain and the built
/// programs.
struct Setup {
    config: Config,
    registry: Arc<Registry>,
    domain: Arc<Domain>,
    programs: Arc<ProgramBuilder>,
    rt: tokio::runtime::Runtime,
}

impl Setup {
    /// The domain's oracle, built with all four kinds.
    fn oracle(&self) -> anyhow::Result<std::sync::Arc<crate::guest::sandbox::Program>> {
        Ok(self
            .rt
            .block_on(crate::domain::oracle::program(&self.programs, &self.domain))?)
    }

    /// The program of model set `id` of the local user (the sets `learn` makes), with its row.
    fn model_set(
        &self,
        id: &str,
    ) -> anyhow::Result<(
        std::sync::Arc<crate::guest::sandbox::Program>,
        crate::store::learning::ModelSetRow,
    )> {
        self.rt.block_on(async {
            let store = self.config.open_store().await?;
            let user = store.ensure_user(crate::store::users::LOCAL_USER).await?;
            let set = store.model_set(&user.id, id).await?.ok_or_else(|| {
                anyhow!(
                    "no model set `{id}` in {} (`learn` prints the ids of those it makes)",
                    self.config.data_dir.display()
                )
            })?;
            let program =
                crate::app::modelsets::program(&self.programs, &self.domain, &set).await?;
            Ok((program, set))
        })
    }
}

fn setup(data_dir: PathBuf, domain: &DomainArg) -> anyhow::Result<Setup> {
    let config = Config::new(data_dir);
    let rt = runtime()?;
    let registry = Arc::new(config.registry());
    let domain = domain.resolve(&registry, &config, &rt)?;
    std::fs::create_dir_all(&config.data_dir).with_context(|| {
        format!(
            "cannot create the data folder {}",
            config.data_dir.display()
        )
    })?;
    let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
    Ok(Setup {
        config,
        registry,
        domain,
        programs,
        rt,
    })
}

pub fn read_file(path: &PathBuf, what: &str) -> anyhow::Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| anyhow!("cannot read the {what} {}: {e}", path.display()))
}

/// A program file read as `POST /v1/programs` and an LLM's reply are (one reading of untrusted
/// source): the source to build and what reading changed, each change also told on stderr.
fn read_program(
    domain: &Domain,
    path: &PathBuf,
    kinds: &[guest_sdk::ModelKind],
) -> anyhow::Result<(String, Vec<crate::guest::source::reply::Change>)> {
    let text = read_file(path, "program")?;
    let (source, changes) = crate::app::evaluate::read_submitted(&domain.api.source, &text, kinds)
        .map_err(|problem| anyhow!("{}: {problem}", path.display()))?;
    for change in &changes {
        eprintln!("{}: read as a reply is: {change}", path.display());
    }
    Ok((source, changes))
}

pub fn print_json(value: &serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(value).expect("JSON prints")
    );
}

/// The planner `--planner` names.
pub fn planner_kind(name: &str) -> anyhow::Result<crate::logic::plan::PlannerKind> {
    crate::logic::plan::PlannerKind::parse(name).ok_or_else(|| {
        anyhow!("unknown planner `{name}`: `belief-search` (or `astar`), `pomcp` or `lookahead`")
    })
}
