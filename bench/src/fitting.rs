//! `pomdp-coder-bench fitting`: what fitting a model's probabilities buys a planner, and what it
//! costs. Two figures, measured in one run:
//! - planning: Tiger and RockSample, each with an observation model whose numbers are wrong
//!   (Tiger's listening right 60 % of the time for the truth's 85 %; RockSample's sensor right
//!   60 % of the time at every distance, ten draw sites by squared distance, for the truth's
//!   0.5 + 0.5·2^(−d/20), 91 % to 100 % on this grid), fitted (`app::fit`) on episodes recorded
//!   in the domain's world; the oracle, the mis-specified model set and the fitted one (each the
//!   oracle with its observation model replaced) plan the same worlds (episode k seeded alike),
//!   mean discounted return with its standard error side by side;
//! - time: fitting a program with ten draw sites on a domain's demonstrations (the same
//!   RockSample sensor on `demos.jsonl`), and a MiniGrid Corners layout of three sites on 1000
//!   recorded episodes: the fitting build, the enumeration in the sandbox, EM; median of runs.
//!
//! It names the domains it measures, as a benchmark's reference must.

use std::sync::Arc;

use anyhow::anyhow;
use guest_sdk::ModelKind;
use serde::Serialize;

use crate::{median, ms};
use pomdp_coder::app::episode;
use pomdp_coder::app::fit::{self, FitInput, Fitted};
use pomdp_coder::domain::dataset::{self, Episode};
use pomdp_coder::domain::demos::{self, Recording};
use pomdp_coder::domain::Domain;
use pomdp_coder::edge::cli::print_json;
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::logic::fit::FitSettings;
use pomdp_coder::logic::seeds;
use pomdp_coder::logic::settings::Overrides;

/// Tiger's observation model with listening right 60 % of the time.
const TIGER_OBSERVATION: &str = r#"fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => {
            let correct = rng.bernoulli(0.6);
            let tiger_left = next_state.tiger_location == 0;
            if tiger_left == correct {
                Observation::HearLeft
            } else {
                Observation::HearRight
            }
        }
        Action::OpenLeft | Action::OpenRight => Observation::None,
    }
}
"#;

/// RockSample's observation model with a sensor right 60 % of the time at every distance: one
/// draw site per squared distance (ten sites).
const ROCKSAMPLE_OBSERVATION: &str = r#"fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    let rock = match action {
        Action::Check0 => Some(0usize),
        Action::Check1 => Some(1usize),
        _ => None,
    };
    let mut observation = Observation {
        x: next_state.x,
        y: next_state.y,
        checked: None,
        reading: None,
    };
    if let Some(i) = rock {
        let (rx, ry) = ROCKS[i];
        let (dx, dy) = (next_state.x - rx, next_state.y - ry);
        // The sensor is unreliable, closer or not.
        let correct = match dx * dx + dy * dy {
            0 => rng.bernoulli(0.6),
            1 => rng.bernoulli(0.6),
            2 => rng.bernoulli(0.6),
            4 => rng.bernoulli(0.6),
            5 => rng.bernoulli(0.6),
            8 => rng.bernoulli(0.6),
            9 => rng.bernoulli(0.6),
            10 => rng.bernoulli(0.6),
            13 => rng.bernoulli(0.6),
            _ => rng.bernoulli(0.6),
        };
        observation.checked = Some(i as u8);
        observation.reading = Some(if correct {
            next_state.rocks[i]
        } else {
            !next_state.rocks[i]
        });
    }
    observation
}
"#;

/// MiniGrid Corners' initial layout guessed with three draw sites.
const CORNERS_INITIAL: &str = r#"const CORNERS: [(i32, i32); 4] = [(1, 1), (1, 8), (8, 1), (8, 8)];

fn add_outer_walls(grid: &mut [Vec<u8>]) {
    let w = grid.len();
    for x in 0..w {
        let h = grid[x].len();
        for y in 0..h {
            if x == 0 || y == 0 || x == w - 1 || y == h - 1 {
                grid[x][y] = WALL;
            }
        }
    }
}

fn initial_func(empty_state: &State, rng: &mut Rng) -> State {
    let mut state = empty_state.clone();
    add_outer_walls(&mut state.grid);
    let (gx, gy) = CORNERS[rng.categorical(&[0.4, 0.3, 0.2, 0.1])];
    state.grid[gx as usize][gy as usize] = GOAL;
    let mut cells = Vec::new();
    for x in 1..=8 {
        for y in 1..=8 {
            if !CORNERS.contains(&(x, y)) {
                cells.push((x, y));
            }
        }
    }
    state.agent_pos = *rng.choice(&cells);
    state.agent_dir = rng.categorical(&[0.1, 0.2, 0.3, 0.4]) as u8;
    state.carrying = if rng.bernoulli(0.3) { Some(BALL) } else { None };
    state
}
"#;

/// A model set's returns on the shared worlds.
#[derive(Serialize)]
struct Returns {
    models: String,
    episodes: usize,
    mean_discounted_return: f64,
    standard_error: f64,
}

/// One domain's planning comparison.
#[derive(Serialize)]
struct Planning {
    domain: String,
    /// Episodes recorded for the fit (half of them its training half).
    recorded: usize,
    /// Each site's (line, old, new) values.
    sites: Vec<(usize, Vec<f64>, Vec<f64>)>,
    held_out_log_likelihood: Option<(f64, f64)>,
    returns: Vec<Returns>,
}

/// One fitting time.
#[derive(Serialize)]
struct FitTime {
    program: String,
    sites: usize,
    samples: usize,
    build_ms: f64,
    enumeration_ms: f64,
    em_ms: f64,
    /// Enumeration and EM, the fit once its build is cached (median of the runs).
    fit_ms: f64,
    iterations: usize,
}

/// Runs the benchmark: `episodes` planning episodes per model set, `recorded` episodes to fit
/// from, `runs` timed fits.
pub fn bench_fitting(
    config: Config,
    episodes: usize,
    recorded: usize,
    runs: usize,
    json: bool,
) -> anyhow::Result<()> {
    let rt = pomdp_coder::edge::cli::runtime()?;
    let registry = config.registry();
    let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
    let paths = config.limits.enumeration_paths;
    let mut planning = Vec::new();
    for (name, guessed) in [
        ("tiger", TIGER_OBSERVATION),
        ("rocksample", ROCKSAMPLE_OBSERVATION),
    ] {
        let domain = registry.builtin(name)?;
        let recording = Recording::resolve(&domain, None, None, recorded, 1)?;
        let data = rt.block_on(demos::record(&programs, domain.clone(), recording, None))?;
        let fitted = fit_on(
            &rt,
            &programs,
            &domain,
            ModelKind::Observation,
            guessed,
            &data,
            paths,
        )?;
        let report = &fitted.report;
        if !json {
            println!("{name}: fitted on {recorded} recorded episodes");
            for line in report.site_lines() {
                println!("  {line}");
            }
        }
        let oracle = domain
            .oracle_source()?
            .ok_or_else(|| anyhow!("{name} has no oracle"))?;
        let mut returns = Vec::new();
        for (label, observation) in [
            ("oracle", None),
            ("mis-specified", Some(guessed)),
            ("fitted", Some(fitted.source.as_str())),
        ] {
            let r = plan(&rt, &programs, &domain, &oracle, observation, episodes)?;
            if !json {
                println!(
                    "  {label:>13}: mean discounted return {:.4} ± {:.4} over {episodes} episodes",
                    r.0, r.1
                );
            }
            returns.push(Returns {
                models: label.into(),
                episodes,
                mean_discounted_return: r.0,
                standard_error: r.1,
            });
        }
        planning.push(Planning {
            domain: name.into(),
            recorded,
            sites: report
                .sites
                .iter()
                .map(|s| (s.line, s.old.clone(), s.new.clone()))
                .collect(),
            held_out_log_likelihood: report.test_log_likelihood.map(|l| (l.before, l.after)),
            returns,
        });
    }
    let times = fit_times(&rt, &programs, &registry, paths, runs, json)?;
    if json {
        print_json(&serde_json::json!({"planning": planning, "fit_times": times}));
    }
    Ok(())
}

fn fit_on(
    rt: &tokio::runtime::Runtime,
    programs: &ProgramBuilder,
    domain: &Domain,
    kind: ModelKind,
    source: &str,
    episodes: &[Episode],
    paths: usize,
) -> anyhow::Result<Fitted> {
    let codec = rt.block_on(programs.codec(&domain.api))?;
    let mut codec = codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
    let wire = dataset::encode(&mut codec, episodes, &[])?;
    let input = FitInput {
        kind,
        source: source.to_string(),
        samples: dataset::samples(kind, &wire),
        settings: FitSettings::default(),
        paths,
    };
    Ok(rt.block_on(fit::fit(programs, &domain.api, input))?)
}

/// The mean discounted return and its standard error of `episodes` episodes planned with the
/// oracle, its observation model replaced by `observation` when given.
fn plan(
    rt: &tokio::runtime::Runtime,
    programs: &ProgramBuilder,
    domain: &Domain,
    oracle: &str,
    observation: Option<&str>,
    episodes: usize,
) -> anyhow::Result<(f64, f64)> {
    let kinds: Vec<(ModelKind, String)> = observation
        .map(|s| vec![(ModelKind::Observation, s.to_string())])
        .unwrap_or_default();
    let source =
        pomdp_coder::app::evidence::model_set_source(oracle, &kinds).map_err(|e| anyhow!(e))?;
    let built = rt.block_on(programs.build(&domain.api, &source, &ModelKind::ALL))?;
    let models = built.program.map_err(|f| {
        anyhow!(
            "{}: the model set does not build: {}",
            domain.name(),
            f.diagnostics()
        )
    })?;
    let world = rt.block_on(pomdp_coder::domain::oracle::program(programs, domain))?;
    let settings = domain
        .episode_settings(&Overrides::default())
        .map_err(|e| anyhow!("{}", e.message))?;
    let mut returns = Vec::with_capacity(episodes);
    for e in 0..episodes {
        let seed = seeds::experiment_world(0, e);
        let result = episode::run_episode_with(domain, &world, &models, &settings, seed, |_| {})
            .map_err(|f| anyhow!("{} episode {e}: {f}", domain.name()))?;
        returns.push(result.discounted_return);
    }
    let n = returns.len() as f64;
    let mean = returns.iter().sum::<f64>() / n;
    let variance = returns.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    Ok((mean, (variance / n).sqrt()))
}

fn fit_times(
    rt: &tokio::runtime::Runtime,
    programs: &ProgramBuilder,
    registry: &pomdp_coder::domain::registry::Registry,
    paths: usize,
    runs: usize,
    json: bool,
) -> anyhow::Result<Vec<FitTime>> {
    let rocksample = registry.builtin("rocksample")?;
    let demos = dataset::parse_jsonl(&std::fs::read_to_string(rocksample.demos_path())?)?;
    let corners = registry.builtin("minigrid-corners")?;
    let recording = Recording::resolve(&corners, None, None, 1000, 0)?;
    let layouts = rt.block_on(demos::record(programs, corners.clone(), recording, None))?;
    let cases = [
        (
            "rocksample observation, 10 sites, demos.jsonl",
            &rocksample,
            ModelKind::Observation,
            ROCKSAMPLE_OBSERVATION,
            &demos,
        ),
        (
            "minigrid-corners initial, 3 sites, 1000 recorded episodes",
            &corners,
            ModelKind::Initial,
            CORNERS_INITIAL,
            &layouts,
        ),
    ];
    let mut out = Vec::new();
    for (label, domain, kind, source, episodes) in cases {
        let mut fits = Vec::new();
        let mut first = None;
        for _ in 0..runs.max(1) + 1 {
            let fitted = fit_on(rt, programs, domain, kind, source, episodes, paths)?;
            fits.push(fitted.timings);
            first.get_or_insert(fitted);
        }
        let fitted = first.expect("one fit");
        // The first fit built the fitting build; the others found it cached.
        let cached = &fits[1..];
        let time = FitTime {
            program: label.into(),
            sites: fitted.report.sites.len(),
            samples: fitted.report.train_samples + fitted.report.test_samples,
            build_ms: ms(fits[0].build),
            enumeration_ms: median(cached.iter().map(|t| ms(t.enumeration)).collect()),
            em_ms: median(cached.iter().map(|t| ms(t.em)).collect()),
            fit_ms: median(cached.iter().map(|t| ms(t.enumeration + t.em)).collect()),
            iterations: fitted.report.iterations,
        };
        if !json {
            println!(
                "fit {label}: {} samples, {:.1} ms (enumeration {:.1} ms, EM {:.2} ms, {} iterations); its first build {:.0} ms",
                time.samples, time.fit_ms, time.enumeration_ms, time.em_ms, time.iterations, time.build_ms
            );
        }
        out.push(time);
    }
    Ok(out)
}
