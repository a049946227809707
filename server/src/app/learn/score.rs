//! Scoring a built candidate for the tree: coverage on both halves, the held-out
//! log-likelihood, and the training counterexamples its refinement prompt will show. A joint
//! candidate (the four functions, learned from episodes without states) is scored by its
//! evidence instead: its reward is the geometric mean of the steps' predictive probabilities
//! (in [0, 1], like coverage), the held-out log-evidence breaks ties, and its counterexamples
//! are the training steps it explains worst. Blocking (it runs guests): the runner calls it on the
//! sandbox pool (`guest::pool`).

use std::collections::HashMap;

use guest_sdk::ModelKind;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use guest_sdk::abi;
use serde_json::json;

use super::prompts::{Counterexample, ModelOutcome, ShownEpisode};
use crate::app::evidence::{self, Enumerated};
use crate::domain::dataset::{self, Episode};
use crate::domain::observed::ObservedStep;
use crate::guest::outcomes::Effort;
use crate::guest::sandbox::{GuestInstance, Program, RunFailure};
use crate::logic::coverage::{self, Distribution, Sample, Split};
use crate::logic::evidence::{EvidenceError, EvidenceSettings, SeenStep};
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

/// Episodes a joint tree's initial prompt shows, and steps of each.
pub const SHOWN_EPISODES: usize = 3;
pub const SHOWN_STEPS: usize = 12;
/// States of a belief, and outcomes predicted, a joint refinement shows per step.
pub const SHOWN_STATES: usize = 5;

/// A joint tree's data: episodes as their agents saw them, in wire bytes and in JSON.
#[derive(Clone, Debug)]
pub struct SeenData {
    pub steps: Vec<Vec<SeenStep>>,
    pub episodes: Vec<Vec<ObservedStep>>,
    pub settings: EvidenceSettings,
}

impl SeenData {
    /// Up to [`SHOWN_EPISODES`] training episodes (picked with `seed`), their first
    /// [`SHOWN_STEPS`] steps as `action -> {observation, reward, done}`.
    pub fn shown_episodes(&self, seed: u64) -> Vec<ShownEpisode> {
        let n = self.episodes.len();
        let mut picked: Vec<usize> = (0..n)
            .filter(|&e| Split::of_episode(e, n) == Split::Train)
            .collect();
        if picked.is_empty() {
            picked = (0..n).collect();
        }
        picked.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        picked.truncate(SHOWN_EPISODES);
        picked.sort_unstable();
        picked
            .into_iter()
            .map(|e| {
                let episode = &self.episodes[e];
                ShownEpisode {
                    steps: episode
                        .iter()
                        .take(SHOWN_STEPS)
                        .map(|s| format!("{} -> {}", s.action, seen_json(s)))
                        .collect(),
                    more: episode.len().saturating_sub(SHOWN_STEPS),
                }
            })
            .collect()
    }
}

fn seen_json(step: &ObservedStep) -> serde_json::Value {
    json!({"observation": step.observation, "reward": step.reward, "done": step.done})
}

/// Scores a joint candidate by its evidence on both halves of `data`: the geometric mean
/// predictive probability of all steps (the node's reward), of each half's, and the held-out
/// log-evidence; and the training steps it explains worst. An episode where some kind does not
/// enumerate is estimated by particles (`app::evidence`), and the node is then not `exact`.
pub fn score_seen(
    program: &Program,
    codec: &Program,
    data: &SeenData,
    paths: usize,
) -> Result<Scored, RunFailure> {
    let refuse = |e: EvidenceError<RunFailure>| match e {
        EvidenceError::Model(f) => f,
        other => RunFailure::Unsupported(other.to_string()),
    };
    let mut models = Enumerated::new(program, paths)?;
    let mut codec = codec.instantiate(0)?;
    let answer = evidence::evidence_of(&mut models, &mut codec, &data.steps, data.settings)
        .map_err(refuse)?;
    let n = data.steps.len();
    let mean = |half: Option<Split>| {
        let (mut log, mut steps) = (0.0, 0);
        for (e, episode) in answer.episodes.iter().enumerate() {
            if half.is_none_or(|h| Split::of_episode(e, n) == h) {
                log += episode.log_evidence.unwrap_or(f64::NEG_INFINITY);
                steps += data.steps[e].len();
            }
        }
        (steps > 0).then(|| (log / steps as f64).exp())
    };
    let counterexamples =
        surprising_steps(&mut models, &mut codec, data, &answer).map_err(refuse)?;
    Ok(Scored {
        score: Score {
            coverage: mean(None),
            train_coverage: mean(Some(Split::Train)),
            test_coverage: mean(Some(Split::Test)),
            test_log_likelihood: answer.test_log_evidence,
        },
        exact: answer.exact,
        counterexamples,
    })
}

/// The training steps a joint candidate explains worst, as its refinement shows them: first
/// the first step it calls impossible (in the first training episode that has one), then the
/// steps of lowest predictive probability below 1 (ties in episode and step order), at most
/// [`SHOWN_CONDITIONS`] in all. Each condition holds its episode, step, action, predictive
/// probability and the most likely states before it; `real` is what was seen, `model` what the
/// candidate predicted.
fn surprising_steps(
    models: &mut Enumerated,
    codec: &mut GuestInstance,
    data: &SeenData,
    answer: &evidence::EvidenceAnswer,
) -> Result<Vec<Counterexample>, EvidenceError<RunFailure>> {
    let n = data.steps.len();
    let train = |e: usize| Split::of_episode(e, n) == Split::Train;
    let mut picked: Vec<(usize, usize, f64)> = Vec::new();
    if let Some(first) = answer
        .episodes
        .iter()
        .find(|e| train(e.episode) && e.first_unexplained.is_some())
    {
        let step = first.first_unexplained.as_ref().map_or(0, |u| u.step);
        picked.push((first.episode, step, 0.0));
    }
    let mut low: Vec<(usize, usize, f64)> = answer
        .episodes
        .iter()
        .filter(|e| train(e.episode))
        .flat_map(|e| {
            e.predictive
                .iter()
                .enumerate()
                .map(move |(t, &p)| (e.episode, t, p))
        })
        .filter(|&(e, t, p)| p < 1.0 && !picked.iter().any(|q| (q.0, q.1) == (e, t)))
        .collect();
    low.sort_by(|a, b| a.2.total_cmp(&b.2).then((a.0, a.1).cmp(&(b.0, b.1))));
    picked.extend(low.into_iter().take(SHOWN_CONDITIONS - picked.len()));
    let json_of = |codec: &mut GuestInstance, ty: u32, bytes: &[u8]| {
        dataset::to_json(codec, ty, bytes).unwrap_or(serde_json::Value::Null)
    };
    let mut out = Vec::with_capacity(picked.len());
    for (e, t, predictive) in picked {
        let surprise = crate::logic::evidence::surprise(
            models,
            &data.steps[e],
            data.settings,
            t,
            SHOWN_STATES,
        )?;
        let belief: Vec<serde_json::Value> = surprise
            .belief
            .iter()
            .map(|(s, p)| json!({"state": json_of(codec, abi::TYPE_STATE, s), "probability": p}))
            .collect();
        let model = surprise
            .predicted
            .iter()
            .map(|(o, r, p)| {
                let (reward, done): (f64, bool) =
                    guest_sdk::wire::decode(r).unwrap_or((f64::NAN, false));
                ModelOutcome {
                    outcome: json!({"observation": json_of(codec, abi::TYPE_OBSERVATION, o), "reward": reward, "done": done}),
                    probability: *p,
                }
            })
            .collect();
        let step = &data.episodes[e][t];
        out.push(Counterexample {
            condition: json!({"episode": e, "step": t, "action": step.action, "predictive": predictive, "belief": belief}),
            real: vec![seen_json(step)],
            model,
        });
    }
    Ok(out)
}
