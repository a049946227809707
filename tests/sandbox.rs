//! Good programs through the real compile and run path: coverage, exact distributions, caching.

use guest_sdk::ModelKind;
use pomdp_coder::coverage::Distribution;
use pomdp_coder::dataset;
use pomdp_coder::evaluate::{self, Effort};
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
    let codec = programs.codec(&domain).await.unwrap();
    let built = programs
        .build(
            &domain,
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
        let d = evaluate::distribution(&mut instance, ModelKind::Observation, &condition, effort)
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
        .build(&domain, &source, &[ModelKind::Reward])
        .await
        .unwrap();
    assert!(first.program.is_ok());
    assert_eq!(first.source, "compiled");
    let second = programs
        .build(&domain, &source, &[ModelKind::Reward])
        .await
        .unwrap();
    assert_eq!(second.source, "memory");
    // A different kind set is a different artifact.
    let other = programs
        .build(&domain, &source, &[ModelKind::Initial])
        .await
        .unwrap();
    assert_eq!(other.source, "compiled");
}
