//! Scoring a built candidate for the tree: coverage on both halves, the held-out
//! log-likelihood, and the training counterexamples its refinement prompt will show. Blocking
//! (it runs guests): the runner calls it in `spawn_blocking`.

use std::collections::HashMap;

use guest_sdk::ModelKind;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::prompts::{Counterexample, ModelOutcome};
use crate::domain::dataset::{self, Episode};
use crate::guest::outcomes::Effort;
use crate::guest::sandbox::{Program, RunFailure};
use crate::logic::coverage::{self, Distribution, Sample, Split};
use crate::logic::tree::Score;

/// The paper's NC and NS: conditions shown per refinement, samples shown per condition.
pub const SHOWN_CONDITIONS: usize = 5;
pub const SHOWN_SAMPLES: usize = 5;

/// One kind's data: its samples (both halves) and the episodes' JSON to show them.
#[derive(Clone, Debug)]
pub struct KindData {
    pub kind: ModelKind,
    pub samples: Vec<Sample>,
    pub train: Vec<Sample>,
    pub test: Vec<Sample>,
    pub episodes: Vec<Episode>,
}

impl KindData {
    pub fn new(kind: ModelKind, samples: Vec<Sample>, episodes: Vec<Episode>) -> KindData {
        let (train, test) = samples
            .iter()
            .cloned()
            .partition(|s| s.split == Split::Train);
        KindData {
            kind,
            samples,
            train,
            test,
            episodes,
        }
    }

    /// Up to `n` training samples in the dataset's JSON, picked with `seed`.
    pub fn shown_samples(
        &self,
        n: usize,
        seed: u64,
    ) -> Vec<(serde_json::Value, serde_json::Value)> {
        let mut picked: Vec<&Sample> = self.train.iter().collect();
        if picked.is_empty() {
            picked = self.samples.iter().collect();
        }
        picked.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        picked
            .into_iter()
            .take(n)
            .map(|s| dataset::sample_json(self.kind, &self.episodes, s))
            .collect()
    }
}

/// A scored candidate.
#[derive(Clone, Debug, PartialEq)]
pub struct Scored {
    pub score: Score,
    pub exact: bool,
    pub counterexamples: Vec<Counterexample>,
}

/// Scores `program` on `data`; `codec` decodes the model's outcomes for the counterexamples;
/// `seed` picks which failing conditions are shown.
pub fn score(
    program: &Program,
    codec: &Program,
    data: &KindData,
    effort: Effort,
    seed: u64,
) -> Result<Scored, RunFailure> {
    let kind = data.kind;
    let mut instance = program.instantiate(effort.seed)?;
    let mut memo: HashMap<Vec<u8>, Distribution> = HashMap::new();
    let mut distribution_of = |condition: &[u8]| -> Result<Distribution, RunFailure> {
        if let Some(d) = memo.get(condition) {
            return Ok(d.clone());
        }
        let d = crate::guest::outcomes::distribution(&mut instance, kind, condition, effort)?;
        memo.insert(condition.to_vec(), d.clone());
        Ok(d)
    };
    let all = coverage::score(&data.samples, &mut distribution_of, SHOWN_SAMPLES)?;
    let held_out = coverage::score(&data.test, &mut distribution_of, SHOWN_SAMPLES)?;
    let mut codec = codec.instantiate(0)?;

    // The training conditions with an uncovered sample, grouped, in a seeded order.
    let mut order: Vec<Vec<u8>> = Vec::new();
    let mut by_condition: HashMap<Vec<u8>, Vec<&coverage::Uncovered>> = HashMap::new();
    for u in all
        .uncovered
        .iter()
        .filter(|u| u.sample.split == Split::Train)
    {
        let group = by_condition.entry(u.sample.condition.clone()).or_default();
        if group.is_empty() {
            order.push(u.sample.condition.clone());
        }
        group.push(u);
    }
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let mut counterexamples = Vec::new();
    for condition in order.into_iter().take(SHOWN_CONDITIONS) {
        let group = &by_condition[&condition];
        let (condition_json, _) = dataset::sample_json(kind, &data.episodes, &group[0].sample);
        let mut real: Vec<serde_json::Value> = Vec::new();
        for u in group {
            let (_, outcome) = dataset::sample_json(kind, &data.episodes, &u.sample);
            if !real.contains(&outcome) {
                real.push(outcome);
            }
            if real.len() == SHOWN_SAMPLES {
                break;
            }
        }
        let model = group[0]
            .model_outcomes
            .iter()
            .take(SHOWN_SAMPLES)
            .map(|(bytes, p)| ModelOutcome {
                outcome: dataset::to_json(&mut codec, dataset::outcome_type(kind), bytes)
                    .unwrap_or(serde_json::Value::Null),
                probability: *p,
            })
            .collect();
        counterexamples.push(Counterexample {
            condition: condition_json,
            real,
            model,
        });
    }
    Ok(Scored {
        score: Score {
            coverage: all.coverage,
            train_coverage: all.train_coverage,
            test_coverage: all.test_coverage,
            test_log_likelihood: if held_out.exact {
                held_out.log_likelihood
            } else {
                None
            },
        },
        exact: all.exact,
        counterexamples,
    })
}
