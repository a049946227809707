//! One live session: the instantiated model set and world around an [`Episode`] (the belief
//! and the loop of plan, step, filter that the command line runs too), the step and plan
//! operations, and what they answer and store. Blocking (guest calls); the caller runs it on the
//! blocking pool.

use std::sync::Arc;

use guest_sdk::abi;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use super::spec::WorldRequest;
use super::SessionError;
use crate::app::episode::{Choice, Episode, Standing};
pub use crate::app::episode::{FilterMethod, FilterReport};
use crate::domain::dataset;
use crate::domain::picture::Picture;
use crate::domain::render;
use crate::domain::world::SeededWorld;
use crate::domain::Domain;
use crate::guest::model::SandboxModel;
use crate::guest::modelset::Models;
use crate::guest::sandbox::Program;
use crate::logic::plan::SharedAnswers;
use crate::logic::plan::{Belief, PlannerKind};
use crate::logic::seeds::{self, Draw};
use crate::logic::settings::EpisodeSettings;
use crate::store::sessions::SessionRow;

/// `POST /v1/sessions/{id}/step`.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct StepInput {
    /// The action taken, in the JSON form `plan` answers.
    pub action: Value,
    /// The observation the caller saw (required without a world, refused with one).
    #[serde(default)]
    pub observation: Option<Value>,
    /// The reward the caller received (without a world; recorded only).
    #[serde(default)]
    pub reward: Option<f64>,
    /// Whether the caller's episode ended (without a world).
    #[serde(default)]
    pub done: Option<bool>,
}

/// What a step answers.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct StepAnswer {
    /// The step's number (0 for the first).
    pub step: usize,
    #[schema(value_type = Value)]
    pub observation: Value,
    /// The world's reward (null without a world unless the caller sent one).
    pub reward: Option<f64>,
    pub done: bool,
    /// Whether the session takes no more steps (done, or its step limit reached).
    pub ended: bool,
    pub belief: BeliefSummary,
    pub filter: FilterReport,
}

/// Why a plan is not the planner's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Fallback {
    /// A uniformly random action (the belief was lost, as the paper's released code does).
    Random,
}

/// What plan answers.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct PlanAnswer {
    /// The action, in the JSON form step takes.
    #[schema(value_type = Value)]
    pub action: Value,
    /// Its index in the domain's action list.
    pub index: usize,
    pub step: usize,
    /// Null when the planner chose; `random` when it could not (the belief was lost).
    pub fallback: Option<Fallback>,
    /// The planner that chose (`belief_search` also when the lookahead saw no reward and took
    /// the belief search's answer, which did); with a `random` fallback, the session's planner.
    pub planner: PlannerKind,
    pub cost: Option<f64>,
    /// The planner's value estimate of the action: the expected discounted return (POMCP, the
    /// lookahead) or the reward expected along its best path (the belief search).
    pub value: Option<f64>,
    /// Whether some outcome within the planner's reach carried a reward different from the
    /// others; false means it chose blind, guided by observations alone.
    pub reward_in_reach: Option<bool>,
    /// The least and greatest reward among the outcomes the planner looked at.
    pub rewards_seen: Option<[f64; 2]>,
    /// How deep the planner looked (the belief search: its best node's depth; POMCP: its
    /// deepest tree node; the lookahead: the depth it searched to).
    pub depth: Option<usize>,
    pub expansions: Option<usize>,
    /// Steps in a row, up to this one, whose plan saw no reward within reach.
    pub blind_steps: usize,
    /// Set once `blind_steps` reaches 3: what it means and what to try.
    pub warning: Option<String>,
}

/// Steps in a row planned blind before a session warns.
pub const BLIND_STEPS_WARNING: usize = 3;

/// Whether the session's planner has been choosing blind (in the plan answer and the session).
#[derive(Clone, Debug, Default, Serialize, Deserialize, ToSchema)]
pub struct PlanningReport {
    /// Steps in a row, up to the current one, whose plan saw no reward within reach.
    pub blind_steps: usize,
    /// Set once `blind_steps` reaches 3: what it means and what to try.
    pub warning: Option<String>,
}

impl PlanningReport {
    fn of(blind_steps: usize) -> PlanningReport {
        PlanningReport {
            blind_steps,
            warning: (blind_steps >= BLIND_STEPS_WARNING).then(|| {
                format!(
                    "the planner has seen no reward within reach for {blind_steps} steps in a row: \
                     its actions are guided by observations alone. Give it a deeper search \
                     (planner.expansions, planner.max_depth) or another planner \
                     (planner.kind \"lookahead\" values states beyond its search)"
                )
            }),
        }
    }
}

/// A belief, summarized.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct BeliefSummary {
    /// Particles the filter keeps.
    pub particles: usize,
    /// Distinct states among them.
    pub distinct: usize,
    pub entropy: f64,
    pub effective_sample_size: f64,
    /// The most likely states with their probabilities.
    pub top: Vec<WeightedState>,
    /// A text picture of the belief.
    pub picture: String,
}

/// A state with its probability.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct WeightedState {
    #[schema(value_type = Value)]
    pub state: Value,
    pub probability: f64,
}

/// A step of a session's history, as the API shows it.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct StepRecord {
    /// The step's number (0 for the first).
    pub step: usize,
    #[schema(value_type = Value)]
    pub action: Value,
    #[schema(value_type = Value)]
    pub observation: Value,
    /// The reward (null without a world unless the caller sent one).
    pub reward: Option<f64>,
    pub done: bool,
    /// How the filter handled it (null on the step that ended the episode).
    pub filter: Option<FilterReport>,
}

/// A step as stored: the record and the canonical bytes the history replays from.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StoredStep {
    #[serde(flatten)]
    pub record: StepRecord,
    pub wire: StepWire,
    /// Whether the plan answered at this step saw no reward within reach (absent when the step
    /// was not planned), for the session's count of blind steps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blind: Option<bool>,
}

/// A step's action and observation in canonical bytes (hex), for rebuilding the history.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StepWire {
    pub action: String,
    pub observation: String,
}

impl StoredStep {
    /// A stored step read back; an error naming the session and the step when it does not.
    pub fn read(session: &str, position: i64, record: Value) -> Result<StoredStep, SessionError> {
        serde_json::from_value(record).map_err(|e| {
            SessionError::Internal(format!(
                "session {session}: stored step {position} does not read back: {e}"
            ))
        })
    }
}

/// A session as the API shows it. The list leaves out `belief` and `history`.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct SessionView {
    pub id: String,
    pub domain: String,
    /// `oracle` or the id of a model set.
    #[schema(value_type = String)]
    pub models: Models,
    /// The seed of the filter and the planner.
    pub seed: u64,
    /// The simulated world, when the session has one.
    pub world: Option<WorldRequest>,
    /// The settings the session resolved at creation.
    pub settings: EpisodeSettings,
    /// Steps taken.
    pub steps: usize,
    /// Whether the world (or the caller) said the episode is done.
    pub done: bool,
    /// Whether the session takes no more steps (done, or its step limit reached).
    pub ended: bool,
    pub rejuvenations_left: usize,
    pub created_at: String,
    pub updated_at: String,
    /// The current belief (not in the list).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub belief: Option<BeliefSummary>,
    /// Every step taken (not in the list).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub history: Option<Vec<StepRecord>>,
    /// Whether the planner has been choosing blind (not in the list).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planning: Option<PlanningReport>,
}

impl SessionView {
    /// A stored session's view, without belief and history.
    pub fn of_row(row: &SessionRow) -> Result<SessionView, SessionError> {
        let settings = row.settings;
        let steps = row.steps.max(0) as usize;
        Ok(SessionView {
            id: row.id.clone(),
            domain: row.domain.clone(),
            models: row.models.clone(),
            seed: row.seed as u64,
            world: row.world_seed.map(|s| WorldRequest {
                seed: s as u64,
                models: Models::of_set(row.world_models.clone()),
            }),
            ended: row.done || steps >= settings.max_steps,
            settings,
            steps,
            done: row.done,
            rejuvenations_left: row.rejuvenations_left.max(0) as usize,
            created_at: row.created_at.clone(),
            updated_at: row.updated_at.clone(),
            belief: None,
            history: None,
            planning: None,
        })
    }
}

/// What must be stored after a step, in one transaction.
pub struct Persist {
    pub row: SessionRow,
    pub step_position: i64,
    pub record: StoredStep,
}

/// A session, instantiated.
pub struct Live {
    pub id: String,
    row: SessionRow,
    domain: Arc<Domain>,
    spec: EpisodeSettings,
    model: SandboxModel,
    world: Option<SeededWorld>,
    /// The belief, the history since it was rebuilt, the counters: the loop itself.
    episode: Episode,
    /// Steps in a row before this one whose plan was blind.
    blind_before: usize,
    /// Whether the last plan at the current step was blind (None: no plan this step yet).
    blind_now: Option<bool>,
    /// Counts this session in the `live_sessions` gauge while it is in memory.
    _counted: crate::app::metrics::Counted,
}

fn encode_belief(belief: &Belief) -> Vec<u8> {
    let entries: Vec<(&[u8], f64)> = belief.iter().collect();
    postcard::to_allocvec(&entries).expect("a belief encodes")
}

fn decode_belief(bytes: &[u8]) -> Result<Belief, SessionError> {
    let entries: Vec<(Vec<u8>, f64)> = postcard::from_bytes(bytes)
        .map_err(|e| SessionError::Internal(format!("stored belief: {e}")))?;
    Ok(Belief::from_weighted(entries))
}

fn action_wires(model: &mut SandboxModel, domain: &Domain) -> Result<Vec<Vec<u8>>, SessionError> {
    domain
        .spec
        .actions
        .iter()
        .map(|a| {
            dataset::to_wire(model.instance(), abi::TYPE_ACTION, a).map_err(|e| {
                SessionError::Model(format!("the domain's action {a} does not encode: {e}"))
            })
        })
        .collect()
}

impl Live {
    /// A new session: the initial belief drawn, the world (if any) started.
    #[allow(clippy::too_many_arguments)]
    pub fn create(
        id: String,
        user_id: String,
        domain: Arc<Domain>,
        spec: EpisodeSettings,
        seed: u64,
        world_request: Option<&WorldRequest>,
        models_name: Models,
        models: &Program,
        answers: Arc<SharedAnswers>,
        world: Option<&Program>,
    ) -> Result<(Live, SessionRow), SessionError> {
        let mut model =
            SandboxModel::instantiate_sharing(models, seeds::derive(seed, 0, Draw::Init), answers)?;
        let actions = action_wires(&mut model, &domain)?;
        let episode = Episode::start(domain.name(), spec, seed, actions, &mut model)?;
        let world = match (world, world_request) {
            (Some(program), Some(w)) => Some(SeededWorld::start(program, w.seed)?),
            _ => None,
        };
        let row = SessionRow {
            id: id.clone(),
            user_id,
            domain: domain.name().to_string(),
            models: models_name,
            settings: spec,
            seed: seed as i64,
            world_seed: world_request.map(|w| w.seed as i64),
            world_state: world.as_ref().map(|w| w.state_wire().to_vec()),
            world_models: world_request.and_then(WorldRequest::stored_models),
            belief: encode_belief(episode.belief()),
            steps: 0,
            done: false,
            rejuvenations_left: spec.rejuvenations as i64,
            closed_at: None,
            created_at: String::new(),
            updated_at: String::new(),
        };
        let live = Live {
            id,
            row: row.clone(),
            domain,
            spec,
            model,
            world,
            episode,
            blind_before: 0,
            blind_now: None,
            _counted: crate::app::metrics::metrics().live_session(),
        };
        Ok((live, row))
    }

    /// A stored session rebuilt: the belief and world state as stored, the history replayed
    /// from the stored steps.
    pub fn restore(
        row: SessionRow,
        spec: EpisodeSettings,
        steps: Vec<(i64, Value)>,
        domain: Arc<Domain>,
        models: &Program,
        answers: Arc<SharedAnswers>,
        world: Option<&Program>,
    ) -> Result<Live, SessionError> {
        let seed = row.seed as u64;
        let mut model =
            SandboxModel::instantiate_sharing(models, seeds::derive(seed, 0, Draw::Init), answers)?;
        let actions = action_wires(&mut model, &domain)?;
        let belief = decode_belief(&row.belief)?;
        let world = match (world, &row.world_state) {
            (Some(program), Some(state)) => Some(SeededWorld::resume(
                program,
                row.world_seed.unwrap_or(0) as u64,
                state.clone(),
            )?),
            _ => None,
        };
        let mut history = Vec::new();
        let mut lost = false;
        let mut blind_before = 0;
        for (position, record) in steps {
            let stored = StoredStep::read(&row.id, position, record)?;
            blind_before = next_blind_run(blind_before, stored.blind);
            let wire = |text: &str| -> Result<Vec<u8>, SessionError> {
                hex::decode(text).map_err(|e| {
                    SessionError::Internal(format!(
                        "session {}: stored step {position}: {e}",
                        row.id
                    ))
                })
            };
            lost = stored.record.filter.as_ref().is_some_and(|f| f.belief_lost);
            if lost {
                history.clear();
            } else if stored.record.filter.is_some() {
                history.push((wire(&stored.wire.action)?, wire(&stored.wire.observation)?));
            }
        }
        let episode = Episode::resume(
            domain.name(),
            spec,
            seed,
            actions,
            Standing {
                belief,
                history,
                lost,
                steps: row.steps as usize,
                done: row.done,
                rejuvenations_left: row.rejuvenations_left as usize,
            },
        )?;
        Ok(Live {
            id: row.id.clone(),
            domain,
            model,
            world,
            episode,
            blind_before,
            blind_now: None,
            spec,
            row,
            _counted: crate::app::metrics::metrics().live_session(),
        })
    }

    /// An estimate of the bytes this session holds: its guests' linear memories, its belief (in
    /// memory and encoded in its row) and its history. The answers it shares are not its own and
    /// are not counted.
    pub fn estimated_bytes(&self) -> usize {
        const FIXED: usize = 16 << 10; // stores, instance handles, the row's strings
        let guests =
            self.model.memory_bytes() + self.world.as_ref().map_or(0, |w| w.memory_bytes());
        let history: usize = self
            .episode
            .history()
            .iter()
            .map(|(a, o)| a.len() + o.len() + 48)
            .sum();
        FIXED + guests + 2 * self.row.belief.len() + history
    }

    /// Replaces the cached row with the stored one (timestamps filled in).
    pub fn set_row(&mut self, row: SessionRow) {
        self.row = row;
    }

    /// The steps this live session has taken (and stored).
    pub fn steps(&self) -> i64 {
        self.row.steps
    }

    /// Whether the session takes no more steps (done, or its step limit reached).
    pub fn ended(&self) -> bool {
        self.episode.ended()
    }

    fn refuse_if_ended(&self) -> Result<(), SessionError> {
        if self.ended() {
            return Err(SessionError::Conflict(format!(
                "the session has ended after {} steps ({}); create a new one",
                self.episode.steps(),
                if self.episode.done() {
                    "done"
                } else {
                    "its step limit"
                }
            )));
        }
        Ok(())
    }

    /// The next action: the planner's, or a random one when the belief was lost.
    pub fn plan(&mut self) -> Result<PlanAnswer, SessionError> {
        self.refuse_if_ended()?;
        let step = self.episode.steps();
        let mut answer = match self.episode.plan(&mut self.model)? {
            Choice::Planned(p) => {
                self.blind_now = Some(!p.reward_in_reach());
                PlanAnswer {
                    action: self.domain.spec.actions[p.index].clone(),
                    index: p.index,
                    step,
                    fallback: None,
                    planner: p.planner,
                    cost: Some(p.cost),
                    value: Some(p.value),
                    reward_in_reach: Some(p.reward_in_reach()),
                    rewards_seen: p.rewards_seen.map(|(lo, hi)| [lo, hi]),
                    depth: Some(p.depth),
                    expansions: Some(p.expansions),
                    blind_steps: 0,
                    warning: None,
                }
            }
            Choice::Random(index) => PlanAnswer {
                action: self.domain.spec.actions[index].clone(),
                index,
                step,
                fallback: Some(Fallback::Random),
                planner: self.episode.planner_now().kind(),
                cost: None,
                value: None,
                reward_in_reach: None,
                rewards_seen: None,
                depth: None,
                expansions: None,
                blind_steps: 0,
                warning: None,
            },
        };
        let report = self.planning();
        answer.blind_steps = report.blind_steps;
        answer.warning = report.warning;
        Ok(answer)
    }

    /// Whether planning has run blind, as of the last plan.
    pub fn planning(&self) -> PlanningReport {
        PlanningReport::of(match self.blind_now {
            Some(true) => self.blind_before + 1,
            Some(false) => 0,
            None => self.blind_before,
        })
    }

    fn action_wire(&mut self, action: &Value) -> Result<Vec<u8>, SessionError> {
        let names = || serde_json::to_string(&self.domain.spec.actions).unwrap_or_default();
        let wire =
            dataset::to_wire(self.model.instance(), abi::TYPE_ACTION, action).map_err(|e| {
                SessionError::Invalid(
                    "action",
                    format!(
                        "not an action of `{}` ({e}); the actions are {}",
                        self.domain.name(),
                        names()
                    ),
                )
            })?;
        if !self.episode.actions().contains(&wire) {
            return Err(SessionError::Invalid(
                "action",
                format!(
                    "{action} is not one of the actions of `{}`: {}",
                    self.domain.name(),
                    names()
                ),
            ));
        }
        Ok(wire)
    }

    /// Takes one step: the world's answer (or the caller's observation), then the filter.
    pub fn step(&mut self, input: StepInput) -> Result<(StepAnswer, Persist), SessionError> {
        self.refuse_if_ended()?;
        let action = self.action_wire(&input.action)?;
        let k = self.episode.steps();
        let (observation_json, reward, done) = match self.world.as_mut() {
            Some(world) => {
                if input.observation.is_some() || input.reward.is_some() || input.done.is_some() {
                    return Err(SessionError::Invalid(
                        "observation",
                        "this session's simulated world answers the observation, reward and done; send only the action".into(),
                    ));
                }
                let step = world.step(k, &input.action)?;
                (step.observation, Some(step.reward), step.done)
            }
            None => {
                let observation = input.observation.clone().ok_or_else(|| {
                    SessionError::Invalid("observation", "required: this session has no simulated world, so send the observation you saw".into())
                })?;
                if let Some(r) = input.reward {
                    if !r.is_finite() {
                        return Err(SessionError::Invalid(
                            "reward",
                            "must be a finite number".into(),
                        ));
                    }
                }
                (observation, input.reward, input.done.unwrap_or(false))
            }
        };
        let observation = dataset::to_wire(
            self.model.instance(),
            abi::TYPE_OBSERVATION,
            &observation_json,
        )
        .map_err(|e| {
            SessionError::Invalid(
                "observation",
                format!("not an observation of `{}`: {e}", self.domain.name()),
            )
        })?;

        let filter = self
            .episode
            .observe(&mut self.model, &action, &observation, done)?;

        let record = StoredStep {
            record: StepRecord {
                step: k,
                action: input.action.clone(),
                observation: observation_json.clone(),
                reward,
                done,
                filter: filter.clone(),
            },
            wire: StepWire {
                action: hex::encode(&action),
                observation: hex::encode(&observation),
            },
            blind: self.blind_now,
        };
        self.blind_before = next_blind_run(self.blind_before, self.blind_now.take());
        self.row.belief = encode_belief(self.episode.belief());
        self.row.steps = self.episode.steps() as i64;
        self.row.done = self.episode.done();
        self.row.rejuvenations_left = self.episode.rejuvenations_left() as i64;
        self.row.world_state = self.world.as_ref().map(|w| w.state_wire().to_vec());
        let answer = StepAnswer {
            step: k,
            observation: observation_json,
            reward,
            done,
            ended: self.ended(),
            belief: self.belief_summary(5)?,
            filter: filter.unwrap_or(FilterReport {
                method: FilterMethod::None,
                kept: 0,
                rejuvenated: 0,
                rejuvenation_attempts: 0,
                belief_lost: false,
                rejuvenations_left: self.episode.rejuvenations_left(),
            }),
        };
        let persist = Persist {
            row: self.row.clone(),
            step_position: k as i64,
            record,
        };
        Ok((answer, persist))
    }

    /// The belief's summary: `top` most likely states and a picture of (up to 1000 of) them.
    pub fn belief_summary(&mut self, top: usize) -> Result<BeliefSummary, SessionError> {
        summarize(
            &mut self.model,
            self.spec.particles,
            self.episode.belief(),
            top,
            self.domain.spec.picture.as_ref(),
        )
    }

    /// The session's view with its belief, without its history (the caller adds it from the
    /// store).
    pub fn view_without_history(&mut self) -> Result<SessionView, SessionError> {
        let mut view = SessionView::of_row(&self.row)?;
        view.steps = self.episode.steps();
        view.done = self.episode.done();
        view.ended = self.ended();
        view.rejuvenations_left = self.episode.rejuvenations_left();
        view.belief = Some(self.belief_summary(5)?);
        view.planning = Some(self.planning());
        Ok(view)
    }

    /// The summary of a belief stored earlier (`encode_belief`'s bytes, as a past step kept
    /// them), read with this session's model; the current belief is left as it was.
    pub fn stored_belief_summary(
        &mut self,
        bytes: &[u8],
        top: usize,
    ) -> Result<BeliefSummary, SessionError> {
        let past = decode_belief(bytes)?;
        summarize(
            &mut self.model,
            self.spec.particles,
            &past,
            top,
            self.domain.spec.picture.as_ref(),
        )
    }
}

/// `belief`'s summary, its states read as JSON with `model`: the `top` most likely states and a
/// picture of (up to 1000 of) them, drawn as `picture` (the domain's description) says.
fn summarize(
    model: &mut SandboxModel,
    particles: usize,
    belief: &Belief,
    top: usize,
    picture: Option<&Picture>,
) -> Result<BeliefSummary, SessionError> {
    let mut shown = Vec::new();
    for (state, p) in belief.top(1000) {
        let json = dataset::to_json(model.instance(), abi::TYPE_STATE, &state)?;
        shown.push((json, p));
    }
    Ok(BeliefSummary {
        particles,
        distinct: belief.len(),
        entropy: belief.entropy(),
        effective_sample_size: belief.effective_sample_size(),
        picture: render::belief(&shown, picture),
        top: shown
            .into_iter()
            .take(top)
            .map(|(state, probability)| WeightedState { state, probability })
            .collect(),
    })
}

/// The blind run after a step whose plan was `blind` (None: the step was not planned, which
/// leaves the run as it was).
fn next_blind_run(run: usize, blind: Option<bool>) -> usize {
    match blind {
        Some(true) => run + 1,
        Some(false) => 0,
        None => run,
    }
}
