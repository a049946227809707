//! The paper's coverage metric and the outcome distributions it is computed from.
//!
//! Pure logic, no IO, no async: programs are reached through [`distribution::Runner`] and a
//! closure, randomness is the caller's. A test in `tests/architecture.rs` keeps this folder free of
//! IO crates.

pub mod distribution;
pub mod table;

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

pub use distribution::{outcome_distribution, ChoicePoint, Distribution, Replayed, Runner};

/// Which half of the demonstrations a sample belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    Train,
    Test,
}

impl Split {
    /// The paper's split: the first half of the offline episodes is for testing, the second half
    /// for training.
    pub fn of_episode(episode: usize, episodes: usize) -> Split {
        if episode < episodes / 2 {
            Split::Test
        } else {
            Split::Train
        }
    }
}

/// One datapoint of one model kind: a condition and the outcome the world produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub episode: usize,
    pub step: usize,
    pub split: Split,
    pub condition: Vec<u8>,
    pub outcome: Vec<u8>,
}

/// A sample the program gives no support, with the program's own outcomes for its condition.
#[derive(Clone, Debug, PartialEq)]
pub struct Uncovered {
    pub sample: Sample,
    /// The program's most likely outcomes for the same condition, with probabilities (exact) or
    /// frequencies (sampled).
    pub model_outcomes: Vec<(Vec<u8>, f64)>,
}

/// Coverage of one program over a dataset.
#[derive(Clone, Debug, PartialEq)]
pub struct CoverageReport {
    /// Fraction of all samples covered (`None` when there are none).
    pub coverage: Option<f64>,
    pub train_coverage: Option<f64>,
    pub test_coverage: Option<f64>,
    pub samples: usize,
    pub train_samples: usize,
    pub test_samples: usize,
    /// Distinct conditions evaluated (repeats are evaluated once).
    pub conditions: usize,
    /// Every condition's distribution was exact.
    pub exact: bool,
    /// Sum of the log-probabilities of the covered samples, when `exact`.
    pub log_likelihood: Option<f64>,
    pub uncovered: Vec<Uncovered>,
}

/// Scores `samples` with `distribution_of(condition)`, evaluating each distinct condition once.
/// `shown_outcomes` bounds the model outcomes kept per uncovered sample.
pub fn score<E>(
    samples: &[Sample],
    mut distribution_of: impl FnMut(&[u8]) -> Result<Distribution, E>,
    shown_outcomes: usize,
) -> Result<CoverageReport, E> {
    let mut distributions: HashMap<&[u8], Distribution> = HashMap::new();
    for sample in samples {
        if !distributions.contains_key(sample.condition.as_slice()) {
            let d = distribution_of(&sample.condition)?;
            distributions.insert(&sample.condition, d);
        }
    }
    let mut covered = [0usize; 2];
    let mut totals = [0usize; 2];
    let mut log_likelihood = 0.0;
    let mut uncovered = Vec::new();
    for sample in samples {
        let d = &distributions[sample.condition.as_slice()];
        let half = (sample.split == Split::Test) as usize;
        totals[half] += 1;
        let p = d.probability(&sample.outcome);
        if p > 0.0 {
            covered[half] += 1;
            log_likelihood += p.ln();
        } else {
            let mut model_outcomes = d.ranked();
            model_outcomes.truncate(shown_outcomes);
            uncovered.push(Uncovered {
                sample: sample.clone(),
                model_outcomes,
            });
        }
    }
    let ratio = |c: usize, t: usize| (t > 0).then(|| c as f64 / t as f64);
    let exact = distributions.values().all(Distribution::is_exact);
    Ok(CoverageReport {
        coverage: ratio(covered[0] + covered[1], totals[0] + totals[1]),
        train_coverage: ratio(covered[0], totals[0]),
        test_coverage: ratio(covered[1], totals[1]),
        samples: samples.len(),
        train_samples: totals[0],
        test_samples: totals[1],
        conditions: distributions.len(),
        exact,
        log_likelihood: exact.then_some(log_likelihood),
        uncovered,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn sample(episode: usize, condition: u8, outcome: u8) -> Sample {
        Sample {
            episode,
            step: 0,
            split: Split::of_episode(episode, 4),
            condition: vec![condition],
            outcome: vec![outcome],
        }
    }

    /// A model whose outcome for condition c is c or c + 1, each with probability 1/2.
    fn model(condition: &[u8]) -> Result<Distribution, ()> {
        let c = condition[0];
        Ok(Distribution::Exact {
            probabilities: BTreeMap::from([(vec![c], 0.5), (vec![c + 1], 0.5)]),
            paths: 2,
        })
    }

    #[test]
    fn coverage_by_split_with_repeated_conditions_evaluated_once() {
        let samples = vec![
            sample(0, 1, 1), // test, covered
            sample(1, 1, 5), // test, uncovered
            sample(2, 1, 2), // train, covered
            sample(3, 7, 8), // train, covered
        ];
        let mut calls = 0;
        let report = score(
            &samples,
            |c| {
                calls += 1;
                model(c)
            },
            5,
        )
        .unwrap();
        assert_eq!(calls, 2);
        assert_eq!(report.conditions, 2);
        assert_eq!(report.test_coverage, Some(0.5));
        assert_eq!(report.train_coverage, Some(1.0));
        assert_eq!(report.coverage, Some(0.75));
        assert!(report.exact);
        let ll = report.log_likelihood.unwrap();
        assert!((ll - 3.0 * 0.5f64.ln()).abs() < 1e-12);
        assert_eq!(report.uncovered.len(), 1);
        assert_eq!(report.uncovered[0].sample.outcome, vec![5]);
        assert_eq!(report.uncovered[0].model_outcomes.len(), 2);
    }

    #[test]
    fn the_split_puts_the_first_half_in_test() {
        assert_eq!(Split::of_episode(4, 10), Split::Test);
        assert_eq!(Split::of_episode(5, 10), Split::Train);
    }

    #[test]
    fn covering_more_outcomes_never_lowers_coverage() {
        // Coverage is monotone in the outcome set: a broader model covers at least as much.
        let samples: Vec<Sample> = (0..20)
            .map(|i| sample(i % 4, i as u8 % 3, i as u8 % 5))
            .collect();
        let narrow = score(&samples, model, 1).unwrap();
        let broad = score(
            &samples,
            |c| {
                let mut d = model(c)?;
                if let Distribution::Exact { probabilities, .. } = &mut d {
                    for o in 0..6u8 {
                        probabilities.entry(vec![o]).or_insert(0.01);
                    }
                }
                Ok::<_, ()>(d)
            },
            1,
        )
        .unwrap();
        assert!(broad.coverage.unwrap() >= narrow.coverage.unwrap());
    }
}
