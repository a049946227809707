//! The paper's particle filter, as its released code runs it: propagate resampled particles
//! through the transition model, keep those consistent with the real observation (rejection), or
//! weight them by its exact probability where the observation model can be enumerated
//! (likelihood weighting), and rejuvenate a starved belief by replaying the whole history from the
//! initial model within a budget of attempts.
//!
//! Pure logic over [`Model`]; the resampling offset comes from the caller's random number
//! generator. An empty belief is an outcome ([`UpdateOutcome::Empty`]), not an error.

use rand::Rng;

use super::{Belief, Model};

/// The filter's settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FilterSettings {
    /// N: particles propagated per update, and the number rejuvenation tops the belief up to.
    pub particles: usize,
    /// The paper's "max particle rejuvenations": replays from the initial model allowed in this
    /// update. A session with a per-episode budget passes what is left of it and subtracts the
    /// attempts each outcome reports.
    pub max_rejuvenations: usize,
}

/// How particles were tested against the observation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Each next state weighted by the exact probability of the observation.
    Weighted,
    /// An observation sampled per next state; the particle kept only if it equals the real one.
    Rejection,
}

/// What an update did.
#[derive(Clone, Debug, PartialEq)]
pub enum UpdateOutcome {
    /// The new belief, with how it was made.
    Updated {
        belief: Belief,
        method: Method,
        /// Particles that survived propagation (positive weight).
        kept: usize,
        /// Particles added by rejuvenation.
        rejuvenated: usize,
        /// Rejuvenation attempts used (replays started).
        rejuvenation_attempts: usize,
    },
    /// No particle is consistent with the history, even after `attempts` rejuvenations.
    Empty { method: Method, attempts: usize },
}

impl UpdateOutcome {
    /// The method used.
    pub fn method(&self) -> Method {
        match self {
            UpdateOutcome::Updated { method, .. } | UpdateOutcome::Empty { method, .. } => *method,
        }
    }

    /// Particles that survived propagation.
    pub fn kept(&self) -> usize {
        match self {
            UpdateOutcome::Updated { kept, .. } => *kept,
            UpdateOutcome::Empty { .. } => 0,
        }
    }

    /// Rejuvenation attempts used.
    pub fn rejuvenation_attempts(&self) -> usize {
        match self {
            UpdateOutcome::Updated {
                rejuvenation_attempts,
                ..
            } => *rejuvenation_attempts,
            UpdateOutcome::Empty { attempts, .. } => *attempts,
        }
    }

    /// Whether the belief ended empty.
    pub fn is_empty(&self) -> bool {
        matches!(self, UpdateOutcome::Empty { .. })
    }

    /// The new belief, unless it ended empty.
    pub fn belief(&self) -> Option<&Belief> {
        match self {
            UpdateOutcome::Updated { belief, .. } => Some(belief),
            UpdateOutcome::Empty { .. } => None,
        }
    }

    /// The new belief, unless it ended empty.
    pub fn into_belief(self) -> Option<Belief> {
        match self {
            UpdateOutcome::Updated { belief, .. } => Some(belief),
            UpdateOutcome::Empty { .. } => None,
        }
    }
}

/// N particles from the initial model, identical ones merged and normalized. (The model's
/// samplers carry their own randomness, so no generator is needed.)
pub fn initial_belief<M: Model>(model: &mut M, n: usize) -> Result<Belief, M::Error> {
    let mut belief = Belief::new();
    for _ in 0..n {
        belief.add(model.sample_initial()?, 1.0);
        model.check_kept(belief.bytes())?;
    }
    belief.normalize();
    Ok(belief)
}

/// Steps `belief` by the real `action` and `observation`.
///
/// `history` is the episode's earlier (action, observation) pairs, oldest first, without the
/// current step; rejuvenation replays it followed by the current step.
///
/// The method is the model's: the first next state is offered to `observation_probability`;
/// `Some` means likelihood weighting for the whole update (a later `None` falls back, for that
/// particle, to the unbiased 0/1 weight of a sampled observation), `None` means rejection. A
/// probability that is not finite or is negative counts as zero.
///
/// Rejuvenation runs when fewer than N particles survive under rejection, or none (total weight
/// zero) under weighting, and stops once the belief holds N particles or the budget is spent.
///
/// (Topping a weighted belief up to N as well was tried and measured: MiniGrid Corners did not
/// change, 0.764 against 0.767 over 50 episodes, and Lava (without the risk premium) got much
/// worse, 40 of 50 successes against 46: with ten distinct worlds kept, the planner's 1000
/// expansions no longer reach the goal, and the answer is a tie of depth-1 nodes.)
pub fn update<M: Model>(
    belief: &Belief,
    action: &[u8],
    observation: &[u8],
    history: &[(Vec<u8>, Vec<u8>)],
    model: &mut M,
    settings: &FilterSettings,
    rng: &mut impl Rng,
) -> Result<UpdateOutcome, M::Error> {
    let n = settings.particles;
    let mut tester = Tester { method: None };
    let mut next = Belief::new();
    let drawn = belief.resample(n, rng);
    // Resampled copies of one state are adjacent; where the transition is deterministic (the
    // model's exact distribution has one outcome) they share one next state, and under weighting
    // one likelihood.
    let mut i = 0;
    while i < drawn.len() {
        let state = &drawn[i];
        let count = drawn[i..].iter().take_while(|s| *s == state).count();
        i += count;
        let mut copies = count;
        if let Some(mut outcomes) = model.transition_distribution(state, action)? {
            if outcomes.len() == 1 {
                let next_state = outcomes.pop().expect("one outcome").0;
                let weight = tester.likelihood(model, &next_state, action, observation)?;
                if tester.method == Some(Method::Weighted) {
                    next.add_many(next_state, weight, count);
                    model.check_kept(next.bytes())?;
                    continue;
                }
                // Rejection: every copy draws its own observation.
                next.add(next_state.clone(), weight);
                model.check_kept(next.bytes())?;
                for _ in 1..count {
                    let weight = tester.likelihood(model, &next_state, action, observation)?;
                    next.add(next_state.clone(), weight);
                }
                continue;
            }
        }
        while copies > 0 {
            copies -= 1;
            let next_state = model.sample_transition(state, action)?;
            let weight = tester.likelihood(model, &next_state, action, observation)?;
            next.add(next_state, weight);
            model.check_kept(next.bytes())?;
        }
    }
    let kept = next.particles();

    let starved = match tester.method {
        Some(Method::Rejection) => kept < n,
        _ => kept == 0,
    };
    let mut attempts = 0;
    let mut rejuvenated = 0;
    if starved {
        let current = (action, observation);
        let steps = || {
            history
                .iter()
                .map(|(a, o)| (a.as_slice(), o.as_slice()))
                .chain(std::iter::once(current))
        };
        while next.particles() < n && attempts < settings.max_rejuvenations {
            attempts += 1;
            let mut state = model.sample_initial()?;
            let mut weight = 1.0;
            for (a, o) in steps() {
                state = model.sample_transition(&state, a)?;
                weight *= tester.likelihood(model, &state, a, o)?;
                if weight <= 0.0 {
                    break;
                }
            }
            if weight > 0.0 {
                next.add(state, weight);
                model.check_kept(next.bytes())?;
                rejuvenated += 1;
            }
        }
    }

    let method = tester.method.unwrap_or(Method::Rejection);
    next.normalize();
    if next.is_empty() {
        return Ok(UpdateOutcome::Empty { method, attempts });
    }
    Ok(UpdateOutcome::Updated {
        belief: next,
        method,
        kept,
        rejuvenated,
        rejuvenation_attempts: attempts,
    })
}

/// Tests next states against observations, settling the method on first use.
struct Tester {
    method: Option<Method>,
}

impl Tester {
    fn likelihood<M: Model>(
        &mut self,
        model: &mut M,
        next_state: &[u8],
        action: &[u8],
        observation: &[u8],
    ) -> Result<f64, M::Error> {
        if self.method != Some(Method::Rejection) {
            match model.observation_probability(next_state, action, observation)? {
                Some(p) => {
                    self.method = Some(Method::Weighted);
                    return Ok(if p.is_finite() && p > 0.0 { p } else { 0.0 });
                }
                None => {
                    self.method.get_or_insert(Method::Rejection);
                }
            }
        }
        let sampled = model.sample_observation(next_state, action)?;
        Ok(if sampled == observation { 1.0 } else { 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::plan::toy::{Tiger, HEAR_LEFT, HEAR_RIGHT, LEFT, LISTEN, OPEN_LEFT, RIGHT};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    const SETTINGS: FilterSettings = FilterSettings {
        particles: 3000,
        max_rejuvenations: 250_000,
    };

    fn uniform() -> Belief {
        Belief::from_particles(vec![vec![LEFT], vec![RIGHT]])
    }

    fn listen_hear_left(enumerable: bool, seed: u64) -> UpdateOutcome {
        let mut model = Tiger::new(seed, enumerable);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        update(
            &uniform(),
            &[LISTEN],
            &[HEAR_LEFT],
            &[],
            &mut model,
            &SETTINGS,
            &mut rng,
        )
        .unwrap()
    }

    #[test]
    fn weighting_gives_the_exact_posterior() {
        for seed in 0..5 {
            let outcome = listen_hear_left(true, seed);
            assert_eq!(outcome.method(), Method::Weighted);
            assert_eq!(outcome.kept(), 3000);
            assert_eq!(outcome.rejuvenation_attempts(), 0);
            let belief = outcome.belief().unwrap();
            assert!((belief.probability(&[LEFT]) - 0.85).abs() < 1e-12);
            assert_eq!(belief.particles(), 3000);
        }
    }

    #[test]
    fn rejection_is_within_sampling_error_and_tops_up_by_rejuvenation() {
        for seed in 0..5 {
            let outcome = listen_hear_left(false, seed);
            assert_eq!(outcome.method(), Method::Rejection);
            let UpdateOutcome::Updated {
                belief,
                kept,
                rejuvenated,
                rejuvenation_attempts,
                ..
            } = outcome
            else {
                panic!("seed {seed}: empty belief");
            };
            // About half the particles hear left; replays refill the rest.
            assert!((1300..1700).contains(&kept), "seed {seed}: kept {kept}");
            assert_eq!(kept + rejuvenated, 3000);
            assert!(rejuvenation_attempts >= rejuvenated);
            assert!((belief.probability(&[LEFT]) - 0.85).abs() < 0.03);
        }
    }

    #[test]
    fn a_second_step_replays_the_whole_history() {
        // LISTEN → HEAR_LEFT twice: the posterior is 0.85² / (0.85² + 0.15²).
        let expected = 0.85f64.powi(2) / (0.85f64.powi(2) + 0.15f64.powi(2));
        let mut model = Tiger::new(3, false);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let first = listen_hear_left(false, 3).into_belief().unwrap();
        let history = vec![(vec![LISTEN], vec![HEAR_LEFT])];
        let outcome = update(
            &first,
            &[LISTEN],
            &[HEAR_LEFT],
            &history,
            &mut model,
            &SETTINGS,
            &mut rng,
        )
        .unwrap();
        assert!(outcome.rejuvenation_attempts() > 0);
        let belief = outcome.belief().unwrap();
        assert!((belief.probability(&[LEFT]) - expected).abs() < 0.03);
        // The opposite observation brings the exact filter back to even odds.
        let mut exact = Tiger::new(4, true);
        let once = listen_hear_left(true, 4).into_belief().unwrap();
        let back = update(
            &once,
            &[LISTEN],
            &[HEAR_RIGHT],
            &history,
            &mut exact,
            &SETTINGS,
            &mut rng,
        )
        .unwrap();
        assert!((back.belief().unwrap().probability(&[LEFT]) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn an_impossible_observation_empties_the_belief_within_the_budget() {
        let settings = FilterSettings {
            particles: 100,
            max_rejuvenations: 500,
        };
        for enumerable in [true, false] {
            let mut model = Tiger::new(9, enumerable);
            let mut rng = ChaCha8Rng::seed_from_u64(9);
            // OPEN only ever observes NONE.
            let outcome = update(
                &uniform(),
                &[OPEN_LEFT],
                &[HEAR_LEFT],
                &[],
                &mut model,
                &settings,
                &mut rng,
            )
            .unwrap();
            let method = if enumerable {
                Method::Weighted
            } else {
                Method::Rejection
            };
            assert_eq!(
                outcome,
                UpdateOutcome::Empty {
                    method,
                    attempts: 500
                }
            );
            assert!(outcome.is_empty() && outcome.belief().is_none());
            assert_eq!(outcome.rejuvenation_attempts(), 500);
        }
    }

    #[test]
    fn an_empty_belief_is_rebuilt_from_the_initial_model() {
        let mut model = Tiger::new(5, true);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let settings = FilterSettings {
            particles: 2000,
            max_rejuvenations: 10_000,
        };
        let outcome = update(
            &Belief::new(),
            &[LISTEN],
            &[HEAR_RIGHT],
            &[],
            &mut model,
            &settings,
            &mut rng,
        )
        .unwrap();
        assert_eq!(outcome.method(), Method::Weighted);
        assert_eq!(outcome.kept(), 0);
        assert_eq!(outcome.rejuvenation_attempts(), 2000);
        let belief = outcome.belief().unwrap();
        assert!((belief.probability(&[RIGHT]) - 0.85).abs() < 0.03);
    }

    #[test]
    fn the_initial_belief_is_uniform_for_tiger() {
        let mut model = Tiger::new(11, true);
        let belief = initial_belief(&mut model, 3000).unwrap();
        assert_eq!(belief.particles(), 3000);
        assert_eq!(belief.len(), 2);
        assert!((belief.probability(&[LEFT]) - 0.5).abs() < 0.03);
    }
}
