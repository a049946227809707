//! Demonstrations: episodes recorded from a domain's simulated world under an expert policy.
//!
//! The expert sees the full state (as the paper's human demonstrators did) and, with some
//! probability, takes a random action instead, so that the data shows mistakes and their
//! consequences, not only the shortest path. Everything is seeded: `pomdp-coder demos --domain D
//! --seed S` writes the same `demos.jsonl` every time.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

use crate::dataset::Episode;
use crate::domain::Domain;
use crate::sandbox::{Program, RunFailure};
use crate::world::World;

/// Episodes per domain, as in the paper.
pub const EPISODES: usize = 10;

/// Why demonstrations could not be made.
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    #[error("the domain `{0}` has no expert policy for demonstrations")]
    NoExpert(String),
    #[error("the oracle failed while recording: {0}")]
    Oracle(#[from] RunFailure),
}

/// The expert's next action (JSON) for a full state (JSON), or `None` for a random one.
type Expert = fn(&Value, &mut ExpertMemory, &mut ChaCha8Rng) -> Option<Value>;

/// What an expert remembers within an episode.
#[derive(Default)]
pub struct ExpertMemory {
    pub steps: usize,
    pub plan: usize,
}

fn tiger_expert(state: &Value, memory: &mut ExpertMemory, rng: &mut ChaCha8Rng) -> Option<Value> {
    // Listen one to three times, then open the treasure door (the one without the tiger).
    if memory.steps == 0 {
        memory.plan = rng.random_range(1..=3);
    }
    if memory.steps < memory.plan {
        return Some(Value::from("LISTEN"));
    }
    let tiger_left = state["tiger_location"] == 0;
    Some(Value::from(if tiger_left {
        "OPEN_RIGHT"
    } else {
        "OPEN_LEFT"
    }))
}

fn expert_for(name: &str) -> Option<(Expert, f64)> {
    // (policy, probability of a random action instead)
    match name {
        "tiger" => Some((tiger_expert as Expert, 0.15)),
        _ => None,
    }
}

/// Records `episodes` episodes in `domain`'s world run by `oracle`.
pub fn record(
    domain: &Domain,
    oracle: &Program,
    episodes: usize,
    seed: u64,
) -> Result<Vec<Episode>, DemoError> {
    let (expert, epsilon) =
        expert_for(domain.name()).ok_or_else(|| DemoError::NoExpert(domain.name().into()))?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let actions = &domain.spec.actions;
    let mut out = Vec::with_capacity(episodes);
    for e in 0..episodes {
        let mut world = World::new(oracle, seed.wrapping_add(e as u64 + 1))?;
        let mut memory = ExpertMemory::default();
        let mut steps = Vec::new();
        while steps.len() < domain.spec.max_steps {
            let state = world.state_json()?;
            let planned = expert(&state, &mut memory, &mut rng);
            memory.steps += 1;
            let action = match planned {
                Some(a) if !rng.random_bool(epsilon) => a,
                _ => actions[rng.random_range(0..actions.len())].clone(),
            };
            let step = world.step(&action)?;
            let done = step.done;
            steps.push(step);
            if done {
                break;
            }
        }
        out.push(steps);
    }
    Ok(out)
}
