//! `pomdp-coder bench sandbox` and `bench planning`: figures measured in one run, as ratios
//! against a reference measured in the same run where there is one (the same program compiled
//! natively, behind the same planning code).

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::anyhow;
use guest_sdk::{abi, ModelKind, Rng};
use rand::SeedableRng;
use serde_json::json;

use crate::app::episode::{self, EpisodeMeans, SeededModel};
use crate::app::evaluate;
use crate::domain::dataset;
use crate::domain::world::World;
use crate::domain::Domain;
use crate::edge::cli::native::{self, NativeDraws};
use crate::edge::config::Config;
use crate::guest::builder::ProgramBuilder;
use crate::guest::model::{self, Enumerated, ProgramCalls, SandboxModel};
use crate::guest::outcomes::Effort;
use crate::guest::sandbox::RunFailure;
use crate::logic::coverage::{ChoicePoint, Distribution, Replayed, Runner};
use crate::logic::plan::{self, Belief, FilterSettings, Model, PlannerKind, SharedAnswers};
use crate::logic::settings::{EpisodeSettings, Overrides, PlannerSettings};

/// Resident memory of this process, in MiB.
fn rss_mib() -> f64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: f64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .unwrap_or(0.0);
    pages * 4096.0 / (1024.0 * 1024.0)
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// Time per model call through the sandbox and natively, on one condition: the fastest round of
/// each (load from other processes only ever adds time), and the median round beside it.
struct CallTimes {
    wasm_ns: f64,
    native_ns: f64,
    wasm_median_ns: f64,
    native_median_ns: f64,
    calls_per_round: usize,
}

impl CallTimes {
    fn ratio(&self) -> f64 {
        self.wasm_ns / self.native_ns
    }

    fn median_ratio(&self) -> f64 {
        self.wasm_median_ns / self.native_median_ns
    }

    fn json(&self) -> serde_json::Value {
        json!({
            "wasm_native_ratio": self.ratio(),
            "wasm_ns_per_call": self.wasm_ns,
            "native_ns_per_call": self.native_ns,
            "median_wasm_native_ratio": self.median_ratio(),
            "median_wasm_ns_per_call": self.wasm_median_ns,
            "median_native_ns_per_call": self.native_median_ns,
            "calls_per_round": self.calls_per_round,
        })
    }
}

impl std::fmt::Display for CallTimes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "sandbox {:.0} ns/call ({:.0}/s), native {:.0} ns/call; ratio {:.2} \
             (median rounds: {:.0} and {:.0} ns, ratio {:.2})",
            self.wasm_ns,
            1e9 / self.wasm_ns,
            self.native_ns,
            self.ratio(),
            self.wasm_median_ns,
            self.native_median_ns,
            self.median_ratio()
        )
    }
}

type NativeDispatch = fn(u32, &[u8], &mut Rng) -> guest_sdk::glue::RunResult;

/// Rounds of the call benchmark, and how long a round of sandboxed calls should take: short
/// enough that most rounds run without being preempted on a shared machine.
const CALL_ROUNDS: usize = 40;
const ROUND_NANOS: f64 = 300_000.0;

/// Runs operation `op` on `condition` in the sandbox and natively, in alternating rounds (so that
/// both sides see the same machine load) of as many calls as fit in [`ROUND_NANOS`] of sandboxed
/// calls (measured in a first round of each, which warms both up). Every output is an owned
/// buffer on both sides.
fn call_times(
    program: &crate::guest::sandbox::Program,
    native: NativeDispatch,
    op: u32,
    condition: &[u8],
) -> anyhow::Result<CallTimes> {
    let mut instance = program.instantiate(1).map_err(|e| anyhow!("{e}"))?;
    let mut rng = Rng::native(Box::new(NativeDraws(
        rand_chacha::ChaCha8Rng::seed_from_u64(1),
    )));
    let mut sandboxed = |calls: usize| -> anyhow::Result<f64> {
        let t = Instant::now();
        for _ in 0..calls {
            let out = instance.call(op, condition).map_err(|e| anyhow!("{e}"))?;
            std::hint::black_box(out);
        }
        Ok(t.elapsed().as_nanos() as f64 / calls as f64)
    };
    let mut compiled = |calls: usize| -> anyhow::Result<f64> {
        let t = Instant::now();
        for _ in 0..calls {
            let out = native(op, std::hint::black_box(condition), &mut rng)
                .map_err(|(_, m)| anyhow!("{m}"))?;
            std::hint::black_box(out);
        }
        Ok(t.elapsed().as_nanos() as f64 / calls as f64)
    };
    let first = sandboxed(2_000)?;
    compiled(2_000)?;
    let calls = ((ROUND_NANOS / first) as usize).clamp(100, 20_000);
    let (mut wasm, mut native) = (Vec::new(), Vec::new());
    for _ in 0..CALL_ROUNDS {
        wasm.push(sandboxed(calls)?);
        native.push(compiled(calls)?);
    }
    let fastest = |xs: &[f64]| xs.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(CallTimes {
        wasm_ns: fastest(&wasm),
        native_ns: fastest(&native),
        wasm_median_ns: median(wasm),
        native_median_ns: median(native),
        calls_per_round: calls,
    })
}

/// Times the coverage of `program` (exporting all kinds) on encoded demonstrations, per kind.
fn time_coverage(
    program: &crate::guest::sandbox::Program,
    domain: &Domain,
    wire: &[Vec<dataset::WireStep>],
    paths: usize,
    say: &dyn Fn(String),
) -> anyhow::Result<serde_json::Map<String, serde_json::Value>> {
    let mut times = serde_json::Map::new();
    for kind in ModelKind::ALL {
        let effort = Effort {
            paths,
            samples: domain.samples_for(kind) as u32,
            seed: 0,
        };
        let t = Instant::now();
        let report = evaluate::coverage(program, kind, wire, effort).map_err(|e| anyhow!("{e}"))?;
        let elapsed = ms(t.elapsed());
        say(format!(
            "coverage of the oracle on {}, {kind}: {elapsed:.2} ms ({} samples, {} conditions, {}, coverage {:?})",
            domain.name(),
            report.samples,
            report.conditions,
            if report.exact { "exact" } else { "sampled" },
            report.coverage
        ));
        times.insert(kind.name().into(), elapsed.into());
    }
    Ok(times)
}

pub fn sandbox(
    config: Config,
    candidates: usize,
    loads: usize,
    json_out: bool,
) -> anyhow::Result<()> {
    let rt = super::runtime()?;
    let domain = config.registry().builtin("tiger")?;
    let programs = ProgramBuilder::new(&config.guest())?;
    let oracle = std::fs::read_to_string(domain.oracle_path())?;
    let say = |line: String| {
        if !json_out {
            eprintln!("{line}");
        }
    };

    let start = Instant::now();
    let codec = rt.block_on(programs.codec(&domain.api))?;
    say(format!(
        "setup (SDK and domain libraries, once per data folder): {:.0} ms",
        ms(start.elapsed())
    ));

    // Cold compiles of a typical candidate (the oracle, made distinct so nothing is cached).
    let nonce = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let mut cold = Vec::new();
    for i in 0..3 {
        let source = format!("{oracle}\n// bench {nonce} {i}\n");
        let built = rt.block_on(programs.build(&domain.api, &source, &ModelKind::ALL))?;
        built
            .program
            .map_err(|f| anyhow!("the oracle failed: {}", f.diagnostics()))?;
        cold.push(ms(built.elapsed));
    }
    let cold_ms = median(cold);
    say(format!(
        "cold compile (rustc + wasmtime, median of 3): {cold_ms:.0} ms"
    ));

    let source = format!("{oracle}\n// bench {nonce} 0\n");
    programs.forget_loaded();
    let disk = rt.block_on(programs.build(&domain.api, &source, &ModelKind::ALL))?;
    let memory = rt.block_on(programs.build(&domain.api, &source, &ModelKind::ALL))?;
    let program = memory
        .program
        .map_err(|f| anyhow!("the oracle failed: {}", f.diagnostics()))?;
    say(format!(
        "cached load: {:.2} ms from disk, {:.3} ms from memory",
        ms(disk.elapsed),
        ms(memory.elapsed)
    ));

    // Model calls per second, sandboxed and native, on the same condition.
    let mut codec_instance = codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
    let condition = dataset::condition_wire(
        &mut codec_instance,
        ModelKind::Observation,
        &json!({"next_state": {"tiger_location": 0}, "action": "LISTEN"}),
    )
    .map_err(|e| anyhow!("{e}"))?;
    let op = ModelKind::Observation.op();
    let tiger_native = native::tiger::oracle::__dispatch;
    let tiger = call_times(&program, tiger_native, op, &condition)?;
    say(format!(
        "tiger observation calls (LISTEN: one draw): {tiger}"
    ));
    // Where the fixed cost goes: the same model on a condition that draws nothing, and the
    // cheapest call there is (the domain's empty state: no decoding, no model function).
    let no_draw = dataset::condition_wire(
        &mut codec_instance,
        ModelKind::Observation,
        &json!({"next_state": {"tiger_location": 0}, "action": "OPEN_LEFT"}),
    )
    .map_err(|e| anyhow!("{e}"))?;
    let tiger_no_draw = call_times(&program, tiger_native, op, &no_draw)?;
    say(format!(
        "tiger observation calls (OPEN_LEFT: no draw): {tiger_no_draw}"
    ));
    let empty_state = call_times(&program, tiger_native, abi::OP_EMPTY_STATE, &[])?;
    say(format!(
        "empty-state calls (no model function): {empty_state}"
    ));

    // The same on a grid-sized state: MiniGrid Lava's observation of a demonstration's state.
    let lava = config.registry().builtin("minigrid-lava")?;
    let lava_source = std::fs::read_to_string(lava.oracle_path())?;
    let lava_program = rt
        .block_on(programs.build(&lava.api, &lava_source, &ModelKind::ALL))?
        .program
        .map_err(|f| anyhow!("the lava oracle failed: {}", f.diagnostics()))?;
    let lava_codec = rt.block_on(programs.codec(&lava.api))?;
    let mut lava_codec = lava_codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
    let lava_demos = dataset::parse_jsonl(&std::fs::read_to_string(lava.demos_path())?)?;
    let step = &lava_demos[0][lava_demos[0].len() / 2];
    let lava_condition = dataset::condition_wire(
        &mut lava_codec,
        ModelKind::Observation,
        &json!({"next_state": step.next_state, "action": step.action}),
    )
    .map_err(|e| anyhow!("{e}"))?;
    let grid = call_times(
        &lava_program,
        native::minigrid_lava::oracle::__dispatch,
        op,
        &lava_condition,
    )?;
    say(format!(
        "minigrid-lava observation calls (10x10 grid state): {grid}"
    ));

    // Coverage of the oracle on the domain's demonstrations, once compiled.
    let text = std::fs::read_to_string(domain.demos_path())?;
    let episodes = dataset::parse_jsonl(&text)?;
    let wire = dataset::encode(&mut codec_instance, &episodes, &[])?;
    let coverage_ms = time_coverage(
        &program,
        &domain,
        &wire,
        config.limits.enumeration_paths,
        &say,
    )?;

    // The same on a grid domain's demonstrations (larger states, more distinct conditions).
    let lava_wire = dataset::encode(&mut lava_codec, &lava_demos, &[])?;
    let lava_coverage_ms = time_coverage(
        &lava_program,
        &lava,
        &lava_wire,
        config.limits.enumeration_paths,
        &say,
    )?;

    // Memory across many candidates: distinct compiles, then many loads, instantiations and runs.
    let rss_start = rss_mib();
    let mut wasm = None;
    for i in 0..candidates {
        let source = format!("{oracle}\n// memory {nonce} {i}\n");
        if wasm.is_none() {
            wasm = rt
                .block_on(programs.compiler.compile(
                    &domain.api,
                    &source,
                    &ModelKind::ALL.map(guest_sdk::Export::Model),
                ))?
                .ok();
        }
        let built = rt.block_on(programs.build(&domain.api, &source, &ModelKind::ALL))?;
        if let Ok(p) = built.program {
            let mut inst = p.instantiate(i as u64).map_err(|e| anyhow!("{e}"))?;
            for _ in 0..100 {
                inst.call(op, &condition).map_err(|e| anyhow!("{e}"))?;
            }
        }
    }
    let rss_after_compiles = rss_mib();
    let wasm = wasm.ok_or_else(|| anyhow!("no module to load"))?;
    let mut rss_warm = rss_after_compiles;
    for i in 0..loads {
        let p = programs.sandbox.load(&wasm).map_err(|e| anyhow!("{e}"))?;
        let mut inst = p.instantiate(i as u64).map_err(|e| anyhow!("{e}"))?;
        for _ in 0..100 {
            inst.call(op, &condition).map_err(|e| anyhow!("{e}"))?;
        }
        if i == loads / 10 {
            rss_warm = rss_mib();
        }
    }
    let rss_end = rss_mib();
    say(format!(
        "resident memory: {rss_start:.0} MiB before, {rss_after_compiles:.0} MiB after {candidates} compiled candidates, \
         {rss_warm:.0} MiB after {} loads, {rss_end:.0} MiB after {loads} loads (each instantiated and run 100 times)",
        loads / 10
    ));

    let report = json!({
        "wasm_native_ratio": tiger.ratio(),
        "wasm_ns_per_call": tiger.wasm_ns,
        "native_ns_per_call": tiger.native_ns,
        "median_wasm_native_ratio": tiger.median_ratio(),
        "calls_per_second": 1e9 / tiger.wasm_ns,
        "rounds": CALL_ROUNDS,
        "calls_per_round": tiger.calls_per_round,
        "no_draw": tiger_no_draw.json(),
        "empty_state": empty_state.json(),
        "grid": grid.json(),
        "cold_compile_ms": cold_ms,
        "cached_load_disk_ms": ms(disk.elapsed),
        "cached_load_memory_ms": ms(memory.elapsed),
        "coverage_ms": coverage_ms,
        "minigrid_lava_coverage_ms": lava_coverage_ms,
        "rss_mib": {
            "start": rss_start,
            "after_compiles": rss_after_compiles,
            "after_warmup_loads": rss_warm,
            "end": rss_end,
            "candidates": candidates,
            "loads": loads,
        },
    });
    if json_out {
        println!("{}", serde_json::to_string_pretty(&report)?);
    }
    Ok(())
}

/// A natively compiled oracle behind [`Model`], with the same exact-distribution caching as
/// [`SandboxModel`] (enumeration by replaying choices natively), as the planning benchmark's
/// reference.
struct NativeModel {
    dispatch: NativeDispatch,
    rng: Rng,
    /// Kept as a sandbox model keeps them, so the two are compared on equal terms.
    answers: Arc<SharedAnswers>,
}

/// Answers choices from a prefix, then the first alternative, recording the new points.
#[derive(Default)]
struct Replay {
    prefix: Vec<u32>,
    position: usize,
    points: Vec<ChoicePoint>,
    continuous: bool,
}

struct ReplaySource(Rc<RefCell<Replay>>);

impl guest_sdk::ChoiceSource for ReplaySource {
    fn choose(&mut self, weights: &[f64]) -> usize {
        let total: f64 = weights.iter().sum();
        let alternatives = weights
            .iter()
            .enumerate()
            .filter(|(_, w)| **w > 0.0)
            .map(|(i, w)| (i as u32, w / total))
            .collect();
        self.answer(alternatives) as usize
    }

    fn choose_uniform(&mut self, n: u32) -> u32 {
        self.answer((0..n).map(|i| (i, 1.0 / f64::from(n))).collect())
    }

    fn uniform01(&mut self) -> f64 {
        self.0.borrow_mut().continuous = true;
        0.5
    }
}

impl ReplaySource {
    fn answer(&mut self, alternatives: Vec<(u32, f64)>) -> u32 {
        let mut r = self.0.borrow_mut();
        if r.position < r.prefix.len() {
            r.position += 1;
            return r.prefix[r.position - 1];
        }
        r.position += 1;
        let first = alternatives[0].0;
        r.points.push(ChoicePoint { alternatives });
        first
    }
}

struct NativeRunner<'a> {
    dispatch: NativeDispatch,
    op: u32,
    condition: &'a [u8],
    rng: &'a mut Rng,
}

impl Runner for NativeRunner<'_> {
    type Error = RunFailure;

    fn replay(&mut self, prefix: &[u32]) -> Result<Replayed, RunFailure> {
        let shared = Rc::new(RefCell::new(Replay {
            prefix: prefix.to_vec(),
            ..Replay::default()
        }));
        let mut rng = Rng::native(Box::new(ReplaySource(shared.clone())));
        let outcome = (self.dispatch)(self.op, self.condition, &mut rng)
            .map_err(|(_, m)| RunFailure::BadOutput(m))?;
        let mut r = shared.borrow_mut();
        if r.continuous {
            return Ok(Replayed::NotEnumerable {
                reason: "a continuous draw".into(),
            });
        }
        Ok(Replayed::Done {
            outcome,
            new_points: std::mem::take(&mut r.points),
        })
    }

    fn sample(&mut self) -> Result<Vec<u8>, RunFailure> {
        (self.dispatch)(self.op, self.condition, self.rng)
            .map_err(|(_, m)| RunFailure::BadOutput(m))
    }
}

impl NativeModel {
    fn new(dispatch: NativeDispatch, seed: u64) -> NativeModel {
        NativeModel {
            dispatch,
            rng: NativeModel::rng(seed),
            answers: Arc::default(),
        }
    }

    fn rng(seed: u64) -> Rng {
        Rng::native(Box::new(NativeDraws(
            rand_chacha::ChaCha8Rng::seed_from_u64(seed),
        )))
    }
}

impl ProgramCalls for NativeModel {
    fn call(&mut self, kind: ModelKind, input: &[u8]) -> Result<Vec<u8>, RunFailure> {
        (self.dispatch)(kind.op(), input, &mut self.rng).map_err(|(_, m)| RunFailure::BadOutput(m))
    }

    /// Within the sandbox's path budget.
    fn enumerate(&mut self, kind: ModelKind, condition: &[u8]) -> Enumerated {
        let mut runner = NativeRunner {
            dispatch: self.dispatch,
            op: kind.op(),
            condition,
            rng: &mut self.rng,
        };
        Ok(
            match crate::logic::coverage::distribution::enumerate(
                &mut runner,
                model::OBSERVATION_PATHS,
            )? {
                Ok(Distribution::Exact { probabilities, .. }) => {
                    Some(probabilities.into_iter().collect())
                }
                _ => None,
            },
        )
    }

    fn shared_answers(&self) -> &SharedAnswers {
        &self.answers
    }
}

impl SeededModel for NativeModel {
    fn reseed(&mut self, seed: u64) {
        self.rng = NativeModel::rng(seed);
    }
}

/// Median, 90th percentile and mean of `xs` (ms).
fn spread(xs: &[f64]) -> (f64, f64, f64) {
    let mut sorted = xs.to_vec();
    sorted.sort_by(f64::total_cmp);
    let at = |q: f64| sorted[((sorted.len() - 1) as f64 * q).round() as usize];
    let mean = xs.iter().sum::<f64>() / xs.len().max(1) as f64;
    (at(0.5), at(0.9), mean)
}

/// The released Python code's figures on this machine (issue 5), for the speed-up column.
const RELEASED_MS: [(&str, f64); 4] = [
    ("minigrid-lava", 2300.0),
    ("minigrid-corners", 2900.0),
    ("minigrid-empty", 86.0),
    ("tiger-update", 330.0),
];

fn released_ms(name: &str) -> f64 {
    RELEASED_MS
        .iter()
        .find(|(n, _)| *n == name)
        .map_or(f64::NAN, |(_, ms)| *ms)
}

/// Planner-call times over `episodes` seeded episodes with the domain's own settings.
/// The domain's episode settings, with `kind`'s planner in place of the domain's.
fn planner_settings(domain: &Domain, kind: Option<PlannerKind>) -> anyhow::Result<EpisodeSettings> {
    Ok(domain.episode_settings(&Overrides {
        planner: PlannerSettings {
            kind,
            ..PlannerSettings::default()
        },
        ..Overrides::default()
    })?)
}

fn planner_calls<M: SeededModel>(
    domain: &Domain,
    kind: Option<PlannerKind>,
    world: &crate::guest::sandbox::Program,
    codec: &mut crate::guest::sandbox::GuestInstance,
    episodes: usize,
    mut model_for: impl FnMut(u64) -> anyhow::Result<M>,
) -> anyhow::Result<(Vec<f64>, EpisodeMeans)> {
    let settings = planner_settings(domain, kind)?;
    let mut times = Vec::new();
    let mut results = Vec::new();
    for seed in 0..episodes as u64 {
        let mut model = model_for(seed)?;
        let result = episode::run_episode_on(
            domain,
            world,
            &mut model,
            codec,
            &settings,
            seed,
            |_| {},
            |d| times.push(ms(d)),
        )
        .map_err(|e| anyhow!("{}: {e}", domain.name()))?;
        results.push(result);
    }
    Ok((times, EpisodeMeans::of(&results)))
}

/// Times `update` `reps` times (ms each) after one warm-up call.
fn time_updates(
    reps: usize,
    mut update: impl FnMut(u64) -> anyhow::Result<()>,
) -> anyhow::Result<(f64, Vec<f64>)> {
    let t = Instant::now();
    update(0)?;
    let cold = ms(t.elapsed());
    let mut times = Vec::with_capacity(reps);
    for rep in 1..=reps as u64 {
        let t = Instant::now();
        update(rep)?;
        times.push(ms(t.elapsed()));
    }
    Ok((cold, times))
}

pub fn planning(
    config: Config,
    domain: &super::DomainArg,
    kind: Option<PlannerKind>,
    episodes: usize,
    json_out: bool,
) -> anyhow::Result<()> {
    let episodes = episodes.max(1);
    let rt = super::runtime()?;
    let programs = ProgramBuilder::new(&config.guest())?;
    let registry = config.registry();
    let say = |line: String| {
        if !json_out {
            eprintln!("{line}");
        }
    };
    let oracle =
        |domain: &Domain| -> anyhow::Result<std::sync::Arc<crate::guest::sandbox::Program>> {
            let source = std::fs::read_to_string(domain.oracle_path())?;
            rt.block_on(programs.build(&domain.api, &source, &ModelKind::ALL))?
                .program
                .map_err(|f| anyhow!("the {} oracle failed: {}", domain.name(), f.diagnostics()))
        };
    let mut report = serde_json::Map::new();

    // A domain named on the command line: its planner calls, with its own settings.
    if domain.given() {
        let domain = domain.resolve(&registry, &config, &rt)?;
        let program = oracle(&domain)?;
        let mut codec = program.instantiate(0).map_err(|e| anyhow!("{e}"))?;
        let (times, means) =
            planner_calls(&domain, kind, &program, &mut codec, episodes, |seed| {
                SandboxModel::instantiate(&program, seed).map_err(|e| anyhow!("{e}"))
            })?;
        let (median, p90, mean) = spread(&times);
        let planner = planner_settings(&domain, kind)?.planner.name();
        say(format!(
            "{} {planner} planner call ({} calls over {episodes} episodes): median {median:.2} ms, p90 {p90:.2} ms, mean {mean:.2} ms; success rate {:.2}, mean discounted return {:.4}",
            domain.name(),
            times.len(),
            means.success_rate,
            means.mean_discounted_return
        ));
        report.insert(
            domain.name().into(),
            json!({"planner": planner, "calls": times.len(), "median_ms": median, "p90_ms": p90, "mean_ms": mean,
                   "success_rate": means.success_rate, "mean_discounted_return": means.mean_discounted_return}),
        );
        if json_out {
            println!("{}", serde_json::to_string_pretty(&report)?);
        }
        return Ok(());
    }

    // Planner calls, with the domain's settings (the released code's MiniGrid settings).
    for name in ["minigrid-lava", "minigrid-corners", "minigrid-empty"] {
        let domain = registry.builtin(name)?;
        let program = oracle(&domain)?;
        let mut codec = program.instantiate(0).map_err(|e| anyhow!("{e}"))?;
        let (times, means) =
            planner_calls(&domain, kind, &program, &mut codec, episodes, |seed| {
                SandboxModel::instantiate(&program, seed).map_err(|e| anyhow!("{e}"))
            })?;
        let (median, p90, mean) = spread(&times);
        let released = released_ms(name);
        let mut entry = json!({
            "calls": times.len(),
            "median_ms": median,
            "p90_ms": p90,
            "mean_ms": mean,
            "max_ms": times.iter().copied().fold(0.0, f64::max),
            "success_rate": means.success_rate,
            "mean_discounted_return": means.mean_discounted_return,
            "released_code_mean_ms": released,
            "speedup_vs_released_mean": released / mean,
        });
        let mut line = format!(
            "{name} planner call ({} calls over {episodes} episodes): median {median:.2} ms, p90 {p90:.2} ms, \
             mean {mean:.2} ms; released code {released:.0} ms mean: {:.0}x",
            times.len(),
            released / mean
        );
        if name == "minigrid-lava" {
            let (native, _) =
                planner_calls(&domain, kind, &program, &mut codec, episodes, |seed| {
                    Ok(NativeModel::new(
                        native::minigrid_lava::oracle::__dispatch,
                        seed,
                    ))
                })?;
            let (n_median, n_p90, n_mean) = spread(&native);
            entry["native_median_ms"] = n_median.into();
            entry["native_p90_ms"] = n_p90.into();
            entry["sandbox_native_ratio_median"] = (median / n_median).into();
            line.push_str(&format!(
                "; native oracle: median {n_median:.2} ms, p90 {n_p90:.2} ms, mean {n_mean:.2} ms, ratio {:.2}",
                median / n_median
            ));
        }
        say(line);
        report.insert(name.into(), entry);
    }

    // A Tiger belief update with 3000 particles: LISTEN, HEAR_LEFT from the uniform belief.
    let tiger = registry.builtin("tiger")?;
    let tiger_program = oracle(&tiger)?;
    let mut codec = tiger_program.instantiate(0).map_err(|e| anyhow!("{e}"))?;
    let listen = dataset::to_wire(&mut codec, abi::TYPE_ACTION, &json!("LISTEN"))?;
    let hear_left = dataset::to_wire(&mut codec, abi::TYPE_OBSERVATION, &json!("HEAR_LEFT"))?;
    let filter = FilterSettings {
        particles: 3000,
        max_rejuvenations: 250_000,
    };
    let figures =
        |model: &mut dyn FnMut(&Belief, u64) -> anyhow::Result<()>,
         belief: &Belief|
         -> anyhow::Result<(f64, Vec<f64>)> { time_updates(200, |rep| model(belief, rep)) };
    let mut sandbox_tiger =
        SandboxModel::instantiate(&tiger_program, 1).map_err(|e| anyhow!("{e}"))?;
    let uniform = plan::initial_belief(&mut sandbox_tiger, 3000).map_err(|e| anyhow!("{e}"))?;
    let step = |model: &mut dyn ModelRef, belief: &Belief, rep: u64| -> anyhow::Result<()> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(rep);
        model.update(belief, &listen, &hear_left, &filter, &mut rng)
    };
    let (cold, sandbox_times) = figures(&mut |b, rep| step(&mut sandbox_tiger, b, rep), &uniform)?;
    let mut native_tiger = NativeModel::new(native::tiger::oracle::__dispatch, 1);
    let (native_cold, native_times) =
        figures(&mut |b, rep| step(&mut native_tiger, b, rep), &uniform)?;
    let (median, p90, _) = spread(&sandbox_times);
    let (n_median, _, _) = spread(&native_times);
    let released = released_ms("tiger-update");
    say(format!(
        "tiger belief update, 3000 particles: median {median:.3} ms, p90 {p90:.3} ms (first call {cold:.3} ms); \
         native oracle median {n_median:.3} ms (first {native_cold:.3} ms), ratio {:.2}; released code {released:.0} ms: {:.0}x",
        median / n_median,
        released / median
    ));
    report.insert(
        "tiger_update_3000".into(),
        json!({
            "median_ms": median, "p90_ms": p90, "first_ms": cold,
            "native_median_ms": n_median, "native_first_ms": native_cold,
            "sandbox_native_ratio": median / n_median,
            "released_code_ms": released,
        }),
    );

    // A MiniGrid filter step with 1000 particles: Lava's first real step (turn right) from
    // 1000 particles of the initial model.
    let lava = registry.builtin("minigrid-lava")?;
    let lava_program = oracle(&lava)?;
    let mut world = World::new(&lava_program, 3).map_err(|e| anyhow!("{e}"))?;
    let action_json = lava.spec.actions[1].clone();
    let taken = world.step(&action_json).map_err(|e| anyhow!("{e}"))?;
    let mut codec = lava_program.instantiate(0).map_err(|e| anyhow!("{e}"))?;
    let action = dataset::to_wire(&mut codec, abi::TYPE_ACTION, &action_json)?;
    let observation = dataset::to_wire(&mut codec, abi::TYPE_OBSERVATION, &taken.observation)?;
    let filter = FilterSettings {
        particles: 1000,
        max_rejuvenations: 250_000,
    };
    let mut sandbox_lava =
        SandboxModel::instantiate(&lava_program, 1).map_err(|e| anyhow!("{e}"))?;
    let initial = plan::initial_belief(&mut sandbox_lava, 1000).map_err(|e| anyhow!("{e}"))?;
    let step = |model: &mut dyn ModelRef, belief: &Belief, rep: u64| -> anyhow::Result<()> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(rep);
        model.update(belief, &action, &observation, &filter, &mut rng)
    };
    let figures =
        |model: &mut dyn FnMut(&Belief, u64) -> anyhow::Result<()>,
         belief: &Belief|
         -> anyhow::Result<(f64, Vec<f64>)> { time_updates(200, |rep| model(belief, rep)) };
    let (cold, sandbox_times) = figures(&mut |b, rep| step(&mut sandbox_lava, b, rep), &initial)?;
    let mut native_lava = NativeModel::new(native::minigrid_lava::oracle::__dispatch, 1);
    let (native_cold, native_times) =
        figures(&mut |b, rep| step(&mut native_lava, b, rep), &initial)?;
    let (median, p90, _) = spread(&sandbox_times);
    let (n_median, _, _) = spread(&native_times);
    say(format!(
        "minigrid-lava filter step, 1000 particles ({} distinct states): median {median:.3} ms, p90 {p90:.3} ms \
         (first call {cold:.3} ms); native oracle median {n_median:.3} ms (first {native_cold:.3} ms), ratio {:.2}",
        initial.len(),
        median / n_median
    ));
    report.insert(
        "minigrid_filter_1000".into(),
        json!({
            "distinct_states": initial.len(),
            "median_ms": median, "p90_ms": p90, "first_ms": cold,
            "native_median_ms": n_median, "native_first_ms": native_cold,
            "sandbox_native_ratio": median / n_median,
        }),
    );

    if json_out {
        println!("{}", serde_json::to_string_pretty(&report)?);
    }
    Ok(())
}

/// A model the benchmark's belief updates run on, as a trait object.
trait ModelRef {
    fn update(
        &mut self,
        belief: &Belief,
        action: &[u8],
        observation: &[u8],
        filter: &FilterSettings,
        rng: &mut rand_chacha::ChaCha8Rng,
    ) -> anyhow::Result<()>;
}

impl<M: Model<Error = RunFailure>> ModelRef for M {
    fn update(
        &mut self,
        belief: &Belief,
        action: &[u8],
        observation: &[u8],
        filter: &FilterSettings,
        rng: &mut rand_chacha::ChaCha8Rng,
    ) -> anyhow::Result<()> {
        let outcome = plan::update(belief, action, observation, &[], self, filter, rng)
            .map_err(|e| anyhow!("{e}"))?;
        if outcome.is_empty() {
            return Err(anyhow!("the benchmark's belief update emptied the belief"));
        }
        Ok(())
    }
}
