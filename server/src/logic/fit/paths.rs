//! A program's choice paths for one condition, each with the draw sites it went through: the
//! enumeration of `coverage::distribution` (depth first, a forced prefix per run), keeping every
//! path instead of summing them by outcome. A point the program tagged with a site is kept as
//! (site, alternative taken, probability); the untagged points' probabilities multiply into the
//! path's fixed factor. A tagged point whose weights differ from the site's literals (the program
//! computed them otherwise than its source says, e.g. a method of its own named `bernoulli`)
//! marks the site as mismatched, so it is not fitted. Pure: the program is behind
//! [`Runner`].

use std::collections::{BTreeMap, BTreeSet};

use crate::logic::coverage::{ChoicePoint, Replayed, Runner};

/// One path of a program for one condition.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    pub outcome: Vec<u8>,
    /// The product of the probabilities of its untagged choices.
    pub fixed: f64,
    /// Its tagged choices: (site, alternative taken, probability as the program drew it).
    pub draws: Vec<(u32, u32, f64)>,
}

/// Every path of one condition, and the sites whose weights at run time were not their literals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Paths {
    pub paths: Vec<Path>,
    pub mismatched: BTreeSet<u32>,
}

impl Path {
    /// The path's probability as the program runs it.
    pub fn probability(&self) -> f64 {
        self.draws.iter().fold(self.fixed, |p, d| p * d.2)
    }
}

/// Whether a point's alternatives are the normalized `weights` (zeros left out).
fn matches(point: &ChoicePoint, weights: &[f64]) -> bool {
    let total: f64 = weights.iter().sum();
    let support = weights.iter().filter(|w| **w > 0.0).count();
    total > 0.0
        && support == point.alternatives.len()
        && point.alternatives.iter().all(|&(i, p)| {
            weights
                .get(i as usize)
                .is_some_and(|w| (w / total - p).abs() <= 1e-9 * p.max(1e-300).max(1.0))
        })
}

/// Every path of `runner` within `budget` paths, tagged points checked against `sites` (a
/// site's literal weights by its number); `Ok(Err(reason))` when the program does not enumerate.
pub fn enumerate_paths<R: Runner>(
    runner: &mut R,
    budget: usize,
    sites: &BTreeMap<u32, Vec<f64>>,
) -> Result<Result<Paths, String>, R::Error> {
    let mut stack: Vec<(ChoicePoint, usize)> = Vec::new();
    let mut prefix: Vec<u32> = Vec::new();
    let mut out = Paths::default();
    loop {
        if out.paths.len() >= budget {
            return Ok(Err(format!("more than {budget} choice paths")));
        }
        match runner.replay(&prefix)? {
            Replayed::NotEnumerable { reason } => return Ok(Err(reason)),
            Replayed::Done {
                outcome,
                new_points,
            } => {
                for point in &new_points {
                    if let Some(site) = point.site {
                        if !sites.get(&site).is_some_and(|w| matches(point, w)) {
                            out.mismatched.insert(site);
                        }
                    }
                }
                stack.extend(new_points.into_iter().map(|p| (p, 0)));
                let mut path = Path {
                    outcome,
                    fixed: 1.0,
                    draws: Vec::new(),
                };
                for (point, taken) in &stack {
                    let (index, p) = point.alternatives[*taken];
                    match point.site {
                        Some(site) => path.draws.push((site, index, p)),
                        None => path.fixed *= p,
                    }
                }
                out.paths.push(path);
            }
        }
        while let Some((point, taken)) = stack.last_mut() {
            if *taken + 1 < point.alternatives.len() {
                *taken += 1;
                break;
            }
            stack.pop();
        }
        if stack.is_empty() {
            return Ok(Ok(out));
        }
        prefix.clear();
        prefix.extend(stack.iter().map(|(pt, i)| pt.alternatives[*i].0));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A native program: site 0 is `bernoulli(0.25)`, then an untagged fair coin; the outcome is
    /// the number of heads. Site 1 claims `[0.5, 0.5]` but draws `[0.9, 0.1]`.
    struct Tagged {
        lie: bool,
    }

    impl Runner for Tagged {
        type Error = ();
        fn replay(&mut self, prefix: &[u32]) -> Result<Replayed, ()> {
            let mut pos = 0;
            let mut new_points = Vec::new();
            let mut choose = |w: &[f64], site: Option<u32>| {
                pos += 1;
                if pos <= prefix.len() {
                    return prefix[pos - 1];
                }
                let alternatives: Vec<(u32, f64)> =
                    w.iter().enumerate().map(|(i, &p)| (i as u32, p)).collect();
                new_points.push(ChoicePoint { alternatives, site });
                0
            };
            let a = choose(&[0.75, 0.25], Some(0));
            let b = choose(&[0.5, 0.5], None);
            let c = if self.lie {
                choose(&[0.9, 0.1], Some(1))
            } else {
                0
            };
            Ok(Replayed::Done {
                outcome: vec![(a + b + c) as u8],
                new_points,
            })
        }
        fn sample(&mut self) -> Result<Vec<u8>, ()> {
            Ok(vec![0])
        }
    }

    #[test]
    fn paths_keep_their_tagged_choices_and_multiply_the_rest() {
        let sites = BTreeMap::from([(0, vec![3.0, 1.0]), (1, vec![0.5, 0.5])]);
        let paths = enumerate_paths(&mut Tagged { lie: false }, 100, &sites)
            .unwrap()
            .unwrap();
        assert_eq!(paths.paths.len(), 4);
        assert!(paths.mismatched.is_empty());
        let total: f64 = paths.paths.iter().map(Path::probability).sum();
        assert!((total - 1.0).abs() < 1e-12);
        let heads_first = &paths.paths[2];
        assert_eq!(heads_first.draws, vec![(0, 1, 0.25)]);
        assert_eq!(heads_first.fixed, 0.5);
        let lying = enumerate_paths(&mut Tagged { lie: true }, 100, &sites)
            .unwrap()
            .unwrap();
        assert_eq!(lying.mismatched, BTreeSet::from([1]));
        assert_eq!(
            enumerate_paths(&mut Tagged { lie: true }, 5, &sites).unwrap(),
            Err("more than 5 choice paths".to_string())
        );
    }
}
