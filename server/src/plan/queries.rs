//! The model's answers as the planners ask for them during one call: states and observations
//! interned to dense ids, and each condition's exact distribution (where the model can enumerate
//! it) fetched once and kept for the call; a condition that cannot be enumerated is sampled at
//! every use (`rollouts` samples when a distribution is wanted, one when a draw is).
//!
//! Pure logic over [`Model`]; draws from exact distributions use the caller's random number
//! generator.

use rand::Rng;

use super::intern::{FxHashMap, Interner};
use super::Model;

/// A condition's answer: exact (kept for the call), or not enumerable (sampled at every use).
enum Known<T> {
    Exact(T),
    Sampled,
}

/// The (reward, done) of one (s, a, s'): the probability of each done flag and the reward mass
/// E[r · 1{done = flag}] with it, indexed by the flag.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RewardSplit {
    pub mass: [f64; 2],
    pub reward: [f64; 2],
}

impl RewardSplit {
    fn from_outcomes(outcomes: &[((f64, bool), f64)]) -> RewardSplit {
        let mut split = RewardSplit::default();
        for &((r, done), p) in outcomes {
            if p.is_finite() && p > 0.0 {
                split.mass[usize::from(done)] += p;
                split.reward[usize::from(done)] += p * r;
            }
        }
        split
    }
}

/// Per (state, action): the outcome ids with their probabilities.
type Table = FxHashMap<(u32, u32), Known<Vec<(u32, f64)>>>;

/// One planner call's view of the model.
pub struct Queries<'a, M: Model> {
    pub model: &'a mut M,
    pub actions: &'a [Vec<u8>],
    pub rollouts: usize,
    pub states: Interner,
    pub observations: Interner,
    transitions: Table,
    observe: Table,
    rewards: FxHashMap<(u32, u32, u32), Known<RewardSplit>>,
}

/// Counts of sampled ids as probabilities.
/// An exact distribution's positive outcomes as ids of `ids`; `Sampled` when the model could
/// not enumerate the condition or gave no outcome positive mass.
fn interned(exact: Option<Vec<(Vec<u8>, f64)>>, ids: &mut Interner) -> Known<Vec<(u32, f64)>> {
    match exact {
        Some(outcomes) if outcomes.iter().any(|(_, p)| p.is_finite() && *p > 0.0) => Known::Exact(
            outcomes
                .into_iter()
                .filter(|(_, p)| p.is_finite() && *p > 0.0)
                .map(|(value, p)| (ids.id_owned(value), p))
                .collect(),
        ),
        _ => Known::Sampled,
    }
}

fn frequencies(draws: impl Iterator<Item = u32>) -> Vec<(u32, f64)> {
    let mut counts: Vec<(u32, f64)> = Vec::new();
    let mut n = 0usize;
    for id in draws {
        n += 1;
        match counts.iter_mut().find(|c| c.0 == id) {
            Some(c) => c.1 += 1.0,
            None => counts.push((id, 1.0)),
        }
    }
    for c in &mut counts {
        c.1 /= n.max(1) as f64;
    }
    counts
}

/// A draw from exact outcomes (probabilities summing to about one).
fn draw(outcomes: &[(u32, f64)], rng: &mut impl Rng) -> u32 {
    let total: f64 = outcomes.iter().map(|o| o.1).sum();
    let mut target = rng.random::<f64>() * total;
    for &(id, p) in outcomes {
        if target < p {
            return id;
        }
        target -= p;
    }
    outcomes.last().expect("non-empty outcomes").0
}

impl<'a, M: Model> Queries<'a, M> {
    pub fn new(model: &'a mut M, actions: &'a [Vec<u8>], rollouts: usize) -> Queries<'a, M> {
        Queries {
            model,
            actions,
            rollouts: rollouts.max(1),
            states: Interner::default(),
            observations: Interner::default(),
            transitions: FxHashMap::default(),
            observe: FxHashMap::default(),
            rewards: FxHashMap::default(),
        }
    }

    /// Asks for (s, a)'s exact transition distribution once.
    fn learn_transition(&mut self, s: u32, a: u32) -> Result<(), M::Error> {
        if self.transitions.contains_key(&(s, a)) {
            return Ok(());
        }
        let exact = self
            .model
            .transition_distribution(self.states.get(s), &self.actions[a as usize])?;
        let known = interned(exact, &mut self.states);
        self.transitions.insert((s, a), known);
        Ok(())
    }

    fn sample_transition(&mut self, s: u32, a: u32) -> Result<u32, M::Error> {
        let next = self
            .model
            .sample_transition(self.states.get(s), &self.actions[a as usize])?;
        Ok(self.states.id_owned(next))
    }

    /// The next states of (s, a) with their probabilities: exact, or `rollouts` samples.
    pub fn next_states(&mut self, s: u32, a: u32) -> Result<Vec<(u32, f64)>, M::Error> {
        self.learn_transition(s, a)?;
        if let Some(Known::Exact(outcomes)) = self.transitions.get(&(s, a)) {
            return Ok(outcomes.clone());
        }
        let mut draws = Vec::with_capacity(self.rollouts);
        for _ in 0..self.rollouts {
            draws.push(self.sample_transition(s, a)?);
        }
        Ok(frequencies(draws.into_iter()))
    }

    /// One next state of (s, a).
    pub fn draw_next_state(&mut self, s: u32, a: u32, rng: &mut impl Rng) -> Result<u32, M::Error> {
        self.learn_transition(s, a)?;
        if let Some(Known::Exact(outcomes)) = self.transitions.get(&(s, a)) {
            return Ok(draw(outcomes, rng));
        }
        self.sample_transition(s, a)
    }

    fn learn_observation(&mut self, s2: u32, a: u32) -> Result<(), M::Error> {
        if self.observe.contains_key(&(s2, a)) {
            return Ok(());
        }
        let exact = self
            .model
            .observation_distribution(self.states.get(s2), &self.actions[a as usize])?;
        let known = interned(exact, &mut self.observations);
        self.observe.insert((s2, a), known);
        Ok(())
    }

    fn sample_observation(&mut self, s2: u32, a: u32) -> Result<u32, M::Error> {
        let o = self
            .model
            .sample_observation(self.states.get(s2), &self.actions[a as usize])?;
        Ok(self.observations.id_owned(o))
    }

    /// The observations of (s', a) with their probabilities: exact, or `rollouts` samples.
    pub fn observations_of(&mut self, s2: u32, a: u32) -> Result<Vec<(u32, f64)>, M::Error> {
        self.learn_observation(s2, a)?;
        if let Some(Known::Exact(outcomes)) = self.observe.get(&(s2, a)) {
            return Ok(outcomes.clone());
        }
        let mut draws = Vec::with_capacity(self.rollouts);
        for _ in 0..self.rollouts {
            draws.push(self.sample_observation(s2, a)?);
        }
        Ok(frequencies(draws.into_iter()))
    }

    /// One observation of (s', a).
    pub fn draw_observation(
        &mut self,
        s2: u32,
        a: u32,
        rng: &mut impl Rng,
    ) -> Result<u32, M::Error> {
        self.learn_observation(s2, a)?;
        if let Some(Known::Exact(outcomes)) = self.observe.get(&(s2, a)) {
            return Ok(draw(outcomes, rng));
        }
        self.sample_observation(s2, a)
    }

    /// The (reward, done) of (s, a, s'): exact, or one sample.
    pub fn reward_of(&mut self, s: u32, a: u32, s2: u32) -> Result<RewardSplit, M::Error> {
        let key = (s, a, s2);
        if !self.rewards.contains_key(&key) {
            let exact = self.model.reward_distribution(
                self.states.get(s),
                &self.actions[a as usize],
                self.states.get(s2),
            )?;
            let known = match exact {
                Some(outcomes) if !outcomes.is_empty() => {
                    Known::Exact(RewardSplit::from_outcomes(&outcomes))
                }
                _ => Known::Sampled,
            };
            self.rewards.insert(key, known);
        }
        if let Some(Known::Exact(split)) = self.rewards.get(&key) {
            return Ok(*split);
        }
        let (r, done) = self.model.sample_reward(
            self.states.get(s),
            &self.actions[a as usize],
            self.states.get(s2),
        )?;
        Ok(RewardSplit::from_outcomes(&[((r, done), 1.0)]))
    }

    /// One (reward, done) of (s, a, s'): the done flag drawn, the reward its expectation given
    /// the flag.
    pub fn draw_reward(
        &mut self,
        s: u32,
        a: u32,
        s2: u32,
        rng: &mut impl Rng,
    ) -> Result<(f64, bool), M::Error> {
        let split = self.reward_of(s, a, s2)?;
        let total = split.mass[0] + split.mass[1];
        let done = if split.mass[0] <= 0.0 {
            true
        } else if split.mass[1] <= 0.0 {
            false
        } else {
            rng.random::<f64>() * total >= split.mass[0]
        };
        let flag = usize::from(done);
        Ok((split.reward[flag] / split.mass[flag], done))
    }
}
