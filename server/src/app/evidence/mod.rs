//! The evidence of a model set over episodes the agent saw without their states (the paper's
//! first limitation: coverage needs every step's true state): `logic::evidence`'s forward
//! algorithm over the set's four kinds, run in the sandbox as all model code is, each
//! condition's distribution enumerated once (conditions repeat across steps and episodes). An
//! episode that reaches a condition where some kind does not enumerate (a continuous draw) is
//! estimated by particles instead, with its standard error, and the answer says so.
//! Blocking (it runs guests): async callers run it on the sandbox pool (`guest::pool`).

mod ask;

use std::collections::HashMap;
use std::time::Instant;

use rand::SeedableRng;

use guest_sdk::{abi, ModelKind};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use crate::domain::dataset;
use crate::guest::outcomes::{self, Effort};
use crate::guest::sandbox::{GuestInstance, Program, RunFailure};
use crate::logic::coverage::{Distribution, Split};
use crate::logic::evidence::{
    self, EvidenceError, EvidenceSettings, ExactModels, SampledModels, SeenStep,
};
use crate::logic::plan::Outcomes;
use crate::logic::seeds::{self, Draw};

pub use ask::{ask, AskError, Asked, EvidenceQuestion, Sent};

/// A condition's exact outcomes, None where it does not enumerate.
type Known = Option<Outcomes<Vec<u8>>>;

/// A model set's exact distributions from a guest instance, each condition enumerated once.
pub struct Enumerated {
    instance: GuestInstance,
    paths: usize,
    known: HashMap<(ModelKind, Vec<u8>), Known>,
}

impl Enumerated {
    /// `program`'s four kinds, enumerated within `paths` choice paths a condition.
    pub fn new(program: &Program, paths: usize) -> Result<Enumerated, RunFailure> {
        Ok(Enumerated {
            instance: program.instantiate(0)?,
            paths,
            known: HashMap::new(),
        })
    }
}

impl ExactModels for Enumerated {
    type Error = RunFailure;

    fn outcomes(
        &mut self,
        kind: ModelKind,
        condition: &[u8],
    ) -> Result<Option<Outcomes<Vec<u8>>>, RunFailure> {
        if let Some(known) = self.known.get(&(kind, condition.to_vec())) {
            return Ok(known.clone());
        }
        let effort = Effort {
            paths: self.paths,
            samples: 0,
            seed: 0,
        };
        let answer = match outcomes::distribution(&mut self.instance, kind, condition, effort)? {
            Distribution::Exact { probabilities, .. } => Some(probabilities.into_iter().collect()),
            Distribution::Sampled { .. } => None,
        };
        self.known
            .insert((kind, condition.to_vec()), answer.clone());
        Ok(answer)
    }
}

impl SampledModels for Enumerated {
    fn draw(&mut self, kind: ModelKind, condition: &[u8]) -> Result<Vec<u8>, RunFailure> {
        self.instance.call(kind.op(), condition)
    }
}

/// The step a model set first cannot explain, in the domain's JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Unexplained {
    pub step: usize,
    pub action: Value,
    pub observation: Value,
    pub reward: f64,
    pub done: bool,
}

/// One episode's evidence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct EpisodeEvidenceAnswer {
    pub episode: usize,
    #[schema(value_type = crate::app::evaluate::SplitSchema)]
    pub split: Split,
    /// log p(o, r, done | a, models); null when a step is unexplained and there is no floor
    /// (the evidence is −∞).
    pub log_evidence: Option<f64>,
    /// Each step's predictive probability of what was seen, given the past.
    pub predictive: Vec<f64>,
    pub first_unexplained: Option<Unexplained>,
    /// The belief mass the beam dropped (0 when the figure is exact).
    pub dropped_mass: f64,
    /// Set when the episode was estimated by particles (some kind does not enumerate where it
    /// goes): the standard error of `log_evidence`. None: computed exactly (or bounded).
    pub standard_error: Option<f64>,
}

/// The evidence of a model set over a dataset, with the paper's train/test halves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct EvidenceAnswer {
    /// Null when some step is unexplained and there is no floor.
    pub log_evidence: Option<f64>,
    /// exp(log-evidence / steps): the geometric mean of the steps' predictive probabilities,
    /// in [0, 1].
    pub mean_predictive: f64,
    pub train_log_evidence: Option<f64>,
    pub test_log_evidence: Option<f64>,
    /// No belief passed the beam and no episode was estimated: the figures are exact.
    pub exact: bool,
    pub dropped_mass: f64,
    /// Set when some episode was estimated by particles: the standard error of
    /// `log_evidence` (the episodes' combined).
    pub standard_error: Option<f64>,
    /// Episodes estimated by particles, and the particles each.
    pub estimated_episodes: usize,
    pub particles: usize,
    pub steps: usize,
    pub beam: usize,
    pub floor: Option<f64>,
    pub episodes: Vec<EpisodeEvidenceAnswer>,
    pub seconds: f64,
}

/// The evidence of `program` (all four kinds) over `episodes`; `codec` shows values as JSON.
pub fn evidence(
    program: &Program,
    codec: &mut GuestInstance,
    episodes: &[Vec<SeenStep>],
    settings: EvidenceSettings,
    paths: usize,
) -> Result<EvidenceAnswer, EvidenceError<RunFailure>> {
    let mut models = Enumerated::new(program, paths).map_err(EvidenceError::Model)?;
    evidence_of(&mut models, codec, episodes, settings)
}

/// [`evidence()`] with `models` (whose enumerations a caller goes on using).
pub fn evidence_of(
    models: &mut Enumerated,
    codec: &mut GuestInstance,
    episodes: &[Vec<SeenStep>],
    settings: EvidenceSettings,
) -> Result<EvidenceAnswer, EvidenceError<RunFailure>> {
    let start = Instant::now();
    let n = episodes.len();
    let mut answers = Vec::with_capacity(n);
    let (mut total, mut halves, mut steps, mut dropped) = (0.0, [0.0, 0.0], 0, 0.0);
    let (mut variance, mut estimated) = (0.0, 0);
    for (e, episode) in episodes.iter().enumerate() {
        let (found, standard_error) = match evidence::episode_evidence(models, episode, settings) {
            Ok(found) => (found, None),
            Err(EvidenceError::NotEnumerable { .. }) => {
                // Seeded by the episode alone: a rerun draws the same.
                models.instance.reseed(seeds::derive(1, e, Draw::Evidence));
                let mut rng =
                    rand_chacha::ChaCha8Rng::seed_from_u64(seeds::derive(0, e, Draw::Evidence));
                let estimate = evidence::particle_evidence(
                    models,
                    episode,
                    settings,
                    settings.particles,
                    &mut rng,
                )?;
                estimated += 1;
                variance += estimate.standard_error.powi(2);
                (estimate.evidence, Some(estimate.standard_error))
            }
            Err(other) => return Err(other),
        };
        let split = Split::of_episode(e, n);
        total += found.log_evidence;
        halves[(split == Split::Test) as usize] += found.log_evidence;
        steps += episode.len();
        dropped += found.dropped;
        let first_unexplained = match found.first_unexplained {
            Some(t) => {
                let step = &episode[t];
                let (reward, done): (f64, bool) = guest_sdk::wire::decode(&step.reward)
                    .map_err(|e| EvidenceError::Model(RunFailure::BadInput(e.to_string())))?;
                Some(Unexplained {
                    step: t,
                    action: dataset::to_json(codec, abi::TYPE_ACTION, &step.action)
                        .map_err(EvidenceError::Model)?,
                    observation: dataset::to_json(codec, abi::TYPE_OBSERVATION, &step.observation)
                        .map_err(EvidenceError::Model)?,
                    reward,
                    done,
                })
            }
            None => None,
        };
        answers.push(EpisodeEvidenceAnswer {
            episode: e,
            split,
            log_evidence: finite(found.log_evidence),
            predictive: found.steps.iter().map(|s| s.predictive).collect(),
            first_unexplained,
            dropped_mass: found.dropped,
            standard_error,
        });
    }
    Ok(EvidenceAnswer {
        log_evidence: finite(total),
        mean_predictive: if steps == 0 {
            1.0
        } else {
            (total / steps as f64).exp()
        },
        train_log_evidence: finite(halves[0]),
        test_log_evidence: finite(halves[1]),
        exact: dropped == 0.0 && estimated == 0,
        dropped_mass: dropped,
        standard_error: (estimated > 0).then(|| variance.sqrt()),
        estimated_episodes: estimated,
        particles: settings.particles,
        steps,
        beam: settings.beam,
        floor: settings.floor,
        episodes: answers,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The model set whose evidence is asked for, as one source: each kind from its own source in
/// `kinds`, else from `whole` (which defines the four functions: a submitted program, or the
/// domain's oracle).
pub fn model_set_source(whole: &str, kinds: &[(ModelKind, String)]) -> Result<String, String> {
    let parts: Vec<(ModelKind, &str)> = ModelKind::ALL
        .iter()
        .map(|&kind| {
            let own = kinds.iter().find(|(k, _)| *k == kind);
            (kind, own.map_or(whole, |(_, source)| source.as_str()))
        })
        .collect();
    crate::guest::modelset::combine(&parts)
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}
