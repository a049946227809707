//! EM against closed forms and a grid search, unidentified sites, the clamp.

use super::*;
use crate::logic::evidence::SeenStep;

fn bernoulli(p: f64) -> Site {
    Site {
        weights: vec![1.0 - p, p],
    }
}

/// A path through the given (site, alternative) draws.
fn term(fixed: f64, draws: &[(usize, usize)]) -> Term {
    Term {
        fixed,
        draws: draws.iter().map(|&(s, i)| (s, i, 1)).collect(),
    }
}

fn observed(train: usize, test: usize, paths: Vec<Term>) -> Observed {
    Observed { train, test, paths }
}

#[test]
fn a_listen_accuracy_is_fitted_to_its_frequency_in_closed_form() {
    // Tiger's observation: right with p, wrong with 1 − p; 85 of 100 training listens right.
    let data = vec![
        observed(85, 40, vec![term(1.0, &[(0, 1)])]),
        observed(15, 10, vec![term(1.0, &[(0, 0)])]),
    ];
    let out = fit(&[bernoulli(0.6)], &data, &FitSettings::default());
    assert!(out.converged);
    let site = &out.sites[0];
    assert!(site.met && site.identified);
    assert!((site.values[1] - 0.85).abs() < 1e-12, "{:?}", site.values);
    let expected = 85.0 * 0.85f64.ln() + 15.0 * 0.15f64.ln();
    assert!((out.after.train - expected).abs() < 1e-9);
    assert!(out.after.train > out.before.train);
    assert!((out.before.test - (40.0 * 0.6f64.ln() + 10.0 * 0.4f64.ln())).abs() < 1e-9);
}

/// Site 0 is seen alone at condition 1; at condition 2 the outcome is site 0's draw or site
/// 1's, by a hidden fair coin: EM must reach the likelihood's maximum, found here by a grid.
#[test]
fn em_reaches_the_maximum_of_a_mixture_likelihood() {
    let (a1, a0) = (30, 70);
    let (m1, m0) = (45, 55);
    let data = vec![
        observed(a1, 0, vec![term(1.0, &[(0, 1)])]),
        observed(a0, 0, vec![term(1.0, &[(0, 0)])]),
        observed(m1, 0, vec![term(0.5, &[(0, 1)]), term(0.5, &[(1, 1)])]),
        observed(m0, 0, vec![term(0.5, &[(0, 0)]), term(0.5, &[(1, 0)])]),
    ];
    let settings = FitSettings {
        tolerance: 1e-10,
        max_iterations: 100_000,
        ..FitSettings::default()
    };
    let out = fit(&[bernoulli(0.5), bernoulli(0.5)], &data, &settings);
    assert!(out.converged);
    let ll = |a: f64, b: f64| {
        let m = 0.5 * a + 0.5 * b;
        a1 as f64 * a.ln()
            + a0 as f64 * (1.0 - a).ln()
            + m1 as f64 * m.ln()
            + m0 as f64 * (1.0 - m).ln()
    };
    let mut best = (f64::NEG_INFINITY, 0.0, 0.0);
    for i in 1..1000 {
        for j in 1..1000 {
            let (a, b) = (i as f64 / 1000.0, j as f64 / 1000.0);
            let v = ll(a, b);
            if v > best.0 {
                best = (v, a, b);
            }
        }
    }
    let (a, b) = (out.sites[0].values[1], out.sites[1].values[1]);
    assert!(
        (a - best.1).abs() < 2e-3 && (b - best.2).abs() < 2e-3,
        "{a} {b} vs {best:?}"
    );
    assert!(out.after.train >= best.0 - 1e-3);
}

#[test]
fn a_site_no_outcome_depends_on_keeps_its_value_and_is_reported() {
    let data = vec![
        // Site 1 is on both paths of this outcome: whichever it draws, the outcome is the same.
        observed(
            10,
            0,
            vec![term(1.0, &[(0, 1), (1, 0)]), term(1.0, &[(0, 1), (1, 1)])],
        ),
        observed(30, 0, vec![term(1.0, &[(0, 0)])]),
        // Site 2 only at a condition the training half never saw.
        observed(0, 5, vec![term(1.0, &[(2, 1)])]),
    ];
    let sites = [bernoulli(0.5), bernoulli(0.3), bernoulli(0.2)];
    let out = fit(&sites, &data, &FitSettings::default());
    assert!(out.sites[0].identified);
    assert!((out.sites[0].values[1] - 0.25).abs() < 1e-9);
    assert!(out.sites[1].met && !out.sites[1].identified);
    assert!((out.sites[1].values[1] - 0.3).abs() < 1e-15);
    assert!(!out.sites[2].met && !out.sites[2].identified);
    assert!((out.sites[2].values[1] - 0.2).abs() < 1e-15);
}

#[test]
fn fitted_probabilities_stay_inside_epsilon_and_structural_zeros_stay_zero() {
    // Every training outcome took alternative 2 of [0, 1, 1]; the held-out one took 1.
    let site = Site {
        weights: vec![0.0, 1.0, 1.0],
    };
    let data = vec![
        observed(50, 0, vec![term(1.0, &[(0, 2)])]),
        observed(0, 1, vec![term(1.0, &[(0, 1)])]),
        observed(0, 1, vec![]),
    ];
    let settings = FitSettings {
        epsilon: 0.01,
        ..FitSettings::default()
    };
    let out = fit(&[site], &data, &settings);
    assert_eq!(out.sites[0].values, vec![0.0, 0.01, 0.99]);
    assert!(out.after.test.is_finite() && (out.after.test - 0.01f64.ln()).abs() < 1e-9);
    assert_eq!((out.uncovered_train, out.uncovered_test), (0, 1));
}

#[test]
fn values_are_rounded_as_written_and_settings_are_checked() {
    let data = vec![
        observed(1, 0, vec![term(1.0, &[(0, 1)])]),
        observed(2, 0, vec![term(1.0, &[(0, 0)])]),
    ];
    let out = fit(&[bernoulli(0.5)], &data, &FitSettings::default());
    assert_eq!(out.sites[0].values[1], (1.0f64 / 3.0 * 1e4).round() / 1e4);
    assert_eq!(FitSettings::default().decimals(), 4);
    let fine = FitSettings {
        epsilon: 1e-6,
        ..FitSettings::default()
    };
    assert_eq!(fine.decimals(), 7);
    let bad = FitSettings {
        epsilon: 0.5,
        ..FitSettings::default()
    };
    assert_eq!(bad.checked().unwrap_err().0, "epsilon");
}

#[test]
fn observations_group_samples_and_fold_inactive_sites_into_the_fixed_factor() {
    let sample = |split, condition: u8, outcome: u8| Sample {
        episode: 0,
        step: 0,
        split,
        condition: vec![condition],
        outcome: vec![outcome],
    };
    let samples = vec![
        sample(Split::Train, 1, 1),
        sample(Split::Train, 1, 1),
        sample(Split::Test, 1, 1),
        sample(Split::Train, 1, 9),
    ];
    let paths = HashMap::from([(
        vec![1u8],
        Paths {
            paths: vec![Path {
                outcome: vec![1],
                fixed: 0.5,
                draws: vec![(4, 1, 0.2), (7, 0, 0.5)],
            }],
            mismatched: Default::default(),
        },
    )]);
    let active = BTreeMap::from([(7u32, 0usize)]);
    let out = observations(&samples, &paths, &active);
    assert_eq!(out.len(), 2);
    assert_eq!((out[0].train, out[0].test), (2, 1));
    assert_eq!(out[0].paths.len(), 1);
    assert!((out[0].paths[0].fixed - 0.1).abs() < 1e-15);
    assert_eq!(out[0].paths[0].draws, vec![(0, 0, 1)]);
    assert!(out[1].paths.is_empty());
}

/// A Tiger seen without its states: the tiger behind door 0 or 1 (a fair coin, untagged), never
/// moving; each listen hears the right side with site 0's probability; rewards 0. The episodes'
/// likelihood is a mixture over the hidden side, maximised here by a grid.
struct HiddenTiger;

impl PathModels for HiddenTiger {
    type Error = ();
    fn paths(
        &mut self,
        kind: guest_sdk::ModelKind,
        condition: &[u8],
    ) -> Result<Option<Vec<(Vec<u8>, Term)>>, ()> {
        use guest_sdk::ModelKind::*;
        let fixed = |p: f64| Term {
            fixed: p,
            draws: vec![],
        };
        Ok(Some(match kind {
            Initial => vec![(vec![0], fixed(0.5)), (vec![1], fixed(0.5))],
            Transition => vec![(vec![condition[0]], fixed(1.0))],
            Observation => {
                let side = condition[0];
                let heard = |right: bool| if right { side } else { 1 - side };
                vec![
                    (vec![heard(true)], term(1.0, &[(0, 1)])),
                    (vec![heard(false)], term(1.0, &[(0, 0)])),
                ]
            }
            Reward => vec![(vec![0], fixed(1.0))],
        }))
    }
}

#[test]
fn baum_welch_on_episodes_without_states_reaches_the_evidence_maximum() {
    // Eight episodes of listens: (heard 0, heard 1) in each; the first half is held out.
    let counts = [
        (3, 1),
        (0, 4),
        (4, 0),
        (1, 3),
        (5, 0),
        (1, 4),
        (0, 3),
        (3, 1),
    ];
    let episodes: Vec<Vec<SeenStep>> = counts
        .iter()
        .map(|&(zeros, ones)| {
            let heard = |o: u8| SeenStep {
                action: vec![2],
                observation: vec![o],
                reward: vec![0],
            };
            let mut steps: Vec<SeenStep> = (0..zeros).map(|_| heard(0)).collect();
            steps.extend((0..ones).map(|_| heard(1)));
            steps
        })
        .collect();
    let settings = FitSettings {
        tolerance: 1e-10,
        max_iterations: 100_000,
        ..FitSettings::default()
    };
    let data = Hidden::of(&mut HiddenTiger, &episodes, 100)
        .unwrap_or_else(|_| panic!("the lattice is made"));
    let out = fit_hidden(&[bernoulli(0.6)], &data, &settings);
    assert!(out.converged && out.iterations > 2, "{out:?}");
    let evidence = |p: f64, half: std::ops::Range<usize>| -> f64 {
        counts[half]
            .iter()
            .map(|&(z, o)| {
                (0.5 * p.powi(z) * (1.0 - p).powi(o) + 0.5 * p.powi(o) * (1.0 - p).powi(z)).ln()
            })
            .sum()
    };
    // The likelihood is symmetric in p and 1 − p (the side is hidden): EM from 0.6 climbs the
    // maximum above 1/2.
    let best = (5000..10_000)
        .map(|i| i as f64 / 10_000.0)
        .max_by(|a, b| evidence(*a, 4..8).total_cmp(&evidence(*b, 4..8)))
        .unwrap();
    let p = out.sites[0].values[1];
    assert!((p - best).abs() < 2e-4, "EM {p}, grid {best}");
    assert!((out.before.train - evidence(0.6, 4..8)).abs() < 1e-9);
    assert!((out.after.test - evidence(p, 0..4)).abs() < 1e-9);
    assert!(out.after.train > out.before.train);
}
