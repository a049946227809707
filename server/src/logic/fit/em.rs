//! Expectation–maximisation over enumerated paths. Each recorded (condition, outcome) is
//! produced by a known set of paths, each the product of a fixed factor and its draws' site
//! probabilities. The E-step weighs every path by its posterior given the outcome; the M-step
//! sets each site's probabilities to its expected counts, normalized, kept inside [ε, 1 − ε] by
//! water-filling (the maximiser of the expected log-likelihood under that constraint, so each
//! iteration still never lowers the likelihood). Alternatives a site gives weight zero are part
//! of the program's structure and stay zero.

use super::{FitSettings, Likelihoods, Observed, Site, SiteFit};

/// What EM fits: units of data (a recorded sample, an episode seen without states) whose
/// probability is a function of the sites' probabilities `theta`.
pub(super) trait Evidence {
    /// Each unit's log-probability under `theta` (−∞ for one the program cannot produce).
    fn log_probabilities(&self, theta: &[Vec<f64>]) -> Vec<f64>;
    /// Each unit's weight in the training and the held-out half, in the same order.
    fn halves(&self) -> Vec<(f64, f64)>;
    /// The expected count of every (site, alternative) over the training units.
    fn expected_counts(&self, theta: &[Vec<f64>]) -> Vec<Vec<f64>>;
}

/// Recorded samples: each observation's paths are those of its condition producing its outcome.
pub(super) struct Samples<'a>(pub &'a [Observed]);

impl Evidence for Samples<'_> {
    fn log_probabilities(&self, theta: &[Vec<f64>]) -> Vec<f64> {
        let log_theta = logs(theta);
        self.0
            .iter()
            .map(|o| log_sum(&o.paths, &log_theta))
            .collect()
    }

    fn halves(&self) -> Vec<(f64, f64)> {
        self.0
            .iter()
            .map(|o| (o.train as f64, o.test as f64))
            .collect()
    }

    fn expected_counts(&self, theta: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let mut counts: Vec<Vec<f64>> = theta.iter().map(|t| vec![0.0; t.len()]).collect();
        let log_theta = logs(theta);
        for o in self.0.iter().filter(|o| o.train > 0) {
            spread(&o.paths, &log_theta, o.train as f64, &mut counts);
        }
        counts
    }
}

/// The probabilities of `site`'s literal weights (zeros kept).
pub(super) fn normalized(site: &Site) -> Vec<f64> {
    let total: f64 = site.weights.iter().sum();
    site.weights.iter().map(|w| w / total).collect()
}

/// `counts` over the support of `template` (its non-zero entries) as probabilities, each at
/// least `epsilon`: the entries below it are raised to it and the others share the rest in
/// proportion to their counts.
pub(super) fn water_fill(counts: &[f64], template: &[f64], epsilon: f64) -> Vec<f64> {
    let support: Vec<usize> = (0..template.len()).filter(|&i| template[i] > 0.0).collect();
    let mut floored = vec![false; template.len()];
    loop {
        let free: f64 = support
            .iter()
            .filter(|&&i| !floored[i])
            .map(|&i| counts[i])
            .sum();
        let share = 1.0 - epsilon * support.iter().filter(|&&i| floored[i]).count() as f64;
        let mut out = vec![0.0; template.len()];
        let mut raised = false;
        for &i in &support {
            out[i] = if floored[i] {
                epsilon
            } else if free > 0.0 {
                share * counts[i] / free
            } else {
                share / support.iter().filter(|&&j| !floored[j]).count() as f64
            };
            if !floored[i] && out[i] < epsilon {
                floored[i] = true;
                raised = true;
            }
        }
        if !raised {
            return out;
        }
    }
}

/// A path's log-probability under `log_theta`.
pub(super) fn log_weight(term: &super::Term, log_theta: &[Vec<f64>]) -> f64 {
    term.draws.iter().fold(term.fixed.ln(), |sum, &(s, i, n)| {
        sum + f64::from(n) * log_theta[s][i]
    })
}

pub(super) fn logs(theta: &[Vec<f64>]) -> Vec<Vec<f64>> {
    theta
        .iter()
        .map(|t| t.iter().map(|p| p.ln()).collect())
        .collect()
}

/// ln Σ exp(x) of the paths' log-weights.
pub(super) fn log_sum(paths: &[super::Term], log_theta: &[Vec<f64>]) -> f64 {
    let weights: Vec<f64> = paths.iter().map(|t| log_weight(t, log_theta)).collect();
    let top = weights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if top == f64::NEG_INFINITY {
        return top;
    }
    top + weights.iter().map(|w| (w - top).exp()).sum::<f64>().ln()
}

/// The log-likelihood of each half's units that the program can produce, under `theta`.
pub(super) fn likelihoods(data: &dyn Evidence, theta: &[Vec<f64>]) -> Likelihoods {
    let mut out = Likelihoods::default();
    for ((train, test), lp) in data.halves().into_iter().zip(data.log_probabilities(theta)) {
        if lp > f64::NEG_INFINITY {
            out.train += train * lp;
            out.test += test * lp;
        }
    }
    out
}

/// Adds `weight` times each path's posterior (given that one of `paths` happened) times its
/// draws to `counts`.
pub(super) fn spread(
    paths: &[super::Term],
    log_theta: &[Vec<f64>],
    weight: f64,
    counts: &mut [Vec<f64>],
) {
    let weights: Vec<f64> = paths.iter().map(|t| log_weight(t, log_theta)).collect();
    let top = weights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if top == f64::NEG_INFINITY || weight == 0.0 {
        return;
    }
    let total: f64 = weights.iter().map(|w| (w - top).exp()).sum();
    for (term, w) in paths.iter().zip(&weights) {
        let r = weight * (w - top).exp() / total;
        for &(s, i, n) in &term.draws {
            counts[s][i] += r * f64::from(n);
        }
    }
}

/// What EM ends with: the probabilities, whether each site was met on a path of a training
/// observation, the iterations and whether they converged.
pub(super) struct EmEnd {
    pub theta: Vec<Vec<f64>>,
    pub met: Vec<bool>,
    pub iterations: usize,
    pub converged: bool,
}

/// EM from the sites' own values until no probability moves by more than the tolerance, or
/// the iterations run out.
pub(super) fn em(sites: &[Site], data: &dyn Evidence, settings: &FitSettings) -> EmEnd {
    let start: Vec<Vec<f64>> = sites.iter().map(normalized).collect();
    let mut theta = start.clone();
    let mut met = vec![false; sites.len()];
    let (mut iterations, mut converged) = (0, false);
    while iterations < settings.max_iterations {
        iterations += 1;
        let counts = data.expected_counts(&theta);
        let mut moved: f64 = 0.0;
        for (s, c) in counts.iter().enumerate() {
            let total: f64 = c.iter().sum();
            let support = start[s].iter().filter(|p| **p > 0.0).count();
            if total <= 0.0 || support < 2 {
                continue;
            }
            met[s] = true;
            let next = water_fill(c, &start[s], settings.epsilon);
            for (a, b) in next.iter().zip(&theta[s]) {
                moved = moved.max((a - b).abs());
            }
            theta[s] = next;
        }
        if moved < settings.tolerance {
            converged = true;
            break;
        }
    }
    EmEnd {
        theta,
        met,
        iterations,
        converged,
    }
}

/// Whether the training observations' probabilities depend on site `s` near `theta`: moved
/// halfway towards uniform, and halfway towards its least likely alternative, does any
/// observation's probability change?
pub(super) fn identified(data: &dyn Evidence, theta: &[Vec<f64>], s: usize) -> bool {
    let train: Vec<bool> = data.halves().iter().map(|h| h.0 > 0.0).collect();
    let base = data.log_probabilities(theta);
    let support: Vec<usize> = (0..theta[s].len()).filter(|&i| theta[s][i] > 0.0).collect();
    let least = *support
        .iter()
        .min_by(|&&a, &&b| theta[s][a].total_cmp(&theta[s][b]))
        .expect("a site with a support");
    let towards = |target: &dyn Fn(usize) -> f64| -> Vec<Vec<f64>> {
        let mut moved = theta.to_vec();
        for &i in &support {
            moved[s][i] = 0.5 * theta[s][i] + 0.5 * target(i);
        }
        moved
    };
    let uniform = towards(&|_| 1.0 / support.len() as f64);
    let corner = towards(&|i| if i == least { 1.0 } else { 0.0 });
    [uniform, corner].iter().any(|moved| {
        data.log_probabilities(moved)
            .iter()
            .zip(&base)
            .zip(&train)
            .any(|((a, b), t)| *t && a.is_finite() && b.is_finite() && (a - b).abs() > 1e-9)
    })
}

/// The fitted sites: EM's values where the data identify them, rounded as they are written
/// (`decimals` places, kept inside [ε, 1 − ε]), the sites' own values elsewhere.
pub(super) fn fitted_sites(
    sites: &[Site],
    data: &dyn Evidence,
    end: &EmEnd,
    settings: &FitSettings,
) -> Vec<SiteFit> {
    let decimals = settings.decimals() as usize;
    // Rounded as the literal is written, so the value is the one rustc reads back.
    let written = |p: f64| -> f64 {
        format!("{p:.decimals$}")
            .parse()
            .expect("a formatted float parses")
    };
    let (floor, ceiling) = {
        let step = 10f64.powi(-(decimals as i32));
        let floor = written((settings.epsilon / step - 1e-6).ceil() * step);
        (floor, written(1.0 - floor))
    };
    sites
        .iter()
        .enumerate()
        .map(|(s, site)| {
            let old = normalized(site);
            let identified = end.met[s] && identified(data, &end.theta, s);
            let values = if identified {
                end.theta[s]
                    .iter()
                    .zip(&old)
                    .map(|(p, o)| {
                        if *o > 0.0 {
                            written(*p).clamp(floor, ceiling)
                        } else {
                            0.0
                        }
                    })
                    .collect()
            } else {
                old.clone()
            };
            SiteFit {
                met: end.met[s],
                identified,
                values,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn water_filling_floors_small_shares_and_keeps_structural_zeros() {
        let out = water_fill(&[0.0, 10.0, 30.0, 5.0], &[0.0, 1.0, 1.0, 1.0], 0.01);
        assert_eq!(out[0], 0.0);
        assert!((out.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!((out[1] / out[2] - 1.0 / 3.0).abs() < 1e-12);
        let all_on_one = water_fill(&[0.0, 7.0], &[1.0, 1.0], 0.001);
        assert_eq!(all_on_one, vec![0.001, 0.999]);
    }
}
