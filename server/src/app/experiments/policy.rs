//! The methods that act without a model: a [`Policy`] picks each action from the episode so far,
//! and [`run_policy_episode`] plays it in the domain's simulated world (the oracle's
//! [`SeededWorld`], seeded by the world seed, as planned episodes are: the same actions meet the
//! same draws). Here: [`RandomPolicy`] and [`BehaviorCloning`] (the
//! released code's table from observation histories to the majority demonstrated action); the
//! direct-LLM policy lives in `direct_llm.rs`.
//!
//! Blocking (it runs the world's guest); seeded: the same world seed gives the same episode.

use std::collections::HashMap;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

use crate::app::episode::{self, EpisodeResult};
use crate::domain::dataset::Episode;
use crate::domain::world::SeededWorld;
use crate::domain::Domain;
use crate::guest::sandbox::{Program, RunFailure};
use crate::logic::seeds::{self, Draw};

/// One step of the episode so far: the index of the action taken and the observation it gave.
pub type HistoryStep = (usize, Value);

/// A policy's choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Act {
    pub index: usize,
    /// Taken at random for want of anything better (counted in the episode's random actions).
    pub random: bool,
}

/// Why a policy could not choose (the service failed; a bad answer is never this).
#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    #[error("{0}")]
    Failed(String),
    #[error("cancelled")]
    Cancelled,
    /// The experiment's token budget cannot hold the next request.
    #[error("the token budget is spent")]
    Budget,
}

/// Picks actions from the history of the episode so far.
pub trait Policy {
    /// The next action among `actions` (the domain's actions, in JSON) after `history`.
    fn act(
        &mut self,
        history: &[HistoryStep],
        actions: &[Value],
        rng: &mut ChaCha8Rng,
    ) -> Result<Act, PolicyError>;
}

/// A uniformly random action at every step.
#[derive(Clone, Copy, Debug, Default)]
pub struct RandomPolicy;

impl Policy for RandomPolicy {
    fn act(
        &mut self,
        _history: &[HistoryStep],
        actions: &[Value],
        rng: &mut ChaCha8Rng,
    ) -> Result<Act, PolicyError> {
        Ok(Act {
            index: rng.random_range(0..actions.len()),
            random: true,
        })
    }
}

/// Behavior cloning as the paper's released code defines it: for every step of every training
/// demonstration, the observations from the start of the episode up to that step are a key, and
/// the key's action is the one taken most often after it (ties: the one seen first). At run
/// time the episode's own observation history is looked up; a history not in the table gets a
/// random action.
#[derive(Clone, Debug, Default)]
pub struct BehaviorCloning {
    table: HashMap<Vec<String>, usize>,
}

/// The canonical text of a JSON value (object keys sorted), so equal values are equal keys.
fn key(value: &Value) -> String {
    serde_json::to_string(value).expect("JSON values print")
}

impl BehaviorCloning {
    /// The table of `episodes`, actions numbered by their place in `actions`. A demonstrated
    /// action that is not one of `actions` is an error naming it.
    pub fn train(episodes: &[Episode], actions: &[Value]) -> Result<BehaviorCloning, String> {
        // Per history: each action's count and the order it was first seen in.
        let mut counts: HashMap<Vec<String>, Vec<(usize, usize)>> = HashMap::new();
        for (e, episode) in episodes.iter().enumerate() {
            let mut history = Vec::new();
            for (s, step) in episode.iter().enumerate() {
                let index = actions
                    .iter()
                    .position(|a| *a == step.action)
                    .ok_or_else(|| {
                        format!(
                            "demonstration {e}, step {s}: {} is not one of the domain's actions",
                            step.action
                        )
                    })?;
                let entry = counts.entry(history.clone()).or_default();
                match entry.iter_mut().find(|(a, _)| *a == index) {
                    Some((_, n)) => *n += 1,
                    None => entry.push((index, 1)),
                }
                history.push(key(&step.observation));
            }
        }
        let table = counts
            .into_iter()
            .map(|(history, actions)| {
                // max_by_key keeps the last maximum; the first seen wins ties, so search reversed.
                let best = actions
                    .iter()
                    .rev()
                    .max_by_key(|(_, n)| *n)
                    .map(|(a, _)| *a)
                    .expect("every history has an action");
                (history, best)
            })
            .collect();
        Ok(BehaviorCloning { table })
    }

    /// The table's action after the observations `history`, if it saw that history.
    pub fn lookup(&self, history: &[Value]) -> Option<usize> {
        let key: Vec<String> = history.iter().map(key).collect();
        self.table.get(&key).copied()
    }

    /// Histories in the table.
    pub fn len(&self) -> usize {
        self.table.len()
    }

    pub fn is_empty(&self) -> bool {
        self.table.is_empty()
    }
}

impl Policy for BehaviorCloning {
    fn act(
        &mut self,
        history: &[HistoryStep],
        actions: &[Value],
        rng: &mut ChaCha8Rng,
    ) -> Result<Act, PolicyError> {
        let observations: Vec<Value> = history.iter().map(|(_, o)| o.clone()).collect();
        Ok(match self.lookup(&observations) {
            Some(index) => Act {
                index,
                random: false,
            },
            None => Act {
                index: rng.random_range(0..actions.len()),
                random: true,
            },
        })
    }
}

/// Why a policy episode stopped.
#[derive(Debug, thiserror::Error)]
pub enum PolicyEpisodeError {
    /// The world (the domain's oracle) failed while running.
    #[error("the world failed while running: {0}")]
    World(#[from] RunFailure),
    #[error(transparent)]
    Policy(#[from] PolicyError),
}

/// One episode in the world run by `world` (the domain's oracle) seeded `world_seed`, `policy`
/// choosing every action, until the world says done or the domain's step limit. The policy's
/// random draws at step k come from a generator seeded by (world seed, k, `Policy`).
pub fn run_policy_episode(
    domain: &Domain,
    world: &Program,
    world_seed: u64,
    max_steps: usize,
    policy: &mut dyn Policy,
) -> Result<EpisodeResult, PolicyEpisodeError> {
    let actions = &domain.spec.actions;
    episode::refuse_no_actions(domain.name(), actions.len())?;
    let mut world = SeededWorld::start(world, world_seed)?;
    let mut history: Vec<HistoryStep> = Vec::new();
    let mut result = EpisodeResult::new();
    while result.steps < max_steps {
        let k = result.steps;
        let mut rng = ChaCha8Rng::seed_from_u64(seeds::derive(world_seed, k, Draw::Policy));
        let act = policy.act(&history, actions, &mut rng)?;
        if act.random {
            result.random_actions += 1;
        }
        let step = world.step(k, &actions[act.index])?;
        history.push((act.index, step.observation.clone()));
        if result.record(step, domain.spec.discount) {
            break;
        }
    }
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::dataset::Step;
    use serde_json::json;

    fn step(action: &str, observation: &str) -> Step {
        Step {
            state: json!({}),
            action: json!(action),
            observation: json!(observation),
            reward: 0.0,
            done: false,
            next_state: json!({}),
        }
    }

    #[test]
    fn behavior_cloning_takes_the_majority_and_the_first_seen_on_ties() {
        let actions = [json!("A"), json!("B"), json!("C")];
        let episodes = vec![
            vec![step("A", "x"), step("B", "y")],
            vec![step("C", "x"), step("C", "z")],
            vec![step("C", "x"), step("A", "y")],
        ];
        let bc = BehaviorCloning::train(&episodes, &actions).unwrap();
        // The empty history: A once, C twice.
        assert_eq!(bc.lookup(&[]), Some(2));
        // After "x": B once (seen first), C once, A once: the first seen.
        assert_eq!(bc.lookup(&[json!("x")]), Some(1));
        assert_eq!(bc.lookup(&[json!("q")]), None);
        assert_eq!(bc.len(), 2);
        let err = BehaviorCloning::train(&[vec![step("D", "x")]], &actions).unwrap_err();
        assert!(err.contains("\"D\" is not one of"), "{err}");
    }
}
