//! Observation-only episodes: what an agent saw, without the states a simulator would add. Each
//! line of a file is one episode, a JSON list of steps `{action, observation, reward, done}`;
//! a step may also carry `state` and `next_state` (a full demonstration reads as what its agent
//! saw: its states are not read). Values are checked against the domain's own types in its codec
//! program, a bad one named by its line, step and field.

use guest_sdk::abi;
use serde::{Deserialize, Serialize};

use super::dataset::{reward_wire, to_wire, DataError, Step};
use crate::guest::sandbox::{GuestInstance, RunFailure};
use crate::logic::evidence::SeenStep;

/// One step the agent saw, as JSON: a step of an observation-only dataset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ObservedStep {
    #[schema(value_type = Value)]
    pub action: serde_json::Value,
    /// What the agent perceived after the action.
    #[schema(value_type = Value)]
    pub observation: serde_json::Value,
    pub reward: f64,
    pub done: bool,
    /// A full demonstration's states: accepted where a full step is (the evidence route), not
    /// read, never stored in an observation-only dataset nor shown; left out of the schema, so
    /// that a step with states is a `Step` and one without an `ObservedStep`, never both.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(ignore)]
    pub state: Option<serde_json::Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(ignore)]
    pub next_state: Option<serde_json::Value>,
}

impl ObservedStep {
    /// What the agent of a full step saw: its states left out.
    pub fn seen(step: &Step) -> ObservedStep {
        ObservedStep {
            action: step.action.clone(),
            observation: step.observation.clone(),
            reward: step.reward,
            done: step.done,
            state: None,
            next_state: None,
        }
    }

    /// This step as stored in an observation-only dataset: any states it came with dropped.
    pub fn without_states(self) -> ObservedStep {
        ObservedStep {
            state: None,
            next_state: None,
            ..self
        }
    }

    /// Episodes as their agents saw them.
    pub fn episodes(episodes: &[Vec<Step>]) -> Vec<Vec<ObservedStep>> {
        episodes
            .iter()
            .map(|e| e.iter().map(ObservedStep::seen).collect())
            .collect()
    }
}

/// Parses JSON lines (blank lines are skipped) into episodes, with each episode's line number.
pub fn parse_jsonl(text: &str) -> Result<(Vec<Vec<ObservedStep>>, Vec<usize>), DataError> {
    let mut episodes = Vec::new();
    let mut lines = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let episode: Vec<ObservedStep> =
            serde_json::from_str(line).map_err(|e| DataError::Line {
                line: i + 1,
                message: format!(
                    "not an episode (a JSON list of steps {{action, observation, reward, done}}): {e}"
                ),
            })?;
        if episode.is_empty() {
            return Err(DataError::Line {
                line: i + 1,
                message: "the episode has no steps".into(),
            });
        }
        episodes.push(episode);
        lines.push(i + 1);
    }
    if episodes.is_empty() {
        return Err(DataError::Empty);
    }
    Ok((episodes, lines))
}

/// Checks and encodes every step in `codec`; `lines[i]` is the line of episode `i`.
pub fn encode(
    codec: &mut GuestInstance,
    episodes: &[Vec<ObservedStep>],
    lines: &[usize],
) -> Result<Vec<Vec<SeenStep>>, DataError> {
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
            steps.push(SeenStep {
                action: field("action", abi::TYPE_ACTION, &step.action)?,
                observation: field("observation", abi::TYPE_OBSERVATION, &step.observation)?,
                reward: reward_wire(step.reward, step.done),
            });
            if step.done && s + 1 < episode.len() {
                return Err(DataError::Field {
                    line,
                    step: s,
                    field: "done",
                    message: "the episode goes on after a step that ended it".into(),
                });
            }
        }
        out.push(steps);
    }
    Ok(out)
}
