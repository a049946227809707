//! The sandbox-backed model: [`SandboxModel`] runs a model program's four kinds in a
//! [`GuestInstance`] behind the planning core's [`Model`] trait (the adapter between `plan`
//! and the sandbox; the episode loop over it is `episode`).
//!
//! `SandboxModel` enumerates each condition's outcome distribution once (deterministic
//! conditions are one guest call) and keeps it in a [`SharedDistributions`] (its own, or one
//! shared by every model of the same program, as planning sessions of one model set do), so the
//! planners and the filter ask the guest again only where a model is stochastic and not
//! enumerable. [`Enumerations`] is the same caching for a model of another kind (the planning
//! benchmark's native oracle).
//!
//! Blocking (it runs guests); async callers wrap it in `spawn_blocking`.

use std::sync::{Arc, Mutex};

use guest_sdk::ModelKind;

use crate::coverage::Distribution;
use crate::evaluate::{self, Effort};
use crate::plan::{FxHashMap, Model, Outcomes, PlanMemory};
use crate::sandbox::{GuestInstance, Program, RunFailure};

/// Choice paths enumerated per observation condition before the model counts as not enumerable
/// there (observation models are small; a larger one falls back to rejection).
pub const OBSERVATION_PATHS: usize = 64;

/// Cached distributions kept per model kind before that cache is cleared (a bound on memory).
const DISTRIBUTION_CACHE: usize = 200_000;

/// A model program (exporting all four kinds) as the planning core's [`Model`].
///
/// Samples come from the instance's own seeded random number generator; exact distributions
/// come from enumerating the model's choice paths, cached per condition.
pub struct SandboxModel {
    instance: GuestInstance,
    paths: usize,
    distributions: Arc<SharedDistributions>,
    /// What the planner's earlier calls remembered of this model's answers (its own: it holds
    /// the planner's ids, unlike the shared distributions).
    plan_memory: PlanMemory,
}

/// Bytes of exact distributions one [`SharedDistributions`] holds before it is cleared.
pub const SHARED_DISTRIBUTION_BYTES: usize = 64 << 20;

/// The exact distributions of one program's conditions, shared by every [`SandboxModel`] of that
/// program (planning sessions of one model set): a condition's exact distribution depends only
/// on the program and the condition, so it is enumerated once for all of them. Bounded by an
/// estimate of its bytes; when full it is cleared (every entry can be enumerated again).
///
/// The lock is held only to look up and to insert, never while the guest enumerates, so
/// sessions that miss at once may enumerate the same condition twice (the results are equal).
pub struct SharedDistributions {
    maps: Mutex<DistributionMaps>,
    budget_bytes: usize,
}

/// Conditions (canonical bytes) to their shared exact outcomes, None where not enumerable.
type SharedMap<T> = FxHashMap<Vec<u8>, Option<Arc<T>>>;

#[derive(Default)]
struct DistributionMaps {
    transitions: SharedMap<Outcomes<Vec<u8>>>,
    observations: SharedMap<Outcomes<Vec<u8>>>,
    rewards: SharedMap<Outcomes<(f64, bool)>>,
    bytes: usize,
}

/// What a map entry costs beyond its bytes (hash table slot, Arc and Vec headers), roughly.
const ENTRY_OVERHEAD: usize = 96;

fn wire_outcomes_bytes(outcomes: &Option<Arc<Outcomes<Vec<u8>>>>) -> usize {
    outcomes.as_ref().map_or(0, |o| {
        o.iter()
            .map(|(wire, _)| wire.len() + std::mem::size_of::<(Vec<u8>, f64)>())
            .sum()
    })
}

impl SharedDistributions {
    /// An empty cache holding at most about `budget_bytes`.
    pub fn new(budget_bytes: usize) -> SharedDistributions {
        SharedDistributions {
            maps: Mutex::new(DistributionMaps::default()),
            budget_bytes,
        }
    }

    /// The estimated bytes held now.
    pub fn bytes(&self) -> usize {
        self.maps.lock().expect("distribution cache").bytes
    }

    /// Conditions held now (of every kind).
    pub fn len(&self) -> usize {
        let maps = self.maps.lock().expect("distribution cache");
        maps.transitions.len() + maps.observations.len() + maps.rewards.len()
    }

    /// Whether nothing is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `pick(maps)[condition]`, computed by `compute` on a miss (without the lock) and kept.
    fn get_or_compute<T>(
        &self,
        pick: fn(&mut DistributionMaps) -> &mut SharedMap<T>,
        size: fn(&Option<Arc<T>>) -> usize,
        condition: Vec<u8>,
        compute: impl FnOnce(&[u8]) -> Result<Option<T>, RunFailure>,
    ) -> Result<Option<Arc<T>>, RunFailure> {
        if let Some(known) =
            pick(&mut self.maps.lock().expect("distribution cache")).get(&condition)
        {
            return Ok(known.clone());
        }
        let value = compute(&condition)?.map(Arc::new);
        let cost = condition.len() + size(&value) + ENTRY_OVERHEAD;
        let mut maps = self.maps.lock().expect("distribution cache");
        if maps.bytes + cost > self.budget_bytes {
            *maps = DistributionMaps::default();
        }
        if pick(&mut maps).insert(condition, value.clone()).is_none() {
            maps.bytes += cost;
        }
        Ok(value)
    }
}

/// A model's exact distributions per condition (its canonical bytes), each enumerated once: the
/// outcomes sorted by bytes, or None where the model could not be enumerated. Each kind's map is
/// cleared when it holds [`DISTRIBUTION_CACHE`] conditions (a bound on memory).
///
/// `enumerate(kind, condition)` is the model's own enumeration, asked only on a miss.
#[derive(Default)]
pub struct Enumerations {
    transitions: FxHashMap<Vec<u8>, Option<Outcomes<Vec<u8>>>>,
    observations: FxHashMap<Vec<u8>, Option<Outcomes<Vec<u8>>>>,
    rewards: FxHashMap<Vec<u8>, Option<Outcomes<(f64, bool)>>>,
}

/// A condition's exact outcomes, None where it cannot be enumerated.
pub type Enumerated = Result<Option<Outcomes<Vec<u8>>>, RunFailure>;

/// What a model enumerates a condition with: `(kind, condition)` to its exact outcomes.
pub type Enumerate<'a> = dyn FnMut(ModelKind, &[u8]) -> Enumerated + 'a;

impl Enumerations {
    /// The transition distribution of (state, action).
    pub fn transition(
        &mut self,
        state: &[u8],
        action: &[u8],
        enumerate: &mut Enumerate<'_>,
    ) -> Result<&Option<Outcomes<Vec<u8>>>, RunFailure> {
        cached(&mut self.transitions, [state, action].concat(), |c| {
            enumerate(ModelKind::Transition, c)
        })
    }

    /// The observation distribution of (next state, action).
    pub fn observation(
        &mut self,
        next_state: &[u8],
        action: &[u8],
        enumerate: &mut Enumerate<'_>,
    ) -> Result<&Option<Outcomes<Vec<u8>>>, RunFailure> {
        cached(&mut self.observations, [next_state, action].concat(), |c| {
            enumerate(ModelKind::Observation, c)
        })
    }

    /// The probability of `observation` on (next state, action), where it can be enumerated.
    pub fn observation_probability(
        &mut self,
        next_state: &[u8],
        action: &[u8],
        observation: &[u8],
        enumerate: &mut Enumerate<'_>,
    ) -> Result<Option<f64>, RunFailure> {
        Ok(self
            .observation(next_state, action, enumerate)?
            .as_ref()
            .map(|d| {
                d.binary_search_by(|(o, _)| o.as_slice().cmp(observation))
                    .map_or(0.0, |i| d[i].1)
            }))
    }

    /// The (reward, done) distribution of (state, action, next state), decoded.
    pub fn reward(
        &mut self,
        state: &[u8],
        action: &[u8],
        next_state: &[u8],
        enumerate: &mut Enumerate<'_>,
    ) -> Result<&Option<Outcomes<(f64, bool)>>, RunFailure> {
        cached(
            &mut self.rewards,
            [state, action, next_state].concat(),
            |c| match enumerate(ModelKind::Reward, c)? {
                Some(outcomes) => outcomes
                    .into_iter()
                    .map(|(wire, p)| {
                        guest_sdk::wire::decode(&wire)
                            .map(|value| (value, p))
                            .map_err(|e| RunFailure::BadOutput(format!("reward: {e}")))
                    })
                    .collect::<Result<Vec<_>, _>>()
                    .map(Some),
                None => Ok(None),
            },
        )
    }
}

/// `cache[condition]`, computed on a miss (the map cleared first when it is full).
fn cached<T>(
    cache: &mut FxHashMap<Vec<u8>, T>,
    condition: Vec<u8>,
    compute: impl FnOnce(&[u8]) -> Result<T, RunFailure>,
) -> Result<&T, RunFailure> {
    if cache.len() >= DISTRIBUTION_CACHE && !cache.contains_key(&condition) {
        cache.clear();
    }
    Ok(match cache.entry(condition) {
        std::collections::hash_map::Entry::Occupied(known) => known.into_mut(),
        std::collections::hash_map::Entry::Vacant(slot) => {
            let value = compute(slot.key())?;
            slot.insert(value)
        }
    })
}

impl SandboxModel {
    /// Wraps an instance of a program exporting all four kinds, with a cache of its own.
    pub fn new(instance: GuestInstance) -> SandboxModel {
        SandboxModel::sharing(
            instance,
            Arc::new(SharedDistributions::new(SHARED_DISTRIBUTION_BYTES)),
        )
    }

    /// Wraps an instance that keeps its exact distributions in `distributions`, shared with
    /// every other model of the same program.
    pub fn sharing(
        instance: GuestInstance,
        distributions: Arc<SharedDistributions>,
    ) -> SandboxModel {
        SandboxModel {
            instance,
            paths: OBSERVATION_PATHS,
            distributions,
            plan_memory: PlanMemory::default(),
        }
    }

    /// The exact outcomes of `condition` under `kind` within the path budget, None where the
    /// model cannot be enumerated there.
    fn enumerate(&mut self, kind: ModelKind, condition: &[u8]) -> Enumerated {
        let effort = Effort {
            paths: self.paths,
            samples: 0,
            seed: 0,
        };
        Ok(
            match evaluate::distribution(&mut self.instance, kind, condition, effort)? {
                Distribution::Exact { probabilities, .. } => {
                    Some(probabilities.into_iter().collect())
                }
                Distribution::Sampled { .. } => None,
            },
        )
    }

    fn transition_outcomes(
        &mut self,
        state: &[u8],
        action: &[u8],
    ) -> Result<Option<Arc<Outcomes<Vec<u8>>>>, RunFailure> {
        let shared = self.distributions.clone();
        shared.get_or_compute(
            |m| &mut m.transitions,
            wire_outcomes_bytes,
            [state, action].concat(),
            |c| self.enumerate(ModelKind::Transition, c),
        )
    }

    fn observation_outcomes(
        &mut self,
        next_state: &[u8],
        action: &[u8],
    ) -> Result<Option<Arc<Outcomes<Vec<u8>>>>, RunFailure> {
        let shared = self.distributions.clone();
        shared.get_or_compute(
            |m| &mut m.observations,
            wire_outcomes_bytes,
            [next_state, action].concat(),
            |c| self.enumerate(ModelKind::Observation, c),
        )
    }

    /// An instance of `program` seeded with `seed`, wrapped.
    pub fn instantiate(program: &Program, seed: u64) -> Result<SandboxModel, RunFailure> {
        Ok(SandboxModel::new(program.instantiate(seed)?))
    }

    /// An instance of `program` seeded with `seed`, keeping its distributions in `shared`.
    pub fn instantiate_sharing(
        program: &Program,
        seed: u64,
        shared: Arc<SharedDistributions>,
    ) -> Result<SandboxModel, RunFailure> {
        Ok(SandboxModel::sharing(program.instantiate(seed)?, shared))
    }

    /// The bytes this model holds as its own (for estimating what a live session holds): the
    /// guest's linear memory and the planner's memory of its answers.
    pub fn memory_bytes(&self) -> usize {
        self.instance.memory_bytes() + self.plan_memory.bytes()
    }

    /// The instance, for codec calls (JSON/wire conversions draw nothing).
    pub fn instance(&mut self) -> &mut GuestInstance {
        &mut self.instance
    }

    /// Restarts the instance's random draws from `seed`.
    pub fn reseed(&mut self, seed: u64) {
        self.instance.reseed(seed);
    }
}

impl Model for SandboxModel {
    type Error = RunFailure;

    fn take_plan_memory(&mut self) -> PlanMemory {
        std::mem::take(&mut self.plan_memory)
    }

    fn keep_plan_memory(&mut self, memory: PlanMemory) {
        self.plan_memory = memory;
    }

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
        Ok(self.observation_outcomes(next_state, action)?.map(|d| {
            d.binary_search_by(|(o, _)| o.as_slice().cmp(observation))
                .map_or(0.0, |i| d[i].1)
        }))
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

    fn transition_distribution(
        &mut self,
        state: &[u8],
        action: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, RunFailure> {
        Ok(self
            .transition_outcomes(state, action)?
            .map(|d| d.as_ref().clone()))
    }

    fn observation_distribution(
        &mut self,
        next_state: &[u8],
        action: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, RunFailure> {
        Ok(self
            .observation_outcomes(next_state, action)?
            .map(|d| d.as_ref().clone()))
    }

    fn reward_distribution(
        &mut self,
        state: &[u8],
        action: &[u8],
        next_state: &[u8],
    ) -> Result<Option<Outcomes<(f64, bool)>>, RunFailure> {
        let shared = self.distributions.clone();
        let outcomes = shared.get_or_compute(
            |m| &mut m.rewards,
            |o| o.as_ref().map_or(0, |o| o.len() * 24),
            [state, action, next_state].concat(),
            |c| match self.enumerate(ModelKind::Reward, c)? {
                Some(outcomes) => outcomes
                    .into_iter()
                    .map(|(wire, p)| {
                        guest_sdk::wire::decode(&wire)
                            .map(|value| (value, p))
                            .map_err(|e| RunFailure::BadOutput(format!("reward: {e}")))
                    })
                    .collect::<Result<Vec<_>, _>>()
                    .map(Some),
                None => Ok(None),
            },
        )?;
        Ok(outcomes.map(|d| d.as_ref().clone()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shared_distribution_is_computed_once_and_the_cache_is_cleared_past_its_budget() {
        let shared = SharedDistributions::new(4 * (ENTRY_OVERHEAD + 64));
        let mut computed = 0;
        let mut get = |condition: &[u8]| {
            shared
                .get_or_compute(
                    |m| &mut m.transitions,
                    wire_outcomes_bytes,
                    condition.to_vec(),
                    |c| {
                        computed += 1;
                        Ok(Some(vec![(c.to_vec(), 1.0)]))
                    },
                )
                .unwrap()
        };
        let first = get(b"one");
        let again = get(b"one");
        assert!(Arc::ptr_eq(
            first.as_ref().unwrap(),
            again.as_ref().unwrap()
        ));
        for c in [b"two", b"thr", b"fou", b"fiv"] {
            get(c);
        }
        assert_eq!(computed, 5);
        // Five entries of about 160 bytes do not fit in 640: the cache was cleared once.
        assert!(shared.len() < 5 && !shared.is_empty(), "{}", shared.len());
        assert!(shared.bytes() <= 4 * (ENTRY_OVERHEAD + 64));
    }
}
