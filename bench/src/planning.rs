//! `pomdp-coder-bench planning`: planner calls and belief updates, each beside the same work on
//! the oracle compiled natively into the server, measured in the same run.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;
use std::time::Instant;

use anyhow::anyhow;
use guest_sdk::{abi, ModelKind, Rng};
use rand::SeedableRng;
use serde_json::json;

use crate::native::{self, NativeDraws};
use pomdp_coder::app::episode::{self, EpisodeMeans, SeededModel};
use pomdp_coder::domain::dataset;
use pomdp_coder::domain::world::World;
use pomdp_coder::domain::Domain;
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::guest::model::{self, Enumerated, ProgramCalls, SandboxModel};
use pomdp_coder::guest::sandbox::{Program, RunFailure};
use pomdp_coder::logic::coverage::{ChoicePoint, Distribution, Replayed, Runner};
use pomdp_coder::logic::plan::{self, Belief, FilterSettings, Model, PlannerKind, SharedAnswers};
use pomdp_coder::logic::settings::{EpisodeSettings, Overrides, PlannerSettings};

use crate::{ms, spread, NativeDispatch};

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
        r.points.push(ChoicePoint {
            alternatives,
            site: None,
        });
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
            match pomdp_coder::logic::coverage::distribution::enumerate(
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

/// Planner-call times over `episodes` seeded episodes with the domain's own settings.
fn planner_calls<M: SeededModel>(
    domain: &Domain,
    kind: Option<PlannerKind>,
    world: &pomdp_coder::guest::sandbox::Program,
    codec: &mut pomdp_coder::guest::sandbox::GuestInstance,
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

/// What every part of the planning benchmark works with.
struct Bench<'a> {
    rt: &'a tokio::runtime::Runtime,
    programs: &'a ProgramBuilder,
    kind: Option<PlannerKind>,
    episodes: usize,
    say: &'a dyn Fn(String),
}

impl Bench<'_> {
    /// `domain`'s oracle, compiled.
    fn oracle(&self, domain: &Domain) -> anyhow::Result<Arc<Program>> {
        let source = std::fs::read_to_string(domain.oracle_path())?;
        self.rt
            .block_on(self.programs.build(&domain.api, &source, &ModelKind::ALL))?
            .program
            .map_err(|f| anyhow!("the {} oracle failed: {}", domain.name(), f.diagnostics()))
    }

    /// A domain named on the command line: its planner calls, with its own settings.
    fn named_domain(&self, domain: &Domain) -> anyhow::Result<serde_json::Value> {
        let episodes = self.episodes;
        let program = self.oracle(domain)?;
        let mut codec = program.instantiate(0).map_err(|e| anyhow!("{e}"))?;
        let (times, means) =
            planner_calls(domain, self.kind, &program, &mut codec, episodes, |seed| {
                SandboxModel::instantiate(&program, seed).map_err(|e| anyhow!("{e}"))
            })?;
        let (median, p90, mean) = spread(&times);
        let planner = planner_settings(domain, self.kind)?.planner.name();
        (self.say)(format!(
            "{} {planner} planner call ({} calls over {episodes} episodes): median {median:.2} ms, p90 {p90:.2} ms, mean {mean:.2} ms; success rate {:.2}, mean discounted return {:.4}",
            domain.name(),
            times.len(),
            means.success_rate,
            means.mean_discounted_return
        ));
        Ok(
            json!({"planner": planner, "calls": times.len(), "median_ms": median, "p90_ms": p90, "mean_ms": mean,
                   "success_rate": means.success_rate, "mean_discounted_return": means.mean_discounted_return}),
        )
    }

    /// Planner calls on the MiniGrid domain `name`, with its settings (the released code's
    /// MiniGrid settings), against the released code's time; on Lava also against the native
    /// oracle.
    fn minigrid(&self, domain: &Domain, name: &str) -> anyhow::Result<serde_json::Value> {
        let (kind, episodes) = (self.kind, self.episodes);
        let program = self.oracle(domain)?;
        let mut codec = program.instantiate(0).map_err(|e| anyhow!("{e}"))?;
        let (times, means) = planner_calls(domain, kind, &program, &mut codec, episodes, |seed| {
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
                planner_calls(domain, kind, &program, &mut codec, episodes, |seed| {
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
        (self.say)(line);
        Ok(entry)
    }

    /// A Tiger belief update with 3000 particles: LISTEN, HEAR_LEFT from the uniform belief,
    /// sandboxed and native.
    fn tiger_update(&self, tiger: &Domain) -> anyhow::Result<serde_json::Value> {
        let tiger_program = self.oracle(tiger)?;
        let mut codec = tiger_program.instantiate(0).map_err(|e| anyhow!("{e}"))?;
        let listen = dataset::to_wire(&mut codec, abi::TYPE_ACTION, &json!("LISTEN"))?;
        let hear_left = dataset::to_wire(&mut codec, abi::TYPE_OBSERVATION, &json!("HEAR_LEFT"))?;
        let filter = FilterSettings {
            particles: 3000,
            max_rejuvenations: 250_000,
        };
        let mut sandbox_tiger =
            SandboxModel::instantiate(&tiger_program, 1).map_err(|e| anyhow!("{e}"))?;
        let uniform = plan::initial_belief(&mut sandbox_tiger, 3000).map_err(|e| anyhow!("{e}"))?;
        let step = Step {
            action: &listen,
            observation: &hear_left,
            filter: &filter,
        };
        let (cold, sandbox_times) = step.times(&mut sandbox_tiger, &uniform)?;
        let mut native_tiger = NativeModel::new(native::tiger::oracle::__dispatch, 1);
        let (native_cold, native_times) = step.times(&mut native_tiger, &uniform)?;
        let (median, p90, _) = spread(&sandbox_times);
        let (n_median, _, _) = spread(&native_times);
        let released = released_ms("tiger-update");
        (self.say)(format!(
            "tiger belief update, 3000 particles: median {median:.3} ms, p90 {p90:.3} ms (first call {cold:.3} ms); \
             native oracle median {n_median:.3} ms (first {native_cold:.3} ms), ratio {:.2}; released code {released:.0} ms: {:.0}x",
            median / n_median,
            released / median
        ));
        Ok(json!({
            "median_ms": median, "p90_ms": p90, "first_ms": cold,
            "native_median_ms": n_median, "native_first_ms": native_cold,
            "sandbox_native_ratio": median / n_median,
            "released_code_ms": released,
        }))
    }

    /// A MiniGrid filter step with 1000 particles: Lava's first real step (turn right) from
    /// 1000 particles of the initial model, sandboxed and native.
    fn lava_filter_step(&self, lava: &Domain) -> anyhow::Result<serde_json::Value> {
        let lava_program = self.oracle(lava)?;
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
        let step = Step {
            action: &action,
            observation: &observation,
            filter: &filter,
        };
        let (cold, sandbox_times) = step.times(&mut sandbox_lava, &initial)?;
        let mut native_lava = NativeModel::new(native::minigrid_lava::oracle::__dispatch, 1);
        let (native_cold, native_times) = step.times(&mut native_lava, &initial)?;
        let (median, p90, _) = spread(&sandbox_times);
        let (n_median, _, _) = spread(&native_times);
        (self.say)(format!(
            "minigrid-lava filter step, 1000 particles ({} distinct states): median {median:.3} ms, p90 {p90:.3} ms \
             (first call {cold:.3} ms); native oracle median {n_median:.3} ms (first {native_cold:.3} ms), ratio {:.2}",
            initial.len(),
            median / n_median
        ));
        Ok(json!({
            "distinct_states": initial.len(),
            "median_ms": median, "p90_ms": p90, "first_ms": cold,
            "native_median_ms": n_median, "native_first_ms": native_cold,
            "sandbox_native_ratio": median / n_median,
        }))
    }
}

/// One belief update's step: the action taken, the observation seen, the filter's settings.
struct Step<'a> {
    action: &'a [u8],
    observation: &'a [u8],
    filter: &'a FilterSettings,
}

impl Step<'_> {
    /// Times 200 updates of `belief` by `model` after a warm-up one, each seeded by its
    /// repetition: the first call's ms and each repetition's.
    fn times(&self, model: &mut dyn ModelRef, belief: &Belief) -> anyhow::Result<(f64, Vec<f64>)> {
        time_updates(200, |rep| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(rep);
            model.update(belief, self.action, self.observation, self.filter, &mut rng)
        })
    }
}

/// Runs the planning benchmark: a named domain's planner calls alone, or the MiniGrid planner
/// calls, the Tiger update and the Lava filter step; the figures as lines on stderr, or one
/// JSON object on stdout with `json_out`.
pub fn planning(
    config: Config,
    domain: &pomdp_coder::edge::cli::DomainArg,
    kind: Option<PlannerKind>,
    episodes: usize,
    json_out: bool,
) -> anyhow::Result<()> {
    let rt = pomdp_coder::edge::cli::runtime()?;
    let programs = ProgramBuilder::new(&config.guest())?;
    let registry = config.registry();
    let say = |line: String| {
        if !json_out {
            eprintln!("{line}");
        }
    };
    let bench = Bench {
        rt: &rt,
        programs: &programs,
        kind,
        episodes: episodes.max(1),
        say: &say,
    };
    let mut report = serde_json::Map::new();
    if domain.given() {
        let domain = domain.resolve(&registry, &config, &rt)?;
        report.insert(domain.name().into(), bench.named_domain(&domain)?);
    } else {
        for name in ["minigrid-lava", "minigrid-corners", "minigrid-empty"] {
            let domain = registry.builtin(name)?;
            report.insert(name.into(), bench.minigrid(&domain, name)?);
        }
        let tiger = registry.builtin("tiger")?;
        report.insert("tiger_update_3000".into(), bench.tiger_update(&tiger)?);
        let lava = registry.builtin("minigrid-lava")?;
        report.insert(
            "minigrid_filter_1000".into(),
            bench.lava_filter_step(&lava)?,
        );
    }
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
