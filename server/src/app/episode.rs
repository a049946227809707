//! One episode's loop, the one use case under the command line (`episode`, experiments,
//! benchmarks: [`run_episode_on`]) and the stored HTTP sessions (`sessions::live`): plan, step
//! the world, filter, spend the rejuvenation budget, recover an empty belief.
//!
//! [`Episode`] is that loop as a state machine over any [`SeededModel`]: the belief, the history
//! since the belief was last rebuilt, whether it was lost, the steps taken and the rejuvenations
//! left. [`Episode::plan`] chooses the next action (at random when the belief was lost) and
//! [`Episode::observe`] takes the step's action and observation through the filter. It neither
//! runs the world nor converts JSON: [`run_episode_on`] runs it against a [`SeededWorld`], a
//! session against its world or its caller.
//!
//! Every draw is seeded by where it happens ([`seeds::derive`]): the initial belief by
//! (seed, 0, `Init`), the plan at step k by (seed, k, `Plan`), the filter after step k by
//! (seed, k, `Filter`), the world's step k by (world seed, k, `World`). So an episode's state
//! after k steps (belief, history, counters, world state) is all it needs to go on, which is
//! what lets a stored session resume; a command-line episode seeded `s` runs its world from `s`
//! and its planner and filter from (s, 0, `Episode`).
//!
//! Blocking (it runs guests); async callers run it on the sandbox pool (`guest::pool`).

use guest_sdk::abi;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::domain::dataset::{self, Step};
use crate::domain::world::SeededWorld;
use crate::domain::Domain;
use crate::guest::model::SandboxModel;
use crate::guest::sandbox::{GuestInstance, Program, RunFailure};
use crate::guest::table::TableModel;
use crate::logic::plan::{self, Belief, FilterSettings, Model, Plan, PlannerChoice, UpdateOutcome};
use crate::logic::seeds::{self, Draw};
use crate::logic::settings::EpisodeSettings;

/// A model whose random draws restart from a seed, as each step of an episode asks.
pub trait SeededModel: Model<Error = RunFailure> {
    /// Restarts the model's draws from `seed`, as if it had just been made with it.
    fn reseed(&mut self, seed: u64);
}

impl SeededModel for SandboxModel {
    fn reseed(&mut self, seed: u64) {
        SandboxModel::reseed(self, seed);
    }
}

impl SeededModel for TableModel {
    fn reseed(&mut self, seed: u64) {
        TableModel::reseed(self, seed);
    }
}

/// The one refusal of a domain without actions (nothing could be planned or drawn).
pub fn refuse_no_actions(domain: &str, actions: usize) -> Result<(), RunFailure> {
    if actions == 0 {
        return Err(RunFailure::BadInput(format!(
            "the domain `{domain}` lists no actions"
        )));
    }
    Ok(())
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
    /// Planner answers that saw no reward within reach (every outcome looked at carried the
    /// same reward): the planner chose blind.
    pub blind_plans: usize,
    /// Every step, in the dataset's JSON.
    pub trajectory: Vec<Step>,
}

impl EpisodeResult {
    /// The summary the command line prints: `return`, `discounted_return`, `success`, `steps`,
    /// how often the belief was lost (`empty_beliefs`, `random_actions`) and how often the
    /// planner saw no reward (`blind_plans`).
    pub fn summary_json(&self) -> serde_json::Value {
        serde_json::json!({
            "return": self.total_return,
            "discounted_return": self.discounted_return,
            "success": self.success,
            "steps": self.steps,
            "empty_beliefs": self.empty_beliefs,
            "random_actions": self.random_actions,
            "blind_plans": self.blind_plans,
        })
    }
}

/// How the filter updated the belief.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum FilterMethod {
    /// Likelihood weighting with the observation model's exact probabilities.
    Weighted,
    /// The paper's rejection filter.
    Rejection,
    /// No update: the step ended the episode.
    None,
}

/// How the filter handled a step.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct FilterReport {
    pub method: FilterMethod,
    pub kept: usize,
    pub rejuvenated: usize,
    pub rejuvenation_attempts: usize,
    /// No particle fitted the history: the belief was rebuilt from the initial model and the
    /// next plan is a random action (the paper's released code does the same).
    pub belief_lost: bool,
    pub rejuvenations_left: usize,
}

/// The next action, as [`Episode::plan`] chose it.
#[derive(Clone, Debug)]
pub enum Choice {
    /// The planner's answer.
    Planned(Plan),
    /// A uniformly random action (its index): the belief was lost or the planner had no
    /// answer, and the paper's released code acts at random then.
    Random(usize),
}

impl Choice {
    /// The chosen action's index in the domain's action list.
    pub fn index(&self) -> usize {
        match self {
            Choice::Planned(p) => p.index,
            Choice::Random(index) => *index,
        }
    }
}

/// Where an episode stands, as a stored session keeps it: for [`Episode::resume`].
pub struct Standing {
    pub belief: Belief,
    /// (action, observation) in canonical bytes since the belief was last rebuilt.
    pub history: Vec<(Vec<u8>, Vec<u8>)>,
    /// Whether the last filter update lost the belief (the next plan is random).
    pub lost: bool,
    pub steps: usize,
    pub done: bool,
    pub rejuvenations_left: usize,
}

/// One episode's planning and filtering, step by step (see the module's documentation).
pub struct Episode {
    settings: EpisodeSettings,
    seed: u64,
    /// The domain's actions in canonical bytes, in its order.
    actions: Vec<Vec<u8>>,
    belief: Belief,
    history: Vec<(Vec<u8>, Vec<u8>)>,
    lost: bool,
    steps: usize,
    done: bool,
    rejuvenations_left: usize,
}

impl Episode {
    /// A new episode seeded `seed` over `actions` (canonical bytes; none is an error): the
    /// initial belief drawn from `model` reseeded by (seed, 0, `Init`).
    pub fn start<M: SeededModel>(
        domain: &str,
        settings: EpisodeSettings,
        seed: u64,
        actions: Vec<Vec<u8>>,
        model: &mut M,
    ) -> Result<Episode, RunFailure> {
        refuse_no_actions(domain, actions.len())?;
        model.reseed(seeds::derive(seed, 0, Draw::Init));
        let belief = plan::initial_belief(model, settings.filter().particles)?;
        Ok(Episode {
            rejuvenations_left: settings.filter().max_rejuvenations,
            settings,
            seed,
            actions,
            belief,
            history: Vec::new(),
            lost: false,
            steps: 0,
            done: false,
        })
    }

    /// An episode seeded `seed` going on from `standing` (a stored session's).
    pub fn resume(
        domain: &str,
        settings: EpisodeSettings,
        seed: u64,
        actions: Vec<Vec<u8>>,
        standing: Standing,
    ) -> Result<Episode, RunFailure> {
        refuse_no_actions(domain, actions.len())?;
        Ok(Episode {
            settings,
            seed,
            actions,
            belief: standing.belief,
            history: standing.history,
            lost: standing.lost,
            steps: standing.steps,
            done: standing.done,
            rejuvenations_left: standing.rejuvenations_left,
        })
    }

    /// The next action: the planner's (looking no further than the steps left), or a random one
    /// when the belief was lost or the planner had no answer. Its draws come from
    /// (seed, steps, `Plan`), so asking again before the step answers the same.
    pub fn plan<M: SeededModel>(&self, model: &mut M) -> Result<Choice, RunFailure> {
        let seed = seeds::derive(self.seed, self.steps, Draw::Plan);
        model.reseed(seed);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let planned = if self.lost {
            None
        } else {
            let planner = self.planner_now();
            plan::choose_action(&planner, &self.belief, &self.actions, model, &mut rng)?
        };
        Ok(match planned {
            Some(p) => Choice::Planned(p),
            None => Choice::Random(rng.random_range(0..self.actions.len())),
        })
    }

    /// The planner as it plans now: looking no further than the steps the episode has left.
    pub fn planner_now(&self) -> PlannerChoice {
        self.settings
            .planner
            .within(self.settings.max_steps.saturating_sub(self.steps))
    }

    /// Takes the step's `action` and `observation` (canonical bytes) and whether it ended the
    /// episode: the filter's update (None when `done`: there is no next belief to track), its
    /// draws from (seed, step, `Filter`). An emptied belief is rebuilt from the initial model
    /// with a fresh history, and the next plan is random.
    pub fn observe<M: SeededModel>(
        &mut self,
        model: &mut M,
        action: &[u8],
        observation: &[u8],
        done: bool,
    ) -> Result<Option<FilterReport>, RunFailure> {
        let report = if done {
            None
        } else {
            Some(self.filter(model, action, observation)?)
        };
        self.steps += 1;
        self.done = done;
        Ok(report)
    }

    fn filter<M: SeededModel>(
        &mut self,
        model: &mut M,
        action: &[u8],
        observation: &[u8],
    ) -> Result<FilterReport, RunFailure> {
        let seed = seeds::derive(self.seed, self.steps, Draw::Filter);
        model.reseed(seed);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let settings = FilterSettings {
            particles: self.settings.filter().particles,
            max_rejuvenations: self.rejuvenations_left,
        };
        let outcome = plan::update(
            &self.belief,
            action,
            observation,
            &self.history,
            model,
            &settings,
            &mut rng,
        )?;
        self.rejuvenations_left = self
            .rejuvenations_left
            .saturating_sub(outcome.rejuvenation_attempts());
        let mut report = FilterReport {
            method: match outcome.method() {
                plan::Method::Weighted => FilterMethod::Weighted,
                plan::Method::Rejection => FilterMethod::Rejection,
            },
            kept: outcome.kept(),
            rejuvenated: 0,
            rejuvenation_attempts: outcome.rejuvenation_attempts(),
            belief_lost: false,
            rejuvenations_left: self.rejuvenations_left,
        };
        match outcome {
            UpdateOutcome::Updated {
                belief,
                rejuvenated,
                ..
            } => {
                report.rejuvenated = rejuvenated;
                self.belief = belief;
                self.history.push((action.to_vec(), observation.to_vec()));
                self.lost = false;
            }
            UpdateOutcome::Empty { .. } => {
                // No state fits the history: act at random next, from a belief rebuilt from the
                // initial model with a fresh history.
                report.belief_lost = true;
                self.lost = true;
                self.history.clear();
                self.belief = plan::initial_belief(model, self.settings.filter().particles)?;
            }
        }
        Ok(report)
    }

    /// Whether the episode takes no more steps (done, or its step limit reached).
    pub fn ended(&self) -> bool {
        self.done || self.steps >= self.settings.max_steps
    }

    /// The settings the episode runs with.
    pub fn settings(&self) -> &EpisodeSettings {
        &self.settings
    }

    /// The domain's actions in canonical bytes.
    pub fn actions(&self) -> &[Vec<u8>] {
        &self.actions
    }

    pub fn belief(&self) -> &Belief {
        &self.belief
    }

    /// (action, observation) since the belief was last rebuilt.
    pub fn history(&self) -> &[(Vec<u8>, Vec<u8>)] {
        &self.history
    }

    /// Steps taken.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Whether the last filter update lost the belief (the next plan is random).
    pub fn lost(&self) -> bool {
        self.lost
    }

    /// Whether the last step ended the episode.
    pub fn done(&self) -> bool {
        self.done
    }

    pub fn rejuvenations_left(&self) -> usize {
        self.rejuvenations_left
    }
}

impl EpisodeResult {
    /// An episode with no steps yet.
    pub fn new() -> EpisodeResult {
        EpisodeResult {
            steps: 0,
            total_return: 0.0,
            discounted_return: 0.0,
            success: false,
            done: false,
            empty_beliefs: 0,
            random_actions: 0,
            blind_plans: 0,
            trajectory: Vec::new(),
        }
    }

    /// Counts `step` (its reward discounted by γ = `discount` per step so far) and keeps it in
    /// the trajectory; true when it ended the episode (a success if its reward is positive).
    pub fn record(&mut self, step: Step, discount: f64) -> bool {
        self.total_return += step.reward;
        // γᵗ as a running product, the same floating-point steps as multiplying as one goes.
        let weight = (0..self.steps).fold(1.0, |w, _| w * discount);
        self.discounted_return += weight * step.reward;
        self.steps += 1;
        let done = step.done;
        if done {
            self.done = true;
            self.success = step.reward > 0.0;
        }
        self.trajectory.push(step);
        done
    }
}

impl Default for EpisodeResult {
    fn default() -> EpisodeResult {
        EpisodeResult::new()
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
/// taken (to render it).
pub fn run_episode_with(
    domain: &Domain,
    world: &Program,
    models: &Program,
    settings: &EpisodeSettings,
    seed: u64,
    observe: impl FnMut(&Step),
) -> Result<EpisodeResult, RunFailure> {
    // The episode reseeds the model before every draw: the instance's own seed is never used.
    let mut model = SandboxModel::instantiate(models, 0)?;
    let mut codec = models.instantiate(0)?;
    run_episode_on(
        domain,
        world,
        &mut model,
        &mut codec,
        settings,
        seed,
        observe,
        |_| {},
    )
}

/// One episode in the world run by `world` seeded `seed`, planning and filtering with any
/// `model` seeded from (seed, 0, `Episode`), `codec` (an instance of a program of the domain)
/// converting actions and observations to wire bytes; `observe` sees each step, `timed` the
/// duration of each planner call.
#[allow(clippy::too_many_arguments)]
pub fn run_episode_on<M: SeededModel>(
    domain: &Domain,
    world: &Program,
    model: &mut M,
    codec: &mut GuestInstance,
    settings: &EpisodeSettings,
    seed: u64,
    mut observe: impl FnMut(&Step),
    mut timed: impl FnMut(std::time::Duration),
) -> Result<EpisodeResult, RunFailure> {
    let actions_json = &domain.spec.actions;
    let mut actions = Vec::with_capacity(actions_json.len());
    for action in actions_json {
        actions.push(dataset::to_wire(codec, abi::TYPE_ACTION, action)?);
    }
    let mut episode = Episode::start(
        domain.name(),
        *settings,
        seeds::derive(seed, 0, Draw::Episode),
        actions,
        model,
    )?;
    let mut world = SeededWorld::start(world, seed)?;
    let mut result = EpisodeResult::new();

    while !episode.ended() {
        let start = std::time::Instant::now();
        let choice = episode.plan(model)?;
        if !episode.lost() {
            timed(start.elapsed());
        }
        match &choice {
            Choice::Planned(p) if !p.reward_in_reach() => result.blind_plans += 1,
            Choice::Planned(_) => {}
            Choice::Random(_) => result.random_actions += 1,
        }
        let index = choice.index();
        let step = world.step(episode.steps(), &actions_json[index])?;
        observe(&step);
        let observation = dataset::to_wire(codec, abi::TYPE_OBSERVATION, &step.observation)?;
        let done = result.record(step, settings.discount);
        let action = episode.actions()[index].clone();
        let report = episode.observe(model, &action, &observation, done)?;
        if report.is_some_and(|r| r.belief_lost) {
            result.empty_beliefs += 1;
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
