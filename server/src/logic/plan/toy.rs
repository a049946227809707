//! The toy Tiger model the plan tests share, written natively: the tiger is behind the left
//! (state `[0]`) or right (`[1]`) door; LISTEN (`[2]`) hears the correct side with probability
//! 0.85; OPEN_LEFT (`[0]`) and OPEN_RIGHT (`[1]`) observe NONE (`[2]`), pay +1 when they open the
//! door without the tiger, and end the episode. With `enumerable` it answers the exact
//! distributions too; `calls` counts every model call.

use std::convert::Infallible;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Model, Outcomes};

pub const LEFT: u8 = 0;
pub const RIGHT: u8 = 1;
pub const OPEN_LEFT: u8 = 0;
pub const OPEN_RIGHT: u8 = 1;
pub const LISTEN: u8 = 2;
pub const HEAR_LEFT: u8 = 0;
pub const HEAR_RIGHT: u8 = 1;
pub const NONE: u8 = 2;

/// The three actions, in the domain's order.
pub fn actions() -> Vec<Vec<u8>> {
    vec![vec![OPEN_LEFT], vec![OPEN_RIGHT], vec![LISTEN]]
}

/// The toy Tiger; `enumerable` says whether it answers `observation_probability`.
pub struct Tiger {
    rng: ChaCha8Rng,
    enumerable: bool,
    pub calls: usize,
    /// The answers it keeps from one planner call to the next (as a session's model does), if
    /// any.
    pub answers: Option<std::sync::Arc<super::Answers>>,
}

impl Tiger {
    pub fn new(seed: u64, enumerable: bool) -> Tiger {
        Tiger {
            rng: ChaCha8Rng::seed_from_u64(seed),
            enumerable,
            calls: 0,
            answers: None,
        }
    }

    fn probability(next_state: &[u8], action: &[u8], observation: &[u8]) -> f64 {
        match (action[0], observation[0]) {
            (LISTEN, NONE) => 0.0,
            (LISTEN, o) if o == next_state[0] => 0.85,
            (LISTEN, _) => 0.15,
            (_, NONE) => 1.0,
            _ => 0.0,
        }
    }
}

impl Model for Tiger {
    type Error = Infallible;

    fn answers(&self) -> Option<std::sync::Arc<super::Answers>> {
        self.answers.clone()
    }

    fn sample_initial(&mut self) -> Result<Vec<u8>, Infallible> {
        self.calls += 1;
        Ok(vec![self.rng.random_range(0..2u8)])
    }

    fn sample_transition(&mut self, state: &[u8], _action: &[u8]) -> Result<Vec<u8>, Infallible> {
        self.calls += 1;
        Ok(state.to_vec())
    }

    fn sample_observation(
        &mut self,
        next_state: &[u8],
        action: &[u8],
    ) -> Result<Vec<u8>, Infallible> {
        self.calls += 1;
        if action[0] != LISTEN {
            return Ok(vec![NONE]);
        }
        let correct = self.rng.random::<f64>() < 0.85;
        let side = next_state[0];
        Ok(vec![if correct { side } else { 1 - side }])
    }

    fn observation_probability(
        &mut self,
        next_state: &[u8],
        action: &[u8],
        observation: &[u8],
    ) -> Result<Option<f64>, Infallible> {
        self.calls += 1;
        Ok(self
            .enumerable
            .then(|| Tiger::probability(next_state, action, observation)))
    }

    fn sample_reward(
        &mut self,
        state: &[u8],
        action: &[u8],
        _next_state: &[u8],
    ) -> Result<(f64, bool), Infallible> {
        self.calls += 1;
        Ok(Tiger::reward(state, action))
    }

    fn transition_distribution(
        &mut self,
        state: &[u8],
        _action: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, Infallible> {
        self.calls += 1;
        Ok(self.enumerable.then(|| vec![(state.to_vec(), 1.0)]))
    }

    fn observation_distribution(
        &mut self,
        next_state: &[u8],
        action: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, Infallible> {
        self.calls += 1;
        Ok(self.enumerable.then(|| {
            [HEAR_LEFT, HEAR_RIGHT, NONE]
                .into_iter()
                .map(|o| (vec![o], Tiger::probability(next_state, action, &[o])))
                .filter(|(_, p)| *p > 0.0)
                .collect()
        }))
    }

    fn reward_distribution(
        &mut self,
        state: &[u8],
        action: &[u8],
        _next_state: &[u8],
    ) -> Result<Option<Outcomes<(f64, bool)>>, Infallible> {
        self.calls += 1;
        Ok(self
            .enumerable
            .then(|| vec![(Tiger::reward(state, action), 1.0)]))
    }
}

impl Tiger {
    fn reward(state: &[u8], action: &[u8]) -> (f64, bool) {
        match action[0] {
            LISTEN => (0.0, false),
            door if door == state[0] => (0.0, true),
            _ => (1.0, true),
        }
    }
}
