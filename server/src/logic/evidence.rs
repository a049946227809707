//! The evidence of a model set: log p(o₁…T, r₁…T, done₁…T | a₁…T, model), the exact probability
//! the models give an episode the agent saw without its states, by the forward algorithm over
//! the belief.
//!
//! From the initial model's distribution, each step moves every state of the belief through the
//! transition distribution of the step's action and weighs each next state by the probability
//! the observation model gives the observation and the reward model gives the (reward, done)
//! seen; equal states merge (the belief is a map from canonical bytes). The step's total is its
//! predictive probability given the past, and the episode's log-evidence is the sum of their
//! logarithms. Where every distribution enumerates this is exact. Where a belief's support
//! passes the beam bound, the most likely states are kept and the rest dropped *without
//! renormalizing*, so each later step's total sums fewer paths: the figure is then a lower bound,
//! and the dropped mass is reported. A step the models give probability zero is the first
//! unexplained step; without a floor the evidence is −∞ from there; with a floor ε the step
//! counts ln ε and the belief goes on from its prediction (the next states before the
//! observation weighed them). Pure: the models are reached through [`ExactModels`].
//!
//! Where a kind does not enumerate (a program that draws from a continuous distribution, or has
//! more choice paths than the enumeration's bound), [`particle_evidence`] estimates the same
//! figure with a particle filter: each particle moves by a draw of the transition, and is
//! weighed by the exact probability of what was seen where that kind enumerates, else by
//! whether a draw of the model matches it; a step's predictive probability is the particles'
//! mean weight, and the standard error of the log-evidence is summed over the steps by the
//! delta method (var ln p̂ ≈ var(w) / (N p̂²)).

use guest_sdk::ModelKind;
use rand::Rng;

use crate::logic::plan::intern::FxHashMap;
use crate::logic::plan::Outcomes;

/// A model set's exact distributions: outcomes (canonical bytes) with probabilities, None where
/// a kind cannot be enumerated at a condition.
pub trait ExactModels {
    type Error;
    fn outcomes(
        &mut self,
        kind: ModelKind,
        condition: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, Self::Error>;
}

/// A model set that can also draw one outcome of a kind at a condition (the model's own
/// randomness, as a sampled call runs it), for the particle estimate.
pub trait SampledModels: ExactModels {
    fn draw(&mut self, kind: ModelKind, condition: &[u8]) -> Result<Vec<u8>, Self::Error>;
}

/// One step the agent saw: its action, its observation, and the (reward, done) outcome, in
/// canonical bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct SeenStep {
    pub action: Vec<u8>,
    pub observation: Vec<u8>,
    /// `wire::encode(&(reward, done))`, as the reward model's outcomes are encoded.
    pub reward: Vec<u8>,
}

/// How the forward algorithm is bounded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvidenceSettings {
    /// The most states a belief keeps (the beam); past it the most likely are kept.
    pub beam: usize,
    /// The probability a step the models cannot explain counts (None: it counts 0, −∞ in logs).
    pub floor: Option<f64>,
    /// Particles of the estimate made where a kind does not enumerate.
    pub particles: usize,
}

/// The most particles an estimate may ask for.
pub const MAX_PARTICLES: usize = 100_000;

impl EvidenceSettings {
    /// The settings an edge asks for, checked: a beam of at least one state (default
    /// 100000), a floor in (0, 1), 1 to [`MAX_PARTICLES`] particles (default 1000). A refusal
    /// names the setting and says what it must be.
    pub fn checked(
        beam: Option<usize>,
        floor: Option<f64>,
        particles: Option<usize>,
    ) -> Result<EvidenceSettings, (&'static str, String)> {
        let beam = beam.unwrap_or(EvidenceSettings::default().beam);
        if beam == 0 {
            return Err(("beam", "must be at least 1".into()));
        }
        let particles = particles.unwrap_or(EvidenceSettings::default().particles);
        if particles == 0 || particles > MAX_PARTICLES {
            return Err((
                "particles",
                format!("must be 1 to {MAX_PARTICLES}, not {particles}"),
            ));
        }
        if let Some(floor) = floor {
            if !(floor > 0.0 && floor < 1.0) {
                return Err(("floor", format!("must be in (0, 1), not {floor}")));
            }
        }
        Ok(EvidenceSettings {
            beam,
            floor,
            particles,
        })
    }
}

impl Default for EvidenceSettings {
    fn default() -> EvidenceSettings {
        EvidenceSettings {
            beam: 100_000,
            floor: None,
            particles: 1000,
        }
    }
}

/// One step's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct StepEvidence {
    /// p(o, r, done | the past, the actions): the step's share of the evidence.
    pub predictive: f64,
    /// States in the belief after the step (before the beam).
    pub support: usize,
    /// Mass the beam dropped after the step.
    pub dropped: f64,
}

/// One episode's evidence.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeEvidence {
    /// The sum of the steps' log predictive probabilities (−∞ once a step is unexplained and
    /// there is no floor).
    pub log_evidence: f64,
    pub steps: Vec<StepEvidence>,
    /// The first step the models give probability zero.
    pub first_unexplained: Option<usize>,
    /// The total mass the beam dropped: 0 when the figure is exact.
    pub dropped: f64,
}

/// An episode's evidence estimated by particles, with the standard error of its logarithm.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleEvidence {
    /// `predictive` of each step is the particles' mean weight; `dropped` is 0.
    pub evidence: EpisodeEvidence,
    /// The standard error of `evidence.log_evidence` (0 once it is −∞).
    pub standard_error: f64,
    pub particles: usize,
}

/// Why the evidence cannot be computed.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum EvidenceError<E> {
    #[error("{0}")]
    Model(E),
    /// A kind does not enumerate at a condition the episode reaches (a continuous draw, or
    /// more choice paths than the enumeration's budget).
    #[error("the {kind} model cannot be enumerated at step {step}: its evidence needs exact distributions")]
    NotEnumerable { kind: ModelKind, step: usize },
}

/// A belief: states (canonical bytes) with their probabilities, most likely first.
pub type Belief = Vec<(Vec<u8>, f64)>;

/// A step as the models saw it coming, for a refinement prompt: the belief before it and what
/// they predicted.
#[derive(Clone, Debug, PartialEq)]
pub struct Surprise {
    /// The most likely states before the step, with their probabilities.
    pub belief: Belief,
    /// The most likely (observation, `(reward, done)`) outcomes the models predicted for the
    /// step's action, with their probabilities.
    pub predicted: Vec<(Vec<u8>, Vec<u8>, f64)>,
}

fn exact<M: ExactModels>(
    models: &mut M,
    kind: ModelKind,
    condition: &[u8],
    step: usize,
) -> Result<Outcomes<Vec<u8>>, EvidenceError<M::Error>> {
    models
        .outcomes(kind, condition)
        .map_err(EvidenceError::Model)?
        .ok_or(EvidenceError::NotEnumerable { kind, step })
}

/// The evidence of one episode under `models`.
pub fn episode_evidence<M: ExactModels>(
    models: &mut M,
    steps: &[SeenStep],
    settings: EvidenceSettings,
) -> Result<EpisodeEvidence, EvidenceError<M::Error>> {
    Ok(forward(models, steps, settings)?.0)
}

/// Step `t` of an episode as the models saw it coming: the `top` most likely states of the
/// belief the steps before it left, and the `top` most likely outcomes they predicted.
pub fn surprise<M: ExactModels>(
    models: &mut M,
    steps: &[SeenStep],
    settings: EvidenceSettings,
    t: usize,
    top: usize,
) -> Result<Surprise, EvidenceError<M::Error>> {
    let (_, mut belief) = forward(models, &steps[..t.min(steps.len())], settings)?;
    // (Before the first step the belief is the initial model's, in its own order.)
    belief.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    let Some(step) = steps.get(t) else {
        belief.truncate(top);
        return Ok(Surprise {
            belief,
            predicted: Vec::new(),
        });
    };
    let mut predicted: FxHashMap<(Vec<u8>, Vec<u8>), f64> = FxHashMap::default();
    for (state, p) in &belief {
        let condition = [state.as_slice(), &step.action].concat();
        for (next, q) in exact(models, ModelKind::Transition, &condition, t)? {
            let seen = [next.as_slice(), &step.action].concat();
            let observations = exact(models, ModelKind::Observation, &seen, t)?;
            let rewarded = [state.as_slice(), &step.action, &next].concat();
            let rewards = exact(models, ModelKind::Reward, &rewarded, t)?;
            for (o, po) in &observations {
                for (r, pr) in &rewards {
                    *predicted.entry((o.clone(), r.clone())).or_insert(0.0) += p * q * po * pr;
                }
            }
        }
    }
    let mut predicted: Vec<(Vec<u8>, Vec<u8>, f64)> = predicted
        .into_iter()
        .filter(|(_, p)| *p > 0.0)
        .map(|((o, r), p)| (o, r, p))
        .collect();
    predicted.sort_by(|a, b| {
        b.2.total_cmp(&a.2)
            .then_with(|| (&a.0, &a.1).cmp(&(&b.0, &b.1)))
    });
    predicted.truncate(top);
    belief.truncate(top);
    Ok(Surprise { belief, predicted })
}

/// The forward algorithm over `steps`: the evidence, and the belief the last step left.
fn forward<M: ExactModels>(
    models: &mut M,
    steps: &[SeenStep],
    settings: EvidenceSettings,
) -> Result<(EpisodeEvidence, Belief), EvidenceError<M::Error>> {
    let beam = settings.beam.max(1);
    let mut belief: Belief = exact(models, ModelKind::Initial, &[], 0)?;
    let mut out = EpisodeEvidence {
        log_evidence: 0.0,
        steps: Vec::with_capacity(steps.len()),
        first_unexplained: None,
        dropped: 0.0,
    };
    for (t, step) in steps.iter().enumerate() {
        // Fx-hashed: the same inserts iterate in the same order on every run, so every sum
        // below is the same to the bit.
        let mut posterior: FxHashMap<Vec<u8>, f64> = FxHashMap::default();
        let mut predicted: FxHashMap<Vec<u8>, f64> = FxHashMap::default();
        for (state, p) in &belief {
            let condition = [state.as_slice(), &step.action].concat();
            for (next, q) in exact(models, ModelKind::Transition, &condition, t)? {
                *predicted.entry(next.clone()).or_insert(0.0) += p * q;
                let seen = [next.as_slice(), &step.action].concat();
                let po = probability(
                    &exact(models, ModelKind::Observation, &seen, t)?,
                    &step.observation,
                );
                if po == 0.0 {
                    continue;
                }
                let rewarded = [state.as_slice(), &step.action, &next].concat();
                let pr = probability(
                    &exact(models, ModelKind::Reward, &rewarded, t)?,
                    &step.reward,
                );
                if pr > 0.0 {
                    *posterior.entry(next).or_insert(0.0) += p * q * po * pr;
                }
            }
        }
        let total: f64 = posterior.values().sum();
        let (predictive, next) = if total > 0.0 {
            (total, posterior)
        } else {
            out.first_unexplained.get_or_insert(t);
            (0.0, predicted)
        };
        out.log_evidence += match (predictive > 0.0, settings.floor) {
            (true, _) => predictive.ln(),
            (false, Some(floor)) => floor.ln(),
            (false, None) => f64::NEG_INFINITY,
        };
        // The belief after the step, normalized, in a fixed order (most likely first, ties in
        // byte order) so the beam and every figure are the same on every run.
        let mass: f64 = next.values().sum();
        let mut states: Belief = next.into_iter().map(|(s, w)| (s, w / mass)).collect();
        states.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        let support = states.len();
        let dropped: f64 = states.iter().skip(beam).map(|(_, w)| w).sum();
        states.truncate(beam);
        out.steps.push(StepEvidence {
            predictive,
            support,
            dropped,
        });
        out.dropped += dropped;
        belief = states;
        if out.first_unexplained.is_some() && settings.floor.is_none() {
            break;
        }
    }
    Ok((out, belief))
}

/// An outcome drawn from exact `outcomes` with `rng`.
fn pick<R: Rng + ?Sized>(outcomes: &[(Vec<u8>, f64)], rng: &mut R) -> Vec<u8> {
    let total: f64 = outcomes.iter().map(|(_, p)| p).sum();
    let mut u = rng.random::<f64>() * total;
    for (o, p) in outcomes {
        if u < *p {
            return o.clone();
        }
        u -= p;
    }
    outcomes.last().map(|(o, _)| o.clone()).unwrap_or_default()
}

/// The probability `models` give `seen` as `kind`'s outcome at `condition`: exact where the kind
/// enumerates there, else 1 or 0 as one draw of it matches.
fn weigh<M: SampledModels>(
    models: &mut M,
    kind: ModelKind,
    condition: &[u8],
    seen: &[u8],
) -> Result<f64, M::Error> {
    Ok(match models.outcomes(kind, condition)? {
        Some(outcomes) => probability(&outcomes, seen),
        None => f64::from(models.draw(kind, condition)? == seen),
    })
}

/// The evidence of one episode estimated with `particles` particles (see the module's
/// paragraph); `rng` draws what the exact kinds' distributions and the resampling need, the
/// models' own draws come from their instance. A step no particle explains is the first
/// unexplained one, handled as [`episode_evidence`] handles it (`settings.floor`).
pub fn particle_evidence<M: SampledModels, R: Rng + ?Sized>(
    models: &mut M,
    steps: &[SeenStep],
    settings: EvidenceSettings,
    particles: usize,
    rng: &mut R,
) -> Result<ParticleEvidence, EvidenceError<M::Error>> {
    let n = particles.max(1);
    let draw = |models: &mut M, kind: ModelKind, condition: &[u8], rng: &mut R| {
        Ok(
            match models
                .outcomes(kind, condition)
                .map_err(EvidenceError::Model)?
            {
                Some(outcomes) => pick(&outcomes, rng),
                None => models.draw(kind, condition).map_err(EvidenceError::Model)?,
            },
        )
    };
    let mut cloud: Vec<Vec<u8>> = Vec::with_capacity(n);
    for _ in 0..n {
        cloud.push(draw(models, ModelKind::Initial, &[], rng)?);
    }
    let mut out = EpisodeEvidence {
        log_evidence: 0.0,
        steps: Vec::with_capacity(steps.len()),
        first_unexplained: None,
        dropped: 0.0,
    };
    let mut variance = 0.0;
    for (t, step) in steps.iter().enumerate() {
        let mut next = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        for state in &cloud {
            let condition = [state.as_slice(), &step.action].concat();
            let moved = draw(models, ModelKind::Transition, &condition, rng)?;
            let seen = [moved.as_slice(), &step.action].concat();
            let mut w = weigh(models, ModelKind::Observation, &seen, &step.observation)
                .map_err(EvidenceError::Model)?;
            if w > 0.0 {
                let rewarded = [state.as_slice(), &step.action, &moved].concat();
                w *= weigh(models, ModelKind::Reward, &rewarded, &step.reward)
                    .map_err(EvidenceError::Model)?;
            }
            next.push(moved);
            weights.push(w);
        }
        let mean = weights.iter().sum::<f64>() / n as f64;
        let support = {
            let mut distinct: Vec<&Vec<u8>> = next.iter().collect();
            distinct.sort();
            distinct.dedup();
            distinct.len()
        };
        out.steps.push(StepEvidence {
            predictive: mean,
            support,
            dropped: 0.0,
        });
        if mean > 0.0 {
            out.log_evidence += mean.ln();
            let square = weights.iter().map(|w| w * w).sum::<f64>() / n as f64;
            variance += (square - mean * mean).max(0.0) / (n as f64 * mean * mean);
            // Multinomial resampling in proportion to the weights.
            let total: f64 = weights.iter().sum();
            cloud = (0..n)
                .map(|_| {
                    let mut u = rng.random::<f64>() * total;
                    for (state, w) in next.iter().zip(&weights) {
                        if u < *w {
                            return state.clone();
                        }
                        u -= w;
                    }
                    next[n - 1].clone()
                })
                .collect();
        } else {
            out.first_unexplained.get_or_insert(t);
            match settings.floor {
                Some(floor) => out.log_evidence += floor.ln(),
                None => {
                    out.log_evidence = f64::NEG_INFINITY;
                    break;
                }
            }
            cloud = next;
        }
    }
    let standard_error = if out.log_evidence.is_finite() {
        variance.sqrt()
    } else {
        0.0
    };
    Ok(ParticleEvidence {
        evidence: out,
        standard_error,
        particles: n,
    })
}

fn probability(outcomes: &[(Vec<u8>, f64)], outcome: &[u8]) -> f64 {
    outcomes
        .iter()
        .filter(|(o, _)| o.as_slice() == outcome)
        .map(|(_, p)| p)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A coin state (0 or 1) kept by every action, observed through a channel right with
    /// probability `accuracy`; reward 0 and not done.
    struct Coin {
        accuracy: f64,
        states: u8,
    }

    impl ExactModels for Coin {
        type Error = ();
        fn outcomes(
            &mut self,
            kind: ModelKind,
            condition: &[u8],
        ) -> Result<Option<Outcomes<Vec<u8>>>, ()> {
            let n = self.states as f64;
            Ok(Some(match kind {
                ModelKind::Initial => (0..self.states).map(|s| (vec![s], 1.0 / n)).collect(),
                ModelKind::Transition => vec![(vec![condition[0]], 1.0)],
                ModelKind::Observation => vec![
                    (vec![condition[0]], self.accuracy),
                    (vec![1 - condition[0].min(1)], 1.0 - self.accuracy),
                ],
                ModelKind::Reward => vec![(vec![0], 1.0)],
            }))
        }
    }

    fn seen(observation: u8) -> SeenStep {
        SeenStep {
            action: vec![],
            observation: vec![observation],
            reward: vec![0],
        }
    }

    #[test]
    fn the_evidence_is_the_product_of_the_predictive_probabilities() {
        let mut coin = Coin {
            accuracy: 0.8,
            states: 2,
        };
        let e =
            episode_evidence(&mut coin, &[seen(0), seen(0)], EvidenceSettings::default()).unwrap();
        // p(o1 = 0) = 1/2; then p(o2 = 0 | o1 = 0) = 0.8·0.8 + 0.2·0.2 = 0.68.
        assert!((e.steps[0].predictive - 0.5).abs() < 1e-12);
        assert!((e.steps[1].predictive - 0.68).abs() < 1e-12);
        assert!((e.log_evidence - (0.5f64 * 0.68).ln()).abs() < 1e-12);
        assert_eq!((e.first_unexplained, e.dropped), (None, 0.0));
    }

    #[test]
    fn an_impossible_step_is_named_and_a_floor_keeps_the_evidence_finite() {
        let mut always = Coin {
            accuracy: 1.0,
            states: 2,
        };
        let steps = [seen(0), seen(1), seen(1)];
        let e = episode_evidence(&mut always, &steps, EvidenceSettings::default()).unwrap();
        assert_eq!(e.first_unexplained, Some(1));
        assert_eq!(e.log_evidence, f64::NEG_INFINITY);
        assert_eq!(
            e.steps.len(),
            2,
            "no step is scored after the first unexplained one"
        );
        let floored = EvidenceSettings {
            floor: Some(1e-6),
            ..EvidenceSettings::default()
        };
        let e = episode_evidence(&mut always, &steps, floored).unwrap();
        assert_eq!(e.first_unexplained, Some(1));
        assert_eq!(e.steps.len(), 3);
        assert!(e.log_evidence.is_finite());
    }

    #[test]
    fn a_surprise_shows_the_belief_before_the_step_and_what_was_predicted() {
        let mut always = Coin {
            accuracy: 1.0,
            states: 2,
        };
        let steps = [seen(0), seen(1)];
        let s = surprise(&mut always, &steps, EvidenceSettings::default(), 1, 5).unwrap();
        // After hearing 0 through a perfect channel the coin is 0 for sure, and the models
        // predict hearing 0 again, never the 1 that was heard.
        assert_eq!(s.belief, vec![(vec![0], 1.0)]);
        assert_eq!(s.predicted, vec![(vec![0], vec![0], 1.0)]);
        let first = surprise(&mut always, &steps, EvidenceSettings::default(), 0, 1).unwrap();
        assert_eq!(first.belief.len(), 1, "the belief is cut to the top states");
        assert_eq!(first.predicted.len(), 1);
    }

    impl SampledModels for Coin {
        fn draw(&mut self, _: ModelKind, _: &[u8]) -> Result<Vec<u8>, ()> {
            unreachable!("the coin enumerates")
        }
    }

    /// The coin with its observation model sampled: a draw from a counter-based sequence that is
    /// right `accuracy` of the time, as a continuous draw would be.
    struct SampledCoin {
        exact: Coin,
        rng: rand_chacha::ChaCha8Rng,
    }

    impl ExactModels for SampledCoin {
        type Error = ();
        fn outcomes(
            &mut self,
            kind: ModelKind,
            condition: &[u8],
        ) -> Result<Option<Outcomes<Vec<u8>>>, ()> {
            match kind {
                ModelKind::Observation => Ok(None),
                _ => self.exact.outcomes(kind, condition),
            }
        }
    }

    impl SampledModels for SampledCoin {
        fn draw(&mut self, kind: ModelKind, condition: &[u8]) -> Result<Vec<u8>, ()> {
            assert_eq!(kind, ModelKind::Observation);
            let right = self.rng.random::<f64>() < self.exact.accuracy;
            Ok(vec![if right {
                condition[0]
            } else {
                1 - condition[0]
            }])
        }
    }

    #[test]
    fn particles_estimate_the_evidence_within_their_standard_error() {
        use rand::SeedableRng;
        let steps = [seen(0), seen(0), seen(1), seen(0)];
        let mut coin = Coin {
            accuracy: 0.8,
            states: 2,
        };
        let exact = episode_evidence(&mut coin, &steps, EvidenceSettings::default()).unwrap();
        let mut sampled = SampledCoin {
            exact: Coin {
                accuracy: 0.8,
                states: 2,
            },
            rng: rand_chacha::ChaCha8Rng::seed_from_u64(7),
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let estimate = particle_evidence(
            &mut sampled,
            &steps,
            EvidenceSettings::default(),
            4000,
            &mut rng,
        )
        .unwrap();
        let (e, se) = (estimate.evidence.log_evidence, estimate.standard_error);
        assert!(se > 0.0 && se < 0.1, "{se}");
        assert!(
            (e - exact.log_evidence).abs() < 4.0 * se,
            "{e} against the exact {} (standard error {se})",
            exact.log_evidence
        );
        // Where every kind enumerates, the particles weigh by exact probabilities.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let weighed = particle_evidence(
            &mut coin,
            &steps,
            EvidenceSettings::default(),
            4000,
            &mut rng,
        )
        .unwrap();
        assert!((weighed.evidence.steps[0].predictive - 0.5).abs() < 1e-12);
        // A step no particle explains is named, as the exact figure names it.
        let mut always = SampledCoin {
            exact: Coin {
                accuracy: 1.0,
                states: 2,
            },
            rng: rand_chacha::ChaCha8Rng::seed_from_u64(7),
        };
        let e = particle_evidence(
            &mut always,
            &[seen(0), seen(1)],
            EvidenceSettings::default(),
            100,
            &mut rng,
        )
        .unwrap();
        assert_eq!(e.evidence.first_unexplained, Some(1));
        assert_eq!(e.evidence.log_evidence, f64::NEG_INFINITY);
    }

    #[test]
    fn a_beam_narrower_than_the_belief_gives_a_lower_bound_and_its_dropped_mass() {
        let mut coin = Coin {
            accuracy: 0.8,
            states: 2,
        };
        let steps = [seen(0), seen(0)];
        let exact = episode_evidence(&mut coin, &steps, EvidenceSettings::default()).unwrap();
        let narrow = EvidenceSettings {
            beam: 1,
            ..EvidenceSettings::default()
        };
        let bounded = episode_evidence(&mut coin, &steps, narrow).unwrap();
        assert!((bounded.steps[0].dropped - 0.2).abs() < 1e-12);
        assert!(bounded.dropped > 0.0);
        assert!(bounded.log_evidence < exact.log_evidence);
    }
}
