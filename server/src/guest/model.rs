//! The sandbox-backed model: [`SandboxModel`] runs a model program's four kinds in a
//! [`GuestInstance`] behind the planning core's [`Model`] trait (the adapter between `plan`
//! and the sandbox; the episode loop over it is `episode`).
//!
//! `SandboxModel` enumerates each condition's outcome distribution once (deterministic
//! conditions are one guest call) and keeps it in a [`SharedAnswers`] (its own, or one shared by
//! every model of the same program, as planning sessions of one model set do), so the planners
//! and the filter ask the guest again only where a model is stochastic and not enumerable.
//!
//! Blocking (it runs guests); async callers run it on the sandbox pool (`guest::pool`).

use std::sync::Arc;

use guest_sdk::ModelKind;

use crate::guest::outcomes::Effort;
use crate::guest::sandbox::{GuestInstance, Program, RunFailure};
use crate::logic::coverage::Distribution;
use crate::logic::plan::{Answers, Model, Outcomes, SharedAnswers};

/// Choice paths enumerated per observation condition before the model counts as not enumerable
/// there (observation models are small; a larger one falls back to rejection).
pub const OBSERVATION_PATHS: usize = 64;

/// A model program (exporting all four kinds) as the planning core's [`Model`].
///
/// Samples come from the instance's own seeded random number generator; exact distributions
/// come from enumerating the model's choice paths, kept per condition in its answers.
pub struct SandboxModel {
    instance: GuestInstance,
    paths: usize,
    answers: Arc<SharedAnswers>,
}

/// A condition's exact outcomes, None where it cannot be enumerated.
pub type Enumerated = Result<Option<Outcomes<Vec<u8>>>, RunFailure>;

/// Exact reward outcomes (wire encoded) decoded to (reward, done).
pub fn decode_rewards(
    outcomes: Option<Outcomes<Vec<u8>>>,
) -> Result<Option<Outcomes<(f64, bool)>>, RunFailure> {
    outcomes
        .map(|outcomes| {
            outcomes
                .into_iter()
                .map(|(wire, p)| {
                    guest_sdk::wire::decode(&wire)
                        .map(|value| (value, p))
                        .map_err(|e| RunFailure::BadOutput(format!("reward: {e}")))
                })
                .collect()
        })
        .transpose()
}

impl SandboxModel {
    /// Wraps an instance of a program exporting all four kinds, with a cache of its own.
    pub fn new(instance: GuestInstance) -> SandboxModel {
        SandboxModel::sharing(instance, Arc::new(SharedAnswers::default()))
    }

    /// Wraps an instance that keeps its exact distributions in `answers`, shared with every
    /// other model of the same program.
    pub fn sharing(instance: GuestInstance, answers: Arc<SharedAnswers>) -> SandboxModel {
        SandboxModel {
            instance,
            paths: OBSERVATION_PATHS,
            answers,
        }
    }

    /// An instance of `program` seeded with `seed`, wrapped.
    pub fn instantiate(program: &Program, seed: u64) -> Result<SandboxModel, RunFailure> {
        Ok(SandboxModel::new(program.instantiate(seed)?))
    }

    /// An instance of `program` seeded with `seed`, keeping its distributions in `shared`.
    pub fn instantiate_sharing(
        program: &Program,
        seed: u64,
        shared: Arc<SharedAnswers>,
    ) -> Result<SandboxModel, RunFailure> {
        Ok(SandboxModel::sharing(program.instantiate(seed)?, shared))
    }

    /// The bytes this model holds as its own (for estimating what a live session holds): the
    /// guest's linear memory (the answers are the program's, not the model's).
    pub fn memory_bytes(&self) -> usize {
        self.instance.memory_bytes()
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

/// A model program's four kinds called by operation, with its enumeration and the answers it
/// keeps: what [`Model`] is built from, for the sandboxed [`SandboxModel`] and for the planning
/// benchmark's native oracle alike (so the two keep and read answers the same way).
pub trait ProgramCalls {
    /// Runs `kind` on `input` (its canonical bytes) with sampled draws.
    fn call(&mut self, kind: ModelKind, input: &[u8]) -> Result<Vec<u8>, RunFailure>;

    /// The exact outcomes of `condition` under `kind`, None where it cannot be enumerated.
    fn enumerate(&mut self, kind: ModelKind, condition: &[u8]) -> Enumerated;

    /// Where the exact answers are kept (shared with the other models of the program).
    fn shared_answers(&self) -> &SharedAnswers;

    /// Refuses a belief of this program's states past its memory budget (none by default).
    fn check_kept(&self, bytes: usize) -> Result<(), RunFailure> {
        let _ = bytes;
        Ok(())
    }
}

/// Every question a planner or a filter asks a model is a checkpoint of the work it runs in
/// (`guest::pool`), answered from the shared answers or not: a long plan yields and stops as a
/// long guest call does.
fn pass() -> Result<(), RunFailure> {
    crate::guest::pool::checkpoint().map_err(|why| RunFailure::Interrupted(why.to_string()))
}

impl<P: ProgramCalls> Model for P {
    type Error = RunFailure;

    fn check_kept(&self, bytes: usize) -> Result<(), RunFailure> {
        ProgramCalls::check_kept(self, bytes)
    }

    fn answers(&self) -> Option<Arc<Answers>> {
        Some(self.shared_answers().current())
    }

    fn sample_initial(&mut self) -> Result<Vec<u8>, RunFailure> {
        pass()?;
        self.call(ModelKind::Initial, &[])
    }

    fn sample_transition(&mut self, state: &[u8], action: &[u8]) -> Result<Vec<u8>, RunFailure> {
        pass()?;
        self.call(ModelKind::Transition, &[state, action].concat())
    }

    fn sample_observation(
        &mut self,
        next_state: &[u8],
        action: &[u8],
    ) -> Result<Vec<u8>, RunFailure> {
        pass()?;
        self.call(ModelKind::Observation, &[next_state, action].concat())
    }

    fn observation_probability(
        &mut self,
        next_state: &[u8],
        action: &[u8],
        observation: &[u8],
    ) -> Result<Option<f64>, RunFailure> {
        pass()?;
        let answers = self.shared_answers().current();
        answers.observation_probability(next_state, action, observation, || {
            self.enumerate(ModelKind::Observation, &[next_state, action].concat())
        })
    }

    fn sample_reward(
        &mut self,
        state: &[u8],
        action: &[u8],
        next_state: &[u8],
    ) -> Result<(f64, bool), RunFailure> {
        pass()?;
        let wire = self.call(ModelKind::Reward, &[state, action, next_state].concat())?;
        guest_sdk::wire::decode(&wire).map_err(|e| RunFailure::BadOutput(format!("reward: {e}")))
    }

    fn transition_distribution(
        &mut self,
        state: &[u8],
        action: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, RunFailure> {
        pass()?;
        let answers = self.shared_answers().current();
        answers.transition_of(state, action, || {
            self.enumerate(ModelKind::Transition, &[state, action].concat())
        })
    }

    fn observation_distribution(
        &mut self,
        next_state: &[u8],
        action: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, RunFailure> {
        pass()?;
        let answers = self.shared_answers().current();
        answers.observation_of(next_state, action, || {
            self.enumerate(ModelKind::Observation, &[next_state, action].concat())
        })
    }

    fn reward_distribution(
        &mut self,
        state: &[u8],
        action: &[u8],
        next_state: &[u8],
    ) -> Result<Option<Outcomes<(f64, bool)>>, RunFailure> {
        pass()?;
        // The planners keep reward answers (as splits by done flag) in the answers themselves,
        // so a model asked directly enumerates.
        let condition = [state, action, next_state].concat();
        decode_rewards(self.enumerate(ModelKind::Reward, &condition)?)
    }
}

impl ProgramCalls for SandboxModel {
    fn call(&mut self, kind: ModelKind, input: &[u8]) -> Result<Vec<u8>, RunFailure> {
        self.instance.call(kind.op(), input)
    }

    /// Within the path budget.
    fn enumerate(&mut self, kind: ModelKind, condition: &[u8]) -> Enumerated {
        let effort = Effort {
            paths: self.paths,
            samples: 0,
            seed: 0,
        };
        Ok(
            match crate::guest::outcomes::distribution(&mut self.instance, kind, condition, effort)?
            {
                Distribution::Exact { probabilities, .. } => {
                    Some(probabilities.into_iter().collect())
                }
                Distribution::Sampled { .. } => None,
            },
        )
    }

    fn shared_answers(&self) -> &SharedAnswers {
        &self.answers
    }

    fn check_kept(&self, bytes: usize) -> Result<(), RunFailure> {
        self.instance.check_kept(bytes, "the belief's states")
    }
}
