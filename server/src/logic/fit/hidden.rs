//! EM on episodes seen without their states: Baum–Welch over exact beliefs. Where the states
//! are not recorded, an episode's probability is the forward algorithm's evidence (as in
//! `logic::evidence`): a sum over every sequence of states of the product of the four kinds'
//! probabilities, each a sum over that kind's paths. The lattice of an episode (each step's
//! (state, next state) pairs that agree with what was seen, with the paths of the transition,
//! observation and reward that produce them) is found once, from the program's enumeration; its
//! shape does not depend on the sites' values (a fitted probability stays inside (0, 1), and an
//! alternative of weight zero stays zero), so each EM iteration is a forward and a backward pass
//! over it: the posterior of each pair spread over its paths gives the expected counts. The
//! lattice is exact (no beam): an episode whose belief passes `max_states` is refused.

use guest_sdk::ModelKind;

use super::em::{self, Evidence};
use super::Term;
use crate::logic::coverage::Split;
use crate::logic::evidence::SeenStep;
use crate::logic::plan::intern::FxHashMap;

/// A model set's paths, by kind and condition, with their draws numbered for the fit.
pub trait PathModels {
    type Error;
    /// Every path of `kind` at `condition` with its outcome; `None` when it does not enumerate.
    fn paths(
        &mut self,
        kind: ModelKind,
        condition: &[u8],
    ) -> Result<Option<KindPaths>, Self::Error>;
}

/// A kind's paths at a condition, each with its outcome.
pub type KindPaths = Vec<(Vec<u8>, Term)>;
/// The paths enumerated so far, by kind and condition.
type PathCache = FxHashMap<(ModelKind, Vec<u8>), KindPaths>;

/// A (state, next state) pair of one step, with the paths of each factor that agree with it and
/// with what was seen.
struct Pair {
    from: usize,
    to: usize,
    transition: Vec<Term>,
    observation: Vec<Term>,
    reward: Vec<Term>,
}

/// One episode's lattice: the initial states' paths, then each step's pairs and the states it
/// leads to. `explained` is false when some step has no pair (the program cannot produce the
/// episode: it is left out, like an uncovered sample).
struct Lattice {
    initial: Vec<Vec<Term>>,
    steps: Vec<(usize, Vec<Pair>)>,
    train: f64,
    test: f64,
    explained: bool,
}

/// Why an episode's lattice could not be made.
pub enum Unfit<E> {
    Model(E),
    /// A kind does not enumerate, or a belief is larger than the bound: the reason.
    Refused(String),
}

fn paths<M: PathModels>(
    models: &mut M,
    cache: &mut PathCache,
    kind: ModelKind,
    condition: Vec<u8>,
    step: usize,
) -> Result<KindPaths, Unfit<M::Error>> {
    if let Some(found) = cache.get(&(kind, condition.clone())) {
        return Ok(found.clone());
    }
    let found = models
        .paths(kind, &condition)
        .map_err(Unfit::Model)?
        .ok_or_else(|| {
            Unfit::Refused(format!(
                "the {kind} model does not enumerate at step {step}"
            ))
        })?;
    cache.insert((kind, condition), found.clone());
    Ok(found)
}

fn agreeing(paths: &KindPaths, outcome: &[u8]) -> Vec<Term> {
    paths
        .iter()
        .filter(|(o, _)| o == outcome)
        .map(|(_, t)| t.clone())
        .collect()
}

/// The lattice of one episode.
fn lattice<M: PathModels>(
    models: &mut M,
    cache: &mut PathCache,
    steps: &[SeenStep],
    split: Split,
    max_states: usize,
) -> Result<Lattice, Unfit<M::Error>> {
    let (train, test) = match split {
        Split::Train => (1.0, 0.0),
        Split::Test => (0.0, 1.0),
    };
    let mut states: Vec<Vec<u8>> = Vec::new();
    let mut initial: Vec<Vec<Term>> = Vec::new();
    for (state, term) in paths(models, cache, ModelKind::Initial, Vec::new(), 0)? {
        match states.iter().position(|s| *s == state) {
            Some(i) => initial[i].push(term),
            None => {
                states.push(state);
                initial.push(vec![term]);
            }
        }
    }
    let mut out = Lattice {
        initial,
        steps: Vec::with_capacity(steps.len()),
        train,
        test,
        explained: true,
    };
    for (t, step) in steps.iter().enumerate() {
        let mut next: Vec<Vec<u8>> = Vec::new();
        let mut pairs = Vec::new();
        for (from, state) in states.iter().enumerate() {
            let moved = paths(
                models,
                cache,
                ModelKind::Transition,
                [state.as_slice(), &step.action].concat(),
                t,
            )?;
            let mut outcomes: Vec<&Vec<u8>> = moved.iter().map(|(o, _)| o).collect();
            outcomes.sort();
            outcomes.dedup();
            for to_state in outcomes {
                let seen = [to_state.as_slice(), &step.action].concat();
                let observation = agreeing(
                    &paths(models, cache, ModelKind::Observation, seen, t)?,
                    &step.observation,
                );
                if observation.is_empty() {
                    continue;
                }
                let rewarded = [state.as_slice(), &step.action, to_state].concat();
                let reward = agreeing(
                    &paths(models, cache, ModelKind::Reward, rewarded, t)?,
                    &step.reward,
                );
                if reward.is_empty() {
                    continue;
                }
                let to = match next.iter().position(|s| s == to_state) {
                    Some(i) => i,
                    None => {
                        next.push(to_state.clone());
                        next.len() - 1
                    }
                };
                pairs.push(Pair {
                    from,
                    to,
                    transition: agreeing(&moved, to_state),
                    observation,
                    reward,
                });
            }
        }
        if next.len() > max_states {
            return Err(Unfit::Refused(format!(
                "the belief at step {t} holds more than {max_states} states"
            )));
        }
        if next.is_empty() {
            out.explained = false;
            return Ok(out);
        }
        out.steps.push((next.len(), pairs));
        states = next;
    }
    Ok(out)
}

/// The lattices of episodes seen without their states (the paper's split by their order).
pub struct Hidden(Vec<Lattice>);

impl Hidden {
    /// The lattice of each of `episodes` under `models`; refused when a kind does not
    /// enumerate or a belief passes `max_states`.
    pub fn of<M: PathModels>(
        models: &mut M,
        episodes: &[Vec<SeenStep>],
        max_states: usize,
    ) -> Result<Hidden, Unfit<M::Error>> {
        let mut cache = FxHashMap::default();
        let n = episodes.len();
        let lattices = episodes
            .iter()
            .enumerate()
            .map(|(e, steps)| {
                lattice(
                    models,
                    &mut cache,
                    steps,
                    Split::of_episode(e, n),
                    max_states,
                )
            })
            .collect::<Result<_, _>>()?;
        Ok(Hidden(lattices))
    }
}

fn weight(paths: &[Term], log_theta: &[Vec<f64>]) -> f64 {
    paths
        .iter()
        .map(|t| em::log_weight(t, log_theta).exp())
        .sum()
}

/// The forward pass: each layer's normalized belief and each step's scale (its predictive
/// probability); `None` when a step's total is 0.
#[allow(clippy::type_complexity)]
fn forward(
    l: &Lattice,
    log_theta: &[Vec<f64>],
) -> Option<(Vec<Vec<f64>>, Vec<f64>, Vec<Vec<f64>>)> {
    let alpha0: Vec<f64> = l.initial.iter().map(|p| weight(p, log_theta)).collect();
    let c0: f64 = alpha0.iter().sum();
    let mut alphas = vec![alpha0.iter().map(|a| a / c0).collect::<Vec<f64>>()];
    let mut scales = vec![c0];
    let mut factors = Vec::with_capacity(l.steps.len());
    for (size, pairs) in &l.steps {
        let f: Vec<f64> = pairs
            .iter()
            .map(|p| {
                weight(&p.transition, log_theta)
                    * weight(&p.observation, log_theta)
                    * weight(&p.reward, log_theta)
            })
            .collect();
        let before = alphas.last().expect("a layer");
        let mut alpha = vec![0.0; *size];
        for (p, fp) in pairs.iter().zip(&f) {
            alpha[p.to] += before[p.from] * fp;
        }
        let c: f64 = alpha.iter().sum();
        if c <= 0.0 {
            return None;
        }
        alphas.push(alpha.iter().map(|a| a / c).collect());
        scales.push(c);
        factors.push(f);
    }
    Some((alphas, scales, factors))
}

impl Evidence for Hidden {
    fn log_probabilities(&self, theta: &[Vec<f64>]) -> Vec<f64> {
        let log_theta = em::logs(theta);
        self.0
            .iter()
            .map(|l| match (l.explained, forward(l, &log_theta)) {
                (true, Some((_, scales, _))) => scales.iter().map(|c| c.ln()).sum(),
                _ => f64::NEG_INFINITY,
            })
            .collect()
    }

    fn halves(&self) -> Vec<(f64, f64)> {
        self.0.iter().map(|l| (l.train, l.test)).collect()
    }

    fn expected_counts(&self, theta: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let log_theta = em::logs(theta);
        let mut counts: Vec<Vec<f64>> = theta.iter().map(|t| vec![0.0; t.len()]).collect();
        for l in self.0.iter().filter(|l| l.train > 0.0 && l.explained) {
            let Some((alphas, scales, factors)) = forward(l, &log_theta) else {
                continue;
            };
            // The backward pass, scaled by the forward's scales.
            let mut betas: Vec<Vec<f64>> = vec![vec![1.0; alphas.last().map_or(0, Vec::len)]];
            for (t, (_, pairs)) in l.steps.iter().enumerate().rev() {
                let after = betas.last().expect("a layer");
                let mut beta = vec![0.0; alphas[t].len()];
                for (p, f) in pairs.iter().zip(&factors[t]) {
                    beta[p.from] += f * after[p.to] / scales[t + 1];
                }
                betas.push(beta);
            }
            betas.reverse();
            for (i, paths) in l.initial.iter().enumerate() {
                let gamma = alphas[0][i] * betas[0][i];
                em::spread(paths, &log_theta, l.train * gamma, &mut counts);
            }
            for (t, (_, pairs)) in l.steps.iter().enumerate() {
                for (p, f) in pairs.iter().zip(&factors[t]) {
                    let xi = alphas[t][p.from] * f * betas[t + 1][p.to] / scales[t + 1];
                    for paths in [&p.transition, &p.observation, &p.reward] {
                        em::spread(paths, &log_theta, l.train * xi, &mut counts);
                    }
                }
            }
        }
        counts
    }
}
