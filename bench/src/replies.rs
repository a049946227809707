//! `pomdp-coder-bench replies`: what reading replies the way a person would saves.
//!
//! - Round trips: every reply of the corpus (`tests/replies/`, see `llm::corpus`) is the first
//!   answer of a learning run (budget 0, the domain's demos, the real loop: reading,
//!   validation, rustc, wasmtime, coverage), once with the baseline reading (the last block that
//!   defines the function, `llm::reply::baseline`) and once with the current one, in the same
//!   run. Every later question (a bug fix, a re-ask) is answered with the domain's oracle in one
//!   block, the best an LLM can do, so the figures are the fewest round trips each reading
//!   allows. The figure is LLM round trips per usable candidate (a node that scored).
//! - Compile time: a candidate whose inherent `impl` on an API type the reading rewrote into a
//!   local trait, against the same model written with free functions (what a rule forbidding
//!   such impls would ask for), each compiled cold (rustc and wasmtime) in turns; and rustc alone
//!   on both and on the alternative to the rewrite, the domain's API compiled into every
//!   candidate (where such an impl is local and compiles as written).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context};
use guest_sdk::{Export, ModelKind};
use serde::Serialize;

use pomdp_coder::app::learn::{Learner, ProposerSpec, RunSettings};
use pomdp_coder::domain::dataset;
use pomdp_coder::domain::registry::Registry;
use pomdp_coder::edge::cli::print_json;
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::guest::source::corpus::{self, CorpusReply, Expect};
use pomdp_coder::guest::source::reply::{self, Reader};
use pomdp_coder::store::learning::NewRun;
use pomdp_coder::store::users::LOCAL_USER;
use pomdp_coder::store::Store;

/// One reply's round trips under one reading.
#[derive(Clone, Debug, Serialize)]
struct Trips {
    round_trips: usize,
    usable: bool,
    /// The first answer scored.
    first_try: bool,
}

#[derive(Debug, Serialize)]
struct ReplyFigures {
    name: String,
    correct: bool,
    baseline: Trips,
    current: Trips,
}

#[derive(Debug, Serialize)]
struct ReadingFigures {
    round_trips: usize,
    usable: usize,
    round_trips_per_usable: f64,
    correct_first_try: usize,
}

/// Runs the benchmark over the corpus in `corpus_dir` (the repository's by default).
pub fn run(
    config: Config,
    corpus_dir: Option<PathBuf>,
    compiles: usize,
    json: bool,
) -> anyhow::Result<()> {
    let dir = corpus_dir.unwrap_or_else(|| config.project_dir.join("tests/replies"));
    let replies = corpus::load(&dir)?;
    let rt = pomdp_coder::edge::cli::runtime()?;
    rt.block_on(async {
        let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
        let work = tempfile::Builder::new()
            .prefix("bench-replies-")
            .tempdir_in(&config.data_dir)
            .context("a folder for the benchmark's store")?;
        let store = Store::open(work.path()).await?;
        let user = store.ensure_user(LOCAL_USER).await?;
        let registry = Arc::new(config.registry());
        let learner = Learner::new(store.clone(), programs.clone(), registry.clone(), None);
        let per_reply = every_reply(&registry, &learner, &store, &user.id, &replies).await?;
        let report = Report {
            dir: &dir,
            replies: replies.len(),
            correct: per_reply.iter().filter(|r| r.correct).count(),
            baseline: ReadingFigures::of(&per_reply, |r| &r.baseline),
            current: ReadingFigures::of(&per_reply, |r| &r.current),
            compile: compile_times(&registry, &programs, compiles.max(1)).await?,
            rustc: rustc_times(&config, &registry, &programs, compiles.max(1)).await?,
            per_reply,
        };
        if json {
            print_json(&report.json());
        } else {
            report.print();
        }
        Ok(())
    })
}

/// Every reply's round trips under both readings, learned concurrently.
async fn every_reply(
    registry: &Arc<Registry>,
    learner: &Learner,
    store: &Store,
    user_id: &str,
    replies: &[CorpusReply],
) -> anyhow::Result<Vec<ReplyFigures>> {
    let mut tasks = tokio::task::JoinSet::new();
    for (index, reply) in replies.iter().enumerate() {
        for reader in [Reader::BaselineLastBlock, Reader::Current] {
            let (learner, store, user, reply) = (
                learner.clone(),
                store.clone(),
                user_id.to_string(),
                reply.clone(),
            );
            let registry = registry.clone();
            tasks.spawn(async move {
                let trips = trips(&registry, &learner, &store, &user, &reply, reader).await;
                (index, reader, trips)
            });
        }
    }
    let mut figures: Vec<Option<Trips>> = vec![None; replies.len() * 2];
    while let Some(done) = tasks.join_next().await {
        let (index, reader, trips) = done.context("a benchmark task")?;
        let trips = trips.with_context(|| replies[index].name.clone())?;
        figures[index * 2 + usize::from(reader.is_current())] = Some(trips);
    }
    Ok(replies
        .iter()
        .enumerate()
        .map(|(i, r)| ReplyFigures {
            name: r.name.clone(),
            correct: matches!(r.expect, Expect::Scores { .. }),
            baseline: figures[i * 2].clone().expect("every task reported"),
            current: figures[i * 2 + 1].clone().expect("every task reported"),
        })
        .collect())
}

impl ReadingFigures {
    /// The totals over `per_reply` of the reading `pick` picks.
    fn of(per_reply: &[ReplyFigures], pick: fn(&ReplyFigures) -> &Trips) -> ReadingFigures {
        let round_trips: usize = per_reply.iter().map(|r| pick(r).round_trips).sum();
        let usable = per_reply.iter().filter(|r| pick(r).usable).count();
        ReadingFigures {
            round_trips,
            usable,
            round_trips_per_usable: round_trips as f64 / usable.max(1) as f64,
            correct_first_try: per_reply
                .iter()
                .filter(|r| r.correct && pick(r).first_try)
                .count(),
        }
    }
}

/// Everything the benchmark measured.
struct Report<'a> {
    /// The corpus folder.
    dir: &'a Path,
    replies: usize,
    correct: usize,
    baseline: ReadingFigures,
    current: ReadingFigures,
    per_reply: Vec<ReplyFigures>,
    compile: Vec<CompileFigures>,
    rustc: Vec<RustcFigures>,
}

impl Report<'_> {
    /// The figures as one JSON object.
    fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "corpus": self.dir.display().to_string(),
            "replies": self.replies,
            "correct_replies": self.correct,
            "baseline_reading": self.baseline,
            "current_reading": self.current,
            "per_reply": self.per_reply,
            "impl_rewrite_compile": self.compile,
            "impl_rustc_only": self.rustc,
        })
    }

    /// The figures as lines.
    fn print(&self) {
        let correct = self.correct;
        println!(
            "{} replies of {} ({correct} correct, {} broken); every later question answered with the domain's oracle",
            self.replies,
            self.dir.display(),
            self.replies - correct
        );
        for (name, f) in [
            ("baseline reading (last block)", &self.baseline),
            ("current reading", &self.current),
        ] {
            println!(
                "  {name:30} {:3} round trips, {:2} usable candidates: {:.2} round trips per usable candidate; {}/{correct} correct replies scored on the first try",
                f.round_trips, f.usable, f.round_trips_per_usable, f.correct_first_try
            );
        }
        println!("  per reply (round trips, baseline -> current):");
        for r in &self.per_reply {
            println!(
                "    {:60} {} -> {}{}",
                r.name,
                r.baseline.round_trips,
                r.current.round_trips,
                if r.current.usable {
                    ""
                } else {
                    " (never usable)"
                }
            );
        }
        for c in &self.compile {
            println!(
                "cold compile (rustc + wasmtime), {}: free functions {:.0} ms, impl rewritten into a trait {:.0} ms (median of {}; {:+.1} %); reading the reply {:.0} µs (median of 21)",
                c.model, c.free_functions_ms, c.rewritten_ms, c.compiles, c.change_percent, c.reading_us
            );
        }
        for r in &self.rustc {
            println!(
                "rustc alone, {}: prebuilt API, free functions {:.0} ms; prebuilt API, impl rewritten {:.0} ms; API compiled into the candidate, impl as written {:.0} ms (median of {})",
                r.model,
                r.prebuilt_api_free_functions_ms,
                r.prebuilt_api_impl_rewritten_ms,
                r.api_in_candidate_impl_as_written_ms,
                r.compiles
            );
        }
    }
}

/// Round trips until a usable candidate for `reply` under `reader`: a run of budget 0 whose
/// first answer is the reply and every later one the domain's oracle.
async fn trips(
    registry: &Registry,
    learner: &Learner,
    store: &Store,
    user: &str,
    reply: &CorpusReply,
    reader: Reader,
) -> anyhow::Result<Trips> {
    let domain = registry.builtin(&reply.domain)?;
    let oracle = std::fs::read_to_string(domain.oracle_path())?;
    let kind = reply.kind.name();
    let mut script = format!("=== {kind}\n{}", reply.text);
    for _ in 0..pomdp_coder::app::learn::MAX_REASKS + pomdp_coder::app::learn::MAX_FIXES {
        script.push_str(&format!(
            "=== {kind}\nThe ground truth.\n\n```rust\n{oracle}```\n"
        ));
    }
    let episodes = dataset::parse_jsonl(&std::fs::read_to_string(domain.demos_path())?)?;
    let ds = store
        .create_dataset(user, domain.name(), "demos", &episodes, "demos")
        .await?;
    let settings = RunSettings {
        budget: 0,
        smoothing: pomdp_coder::logic::tree::DEFAULT_SMOOTHING,
        seed: 0,
        proposer: ProposerSpec::Scripted(script),
        refines: true,
        continue_from: None,
        reading: reader,
        joint: false,
        floor: None,
        given: None,
        parallel: 1,
        max_tokens: None,
        fit: false,
    };
    let run = store
        .create_run(NewRun {
            user_id: user,
            dataset_id: &ds.id,
            episodes: episodes.len() as i64,
            domain: domain.name(),
            kinds: &[pomdp_coder::logic::tree::Target::Kind(reply.kind)],
            proposer: "scripted",
            proposer_label: pomdp_coder::llm::SCRIPTED_LABEL,
            settings: &settings,
            max_active: None,
        })
        .await?;
    let summary = learner.drive(&run.id).await?;
    if summary.state != pomdp_coder::app::learn::RunState::Succeeded {
        return Err(anyhow!(
            "the run {:?}: {}",
            summary.state,
            summary.error.unwrap_or_default()
        ));
    }
    let nodes = store.nodes(&run.id, Some(kind)).await?;
    let node = nodes.first().ok_or_else(|| anyhow!("no node"))?;
    let k = &summary.kinds[&pomdp_coder::logic::tree::Target::Kind(reply.kind)];
    Ok(Trips {
        round_trips: k.llm_calls,
        usable: node.outcome == pomdp_coder::guest::builder::Outcome::Ok,
        first_try: node.outcome == pomdp_coder::guest::builder::Outcome::Ok && node.attempts == 1,
    })
}

/// One model's compile times with and without the impl rewrite.
#[derive(Debug, Serialize)]
struct CompileFigures {
    model: &'static str,
    compiles: usize,
    free_functions_ms: f64,
    rewritten_ms: f64,
    change_percent: f64,
    reading_us: f64,
}

/// A reply with an inherent impl on Tiger's `State`, and its model as free functions.
const TIGER_IMPL_REPLY: &str = "Listening is right 85% of the time.\n\n```rust
impl State {
    pub fn tiger_left(&self) -> bool {
        self.tiger_location == 0
    }

    pub fn true_growl(&self) -> Observation {
        if self.tiger_left() { Observation::HearLeft } else { Observation::HearRight }
    }

    pub const ACCURACY: f64 = 0.85;
}

fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => {
            if rng.bernoulli(State::ACCURACY) {
                next_state.true_growl()
            } else if next_state.tiger_left() {
                Observation::HearRight
            } else {
                Observation::HearLeft
            }
        }
        Action::OpenLeft | Action::OpenRight => Observation::None,
    }
}
```\n";

const TIGER_FREE_FUNCTIONS: &str = "fn tiger_left(state: &State) -> bool {
    state.tiger_location == 0
}

fn true_growl(state: &State) -> Observation {
    if tiger_left(state) { Observation::HearLeft } else { Observation::HearRight }
}

const ACCURACY: f64 = 0.85;

fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => {
            if rng.bernoulli(ACCURACY) {
                true_growl(next_state)
            } else if tiger_left(next_state) {
                Observation::HearRight
            } else {
                Observation::HearLeft
            }
        }
        Action::OpenLeft | Action::OpenRight => Observation::None,
    }
}
";

/// A reply with methods on MiniGrid's `State` and a helper struct, and the same as free
/// functions.
const MINIGRID_IMPL_REPLY: &str = "Forward moves unless blocked; turns change the direction.\n\n```rust
#[derive(Clone, Copy)]
struct Cell { x: i32, y: i32 }

impl State {
    fn front(&self) -> Cell {
        let (dx, dy) = DIR_TO_VEC[(self.agent_dir % 4) as usize];
        Cell { x: self.agent_pos.0 + dx, y: self.agent_pos.1 + dy }
    }

    fn cell(&self, c: Cell) -> u8 {
        if c.x < 0 || c.y < 0 || c.x as usize >= self.grid.len() || c.y as usize >= self.grid[0].len() {
            WALL
        } else {
            self.grid[c.x as usize][c.y as usize]
        }
    }

    fn set(&mut self, c: Cell, code: u8) {
        self.grid[c.x as usize][c.y as usize] = code;
    }
}

fn transition_func(state: &State, action: Action, _rng: &mut Rng) -> State {
    let mut next = state.clone();
    let front = state.front();
    let ahead = state.cell(front);
    match action {
        Action::Left => next.agent_dir = (state.agent_dir + 3) % 4,
        Action::Right => next.agent_dir = (state.agent_dir + 1) % 4,
        Action::Forward => {
            if matches!(ahead, EMPTY | OPEN_DOOR | GOAL | LAVA) {
                next.agent_pos = (front.x, front.y);
            }
        }
        Action::Pickup => {
            if state.carrying.is_none() && (ahead == KEY || ahead == BALL) {
                next.carrying = Some(ahead);
                next.set(front, EMPTY);
            }
        }
        Action::Drop => {
            if let Some(object) = state.carrying {
                if ahead == EMPTY {
                    next.set(front, object);
                    next.carrying = None;
                }
            }
        }
        Action::Toggle => match ahead {
            CLOSED_DOOR => next.set(front, OPEN_DOOR),
            OPEN_DOOR => next.set(front, CLOSED_DOOR),
            LOCKED_DOOR if state.carrying == Some(KEY) => next.set(front, OPEN_DOOR),
            _ => {}
        },
    }
    next
}
```\n";

const MINIGRID_FREE_FUNCTIONS: &str = "#[derive(Clone, Copy)]
struct Cell { x: i32, y: i32 }

fn front(state: &State) -> Cell {
    let (dx, dy) = DIR_TO_VEC[(state.agent_dir % 4) as usize];
    Cell { x: state.agent_pos.0 + dx, y: state.agent_pos.1 + dy }
}

fn cell(state: &State, c: Cell) -> u8 {
    if c.x < 0 || c.y < 0 || c.x as usize >= state.grid.len() || c.y as usize >= state.grid[0].len() {
        WALL
    } else {
        state.grid[c.x as usize][c.y as usize]
    }
}

fn set(state: &mut State, c: Cell, code: u8) {
    state.grid[c.x as usize][c.y as usize] = code;
}

fn transition_func(state: &State, action: Action, _rng: &mut Rng) -> State {
    let mut next = state.clone();
    let front = front(state);
    let ahead = cell(state, front);
    match action {
        Action::Left => next.agent_dir = (state.agent_dir + 3) % 4,
        Action::Right => next.agent_dir = (state.agent_dir + 1) % 4,
        Action::Forward => {
            if matches!(ahead, EMPTY | OPEN_DOOR | GOAL | LAVA) {
                next.agent_pos = (front.x, front.y);
            }
        }
        Action::Pickup => {
            if state.carrying.is_none() && (ahead == KEY || ahead == BALL) {
                next.carrying = Some(ahead);
                set(&mut next, front, EMPTY);
            }
        }
        Action::Drop => {
            if let Some(object) = state.carrying {
                if ahead == EMPTY {
                    set(&mut next, front, object);
                    next.carrying = None;
                }
            }
        }
        Action::Toggle => match ahead {
            CLOSED_DOOR => set(&mut next, front, OPEN_DOOR),
            OPEN_DOOR => set(&mut next, front, CLOSED_DOOR),
            LOCKED_DOOR if state.carrying == Some(KEY) => set(&mut next, front, OPEN_DOOR),
            _ => {}
        },
    }
    next
}
";

/// rustc alone (no wasmtime) on one model three ways: against the prebuilt domain library as free
/// functions and with the impl rewritten, and with the domain's API compiled into the candidate
/// itself, where the impl compiles as written (the alternative to the rewrite).
#[derive(Debug, Serialize)]
struct RustcFigures {
    model: &'static str,
    compiles: usize,
    prebuilt_api_free_functions_ms: f64,
    prebuilt_api_impl_rewritten_ms: f64,
    api_in_candidate_impl_as_written_ms: f64,
}

/// The code of `reply`'s one ```rust block.
fn block_of(reply: &str) -> &str {
    let start = reply.find("```rust\n").map_or(0, |i| i + "```rust\n".len());
    let end = reply[start..]
        .find("```")
        .map_or(reply.len(), |i| start + i);
    &reply[start..end]
}

/// A candidate crate with the domain's API inside it (so that an `impl` on its types is local),
/// its codecs and the export glue.
fn api_in_candidate_root(api: &str, source: &str, kind: ModelKind) -> String {
    format!(
        "mod api {{\n{api}\n}}\npub use api::*;\nguest_sdk::domain_codecs!();\n{source}\n\
         #[allow(unused_imports)]\nuse guest_sdk::Rng;\n\
         guest_sdk::export_program!(crate::__Domain; {} => {});\n",
        kind.name(),
        kind.function_name()
    )
}

async fn rustc_times(
    config: &Config,
    registry: &Registry,
    programs: &ProgramBuilder,
    compiles: usize,
) -> anyhow::Result<Vec<RustcFigures>> {
    let compiler = &programs.compiler;
    let rustc = compiler.toolchain().await?.rustc.clone();
    let sdk = compiler.sdk().await?.clone();
    let mut figures = Vec::new();
    for (model, domain, kind, impl_reply, free) in pairs() {
        let domain = registry.builtin(domain)?;
        let lib = compiler.domain_lib(&domain.api).await?;
        let api = reply::Api::of(&domain.api.source);
        let rewritten = reply::read(impl_reply, kind, &api)
            .proposal
            .map_err(|e| anyhow!("{model}: {e}"))?
            .source;
        let variants = [
            (
                pomdp_coder::guest::compile::crate_root(free, &[Export::Model(kind)]),
                Some(lib.rlib.clone()),
            ),
            (
                pomdp_coder::guest::compile::crate_root(&rewritten, &[Export::Model(kind)]),
                Some(lib.rlib.clone()),
            ),
            (
                api_in_candidate_root(&domain.api.source, block_of(impl_reply), kind),
                None,
            ),
        ];
        let mut times: [Vec<Duration>; 3] = Default::default();
        for i in 0..=compiles {
            for (which, (root, domain_rlib)) in variants.iter().enumerate() {
                let work = tempfile::tempdir_in(config.cache_dir())?;
                std::fs::write(
                    work.path()
                        .join(pomdp_coder::guest::compile::CANDIDATE_FILE),
                    root,
                )?;
                let externs: Vec<(&str, &std::path::Path)> = match domain_rlib {
                    Some(rlib) => vec![("domain", rlib.as_path())],
                    None => vec![("serde", sdk.serde.as_path())],
                };
                let mut command = std::process::Command::new(&rustc);
                command
                    .args(pomdp_coder::guest::compile::rustc_args(&sdk, &externs))
                    .args([
                        "-o",
                        "program.wasm",
                        pomdp_coder::guest::compile::CANDIDATE_FILE,
                    ])
                    .current_dir(work.path());
                let start = Instant::now();
                let out = tokio::task::spawn_blocking(move || command.output()).await??;
                let elapsed = start.elapsed();
                if !out.status.success() {
                    return Err(anyhow!(
                        "{model}, variant {which}: rustc failed: {}",
                        String::from_utf8_lossy(&out.stderr)
                    ));
                }
                if i > 0 {
                    times[which].push(elapsed);
                }
            }
        }
        let median = |v: &mut Vec<Duration>| {
            v.sort();
            v[v.len() / 2].as_secs_f64() * 1000.0
        };
        figures.push(RustcFigures {
            model,
            compiles,
            prebuilt_api_free_functions_ms: median(&mut times[0]),
            prebuilt_api_impl_rewritten_ms: median(&mut times[1]),
            api_in_candidate_impl_as_written_ms: median(&mut times[2]),
        });
    }
    Ok(figures)
}

/// The models timed: a reply with an inherent impl on an API type, and the same model written
/// with free functions.
fn pairs() -> [(
    &'static str,
    &'static str,
    ModelKind,
    &'static str,
    &'static str,
); 2] {
    [
        (
            "tiger observation (3 items on State)",
            "tiger",
            ModelKind::Observation,
            TIGER_IMPL_REPLY,
            TIGER_FREE_FUNCTIONS,
        ),
        (
            "minigrid-empty transition (3 methods on State)",
            "minigrid-empty",
            ModelKind::Transition,
            MINIGRID_IMPL_REPLY,
            MINIGRID_FREE_FUNCTIONS,
        ),
    ]
}

/// Cold compiles, in turns, of each pair's rewritten reply and its free-function twin.
async fn compile_times(
    registry: &Registry,
    programs: &ProgramBuilder,
    compiles: usize,
) -> anyhow::Result<Vec<CompileFigures>> {
    let nonce = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let mut figures = Vec::new();
    for (model, domain, kind, impl_reply, free) in pairs() {
        let domain = registry.builtin(domain)?;
        let api = reply::Api::of(&domain.api.source);
        let mut reading_times = Vec::new();
        for _ in 0..21 {
            let start = Instant::now();
            std::hint::black_box(reply::read(impl_reply, kind, &api));
            reading_times.push(start.elapsed());
        }
        reading_times.sort();
        let reading_time = reading_times[reading_times.len() / 2];
        let reading = reply::read(impl_reply, kind, &api);
        let rewritten = reading
            .proposal
            .map_err(|e| anyhow!("{model}: {e}"))?
            .source;
        if !reading
            .changes
            .iter()
            .any(|c| c.action == reply::ChangeAction::Rewrote)
        {
            return Err(anyhow!("{model}: the reading did not rewrite the impl"));
        }
        // One warm-up of each (the domain library, the first rustc of the process).
        let mut times: [Vec<Duration>; 2] = Default::default();
        for i in 0..=compiles {
            for (which, source) in [free, rewritten.as_str()].into_iter().enumerate() {
                let source = format!("// bench replies {nonce}-{i}\n{source}");
                let built = programs.build(&domain.api, &source, &[kind]).await?;
                if built.source != "compiled" {
                    return Err(anyhow!("{model}: not compiled cold ({})", built.source));
                }
                built
                    .program
                    .map_err(|f| anyhow!("{model}: {}", f.diagnostics()))?;
                if i > 0 {
                    times[which].push(built.elapsed);
                }
            }
        }
        let median = |v: &mut Vec<Duration>| {
            v.sort();
            v[v.len() / 2].as_secs_f64() * 1000.0
        };
        let free_ms = median(&mut times[0]);
        let rewritten_ms = median(&mut times[1]);
        figures.push(CompileFigures {
            model,
            compiles,
            free_functions_ms: free_ms,
            rewritten_ms,
            change_percent: (rewritten_ms / free_ms - 1.0) * 100.0,
            reading_us: reading_time.as_secs_f64() * 1e6,
        });
    }
    Ok(figures)
}
