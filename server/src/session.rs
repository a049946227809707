//! The adapter between the pure planning core (`plan`) and the sandbox: [`SandboxModel`] runs a
//! model program's four kinds in a [`GuestInstance`] behind the [`Model`] trait, and
//! [`run_episode`] plays one episode in a domain's simulated world, planning with the paper's
//! belief-space planner and filtering the belief with its particle filter.
//!
//! Blocking (it runs guests); async callers wrap it in `spawn_blocking`. Everything is seeded:
//! the same domain, program, settings and seed give the same episode.

use std::collections::{BTreeMap, HashMap};

use guest_sdk::{abi, ModelKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::coverage::Distribution;
use crate::dataset::{self, Step};
use crate::domain::Domain;
use crate::evaluate::{self, Effort};
use crate::plan::{self, FilterSettings, Model, PlannerSettings, UpdateOutcome};
use crate::sandbox::{GuestInstance, Program, RunFailure};
use crate::world::World;

/// Choice paths enumerated per observation condition before the model counts as not enumerable
/// there (observation models are small; a larger one falls back to rejection).
pub const OBSERVATION_PATHS: usize = 64;

/// Cached observation distributions kept before the cache is cleared (a bound on memory).
const OBSERVATION_CACHE: usize = 200_000;

/// Mixed into an episode's seed for the model set's instance and for the planner and filter.
const MODEL_SEED: u64 = 0xA076_1D64_78BD_642F;
const PLANNER_SEED: u64 = 0xD1B5_4A32_D192_ED03;

/// A model program (exporting all four kinds) as the planning core's [`Model`].
///
/// Samples come from the instance's own seeded random number generator; exact observation
/// probabilities come from enumerating the observation model, cached per condition.
pub struct SandboxModel {
    instance: GuestInstance,
    paths: usize,
    /// Per observation condition (next state ++ action): the exact distribution, or None when
    /// the model could not be enumerated there.
    observations: HashMap<Vec<u8>, Option<BTreeMap<Vec<u8>, f64>>>,
}

impl SandboxModel {
    /// Wraps an instance of a program exporting all four kinds.
    pub fn new(instance: GuestInstance) -> SandboxModel {
        SandboxModel {
            instance,
            paths: OBSERVATION_PATHS,
            observations: HashMap::new(),
        }
    }

    /// An instance of `program` seeded with `seed`, wrapped.
    pub fn instantiate(program: &Program, seed: u64) -> Result<SandboxModel, RunFailure> {
        Ok(SandboxModel::new(program.instantiate(seed)?))
    }

    /// The instance, for codec calls (JSON/wire conversions draw nothing).
    pub fn instance(&mut self) -> &mut GuestInstance {
        &mut self.instance
    }
}

impl Model for SandboxModel {
    type Error = RunFailure;

    fn sample_initial(&mut self) -> Result<Vec<u8>, RunFailure> {
        self.instance.call(ModelKind::Initial.op(), &[])
    }

    fn sample_transition(&mut self, state: &[u8], action: &[u8]) -> Result<Vec<u8>, RunFailure> {
        self.instance
            .call(ModelKind::Transition.op(), &[state, action].concat())
    }

    fn sample_observation(
        &mut self,
        next_state: &[u8],
        action: &[u8],
    ) -> Result<Vec<u8>, RunFailure> {
        self.instance
            .call(ModelKind::Observation.op(), &[next_state, action].concat())
    }

    fn observation_probability(
        &mut self,
        next_state: &[u8],
        action: &[u8],
        observation: &[u8],
    ) -> Result<Option<f64>, RunFailure> {
        let condition = [next_state, action].concat();
        if let Some(known) = self.observations.get(&condition) {
            return Ok(known
                .as_ref()
                .map(|d| d.get(observation).copied().unwrap_or(0.0)));
        }
        let effort = Effort {
            paths: self.paths,
            samples: 0,
            seed: 0,
        };
        let exact = match evaluate::distribution(
            &mut self.instance,
            ModelKind::Observation,
            &condition,
            effort,
        )? {
            Distribution::Exact { probabilities, .. } => Some(probabilities),
            Distribution::Sampled { .. } => None,
        };
        let p = exact
            .as_ref()
            .map(|d| d.get(observation).copied().unwrap_or(0.0));
        if self.observations.len() >= OBSERVATION_CACHE {
            self.observations.clear();
        }
        self.observations.insert(condition, exact);
        Ok(p)
    }

    fn sample_reward(
        &mut self,
        state: &[u8],
        action: &[u8],
        next_state: &[u8],
    ) -> Result<(f64, bool), RunFailure> {
        let wire = self.instance.call(
            ModelKind::Reward.op(),
            &[state, action, next_state].concat(),
        )?;
        guest_sdk::wire::decode(&wire).map_err(|e| RunFailure::BadOutput(format!("reward: {e}")))
    }
}

/// How an episode is planned and filtered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeSettings {
    pub planner: PlannerSettings,
    /// `max_rejuvenations` is the budget for the whole episode (each update gets what is left).
    pub filter: FilterSettings,
    /// Steps before the episode is cut off.
    pub max_steps: usize,
    /// γ, for the discounted return.
    pub discount: f64,
}

impl EpisodeSettings {
    /// The domain's own settings (`[planner]` in `domain.toml`, its max steps and discount):
    /// the same particle count for the belief and for each planner expansion.
    pub fn of_domain(domain: &Domain) -> EpisodeSettings {
        let p = &domain.spec.planner;
        EpisodeSettings {
            planner: PlannerSettings {
                expansions: p.expansions,
                rollouts: p.rollouts,
                lambda: p.lambda,
                alpha: p.alpha,
                action_cost: p.action_cost,
                particles: p.particles,
            },
            filter: FilterSettings {
                particles: p.particles,
                max_rejuvenations: p.rejuvenation_attempts,
            },
            max_steps: domain.spec.max_steps,
            discount: domain.spec.discount,
        }
    }

    /// The same settings with `n` particles for the belief and the planner.
    pub fn with_particles(mut self, n: usize) -> EpisodeSettings {
        self.planner.particles = n;
        self.filter.particles = n;
        self
    }

    /// The same settings with a budget of `h` planner expansions.
    pub fn with_expansions(mut self, h: usize) -> EpisodeSettings {
        self.planner.expansions = h;
        self
    }
}

/// What one episode did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EpisodeResult {
    /// Steps taken.
    pub steps: usize,
    /// The sum of the rewards.
    #[serde(rename = "return")]
    pub total_return: f64,
    /// Σ γᵗ rₜ.
    pub discounted_return: f64,
    /// Whether the episode ended (done) with a positive final reward.
    pub success: bool,
    /// Whether the world said done (rather than the step limit ending it).
    pub done: bool,
    /// Times the belief emptied (each followed by a random action and a belief rebuilt from the
    /// initial model).
    pub empty_beliefs: usize,
    /// Actions taken at random because the belief was lost or the planner had no answer.
    pub random_actions: usize,
    /// Every step, in the dataset's JSON.
    pub trajectory: Vec<Step>,
}

impl EpisodeResult {
    /// The summary the command line prints: `return`, `discounted_return`, `success`, `steps`.
    pub fn summary_json(&self) -> serde_json::Value {
        serde_json::json!({
            "return": self.total_return,
            "discounted_return": self.discounted_return,
            "success": self.success,
            "steps": self.steps,
        })
    }
}

/// Plays one episode in `domain`'s world run by `oracle` (a program exporting all four kinds),
/// planning and filtering with the oracle itself as the model set.
pub fn run_episode(
    domain: &Domain,
    oracle: &Program,
    settings: &EpisodeSettings,
    seed: u64,
) -> Result<EpisodeResult, RunFailure> {
    run_episode_with(domain, oracle, oracle, settings, seed, |_| {})
}

/// One episode in the world run by `world` (the domain's oracle), planning and filtering with
/// `models` (any program exporting all four kinds), calling `observe` with each step as it is
/// taken (to render it). The world, the model set and the planner each get their own seed
/// derived from `seed`.
pub fn run_episode_with(
    domain: &Domain,
    world: &Program,
    models: &Program,
    settings: &EpisodeSettings,
    seed: u64,
    mut observe: impl FnMut(&Step),
) -> Result<EpisodeResult, RunFailure> {
    let mut world = World::new(world, seed)?;
    let mut model = SandboxModel::instantiate(models, seed ^ MODEL_SEED)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ PLANNER_SEED);

    let actions_json = &domain.spec.actions;
    let mut actions = Vec::with_capacity(actions_json.len());
    for action in actions_json {
        actions.push(dataset::to_wire(
            model.instance(),
            abi::TYPE_ACTION,
            action,
        )?);
    }
    if actions.is_empty() {
        return Err(RunFailure::BadInput(format!(
            "the domain `{}` lists no actions",
            domain.name()
        )));
    }

    let mut belief = plan::initial_belief(&mut model, settings.filter.particles)?;
    let mut history: Vec<(Vec<u8>, Vec<u8>)> = Vec::new();
    let mut rejuvenations_left = settings.filter.max_rejuvenations;
    let mut lost = false;
    let mut result = EpisodeResult {
        steps: 0,
        total_return: 0.0,
        discounted_return: 0.0,
        success: false,
        done: false,
        empty_beliefs: 0,
        random_actions: 0,
        trajectory: Vec::new(),
    };
    let mut discount = 1.0;

    while result.steps < settings.max_steps {
        let planned = if lost {
            None
        } else {
            plan::plan(&belief, &actions, &mut model, &settings.planner, &mut rng)?
        };
        let index = match planned {
            Some(p) => p.index,
            None => {
                // The released code's fallback when it has no belief to plan from.
                result.random_actions += 1;
                rng.random_range(0..actions.len())
            }
        };
        lost = false;

        let step = world.step(&actions_json[index])?;
        observe(&step);
        result.steps += 1;
        result.total_return += step.reward;
        result.discounted_return += discount * step.reward;
        discount *= settings.discount;
        let done = step.done;
        let last_reward = step.reward;
        let observation =
            dataset::to_wire(model.instance(), abi::TYPE_OBSERVATION, &step.observation)?;
        result.trajectory.push(step);
        if done {
            result.done = true;
            result.success = last_reward > 0.0;
            break;
        }

        let filter = FilterSettings {
            particles: settings.filter.particles,
            max_rejuvenations: rejuvenations_left,
        };
        let outcome = plan::update(
            &belief,
            &actions[index],
            &observation,
            &history,
            &mut model,
            &filter,
            &mut rng,
        )?;
        rejuvenations_left = rejuvenations_left.saturating_sub(outcome.rejuvenation_attempts());
        match outcome {
            UpdateOutcome::Updated { belief: next, .. } => {
                belief = next;
                history.push((actions[index].clone(), observation));
            }
            UpdateOutcome::Empty { .. } => {
                // No state fits the history: act at random next, from a belief rebuilt from the
                // initial model with a fresh history.
                result.empty_beliefs += 1;
                lost = true;
                belief = plan::initial_belief(&mut model, settings.filter.particles)?;
                history.clear();
            }
        }
    }
    Ok(result)
}

/// Means over episodes, as the command line prints them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EpisodeMeans {
    pub mean_return: f64,
    pub mean_discounted_return: f64,
    pub success_rate: f64,
    pub mean_steps: f64,
}

impl EpisodeMeans {
    /// The means over `results` (zeros when there are none).
    pub fn of(results: &[EpisodeResult]) -> EpisodeMeans {
        let n = results.len().max(1) as f64;
        let mean = |values: Vec<f64>| values.iter().sum::<f64>() / n;
        EpisodeMeans {
            mean_return: mean(results.iter().map(|r| r.total_return).collect()),
            mean_discounted_return: mean(results.iter().map(|r| r.discounted_return).collect()),
            success_rate: mean(
                results
                    .iter()
                    .map(|r| f64::from(u8::from(r.success)))
                    .collect(),
            ),
            mean_steps: mean(results.iter().map(|r| r.steps as f64).collect()),
        }
    }
}
