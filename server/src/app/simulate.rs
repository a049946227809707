//! Stateless simulation: a model set (the domain's oracle or one of the user's) used as a
//! simulator by someone else's code, a Gymnasium environment's `reset` and `step` (the
//! `pomdp-coder-gym` package's `ModelEnv`). Nothing is stored: the caller holds the state, in the
//! domain's JSON, and sends it back with each step.
//!
//! The draws are the session world's: a reset seeded `seed` draws the initial state a session's
//! world `{"seed": seed}` starts from, and step `k` from a state draws what that world's step `k`
//! draws from it, so an episode stepped here is the episode the same seed and actions play in a
//! session. Every call runs its guest on the blocking pool as a session's does, within the
//! sandbox's fuel, memory and time per call.

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use crate::app::sessions::{SessionError, Sessions};
use crate::domain::world::SeededWorld;
use crate::domain::Domain;
use crate::guest::modelset::Models;
use crate::guest::sandbox::RunFailure;

/// `POST /v1/simulate/reset`.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulateReset {
    /// A built-in domain or one of the caller's own.
    pub domain: String,
    /// `"oracle"` (the default) or the id of one of your model sets.
    #[serde(default)]
    #[schema(value_type = String, default = "oracle")]
    pub models: Models,
    /// The world's seed: the same as a session's `world.seed` draws the same initial state.
    pub seed: u64,
    /// The action the initial observation is drawn as if it had led to the initial state (the
    /// models observe a state reached by an action); default: the domain's first action.
    #[serde(default)]
    #[schema(value_type = Option<Value>)]
    pub observe_with: Option<Value>,
}

/// What a reset answers.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct SimulatedReset {
    /// The initial state, in the domain's JSON: send it back with the first step.
    #[schema(value_type = Value)]
    pub state: Value,
    /// An observation of it, drawn with `observed_with`.
    #[schema(value_type = Value)]
    pub observation: Value,
    #[schema(value_type = Value)]
    pub observed_with: Value,
}

/// `POST /v1/simulate/step`.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulateStep {
    pub domain: String,
    /// `"oracle"` (the default) or the id of one of your model sets.
    #[serde(default)]
    #[schema(value_type = String, default = "oracle")]
    pub models: Models,
    /// The world's seed, as at the reset.
    pub seed: u64,
    /// The step's number in the episode (0 for the first): step k draws from (seed, k).
    pub step: usize,
    /// The state the step starts from, in the domain's JSON (what the reset or the last step
    /// answered).
    #[schema(value_type = Value)]
    pub state: Value,
    /// One of the domain's actions, in its JSON form.
    #[schema(value_type = Value)]
    pub action: Value,
}

/// What a step answers.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct SimulatedStep {
    pub step: usize,
    #[schema(value_type = Value)]
    pub next_state: Value,
    #[schema(value_type = Value)]
    pub observation: Value,
    pub reward: f64,
    pub done: bool,
}

/// A guest failure on the caller's value, named by its field; the models' own failures stay
/// theirs.
fn failure(field: &'static str) -> impl Fn(RunFailure) -> SessionError {
    move |f| match f {
        RunFailure::BadInput(m) => {
            SessionError::Invalid(field, format!("not a value of the domain: {m}"))
        }
        other => SessionError::from(other),
    }
}

fn check_action(domain: &Domain, action: &Value, field: &'static str) -> Result<(), SessionError> {
    if domain.spec.actions.contains(action) {
        return Ok(());
    }
    let names = serde_json::to_string(&domain.spec.actions).unwrap_or_default();
    Err(SessionError::Invalid(
        field,
        format!(
            "{action} is not one of the actions of `{}`: {names}",
            domain.name()
        ),
    ))
}

/// The initial state of the world seeded `request.seed` and an observation of it.
pub async fn reset(
    sessions: &Sessions,
    user_id: &str,
    domain: Arc<Domain>,
    request: SimulateReset,
) -> Result<SimulatedReset, SessionError> {
    let action =
        match request.observe_with {
            Some(action) => {
                check_action(&domain, &action, "observe_with")?;
                action
            }
            None => domain.spec.actions.first().cloned().ok_or_else(|| {
                SessionError::Invalid("domain", "the domain lists no actions".into())
            })?,
        };
    let program = sessions.models(user_id, &domain, &request.models).await?;
    let seed = request.seed;
    sessions
        .run(user_id, move || -> Result<SimulatedReset, SessionError> {
            let mut world = SeededWorld::start(&program, seed)?;
            let state = world.state_json()?;
            let observation = world.observe_start(&action)?;
            Ok(SimulatedReset {
                state,
                observation,
                observed_with: action,
            })
        })
        .await?
}

/// Step `request.step` of the world seeded `request.seed`, from the caller's state.
pub async fn step(
    sessions: &Sessions,
    user_id: &str,
    domain: Arc<Domain>,
    request: SimulateStep,
) -> Result<SimulatedStep, SessionError> {
    check_action(&domain, &request.action, "action")?;
    let program = sessions.models(user_id, &domain, &request.models).await?;
    sessions
        .run(user_id, move || -> Result<SimulatedStep, SessionError> {
            let mut world = SeededWorld::resume_json(&program, request.seed, &request.state)
                .map_err(failure("state"))?;
            let step = world
                .step(request.step, &request.action)
                .map_err(failure("action"))?;
            Ok(SimulatedStep {
                step: request.step,
                next_state: step.next_state,
                observation: step.observation,
                reward: step.reward,
                done: step.done,
            })
        })
        .await?
}
