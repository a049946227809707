//! Outcome distributions of one program for one condition: exact by enumeration, or sampled.
//!
//! A program's discrete draws are choice points with known weights. Running it with a forced
//! prefix of choices (and the first alternative at every new point) visits one path; backtracking
//! depth-first over the choice points visits every path, each with the product of its choices'
//! probabilities. That is the exact outcome distribution, as long as the program makes no
//! continuous draw and has at most a budget of paths; otherwise the distribution is estimated from
//! samples. Pure logic: the program is behind [`Runner`], randomness behind the runner.

use std::collections::BTreeMap;

/// One choice point met during a run: its alternatives (index, probability), in order, with
/// probability > 0. The run took the first. `site` is the draw site of the program's source it
/// came from, when the program was built to say so (a fitting build, `logic::fit`).
#[derive(Clone, Debug, PartialEq)]
pub struct ChoicePoint {
    pub alternatives: Vec<(u32, f64)>,
    pub site: Option<u32>,
}

/// What one replayed run gave.
#[derive(Clone, Debug, PartialEq)]
pub enum Replayed {
    /// The run finished: its outcome and the choice points it met past the prefix.
    Done {
        outcome: Vec<u8>,
        new_points: Vec<ChoicePoint>,
    },
    /// The run cannot be enumerated (it made a continuous draw, or a choice point had more
    /// alternatives than the path budget).
    NotEnumerable { reason: String },
}

/// A program bound to one condition, run by whoever holds it (the sandbox, or a native build).
pub trait Runner {
    type Error;
    /// Runs once, answering the first `prefix.len()` choices from `prefix`.
    fn replay(&mut self, prefix: &[u32]) -> Result<Replayed, Self::Error>;
    /// Runs once with sampled choices and returns the outcome.
    fn sample(&mut self) -> Result<Vec<u8>, Self::Error>;
    /// Refuses a distribution whose distinct outcomes hold more than the runner's memory
    /// budget: `bytes` is what it holds now.
    fn check_kept(&self, bytes: usize) -> Result<(), Self::Error> {
        let _ = bytes;
        Ok(())
    }
}

/// The outcome distribution of a program for one condition.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// Every outcome with its exact probability (they sum to one), and how many paths.
    Exact {
        probabilities: BTreeMap<Vec<u8>, f64>,
        paths: usize,
    },
    /// Outcome counts over `samples` draws, and why enumeration was not used.
    Sampled {
        counts: BTreeMap<Vec<u8>, u32>,
        samples: u32,
        reason: String,
    },
}

impl Distribution {
    pub fn is_exact(&self) -> bool {
        matches!(self, Distribution::Exact { .. })
    }

    /// Whether `outcome` has support (exactly, or among the samples).
    pub fn supports(&self, outcome: &[u8]) -> bool {
        self.probability(outcome) > 0.0
    }

    /// The probability of `outcome` (exact, or its sample frequency).
    pub fn probability(&self, outcome: &[u8]) -> f64 {
        match self {
            Distribution::Exact { probabilities, .. } => {
                probabilities.get(outcome).copied().unwrap_or(0.0)
            }
            Distribution::Sampled {
                counts, samples, ..
            } => counts.get(outcome).copied().unwrap_or(0) as f64 / (*samples).max(1) as f64,
        }
    }

    /// The outcomes, most probable first (ties in byte order), with probabilities or frequencies.
    pub fn ranked(&self) -> Vec<(Vec<u8>, f64)> {
        let mut all: Vec<(Vec<u8>, f64)> = match self {
            Distribution::Exact { probabilities, .. } => {
                probabilities.iter().map(|(o, p)| (o.clone(), *p)).collect()
            }
            Distribution::Sampled { counts, .. } => counts
                .keys()
                .map(|o| (o.clone(), self.probability(o)))
                .collect(),
        };
        all.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        all
    }
}

/// The distribution of `runner`'s outcomes: exact when the program allows it within
/// `path_budget` paths, else from `samples` sampled runs.
pub fn outcome_distribution<R: Runner>(
    runner: &mut R,
    path_budget: usize,
    samples: u32,
) -> Result<Distribution, R::Error> {
    match enumerate(runner, path_budget)? {
        Ok(exact) => Ok(exact),
        Err(reason) => sample(runner, samples, reason),
    }
}

/// Depth-first enumeration; `Ok(Err(reason))` when the program is not enumerable.
pub fn enumerate<R: Runner>(
    runner: &mut R,
    path_budget: usize,
) -> Result<Result<Distribution, String>, R::Error> {
    // The stack of choice points on the current path, with the alternative taken at each.
    let mut stack: Vec<(ChoicePoint, usize)> = Vec::new();
    let mut prefix: Vec<u32> = Vec::new();
    let mut probabilities: BTreeMap<Vec<u8>, f64> = BTreeMap::new();
    let mut kept = 0usize;
    let mut paths = 0usize;
    loop {
        if paths >= path_budget {
            return Ok(Err(format!("more than {path_budget} choice paths")));
        }
        match runner.replay(&prefix)? {
            Replayed::NotEnumerable { reason } => return Ok(Err(reason)),
            Replayed::Done {
                outcome,
                new_points,
            } => {
                stack.extend(new_points.into_iter().map(|p| (p, 0)));
                let p: f64 = stack.iter().map(|(pt, i)| pt.alternatives[*i].1).product();
                *kept_entry(&mut probabilities, outcome, &mut kept) += p;
                runner.check_kept(kept)?;
                paths += 1;
            }
        }
        // Backtrack to the deepest point with an alternative left.
        while let Some((point, taken)) = stack.last_mut() {
            if *taken + 1 < point.alternatives.len() {
                *taken += 1;
                break;
            }
            stack.pop();
        }
        if stack.is_empty() {
            return Ok(Ok(Distribution::Exact {
                probabilities,
                paths,
            }));
        }
        prefix.clear();
        prefix.extend(stack.iter().map(|(pt, i)| pt.alternatives[*i].0));
    }
}

/// `outcome`'s entry of `map`, made when new, its bytes then added to `kept`.
fn kept_entry<'m, V: Default>(
    map: &'m mut BTreeMap<Vec<u8>, V>,
    outcome: Vec<u8>,
    kept: &mut usize,
) -> &'m mut V {
    use std::collections::btree_map::Entry;
    match map.entry(outcome) {
        Entry::Occupied(e) => e.into_mut(),
        Entry::Vacant(e) => {
            *kept += e.key().len();
            e.insert(V::default())
        }
    }
}

fn sample<R: Runner>(
    runner: &mut R,
    samples: u32,
    reason: String,
) -> Result<Distribution, R::Error> {
    let mut counts: BTreeMap<Vec<u8>, u32> = BTreeMap::new();
    let mut kept = 0usize;
    for _ in 0..samples {
        *kept_entry(&mut counts, runner.sample()?, &mut kept) += 1;
        runner.check_kept(kept)?;
    }
    Ok(Distribution::Sampled {
        counts,
        samples,
        reason,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A native stand-in program: two coin flips with P(heads) = 0.25 and 0.5; the outcome is
    /// the number of heads, and a third flip only when the first was heads.
    struct Coins;

    impl Coins {
        fn run(choose: &mut dyn FnMut(&[f64]) -> u32) -> Vec<u8> {
            let a = choose(&[0.75, 0.25]);
            let b = choose(&[0.5, 0.5]);
            let c = if a == 1 { choose(&[0.0, 1.0]) } else { 0 };
            vec![(a + b + c) as u8]
        }
    }

    impl Runner for Coins {
        type Error = ();
        fn replay(&mut self, prefix: &[u32]) -> Result<Replayed, ()> {
            let mut pos = 0;
            let mut new_points = Vec::new();
            let outcome = Coins::run(&mut |w: &[f64]| {
                pos += 1;
                if pos <= prefix.len() {
                    return prefix[pos - 1];
                }
                let alternatives: Vec<(u32, f64)> = w
                    .iter()
                    .enumerate()
                    .filter(|(_, &p)| p > 0.0)
                    .map(|(i, &p)| (i as u32, p))
                    .collect();
                let first = alternatives[0].0;
                new_points.push(ChoicePoint {
                    alternatives,
                    site: None,
                });
                first
            });
            Ok(Replayed::Done {
                outcome,
                new_points,
            })
        }
        fn sample(&mut self) -> Result<Vec<u8>, ()> {
            Ok(Coins::run(&mut |_| 0))
        }
    }

    #[test]
    fn enumeration_is_exact_and_skips_zero_weights() {
        let d = outcome_distribution(&mut Coins, 100, 10).unwrap();
        let Distribution::Exact {
            probabilities,
            paths,
        } = &d
        else {
            panic!("expected exact, got {d:?}");
        };
        assert_eq!(*paths, 4);
        let total: f64 = probabilities.values().sum();
        assert!((total - 1.0).abs() < 1e-12);
        assert!((d.probability(&[0]) - 0.375).abs() < 1e-12);
        assert!((d.probability(&[1]) - 0.375).abs() < 1e-12);
        assert!((d.probability(&[2]) - 0.125).abs() < 1e-12);
        assert!((d.probability(&[3]) - 0.125).abs() < 1e-12);
        assert!(!d.supports(&[4]));
        assert_eq!(d.ranked()[0].0, vec![0]);
    }

    #[test]
    fn falls_back_to_sampling_past_the_budget() {
        let d = outcome_distribution(&mut Coins, 3, 10).unwrap();
        match d {
            Distribution::Sampled {
                samples, reason, ..
            } => {
                assert_eq!(samples, 10);
                assert!(reason.contains("more than 3"));
            }
            other => panic!("expected sampled, got {other:?}"),
        }
    }
}
