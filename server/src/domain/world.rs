//! A simulated world: a domain's oracle program run forward from a seed.
//!
//! The world samples the initial state, then for each action the next state, the observation
//! and the reward, exactly as the oracle's four model functions say. It is what demonstrations
//! are recorded from; [`SeededWorld`] is the world an episode steps (the command line's, a
//! session's with a simulated world, a policy's in an experiment), each step's draws seeded by
//! the step's number so that a stored state is all it needs to go on.

use guest_sdk::{abi, ModelKind};
use serde_json::Value;

use crate::domain::dataset::{self, Step};
use crate::guest::sandbox::{GuestInstance, Program, RunFailure};
use crate::logic::seeds::{self, Draw};

/// The oracle, instantiated, with the current state.
pub struct World {
    instance: GuestInstance,
    state: Vec<u8>,
}

impl World {
    /// Starts a world from `oracle` (a program exporting all four kinds), seeded.
    pub fn new(oracle: &Program, seed: u64) -> Result<World, RunFailure> {
        let mut instance = oracle.instantiate(seed)?;
        let state = instance.call(ModelKind::Initial.op(), &[])?;
        Ok(World { instance, state })
    }

    /// A world from `oracle` already in `state` (canonical bytes), as a restored session
    /// resumes it; the state is checked by converting it to JSON.
    pub fn resume(oracle: &Program, seed: u64, state: Vec<u8>) -> Result<World, RunFailure> {
        let instance = oracle.instantiate(seed)?;
        let mut world = World { instance, state };
        world.state_json()?;
        Ok(world)
    }

    /// A world from `oracle` in `state` given as the domain's JSON (a state a caller holds, as
    /// the stateless simulation sends it); a value that is no state of the domain is
    /// [`RunFailure::BadInput`].
    pub fn resume_json(oracle: &Program, seed: u64, state: &Value) -> Result<World, RunFailure> {
        let mut instance = oracle.instantiate(seed)?;
        let state = dataset::to_wire(&mut instance, abi::TYPE_STATE, state)?;
        Ok(World { instance, state })
    }

    /// The bytes of the oracle instance's linear memory.
    pub fn memory_bytes(&self) -> usize {
        self.instance.memory_bytes()
    }

    /// An observation of the current state as if `action` (JSON) had led to it, drawn from the
    /// instance's stream; the state does not change.
    pub fn observe(&mut self, action: &Value) -> Result<Value, RunFailure> {
        let action_wire = dataset::to_wire(&mut self.instance, abi::TYPE_ACTION, action)?;
        let observation = self.instance.call(
            ModelKind::Observation.op(),
            &[&self.state[..], &action_wire].concat(),
        )?;
        dataset::to_json(&mut self.instance, abi::TYPE_OBSERVATION, &observation)
    }

    /// The current state's canonical bytes.
    pub fn state_wire(&self) -> &[u8] {
        &self.state
    }

    /// Restarts the world's random draws from `seed`.
    pub fn reseed(&mut self, seed: u64) {
        self.instance.reseed(seed);
    }

    /// The current state as JSON.
    pub fn state_json(&mut self) -> Result<Value, RunFailure> {
        dataset::to_json(&mut self.instance, abi::TYPE_STATE, &self.state.clone())
    }

    /// Takes `action` (JSON) and returns the step it made.
    pub fn step(&mut self, action: &Value) -> Result<Step, RunFailure> {
        let action_wire = dataset::to_wire(&mut self.instance, abi::TYPE_ACTION, action)?;
        let transition = [&self.state[..], &action_wire].concat();
        let next = self
            .instance
            .call(ModelKind::Transition.op(), &transition)?;
        let observation = self.instance.call(
            ModelKind::Observation.op(),
            &[&next[..], &action_wire].concat(),
        )?;
        let reward_wire = self.instance.call(
            ModelKind::Reward.op(),
            &[&self.state[..], &action_wire, &next].concat(),
        )?;
        let (reward, done): (f64, bool) = guest_sdk::wire::decode(&reward_wire)
            .map_err(|e| RunFailure::BadOutput(format!("reward: {e}")))?;
        let step = Step {
            state: dataset::to_json(&mut self.instance, abi::TYPE_STATE, &self.state.clone())?,
            action: action.clone(),
            observation: dataset::to_json(&mut self.instance, abi::TYPE_OBSERVATION, &observation)?,
            reward,
            done,
            next_state: dataset::to_json(&mut self.instance, abi::TYPE_STATE, &next)?,
        };
        self.state = next;
        Ok(step)
    }
}

/// A world seeded `seed` whose initial state is drawn from (seed, 0, `Init`) and whose step k
/// draws from (seed, k, `World`), whatever came before: the same seed and the same actions give
/// the same steps, and a world resumed from a stored state steps as the original would have.
pub struct SeededWorld {
    world: World,
    seed: u64,
}

impl SeededWorld {
    /// A world from `oracle` seeded `seed`, in its initial state.
    pub fn start(oracle: &Program, seed: u64) -> Result<SeededWorld, RunFailure> {
        Ok(SeededWorld {
            world: World::new(oracle, seeds::derive(seed, 0, Draw::Init))?,
            seed,
        })
    }

    /// A world from `oracle` seeded `seed` already in `state` (canonical bytes, checked).
    pub fn resume(oracle: &Program, seed: u64, state: Vec<u8>) -> Result<SeededWorld, RunFailure> {
        Ok(SeededWorld {
            world: World::resume(oracle, 0, state)?,
            seed,
        })
    }

    /// A world from `oracle` seeded `seed` in `state`, the domain's JSON (checked): what the
    /// world seeded `seed` would do from there at any step.
    pub fn resume_json(
        oracle: &Program,
        seed: u64,
        state: &Value,
    ) -> Result<SeededWorld, RunFailure> {
        Ok(SeededWorld {
            world: World::resume_json(oracle, 0, state)?,
            seed,
        })
    }

    /// An observation of the initial state as if `action` had led to it (what a caller that
    /// must show one at the start, such as a Gymnasium `reset`, shows), drawn right after the
    /// initial state from the same seed; to be asked before the first step.
    pub fn observe_start(&mut self, action: &Value) -> Result<Value, RunFailure> {
        self.world.observe(action)
    }

    /// Takes `action` (JSON) as step `k` of the episode.
    pub fn step(&mut self, k: usize, action: &Value) -> Result<Step, RunFailure> {
        self.world.reseed(seeds::derive(self.seed, k, Draw::World));
        self.world.step(action)
    }

    /// The current state's canonical bytes.
    pub fn state_wire(&self) -> &[u8] {
        self.world.state_wire()
    }

    /// The current state as JSON.
    pub fn state_json(&mut self) -> Result<Value, RunFailure> {
        self.world.state_json()
    }

    /// The bytes of the oracle instance's linear memory.
    pub fn memory_bytes(&self) -> usize {
        self.world.memory_bytes()
    }
}
