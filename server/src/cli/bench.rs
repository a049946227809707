//! `pomdp-coder bench sandbox`: figures measured in one run, as ratios against a reference
//! measured in the same run where there is one (the same program compiled natively).

use std::time::{Duration, Instant};

use anyhow::anyhow;
use guest_sdk::{ModelKind, Rng};
use rand::SeedableRng;
use serde_json::json;

use crate::config::Config;
use crate::dataset;
use crate::domain::Domain;
use crate::evaluate::{self, Effort};
use crate::native::{self, NativeDraws};
use crate::programs::Programs;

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

/// Time per model call through the sandbox and natively, on one condition.
struct CallTimes {
    wasm_ns: f64,
    native_ns: f64,
}

impl CallTimes {
    fn ratio(&self) -> f64 {
        self.wasm_ns / self.native_ns
    }
}

impl std::fmt::Display for CallTimes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "sandbox {:.0} ns/call ({:.0}/s), native {:.0} ns/call; ratio {:.2}",
            self.wasm_ns,
            1e9 / self.wasm_ns,
            self.native_ns,
            self.ratio()
        )
    }
}

type NativeDispatch = fn(u32, &[u8], &mut Rng) -> guest_sdk::glue::RunResult;

/// Runs the observation model on `condition` many times in the sandbox and natively.
fn calls_per_second(
    program: &crate::sandbox::Program,
    native: NativeDispatch,
    condition: &[u8],
) -> anyhow::Result<CallTimes> {
    let calls = 200_000;
    let op = ModelKind::Observation.op();
    let mut instance = program.instantiate(1).map_err(|e| anyhow!("{e}"))?;
    let t = Instant::now();
    for _ in 0..calls {
        instance.call(op, condition).map_err(|e| anyhow!("{e}"))?;
    }
    let wasm_ns = t.elapsed().as_nanos() as f64 / calls as f64;
    let mut rng = Rng::native(Box::new(NativeDraws(
        rand_chacha::ChaCha8Rng::seed_from_u64(1),
    )));
    let t = Instant::now();
    for _ in 0..calls {
        native(op, std::hint::black_box(condition), &mut rng).map_err(|(_, m)| anyhow!("{m}"))?;
    }
    let native_ns = t.elapsed().as_nanos() as f64 / calls as f64;
    Ok(CallTimes { wasm_ns, native_ns })
}

/// Times the coverage of `program` (exporting all kinds) on encoded demonstrations, per kind.
fn time_coverage(
    program: &crate::sandbox::Program,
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
    let domain = Domain::find(&config.domains_dir(), "tiger")?;
    let programs = Programs::new(&config)?;
    let oracle = std::fs::read_to_string(domain.oracle_path())?;
    let say = |line: String| {
        if !json_out {
            eprintln!("{line}");
        }
    };

    let start = Instant::now();
    let codec = rt.block_on(programs.codec(&domain))?;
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
        let built = rt.block_on(programs.build(&domain, &source, &ModelKind::ALL))?;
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
    let disk = rt.block_on(programs.build(&domain, &source, &ModelKind::ALL))?;
    let memory = rt.block_on(programs.build(&domain, &source, &ModelKind::ALL))?;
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
    let tiger = calls_per_second(&program, native::tiger::oracle::__dispatch, &condition)?;
    say(format!("tiger observation calls: {tiger}"));

    // The same on a grid-sized state: MiniGrid Lava's observation of a demonstration's state.
    let lava = Domain::find(&config.domains_dir(), "minigrid-lava")?;
    let lava_source = std::fs::read_to_string(lava.oracle_path())?;
    let lava_program = rt
        .block_on(programs.build(&lava, &lava_source, &ModelKind::ALL))?
        .program
        .map_err(|f| anyhow!("the lava oracle failed: {}", f.diagnostics()))?;
    let lava_codec = rt.block_on(programs.codec(&lava))?;
    let mut lava_codec = lava_codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
    let lava_demos = dataset::parse_jsonl(&std::fs::read_to_string(lava.demos_path())?)?;
    let step = &lava_demos[0][lava_demos[0].len() / 2];
    let lava_condition = dataset::condition_wire(
        &mut lava_codec,
        ModelKind::Observation,
        &json!({"next_state": step.next_state, "action": step.action}),
    )
    .map_err(|e| anyhow!("{e}"))?;
    let grid = calls_per_second(
        &lava_program,
        native::minigrid_lava::oracle::__dispatch,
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
                .block_on(programs.compiler.compile(&domain, &source, &ModelKind::ALL))?
                .ok();
        }
        let built = rt.block_on(programs.build(&domain, &source, &ModelKind::ALL))?;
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
        "calls_per_second": 1e9 / tiger.wasm_ns,
        "grid": {
            "wasm_native_ratio": grid.ratio(),
            "wasm_ns_per_call": grid.wasm_ns,
            "native_ns_per_call": grid.native_ns,
        },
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

pub fn planning(_config: Config, _episodes: usize, _json_out: bool) -> anyhow::Result<()> {
    Err(anyhow!("not yet"))
}
