//! Datasets of demonstration episodes: the `demos.jsonl` format and its samples per model kind.
//!
//! Each line is one episode, a JSON list of steps `{state, action, observation, reward, done,
//! next_state}` in the same JSON the HTTP API uses. Values are checked against the domain's own
//! types by converting them to wire bytes in the domain's codec program, and a bad line is named
//! by its line number, step and field.

use guest_sdk::{abi, ModelKind};
use serde::{Deserialize, Serialize};

use crate::guest::sandbox::{GuestInstance, RunFailure};
use crate::logic::coverage::{Sample, Split};

/// One step of an episode, as JSON (the demos format): the domain's values in their own JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// The state before the action.
    #[schema(value_type = Value)]
    pub state: serde_json::Value,
    #[schema(value_type = Value)]
    pub action: serde_json::Value,
    /// What the agent perceived after the action.
    #[schema(value_type = Value)]
    pub observation: serde_json::Value,
    pub reward: f64,
    pub done: bool,
    #[schema(value_type = Value)]
    pub next_state: serde_json::Value,
}

/// An episode: its steps in order.
pub type Episode = Vec<Step>;

/// A step's values in canonical wire bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct WireStep {
    pub state: Vec<u8>,
    pub action: Vec<u8>,
    pub observation: Vec<u8>,
    pub reward: Vec<u8>,
    pub next_state: Vec<u8>,
}

/// A dataset line or value that does not fit, named precisely.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataError {
    #[error("line {line}: {message}")]
    Line { line: usize, message: String },
    #[error("line {line}, step {step}, field `{field}`: {message}")]
    Field {
        line: usize,
        step: usize,
        field: &'static str,
        message: String,
    },
    #[error("the dataset has no episodes")]
    Empty,
    #[error("converting the dataset failed in the sandbox: {0}")]
    Sandbox(RunFailure),
}

/// Parses JSON lines (blank lines are skipped) into episodes.
pub fn parse_jsonl(text: &str) -> Result<Vec<Episode>, DataError> {
    let mut episodes = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let episode: Episode = serde_json::from_str(line).map_err(|e| DataError::Line {
            line: i + 1,
            message: format!("not an episode (a JSON list of steps): {e}"),
        })?;
        if episode.is_empty() {
            return Err(DataError::Line {
                line: i + 1,
                message: "the episode has no steps".into(),
            });
        }
        episodes.push(episode);
    }
    if episodes.is_empty() {
        return Err(DataError::Empty);
    }
    Ok(episodes)
}

/// Converts JSON to wire bytes of value type `ty` in `codec`.
pub fn to_wire(
    codec: &mut GuestInstance,
    ty: u32,
    value: &serde_json::Value,
) -> Result<Vec<u8>, RunFailure> {
    let json = serde_json::to_vec(value).expect("a JSON value serializes");
    codec.call(abi::OP_JSON_TO_WIRE + ty, &json)
}

/// Converts wire bytes of value type `ty` to JSON in `codec`.
pub fn to_json(
    codec: &mut GuestInstance,
    ty: u32,
    bytes: &[u8],
) -> Result<serde_json::Value, RunFailure> {
    let json = codec.call(abi::OP_WIRE_TO_JSON + ty, bytes)?;
    serde_json::from_slice(&json).map_err(|e| RunFailure::BadOutput(e.to_string()))
}

/// The wire encoding of a reward outcome `(reward, done)`.
pub fn reward_wire(reward: f64, done: bool) -> Vec<u8> {
    guest_sdk::wire::encode(&(reward, done))
}

/// Checks and encodes every step. `lines[i]` is the line number of episode `i`, for errors.
pub fn encode(
    codec: &mut GuestInstance,
    episodes: &[Episode],
    lines: &[usize],
) -> Result<Vec<Vec<WireStep>>, DataError> {
    let mut out = Vec::with_capacity(episodes.len());
    for (e, episode) in episodes.iter().enumerate() {
        let line = lines.get(e).copied().unwrap_or(e + 1);
        let mut steps = Vec::with_capacity(episode.len());
        for (s, step) in episode.iter().enumerate() {
            let mut field = |field: &'static str, ty: u32, value: &serde_json::Value| {
                to_wire(codec, ty, value).map_err(|f| match f {
                    RunFailure::BadInput(message) => DataError::Field {
                        line,
                        step: s,
                        field,
                        message,
                    },
                    other => DataError::Sandbox(other),
                })
            };
            steps.push(WireStep {
                state: field("state", abi::TYPE_STATE, &step.state)?,
                action: field("action", abi::TYPE_ACTION, &step.action)?,
                observation: field("observation", abi::TYPE_OBSERVATION, &step.observation)?,
                next_state: field("next_state", abi::TYPE_STATE, &step.next_state)?,
                reward: reward_wire(step.reward, step.done),
            });
        }
        out.push(steps);
    }
    Ok(out)
}

/// The samples of one model kind, with the paper's train/test split.
pub fn samples(kind: ModelKind, episodes: &[Vec<WireStep>]) -> Vec<Sample> {
    let n = episodes.len();
    let mut out = Vec::new();
    for (e, steps) in episodes.iter().enumerate() {
        let split = Split::of_episode(e, n);
        let mut push = |step: usize, condition: Vec<u8>, outcome: Vec<u8>| {
            out.push(Sample {
                episode: e,
                step,
                split,
                condition,
                outcome,
            })
        };
        match kind {
            ModelKind::Initial => {
                if let Some(first) = steps.first() {
                    push(0, Vec::new(), first.state.clone());
                }
            }
            _ => {
                for (s, w) in steps.iter().enumerate() {
                    let (condition, outcome) = match kind {
                        ModelKind::Transition => {
                            ([&w.state[..], &w.action].concat(), &w.next_state)
                        }
                        ModelKind::Observation => {
                            ([&w.next_state[..], &w.action].concat(), &w.observation)
                        }
                        _ => ([&w.state[..], &w.action, &w.next_state].concat(), &w.reward),
                    };
                    push(s, condition, outcome.clone());
                }
            }
        }
    }
    out
}

/// The JSON of a sample's condition and outcome, read back from the dataset it came from.
pub fn sample_json(
    kind: ModelKind,
    episodes: &[Episode],
    sample: &Sample,
) -> (serde_json::Value, serde_json::Value) {
    let step = &episodes[sample.episode][sample.step];
    match kind {
        ModelKind::Initial => (serde_json::json!({}), step.state.clone()),
        ModelKind::Transition => (
            serde_json::json!({"state": step.state, "action": step.action}),
            step.next_state.clone(),
        ),
        ModelKind::Observation => (
            serde_json::json!({"next_state": step.next_state, "action": step.action}),
            step.observation.clone(),
        ),
        ModelKind::Reward => (
            serde_json::json!({"state": step.state, "action": step.action, "next_state": step.next_state}),
            serde_json::json!([step.reward, step.done]),
        ),
    }
}

/// The value type of a kind's outcome.
pub fn outcome_type(kind: ModelKind) -> u32 {
    match kind {
        ModelKind::Initial | ModelKind::Transition => abi::TYPE_STATE,
        ModelKind::Observation => abi::TYPE_OBSERVATION,
        ModelKind::Reward => abi::TYPE_REWARD,
    }
}

/// Encodes a condition given as JSON (`{}` for initial; `{state, action}`, `{next_state, action}`
/// or `{state, action, next_state}`), naming a missing or bad field.
pub fn condition_wire(
    codec: &mut GuestInstance,
    kind: ModelKind,
    condition: &serde_json::Value,
) -> Result<Vec<u8>, String> {
    let fields: &[(&str, u32)] = match kind {
        ModelKind::Initial => &[],
        ModelKind::Transition => &[("state", abi::TYPE_STATE), ("action", abi::TYPE_ACTION)],
        ModelKind::Observation => &[
            ("next_state", abi::TYPE_STATE),
            ("action", abi::TYPE_ACTION),
        ],
        ModelKind::Reward => &[
            ("state", abi::TYPE_STATE),
            ("action", abi::TYPE_ACTION),
            ("next_state", abi::TYPE_STATE),
        ],
    };
    let Some(object) = condition.as_object() else {
        return Err("the condition must be a JSON object".into());
    };
    if let Some(extra) = object.keys().find(|k| !fields.iter().any(|(f, _)| f == k)) {
        return Err(format!(
            "unexpected field `{extra}` in a {kind} condition (it takes: {})",
            fields
                .iter()
                .map(|(f, _)| *f)
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let mut bytes = Vec::new();
    for (name, ty) in fields {
        let value = object
            .get(*name)
            .ok_or_else(|| format!("the {kind} condition needs the field `{name}`"))?;
        let wire = to_wire(codec, *ty, value).map_err(|f| {
            format!(
                "field `{name}`: {}",
                match f {
                    RunFailure::BadInput(m) => m,
                    other => other.to_string(),
                }
            )
        })?;
        bytes.extend(wire);
    }
    Ok(bytes)
}
