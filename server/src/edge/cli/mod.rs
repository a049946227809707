//! The command line: `serve`, `coverage`, `sample`, `demos`, `play`, `episode`, `learn`, `tree`,
//! `experiment`, `prepare`, `bench sandbox`, `bench learning`, `bench planning`, `bench service`,
//! `bench replies`.
//!
//! Every command shares the data folder (`--data DIR`, `POMDP_CODER_DATA`, default `./data`;
//! on `coverage`, where `--data` names the dataset file, the folder is `--data-dir`). `--json`
//! prints one JSON object on stdout. Usage errors (an unknown domain or kind, a missing file, an
//! empty or malformed dataset) print one sentence on stderr and exit with status 1; a candidate
//! that fails to build or run is a result, printed with its outcome, and exits 0.
//!
//! Every command finds its domain through the data folder's [`Registry`]: `--domain NAME` names a
//! built-in domain or one the local user registered, `--domain-dir PATH` attaches a folder.

mod bench;
mod bench_replies;
pub mod bench_service;
mod experiment;
mod learn;
pub mod native;
mod play;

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
struct DataDir {
    /// The data folder (SQLite database and caches).
    #[arg(
        long = "data",
        alias = "data-dir",
        env = "POMDP_CODER_DATA",
        default_value = "./data",
        global = true
    )]
    data: PathBuf,
}

/// Which domain: a built-in one or one the local user registered, by name, or a domain folder.
#[derive(Args, Clone, Default)]
#[group(multiple = false)]
struct DomainArg {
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
    fn given(&self) -> bool {
        self.domain.is_some() || self.domain_dir.is_some()
    }

    /// The domain, through `registry` (a folder is attached to it, so that later lookups by
    /// name, e.g. a learning run's, find it too).
    fn resolve(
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
    if !config.data_dir.join(crate::store::DATABASE_FILE).is_file() {
        return Ok(None);
    }
    rt.block_on(async {
        let store = crate::store::Store::open(&config.data_dir).await?;
        Ok(store
            .user_by_name(crate::store::users::LOCAL_USER)
            .await?
            .map(|u| u.id))
    })
}

/// The program a command runs: its domain, its model kind and its source file.
#[derive(Args, Clone)]
struct ProgramArgs {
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
    Serve {
        /// Address to listen on.
        #[arg(long, env = "POMDP_CODER_ADDR", default_value = "127.0.0.1:8080")]
        addr: String,
        #[command(flatten)]
        dir: DataDir,
        /// Single-user mode for a laptop: requests without a token act as the user `local`
        /// (refused unless the address is loopback).
        #[arg(long, env = "POMDP_CODER_LOCAL")]
        local: bool,
        /// Largest request body, in bytes.
        #[arg(long, env = "POMDP_CODER_MAX_BODY_BYTES", default_value_t = ServiceLimits::default().max_body_bytes)]
        max_body_bytes: usize,
        /// Open sessions allowed per user.
        #[arg(long, env = "POMDP_CODER_MAX_SESSIONS", default_value_t = ServiceLimits::default().caps.sessions)]
        max_sessions: usize,
        /// Learning runs queued or running per user.
        #[arg(long, env = "POMDP_CODER_MAX_RUNS", default_value_t = ServiceLimits::default().caps.runs)]
        max_runs: usize,
        /// Experiments queued or running per user.
        #[arg(long, env = "POMDP_CODER_MAX_EXPERIMENTS", default_value_t = ServiceLimits::default().caps.experiments)]
        max_experiments: usize,
        /// Requests per second per user (sustained).
        #[arg(long, env = "POMDP_CODER_RATE", default_value_t = ServiceLimits::default().rate_per_second)]
        rate: u32,
        /// Requests per user allowed in a burst.
        #[arg(long, env = "POMDP_CODER_RATE_BURST", default_value_t = ServiceLimits::default().rate_burst)]
        rate_burst: u32,
        /// MiB the live sessions kept in memory may hold (least recently used dropped past it).
        #[arg(long, env = "POMDP_CODER_SESSION_CACHE_MIB", default_value_t = ServiceLimits::default().session_cache_bytes >> 20)]
        session_cache_mib: usize,
    },
    /// Users and tokens (run on the server's machine, against its data folder).
    Admin {
        #[command(subcommand)]
        command: AdminCommand,
        #[command(flatten)]
        dir: DataDir,
    },
    /// Score a program's coverage of a dataset.
    Coverage {
        #[command(flatten)]
        target: ProgramArgs,
        /// The dataset (JSON lines of episodes); the domain's demos.jsonl by default.
        #[arg(long = "data")]
        dataset: Option<PathBuf>,
        /// The data folder (caches).
        #[arg(long = "data-dir", env = "POMDP_CODER_DATA", default_value = "./data")]
        data_dir: PathBuf,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        json: bool,
    },
    /// Print a program's outcome distribution for one condition.
    Sample {
        #[command(flatten)]
        target: ProgramArgs,
        /// The condition as JSON: `{}` (initial), `{"state","action"}` (transition),
        /// `{"next_state","action"}` (observation), `{"state","action","next_state"}` (reward).
        #[arg(long)]
        condition: String,
        /// Samples to draw when the program cannot be enumerated.
        #[arg(short = 'n', long)]
        samples: Option<u32>,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dir: DataDir,
    },
    /// Record demonstrations in the domain's simulated world (prints JSON lines).
    Demos {
        #[command(flatten)]
        domain: DomainArg,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long, default_value_t = crate::domain::demos::EPISODES)]
        episodes: usize,
        /// Who demonstrates: `expert` (the domain's `expert.rs`; the default where it ships
        /// one), `planner` (the domain's planner acting on the true state; the default
        /// otherwise) or `random`.
        #[arg(long)]
        policy: Option<String>,
        /// The share of steps on which a random action replaces the demonstrator's (default:
        /// the domain's `[demos] epsilon`, else 0.1).
        #[arg(long)]
        epsilon: Option<f64>,
        /// Write to this file instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        dir: DataDir,
    },
    /// Play the domain's simulated world in the terminal and record the episodes (the demos
    /// format, appended to --out), as the paper's demonstrations were recorded by hand.
    Play(play::PlayArgs),
    /// Run planning episodes in the domain's simulated world (the oracle run as the world).
    Episode {
        #[command(flatten)]
        domain: DomainArg,
        /// The model set to plan with: `oracle` (the domain's own oracle) or the id of a model
        /// set that `learn` made (a kind it lacks is taken from the oracle).
        #[arg(long, default_value = "oracle")]
        models: String,
        /// The planner: `belief-search` (or `astar`: the paper's belief-space best-first
        /// planner), `pomcp` or `lookahead` (the default planner); default: the domain's
        /// (`[planner]` in its `domain.toml`; `lookahead` when it has none).
        #[arg(long)]
        planner: Option<String>,
        /// Planner settings overriding the domain's, as a JSON object (e.g. `{"lambda": 0.1}`;
        /// POMCP: `simulations`, `exploration`, `depth`, `discount`, `rollout`; lookahead:
        /// `expansions`, `max_depth`, `mdp_states`, `rollouts`, `particles`,
        /// `fallback_expansions`).
        #[arg(long)]
        planner_settings: Option<String>,
        #[arg(long, default_value_t = 10)]
        episodes: usize,
        /// Episode i is seeded with seed + i.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Particles for the belief and each planner expansion (the domain's by default).
        #[arg(long)]
        particles: Option<usize>,
        /// The planner's budget of expansions (POMCP: simulations; the domain's by default).
        #[arg(long)]
        expansions: Option<usize>,
        /// Print each state on stderr as the episode goes.
        #[arg(long)]
        render: bool,
        /// The paper's outer loop (Algorithm 1): after each episode but the last, add its
        /// trajectory to the dataset of the run that learned `--models` and learn again from
        /// that run's trees (as `learn --continue` does); the next episode plans with the new
        /// model set.
        #[arg(long, requires = "models")]
        relearn: bool,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dir: DataDir,
    },
    /// List the domains (built in, and those the local user registered) with their model
    /// kinds, actions and hyperparameters.
    Domains {
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dir: DataDir,
    },
    /// Print the REST API's OpenAPI document (what `/v1/openapi.json` serves; the Python client
    /// in `clients/python/` is generated from it).
    Openapi,
    /// Print a text picture of a state (JSON).
    Render {
        #[command(flatten)]
        domain: DomainArg,
        /// The state as JSON, in the domain's form.
        #[arg(long)]
        state: String,
        #[command(flatten)]
        dir: DataDir,
    },
    /// Learn model programs for a domain from a dataset (a stored, resumable learning run).
    Learn(learn::LearnArgs),
    /// Print a learning run's candidate trees.
    Tree(learn::TreeArgs),
    /// The paper's experiments: domains × methods × learning seeds × episodes, with every
    /// baseline, normalized returns, the figure and the tables (stored, resumable).
    Experiment(experiment::ExperimentArgs),
    /// Build the guest SDK and the built-in domain libraries now (the first compile does it too).
    Prepare {
        #[command(flatten)]
        dir: DataDir,
    },
    /// Benchmarks that print measured figures.
    Bench {
        #[command(subcommand)]
        which: BenchCommand,
    },
}

#[derive(Subcommand)]
enum BenchCommand {
    /// The REST service under load (Tiger steps per second, latency percentiles, memory).
    Service {
        /// Concurrent clients.
        #[arg(long, default_value_t = 20)]
        clients: usize,
        /// How long the clients step.
        #[arg(long, default_value_t = 30)]
        seconds: u64,
        /// Sessions left open for the memory figure.
        #[arg(long, default_value_t = 100)]
        open: usize,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dir: DataDir,
    },
    /// One refinement step without the LLM's latency (prompt, reply, cold compile, score, store).
    Learning {
        /// Refinement steps measured (distinct candidates, each compiled cold).
        #[arg(long, default_value_t = 5)]
        steps: usize,
        /// The domain (Tiger by default); its oracle's source is the candidate.
        #[command(flatten)]
        domain: DomainArg,
        /// The kind refined (the domain's observation model where it learns one, else its
        /// first kind).
        #[arg(long, value_parser = parse_kind)]
        kind: Option<ModelKind>,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dir: DataDir,
    },
    /// LLM round trips per usable candidate over the corpus of replies, with the baseline and
    /// the current reading; compile time of a candidate whose impl on an API type was rewritten.
    Replies {
        /// The corpus folder (`tests/replies/` of the project by default).
        #[arg(long)]
        corpus: Option<PathBuf>,
        /// Cold compiles timed per candidate for the impl rewrite's cost.
        #[arg(long, default_value_t = 5)]
        compiles: usize,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dir: DataDir,
    },
    /// Planner calls on Lava, Corners and Empty, belief updates on Tiger and MiniGrid, each with
    /// a reference measured in the same run.
    Planning {
        /// Episodes whose planner calls are timed, per domain.
        #[arg(long, default_value_t = 2)]
        episodes: usize,
        /// Time this domain's planner calls instead (no native reference; the Tiger and
        /// MiniGrid figures are left out).
        #[command(flatten)]
        domain: DomainArg,
        /// The planner timed: `belief-search`, `pomcp` or `lookahead` (default: each
        /// domain's own).
        #[arg(long)]
        planner: Option<String>,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dir: DataDir,
    },
    /// Sandbox overhead against native, compile and cache times, coverage time, memory.
    Sandbox {
        /// Distinct candidates compiled for the memory check.
        #[arg(long, default_value_t = 20)]
        candidates: usize,
        /// Modules loaded, instantiated and run for the memory check.
        #[arg(long, default_value_t = 1000)]
        loads: usize,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dir: DataDir,
    },
}

fn parse_kind(text: &str) -> Result<ModelKind, String> {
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

fn runtime() -> anyhow::Result<tokio::runtime::Runtime> {
    Ok(tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?)
}

use crate::edge::telemetry::init_tracing;

/// `pomdp-coder admin ...`.
#[derive(Subcommand)]
enum AdminCommand {
    /// Create a user and print its bearer token (shown once; only its hash is stored).
    CreateUser {
        name: String,
        /// The user may list users and revoke tokens.
        #[arg(long)]
        admin: bool,
    },
    /// Print a new token for an existing user.
    Token { name: String },
    /// Revoke every token of a user.
    Revoke { name: String },
    /// List the users.
    Users,
}

fn admin(command: AdminCommand, data_dir: PathBuf) -> anyhow::Result<()> {
    runtime()?.block_on(async {
        let store = crate::store::Store::open(&data_dir).await?;
        match command {
            AdminCommand::CreateUser { name, admin } => {
                anyhow::ensure!(
                    !name.trim().is_empty() && name.len() <= 100,
                    "a user name is 1 to 100 characters"
                );
                let (user, token) = store.create_user(&name, admin).await?;
                eprintln!(
                    "created user `{}` ({}){}; its token (shown once):",
                    user.name,
                    user.id,
                    if admin { ", admin" } else { "" }
                );
                println!("{token}");
            }
            AdminCommand::Token { name } => {
                let token = store
                    .issue_token(&name)
                    .await?
                    .ok_or_else(|| anyhow!("no user `{name}`"))?;
                println!("{token}");
            }
            AdminCommand::Revoke { name } => {
                let n = store
                    .revoke_tokens(&name)
                    .await?
                    .ok_or_else(|| anyhow!("no user `{name}`"))?;
                println!("revoked {n} token(s) of `{name}`");
            }
            AdminCommand::Users => {
                for user in store.users().await? {
                    println!(
                        "{}\t{}\t{}\t{}",
                        user.name,
                        user.id,
                        if user.is_admin { "admin" } else { "user" },
                        user.created_at
                    );
                }
            }
        }
        Ok(())
    })
}

fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Serve {
            addr,
            dir,
            local,
            max_body_bytes,
            max_sessions,
            max_runs,
            max_experiments,
            rate,
            rate_burst,
            session_cache_mib,
        } => {
            init_tracing();
            let mut config = Config::new(dir.data);
            config.service = ServiceLimits {
                max_body_bytes,
                caps: Caps {
                    sessions: max_sessions,
                    runs: max_runs,
                    experiments: max_experiments,
                },
                rate_per_second: rate,
                rate_burst,
                session_cache_bytes: session_cache_mib << 20,
            };
            runtime()?.block_on(async {
                let options = crate::edge::http::Options {
                    local,
                    ..Default::default()
                };
                let app = crate::edge::http::Application::build(config, &addr, options).await?;
                let bound = app.local_addr()?;
                if app.is_local() {
                    tracing::warn!(addr = %bound, "local mode: requests without a token act as the user `local`");
                }
                tracing::info!(addr = %bound, "pomdp-coder listening");
                // The tests and scripts read this line to find the port.
                println!("listening on http://{bound}");
                app.run().await
            })
        }
        Command::Admin { command, dir } => admin(command, dir.data),
        Command::Coverage {
            target,
            dataset,
            data_dir,
            seed,
            json,
        } => coverage(target, dataset, data_dir, seed, json),
        Command::Sample {
            target,
            condition,
            samples,
            seed,
            json,
            dir,
        } => sample(target, condition, samples, seed, json, dir.data),
        Command::Demos {
            domain,
            seed,
            episodes,
            policy,
            epsilon,
            out,
            dir,
        } => demos(domain, seed, episodes, policy, epsilon, out, dir.data),
        Command::Play(args) => play::play(args),
        Command::Episode {
            domain,
            models,
            planner,
            planner_settings,
            episodes,
            seed,
            particles,
            expansions,
            render,
            relearn,
            json,
            dir,
        } => episode(
            domain,
            EpisodeOptions {
                models,
                planner,
                planner_settings,
                episodes,
                seed,
                particles,
                expansions,
                render,
                relearn,
                json,
            },
            dir.data,
        ),
        Command::Domains { json, dir } => domains(json, dir.data),
        Command::Openapi => {
            print_json(&serde_json::to_value(crate::edge::http::openapi())?);
            Ok(())
        }
        Command::Render { domain, state, dir } => render(domain, state, dir.data),
        Command::Prepare { dir } => {
            init_tracing();
            let config = Config::new(dir.data);
            let programs = ProgramBuilder::new(&config.guest())?;
            let registry = config.registry();
            let rt = runtime()?;
            for name in crate::domain::list(&config.domains_dir()) {
                let domain = registry.builtin(&name)?;
                rt.block_on(programs.codec(&domain.api))
                    .with_context(|| format!("domain {name}"))?;
                println!("prepared {name}");
            }
            Ok(())
        }
        Command::Learn(args) => learn::learn(args),
        Command::Tree(args) => learn::tree(args),
        Command::Experiment(args) => experiment::experiment(args),
        Command::Bench {
            which:
                BenchCommand::Learning {
                    steps,
                    domain,
                    kind,
                    json,
                    dir,
                },
        } => learn::bench_learning(dir.data, &domain, kind, steps.max(1), json),
        Command::Bench {
            which:
                BenchCommand::Service {
                    clients,
                    seconds,
                    open,
                    json,
                    dir,
                },
        } => bench_service::run(&dir.data, clients.max(1), seconds.max(1), open, json),
        Command::Bench {
            which:
                BenchCommand::Sandbox {
                    candidates,
                    loads,
                    json,
                    dir,
                },
        } => bench::sandbox(Config::new(dir.data), candidates, loads, json),
        Command::Bench {
            which:
                BenchCommand::Replies {
                    corpus,
                    compiles,
                    json,
                    dir,
                },
        } => bench_replies::run(Config::new(dir.data), corpus, compiles, json),
        Command::Bench {
            which:
                BenchCommand::Planning {
                    episodes,
                    domain,
                    planner,
                    json,
                    dir,
                },
        } => {
            let kind = planner.as_deref().map(planner_kind).transpose()?;
            bench::planning(Config::new(dir.data), &domain, kind, episodes, json)
        }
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
            let store = crate::store::Store::open(&self.config.data_dir).await?;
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

fn read_file(path: &PathBuf, what: &str) -> anyhow::Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| anyhow!("cannot read the {what} {}: {e}", path.display()))
}

fn print_json(value: &serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(value).expect("JSON prints")
    );
}

fn coverage(
    ProgramArgs {
        domain,
        kind,
        program,
    }: ProgramArgs,
    dataset_path: Option<PathBuf>,
    data_dir: PathBuf,
    seed: u64,
    json: bool,
) -> anyhow::Result<()> {
    let source = read_file(&program, "program")?;
    let s = setup(data_dir, &domain)?;
    let dataset_path = dataset_path.unwrap_or_else(|| s.domain.demos_path());
    let text = read_file(&dataset_path, "dataset")?;
    let episodes =
        dataset::parse_jsonl(&text).map_err(|e| anyhow!("{}: {e}", dataset_path.display()))?;
    let codec = s.rt.block_on(s.programs.codec(&s.domain.api))?;
    let mut codec = codec.instantiate(seed).map_err(|e| anyhow!("{e}"))?;
    let lines = line_numbers(&text);
    let wire = dataset::encode(&mut codec, &episodes, &lines)
        .map_err(|e| anyhow!("{}: {e}", dataset_path.display()))?;
    let built =
        s.rt.block_on(s.programs.build(&s.domain.api, &source, &[kind]))?;
    let effort = Effort {
        paths: s.config.limits.enumeration_paths,
        samples: s.domain.samples_for(kind) as u32,
        seed,
    };
    let answer =
        CoverageAnswer::of_build(&built.program, kind, &wire, &episodes, &mut codec, effort);
    if json {
        print_json(&serde_json::to_value(&answer)?);
    } else {
        print_coverage(&answer);
    }
    Ok(())
}

/// The line number of each non-blank line, in order (episode i is on `lines[i]`).
fn line_numbers(text: &str) -> Vec<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, _)| i + 1)
        .collect()
}

fn print_coverage(answer: &CoverageAnswer) {
    if answer.outcome != Outcome::Ok {
        println!("outcome: {}\n{}", answer.outcome, answer.diagnostics);
        return;
    }
    let pct = |v: Option<f64>| {
        v.map(|c| format!("{:.1}%", 100.0 * c))
            .unwrap_or_else(|| "-".into())
    };
    println!(
        "coverage {} (train {}, test {}) over {} samples, {} ({} distinct conditions)",
        pct(answer.coverage),
        pct(answer.train_coverage),
        pct(answer.test_coverage),
        answer.samples,
        if answer.exact { "exact" } else { "sampled" },
        answer.conditions,
    );
    for u in answer.uncovered.iter().take(10) {
        let model: Vec<String> = u
            .model_outcomes
            .iter()
            .map(|o| format!("{} ({:.3})", o.outcome, o.probability))
            .collect();
        println!(
            "  uncovered: episode {} step {}: {} -> {} (model: {})",
            u.episode,
            u.step,
            u.condition,
            u.outcome,
            model.join(", ")
        );
    }
}

fn sample(
    ProgramArgs {
        domain,
        kind,
        program,
    }: ProgramArgs,
    condition: String,
    samples: Option<u32>,
    seed: u64,
    json: bool,
    data_dir: PathBuf,
) -> anyhow::Result<()> {
    let source = read_file(&program, "program")?;
    let condition: serde_json::Value =
        serde_json::from_str(&condition).map_err(|e| anyhow!("the condition is not JSON: {e}"))?;
    let s = setup(data_dir, &domain)?;
    let codec = s.rt.block_on(s.programs.codec(&s.domain.api))?;
    let mut codec = codec.instantiate(seed).map_err(|e| anyhow!("{e}"))?;
    let wire = dataset::condition_wire(&mut codec, kind, &condition).map_err(|e| anyhow!("{e}"))?;
    let built =
        s.rt.block_on(s.programs.build(&s.domain.api, &source, &[kind]))?;
    let effort = Effort {
        paths: s.config.limits.enumeration_paths,
        samples: samples.unwrap_or(s.domain.samples_for(kind) as u32),
        seed,
    };
    let answer = match &built.program {
        Err(failure) => DistributionAnswer::failed(failure.kind(), failure.diagnostics()),
        Ok(program) => DistributionAnswer::of_program(program, kind, &wire, &mut codec, effort),
    };
    if json {
        print_json(&serde_json::to_value(&answer)?);
    } else if answer.outcome != Outcome::Ok {
        println!("outcome: {}\n{}", answer.outcome, answer.diagnostics);
    } else {
        println!(
            "{} ({})",
            if answer.exact { "exact" } else { "sampled" },
            serde_json::to_value(answer.method)?
        );
        for o in &answer.outcomes {
            match (o.probability, o.count) {
                (Some(p), _) => println!("  {p:.6}  {}", o.outcome),
                (None, count) => println!("  {:>8}  {}", count.unwrap_or(0), o.outcome),
            }
        }
    }
    Ok(())
}

fn demos(
    domain: DomainArg,
    seed: u64,
    episodes: usize,
    policy: Option<String>,
    epsilon: Option<f64>,
    out: Option<PathBuf>,
    data_dir: PathBuf,
) -> anyhow::Result<()> {
    use crate::domain::demos::{Policy, Recording};
    let policy = match policy.as_deref() {
        None => None,
        Some(name) => Some(
            Policy::parse(name)
                .ok_or_else(|| anyhow!("unknown policy `{name}` (planner, expert or random)"))?,
        ),
    };
    let s = setup(data_dir, &domain)?;
    let recording = Recording::resolve(&s.domain, policy, epsilon, episodes, seed)?;
    let recorded = s.rt.block_on(crate::domain::demos::record(
        &s.programs,
        s.domain.clone(),
        recording,
    ))?;
    let mut text = String::new();
    for episode in &recorded {
        text.push_str(&serde_json::to_string(episode)?);
        text.push('\n');
    }
    match out {
        Some(path) => std::fs::write(&path, text)
            .with_context(|| format!("cannot write {}", path.display()))?,
        None => print!("{text}"),
    }
    Ok(())
}

/// What `episode` was asked for, besides the domain and the data folder.
struct EpisodeOptions {
    models: String,
    planner: Option<String>,
    planner_settings: Option<String>,
    episodes: usize,
    seed: u64,
    particles: Option<usize>,
    expansions: Option<usize>,
    render: bool,
    relearn: bool,
    json: bool,
}

fn episode(domain: DomainArg, o: EpisodeOptions, data_dir: PathBuf) -> anyhow::Result<()> {
    use crate::app::episode::{self, EpisodeMeans};
    use crate::logic::settings::{Overrides, PlannerSettings};
    let kind = o.planner.as_deref().map(planner_kind).transpose()?;
    if o.episodes == 0 || o.particles == Some(0) || o.expansions == Some(0) {
        return Err(anyhow!(
            "--episodes, --particles and --expansions must be at least 1"
        ));
    }
    let s = setup(data_dir, &domain)?;
    let world = s.oracle()?;
    let mut models_id = o.models.clone();
    let (mut models, set) = match models_id.as_str() {
        "oracle" => (world.clone(), None),
        id => {
            let (program, row) = s.model_set(id)?;
            (program, Some(row))
        }
    };
    // The run that learned the model set, which --relearn continues after each episode.
    let mut run_id = match (o.relearn, set) {
        (false, _) => None,
        (true, None) => {
            return Err(anyhow!(
                "--relearn needs --models: a model set `learn` made"
            ))
        }
        (true, Some(set)) => Some(set.run_id.ok_or_else(|| {
            anyhow!(
                "the model set `{models_id}` was assembled from programs, not learned: nothing to relearn"
            )
        })?),
    };
    let mut planner: PlannerSettings = match &o.planner_settings {
        Some(text) => serde_json::from_str(text).map_err(|e| {
            anyhow!("--planner-settings must be a JSON object of planner settings: {e}")
        })?,
        None => PlannerSettings::default(),
    };
    match (kind, planner.kind) {
        (Some(a), Some(b)) if a != b => {
            return Err(anyhow!(
                "--planner {} and --planner-settings' `kind` {} disagree",
                a.as_str(),
                b.as_str()
            ))
        }
        (Some(a), _) => planner.kind = Some(a),
        _ => {}
    }
    let settings = s
        .domain
        .episode_settings(&Overrides {
            planner,
            particles: o.particles,
            budget: o.expansions,
            ..Overrides::default()
        })
        .map_err(|e| anyhow!("{e} (--planner-settings, --particles, --expansions)"))?;
    let mut results = Vec::with_capacity(o.episodes);
    let mut summaries = Vec::with_capacity(o.episodes);
    for e in 0..o.episodes {
        let seed = o.seed.wrapping_add(e as u64);
        let render = |step: &dataset::Step| {
            if o.render {
                eprintln!("episode {e}, action {}:", step.action);
                eprint!(
                    "{}",
                    crate::domain::render::state(&step.state, s.domain.spec.picture.as_ref())
                );
                eprintln!(
                    "observation {}, reward {}{}",
                    step.observation,
                    step.reward,
                    if step.done { ", done" } else { "" }
                );
            }
        };
        let result = episode::run_episode_with(&s.domain, &world, &models, &settings, seed, render)
            .map_err(|f| anyhow!("episode {e}: a model failed while running: {f}"))?;
        if o.render {
            if let Some(last) = result.trajectory.last() {
                eprint!(
                    "{}",
                    crate::domain::render::state(&last.next_state, s.domain.spec.picture.as_ref())
                );
            }
        }
        if !o.json {
            println!(
                "episode {e} (seed {seed}): {} in {} steps, return {}, discounted return {:.4}",
                if result.success { "success" } else { "failure" },
                result.steps,
                result.total_return,
                result.discounted_return
            );
        }
        let mut summary = result.summary_json();
        summary["models"] = serde_json::json!(models_id);
        if let (Some(run), true) = (&run_id, e + 1 < o.episodes) {
            let learned = s.rt.block_on(learn::relearn(
                &s.config,
                &s.registry,
                &s.programs,
                run,
                &result.trajectory,
                o.json,
            ))?;
            let set = learned
                .model_set_id
                .clone()
                .ok_or_else(|| anyhow!("run {} succeeded without a model set", learned.id))?;
            if !o.json {
                println!("relearned: run {}, model set {set}", learned.id);
            }
            summary["relearned"] = serde_json::json!({"run_id": learned.id, "model_set_id": set});
            models = s.model_set(&set)?.0;
            models_id = set;
            run_id = Some(learned.id);
        }
        summaries.push(summary);
        results.push(result);
    }
    let means = EpisodeMeans::of(&results);
    if o.json {
        let mut value = serde_json::to_value(means)?;
        value["episodes"] = serde_json::Value::Array(summaries);
        print_json(&value);
    } else {
        println!(
            "mean return {:.4}, mean discounted return {:.4}, success rate {:.2}, mean steps {:.1}",
            means.mean_return, means.mean_discounted_return, means.success_rate, means.mean_steps
        );
    }
    Ok(())
}

/// The planner `--planner` names.
fn planner_kind(name: &str) -> anyhow::Result<crate::logic::plan::PlannerKind> {
    crate::logic::plan::PlannerKind::parse(name).ok_or_else(|| {
        anyhow!("unknown planner `{name}`: `belief-search` (or `astar`), `pomcp` or `lookahead`")
    })
}

/// `planner` with the fields of the JSON object `text` replaced.
fn domains(json: bool, data_dir: PathBuf) -> anyhow::Result<()> {
    let config = Config::new(data_dir);
    let rt = runtime()?;
    let registry = config.registry();
    let user = local_user_id(&config, &rt)?.unwrap_or_default();
    let (builtin, own) = registry.names(&user);
    let mut listed = Vec::new();
    for name in builtin.iter().chain(&own) {
        let domain = registry.find(&user, name)?;
        listed.push(serde_json::to_value(&domain.spec)?);
    }
    if json {
        print_json(&serde_json::json!({ "domains": listed }));
        return Ok(());
    }
    for spec in &listed {
        let names = |key: &str| -> String {
            spec[key]
                .as_array()
                .into_iter()
                .flatten()
                .map(|v| {
                    v.as_str()
                        .map(str::to_string)
                        .unwrap_or_else(|| v.to_string())
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!("{}", spec["name"].as_str().unwrap_or("?"));
        println!("  kinds:   {}", names("kinds"));
        println!("  actions: {}", names("actions"));
        println!(
            "  discount {}, max steps {}, planner {}",
            spec["discount"], spec["max_steps"], spec["planner"]
        );
    }
    Ok(())
}

/// Prints a picture of `state` after checking it against the domain's own `State` type.
fn render(domain: DomainArg, state: String, data_dir: PathBuf) -> anyhow::Result<()> {
    let state: serde_json::Value =
        serde_json::from_str(&state).map_err(|e| anyhow!("the state is not JSON: {e}"))?;
    let s = setup(data_dir, &domain)?;
    let codec = s.rt.block_on(s.programs.codec(&s.domain.api))?;
    let mut codec = codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
    dataset::to_wire(&mut codec, guest_sdk::abi::TYPE_STATE, &state)
        .map_err(|e| anyhow!("the state does not fit {}'s State: {e}", s.domain.name()))?;
    print!(
        "{}",
        crate::domain::render::state(&state, s.domain.spec.picture.as_ref())
    );
    Ok(())
}
