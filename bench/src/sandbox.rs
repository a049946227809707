//! `pomdp-coder-bench sandbox`: model calls through the sandbox against the same source compiled
//! natively (measured in the same run), compile and cached-load times, coverage time, and resident
//! memory across many compiled candidates and module loads.

use std::sync::Arc;
use std::time::Instant;

use anyhow::anyhow;
use guest_sdk::{abi, ModelKind, Rng};
use rand::SeedableRng;
use serde_json::json;

use crate::native::{self, NativeDraws};
use pomdp_coder::app::evaluate;
use pomdp_coder::domain::dataset;
use pomdp_coder::domain::Domain;
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::guest::outcomes::Effort;
use pomdp_coder::guest::sandbox::{GuestInstance, Program};

use crate::{median, ms, rss_mib, NativeDispatch};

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

/// Rounds of the call benchmark, and how long a round of sandboxed calls should take: short
/// enough that most rounds run without being preempted on a shared machine.
const CALL_ROUNDS: usize = 40;
const ROUND_NANOS: f64 = 300_000.0;

/// Runs operation `op` on `condition` in the sandbox and natively, in alternating rounds (so that
/// both sides see the same machine load) of as many calls as fit in [`ROUND_NANOS`] of sandboxed
/// calls (measured in a first round of each, which warms both up). Every output is an owned
/// buffer on both sides.
fn call_times(
    program: &Program,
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
    program: &Program,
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

/// What every phase of the sandbox benchmark works with.
struct Bench<'a> {
    rt: &'a tokio::runtime::Runtime,
    programs: &'a ProgramBuilder,
    /// Tiger, whose oracle the compile, call and memory phases use.
    domain: &'a Domain,
    oracle: &'a str,
    /// Makes this run's sources distinct, so that nothing is cached from an earlier one.
    nonce: u128,
    say: &'a dyn Fn(String),
}

/// Compile and cached-load times, and the oracle's program.
struct Compiles {
    cold_ms: f64,
    disk_ms: f64,
    memory_ms: f64,
    program: Arc<Program>,
}

/// Resident memory through the memory phase, in MiB.
struct Resident {
    start: f64,
    after_compiles: f64,
    warm: f64,
    end: f64,
}

/// MiniGrid Lava, the grid-sized reference: its oracle's program, its codec and its
/// demonstrations.
struct Lava {
    domain: Arc<Domain>,
    program: Arc<Program>,
    codec: GuestInstance,
    demos: Vec<dataset::Episode>,
}

impl Bench<'_> {
    /// Cold compiles of a typical candidate (the oracle, made distinct so nothing is cached),
    /// then the same source loaded from the disk cache and from memory.
    fn compiles(&self) -> anyhow::Result<Compiles> {
        let (rt, programs, domain, oracle, nonce) =
            (self.rt, self.programs, self.domain, self.oracle, self.nonce);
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
        (self.say)(format!(
            "cold compile (rustc + wasmtime, median of 3): {cold_ms:.0} ms"
        ));

        let source = format!("{oracle}\n// bench {nonce} 0\n");
        programs.forget_loaded();
        let disk = rt.block_on(programs.build(&domain.api, &source, &ModelKind::ALL))?;
        let memory = rt.block_on(programs.build(&domain.api, &source, &ModelKind::ALL))?;
        let program = memory
            .program
            .map_err(|f| anyhow!("the oracle failed: {}", f.diagnostics()))?;
        (self.say)(format!(
            "cached load: {:.2} ms from disk, {:.3} ms from memory",
            ms(disk.elapsed),
            ms(memory.elapsed)
        ));
        Ok(Compiles {
            cold_ms,
            disk_ms: ms(disk.elapsed),
            memory_ms: ms(memory.elapsed),
            program,
        })
    }

    /// MiniGrid Lava's oracle compiled, with its codec and demonstrations, and its calls of
    /// operation `op` on a demonstration's state, sandboxed and native.
    fn lava_calls(&self, config: &Config, op: u32) -> anyhow::Result<(Lava, CallTimes)> {
        let (rt, programs) = (self.rt, self.programs);
        let domain = config.registry().builtin("minigrid-lava")?;
        let source = std::fs::read_to_string(domain.oracle_path())?;
        let program = rt
            .block_on(programs.build(&domain.api, &source, &ModelKind::ALL))?
            .program
            .map_err(|f| anyhow!("the lava oracle failed: {}", f.diagnostics()))?;
        let codec = rt.block_on(programs.codec(&domain.api))?;
        let mut codec = codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
        let demos = dataset::parse_jsonl(&std::fs::read_to_string(domain.demos_path())?)?;
        let step = &demos[0][demos[0].len() / 2];
        let condition = dataset::condition_wire(
            &mut codec,
            ModelKind::Observation,
            &json!({"next_state": step.next_state, "action": step.action}),
        )
        .map_err(|e| anyhow!("{e}"))?;
        let grid = call_times(
            &program,
            native::minigrid_lava::oracle::__dispatch,
            op,
            &condition,
        )?;
        (self.say)(format!(
            "minigrid-lava observation calls (10x10 grid state): {grid}"
        ));
        let lava = Lava {
            domain,
            program,
            codec,
            demos,
        };
        Ok((lava, grid))
    }

    /// Memory across many candidates: `candidates` distinct compiles, then `loads` loads of
    /// one module, each instantiated and run 100 times on `condition`.
    fn memory(
        &self,
        op: u32,
        condition: &[u8],
        candidates: usize,
        loads: usize,
    ) -> anyhow::Result<Resident> {
        let (rt, programs, domain, oracle, nonce) =
            (self.rt, self.programs, self.domain, self.oracle, self.nonce);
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
                    inst.call(op, condition).map_err(|e| anyhow!("{e}"))?;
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
                inst.call(op, condition).map_err(|e| anyhow!("{e}"))?;
            }
            if i == loads / 10 {
                rss_warm = rss_mib();
            }
        }
        let rss_end = rss_mib();
        (self.say)(format!(
            "resident memory: {rss_start:.0} MiB before, {rss_after_compiles:.0} MiB after {candidates} compiled candidates, \
             {rss_warm:.0} MiB after {} loads, {rss_end:.0} MiB after {loads} loads (each instantiated and run 100 times)",
            loads / 10
        ));
        Ok(Resident {
            start: rss_start,
            after_compiles: rss_after_compiles,
            warm: rss_warm,
            end: rss_end,
        })
    }
}

/// Tiger's observation calls, sandboxed and native: LISTEN (one draw), OPEN_LEFT (no draw),
/// and the cheapest call there is (the domain's empty state: no decoding, no model function),
/// which show where the fixed cost goes.
fn tiger_calls(
    program: &Program,
    codec: &mut GuestInstance,
    condition: &[u8],
    say: &dyn Fn(String),
) -> anyhow::Result<[CallTimes; 3]> {
    let op = ModelKind::Observation.op();
    let tiger_native = native::tiger::oracle::__dispatch;
    let tiger = call_times(program, tiger_native, op, condition)?;
    say(format!(
        "tiger observation calls (LISTEN: one draw): {tiger}"
    ));
    let no_draw = dataset::condition_wire(
        codec,
        ModelKind::Observation,
        &json!({"next_state": {"tiger_location": 0}, "action": "OPEN_LEFT"}),
    )
    .map_err(|e| anyhow!("{e}"))?;
    let tiger_no_draw = call_times(program, tiger_native, op, &no_draw)?;
    say(format!(
        "tiger observation calls (OPEN_LEFT: no draw): {tiger_no_draw}"
    ));
    let empty_state = call_times(program, tiger_native, abi::OP_EMPTY_STATE, &[])?;
    say(format!(
        "empty-state calls (no model function): {empty_state}"
    ));
    Ok([tiger, tiger_no_draw, empty_state])
}

/// Runs the sandbox benchmark: compiles and loads, model calls against native, coverage time,
/// memory; the figures as lines on stderr, or one JSON object on stdout with `json_out`.
pub fn sandbox(
    config: Config,
    candidates: usize,
    loads: usize,
    json_out: bool,
) -> anyhow::Result<()> {
    let rt = pomdp_coder::edge::cli::runtime()?;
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
    let bench = Bench {
        rt: &rt,
        programs: &programs,
        domain: &domain,
        oracle: &oracle,
        nonce: std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0),
        say: &say,
    };
    let compiles = bench.compiles()?;

    // Model calls per second, sandboxed and native, on the same condition.
    let mut codec_instance = codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
    let condition = dataset::condition_wire(
        &mut codec_instance,
        ModelKind::Observation,
        &json!({"next_state": {"tiger_location": 0}, "action": "LISTEN"}),
    )
    .map_err(|e| anyhow!("{e}"))?;
    let op = ModelKind::Observation.op();
    let [tiger, tiger_no_draw, empty_state] =
        tiger_calls(&compiles.program, &mut codec_instance, &condition, &say)?;

    // The same on a grid-sized state: MiniGrid Lava's observation of a demonstration's state.
    let (mut lava, grid) = bench.lava_calls(&config, op)?;

    // Coverage of the oracle on the domain's demonstrations, once compiled; then the same on a
    // grid domain's demonstrations (larger states, more distinct conditions).
    let text = std::fs::read_to_string(domain.demos_path())?;
    let episodes = dataset::parse_jsonl(&text)?;
    let wire = dataset::encode(&mut codec_instance, &episodes, &[])?;
    let paths = config.limits.enumeration_paths;
    let coverage_ms = time_coverage(&compiles.program, &domain, &wire, paths, &say)?;
    let lava_wire = dataset::encode(&mut lava.codec, &lava.demos, &[])?;
    let lava_coverage_ms = time_coverage(&lava.program, &lava.domain, &lava_wire, paths, &say)?;

    let rss = bench.memory(op, &condition, candidates, loads)?;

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
        "cold_compile_ms": compiles.cold_ms,
        "cached_load_disk_ms": compiles.disk_ms,
        "cached_load_memory_ms": compiles.memory_ms,
        "coverage_ms": coverage_ms,
        "minigrid_lava_coverage_ms": lava_coverage_ms,
        "rss_mib": {
            "start": rss.start,
            "after_compiles": rss.after_compiles,
            "after_warmup_loads": rss.warm,
            "end": rss.end,
            "candidates": candidates,
            "loads": loads,
        },
    });
    if json_out {
        println!("{}", serde_json::to_string_pretty(&report)?);
    }
    Ok(())
}
