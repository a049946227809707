//! Planning with a learned model set: the particle-filter belief ([`belief`]), its update from
//! an action and an observation ([`filter`]) and the paper's belief-space best-first planner
//! ([`astar`]).
//!
//! Pure logic, no IO, not async: the model set is reached through the [`Model`] trait (the
//! sandboxed implementation lives elsewhere), randomness of the filter and planner themselves is
//! the caller's (`&mut impl rand::Rng`). States, actions and observations are opaque canonical
//! bytes: equal bytes are equal values.

pub mod astar;
pub mod belief;
pub mod filter;

#[cfg(test)]
pub(crate) mod toy;

pub use astar::{plan, Plan, PlannerSettings};
pub use belief::{Belief, BeliefId};
pub use filter::{initial_belief, update, FilterSettings, Method, UpdateOutcome};

/// A model set (initial, transition, observation, reward) as the filter and the planner see it.
///
/// The samplers carry their own seeded randomness, so the methods take none. Every value is a
/// canonical encoding; `Err` means the model could not be run at all (the caller decides whether
/// that ends the session).
pub trait Model {
    /// Why a model call failed.
    type Error;

    /// A state drawn from the initial model.
    fn sample_initial(&mut self) -> Result<Vec<u8>, Self::Error>;

    /// A next state drawn from the transition model.
    fn sample_transition(&mut self, state: &[u8], action: &[u8]) -> Result<Vec<u8>, Self::Error>;

    /// An observation drawn from the observation model of the next state and the action.
    fn sample_observation(
        &mut self,
        next_state: &[u8],
        action: &[u8],
    ) -> Result<Vec<u8>, Self::Error>;

    /// The exact probability of `observation`, when the observation model can be enumerated;
    /// None otherwise.
    fn observation_probability(
        &mut self,
        next_state: &[u8],
        action: &[u8],
        observation: &[u8],
    ) -> Result<Option<f64>, Self::Error>;

    /// A reward drawn from the reward model, and whether the episode ends.
    fn sample_reward(
        &mut self,
        state: &[u8],
        action: &[u8],
        next_state: &[u8],
    ) -> Result<(f64, bool), Self::Error>;
}
