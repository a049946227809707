//! Good programs through the real compile and run path: coverage, exact distributions, caching.

use guest_sdk::ModelKind;
use pomdp_coder::app::evaluate;
use pomdp_coder::domain::dataset;
use pomdp_coder::guest::outcomes::Effort;
use pomdp_coder::logic::coverage::Distribution;
use serde_json::json;

use crate::support::{self, programs, score, tiger};

#[tokio::test]
async fn the_oracle_covers_its_own_demonstrations_exactly_for_every_kind() {
    let domain = tiger();
    let source = support::oracle_source(&domain);
    for kind in ModelKind::ALL {
        let report = score(programs(), &source, kind).await.report();
        assert_eq!(report.coverage, Some(1.0), "{kind}: {report:?}");
        assert_eq!(report.train_coverage, Some(1.0), "{kind}");
        assert_eq!(report.test_coverage, Some(1.0), "{kind}");
        assert!(report.exact, "{kind} should be enumerated exactly");
        assert!(report.uncovered.is_empty());
        assert!(report.samples > 0);
        assert!(report.conditions <= report.samples);
    }
}

#[tokio::test]
async fn listening_is_right_with_probability_085_exactly() {
    let domain = tiger();
    let programs = programs();
    let codec = programs.codec(&domain.api).await.unwrap();
    let built = programs
        .build(
            &domain.api,
            &support::oracle_source(&domain),
            &[ModelKind::Observation],
        )
        .await
        .unwrap();
    let program = built.program.expect("oracle builds");
    let result = tokio::task::spawn_blocking(move || {
        let mut codec = codec.instantiate(0).unwrap();
        let condition = dataset::condition_wire(
            &mut codec,
            ModelKind::Observation,
            &json!({"next_state": {"tiger_location": 0}, "action": "LISTEN"}),
        )
        .unwrap();
        let mut instance = program.instantiate(3).unwrap();
        let effort = Effort {
            paths: 100,
            samples: 10,
            seed: 3,
        };
        let d = pomdp_coder::guest::outcomes::distribution(
            &mut instance,
            ModelKind::Observation,
            &condition,
            effort,
        )
        .unwrap();
        let hear_left = dataset::to_wire(
            &mut codec,
            guest_sdk::abi::TYPE_OBSERVATION,
            &json!("HEAR_LEFT"),
        )
        .unwrap();
        let hear_right = dataset::to_wire(
            &mut codec,
            guest_sdk::abi::TYPE_OBSERVATION,
            &json!("HEAR_RIGHT"),
        )
        .unwrap();
        let shown = serde_json::to_value(evaluate::DistributionAnswer::of(
            ModelKind::Observation,
            &d,
            &mut codec,
        ))
        .unwrap();
        (d, hear_left, hear_right, shown)
    })
    .await
    .unwrap();
    let (d, hear_left, hear_right, shown) = result;
    assert!(matches!(d, Distribution::Exact { paths: 2, .. }), "{d:?}");
    assert!((d.probability(&hear_left) - 0.85).abs() < 1e-12);
    assert!((d.probability(&hear_right) - 0.15).abs() < 1e-12);
    assert_eq!(shown["exact"], true);
    assert_eq!(shown["outcomes"][0]["outcome"], "HEAR_LEFT");
}

#[tokio::test]
async fn a_too_narrow_model_misses_samples_and_shows_its_own_outcomes() {
    let source = r#"
fn observation_func(_next_state: &State, action: Action, _rng: &mut Rng) -> Observation {
    // Always hears the tiger on the left when listening.
    match action {
        Action::Listen => Observation::HearLeft,
        _ => Observation::None,
    }
}
"#;
    let report = score(programs(), source, ModelKind::Observation)
        .await
        .report();
    let coverage = report.coverage.unwrap();
    assert!(coverage < 1.0 && coverage > 0.0, "{coverage}");
    assert!(!report.uncovered.is_empty());
    for u in &report.uncovered {
        assert_eq!(u.model_outcomes.len(), 1);
        assert!((u.model_outcomes[0].1 - 1.0).abs() < 1e-12);
    }
    // Exact, so the log-likelihood of the covered samples is known (every one has p = 1).
    assert_eq!(report.log_likelihood, Some(0.0));
}

#[tokio::test]
async fn a_continuous_draw_falls_back_to_sampling() {
    let source = r#"
fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    if action != Action::Listen {
        return Observation::None;
    }
    let correct = rng.uniform(0.0, 1.0) < 0.85;
    if (next_state.tiger_location == 0) == correct { Observation::HearLeft } else { Observation::HearRight }
}
"#;
    let report = score(programs(), source, ModelKind::Observation)
        .await
        .report();
    assert!(!report.exact);
    assert_eq!(report.log_likelihood, None);
    assert!(report.coverage.unwrap() > 0.9, "{report:?}");
}

#[tokio::test]
async fn a_second_build_of_the_same_source_comes_from_the_cache() {
    let domain = tiger();
    let source = format!("{}\n// cache test\n", support::oracle_source(&domain));
    let programs = programs();
    let first = programs
        .build(&domain.api, &source, &[ModelKind::Reward])
        .await
        .unwrap();
    assert!(first.program.is_ok());
    assert_eq!(first.source, "compiled");
    let second = programs
        .build(&domain.api, &source, &[ModelKind::Reward])
        .await
        .unwrap();
    assert_eq!(second.source, "memory");
    // A different kind set is a different artifact.
    let other = programs
        .build(&domain.api, &source, &[ModelKind::Initial])
        .await
        .unwrap();
    assert_eq!(other.source, "compiled");
}

/// A sampled call makes its draws in the guest, from pools of the host's random words (one
/// import call per pool, not one per draw): the draws are exactly those `rand` makes from the
/// host's generator with the same seed, across pool refills (a 64-bit word straddles two pools
/// here) and after a reseed.
#[tokio::test]
async fn sampled_draws_are_the_host_generators_across_pools_and_reseeds() {
    use rand::{Rng as _, SeedableRng};
    const SOURCE: &str = "
fn reward_func(_state: &State, _action: Action, _next_state: &State, rng: &mut Rng) -> (f64, bool) {
    let mut code = 0.0;
    for _ in 0..3 {
        let heads = rng.bernoulli(0.3);
        let face = rng.uniform_int(1, 6);
        let pick = rng.categorical(&[0.5, 0.0, 2.0, 1.5]);
        code = code * 2.0 + if heads { 1.0 } else { 0.0 };
        code = code * 6.0 + (face - 1) as f64;
        code = code * 4.0 + pick as f64;
    }
    (code + rng.uniform(0.0, 1.0), *rng.choice(&[false, true, true]))
}
";
    /// The same draws made by the host with `rand`, as before the guest drew them.
    fn expected(rng: &mut rand_chacha::ChaCha8Rng) -> (f64, bool) {
        let mut code = 0.0;
        for _ in 0..3 {
            let heads = weighted_choice(rng, &[1.0 - 0.3, 0.3]) == 1;
            let face = 1 + rng.random_range(0..6u32) as i64;
            let pick = weighted_choice(rng, &[0.5, 0.0, 2.0, 1.5]);
            code = code * 2.0 + if heads { 1.0 } else { 0.0 };
            code = code * 6.0 + (face - 1) as f64;
            code = code * 4.0 + pick as f64;
        }
        let uniform = 0.0 + (1.0 - 0.0) * rng.random::<f64>();
        (
            code + uniform,
            [false, true, true][rng.random_range(0..3u32) as usize],
        )
    }
    fn weighted_choice(rng: &mut rand_chacha::ChaCha8Rng, weights: &[f64]) -> usize {
        let total: f64 = weights.iter().sum();
        let mut target = rng.random::<f64>() * total;
        let mut last = 0;
        for (i, &w) in weights.iter().enumerate() {
            if w > 0.0 {
                last = i;
                if target < w {
                    return i;
                }
                target -= w;
            }
        }
        last
    }

    let domain = tiger();
    let built = programs()
        .build(&domain.api, SOURCE, &[ModelKind::Reward])
        .await
        .unwrap();
    let program = built.program.expect("the program builds");
    tokio::task::spawn_blocking(move || {
        // State {0}, LISTEN, State {0}.
        let condition = [0u8, 2, 0];
        let mut instance = program.instantiate(5).unwrap();
        let mut reference = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for seed in [None, Some(9), Some(5)] {
            if let Some(seed) = seed {
                instance.reseed(seed);
                reference = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            }
            for call in 0..20 {
                let out = instance.call(ModelKind::Reward.op(), &condition).unwrap();
                let got: (f64, bool) = guest_sdk::wire::decode(&out).unwrap();
                let want = expected(&mut reference);
                assert_eq!(
                    (got.0.to_bits(), got.1),
                    (want.0.to_bits(), want.1),
                    "call {call} after reseed {seed:?}: {got:?} vs {want:?}"
                );
            }
        }
    })
    .await
    .unwrap();
}
