//! Demonstrations: episodes recorded from a domain's simulated world under an expert policy.
//!
//! The expert sees the full state (as the paper's human demonstrators did) and, with some
//! probability, takes a random action instead, so that the data shows mistakes and their
//! consequences, not only the shortest path. Everything is seeded: `pomdp-coder demos --domain D
//! --seed S` writes the same `demos.jsonl` every time.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

mod minigrid;
mod object_search;
mod rocksample;
mod tiger;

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
pub type Expert = fn(&Value, &mut ExpertMemory, &mut ChaCha8Rng) -> Option<Value>;

/// What an expert remembers within an episode.
#[derive(Default)]
pub struct ExpertMemory {
    /// Steps taken so far in this episode.
    pub steps: usize,
    /// A number the expert chose at the start of the episode (e.g. how often to listen).
    pub plan: usize,
}

/// The expert of a domain and its probability of a random action instead.
fn expert_for(name: &str) -> Option<(Expert, f64)> {
    match name {
        "tiger" => Some((tiger::expert as Expert, 0.15)),
        "rocksample" => Some((rocksample::expert as Expert, 0.1)),
        n if n.starts_with("minigrid-") => Some((minigrid::expert as Expert, 0.1)),
        n if n.starts_with("object-search-") => Some((object_search::expert as Expert, 0.1)),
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
