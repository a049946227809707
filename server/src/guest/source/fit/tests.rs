//! Sites found, numbered in source order, tagged and written back.

use super::*;

const PROGRAM: &str = r#"const ACCURACY: f64 = 0.7;
const SHARED: f64 = 0.4;
const TABLE: [f64; 3] = [0.5, 0.25, 0.25];

fn helper(rng: &mut Rng, p: f64) -> bool {
    rng.bernoulli(p)
}

fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    let a = rng.bernoulli(1.0 - 0.15);
    let b = rng.categorical(&[0.2, 0.8]);
    let c = rng.categorical(&[0.25; 4]);
    let d = rng.bernoulli(ACCURACY) || rng.bernoulli(ACCURACY);
    let e = rng.bernoulli(SHARED) && SHARED > 0.1;
    let f = rng.categorical(&TABLE);
    let g = rng.categorical(&vec![0.1, 0.9]);
    let h = helper(rng, 0.3);
    let i = rng.bernoulli(1.0);
    Observation::default()
}
"#;

/// A site as the tests compare it: number, draw, line, weights, constant.
type Summary<'a> = (u32, DrawMethod, usize, Vec<f64>, Option<&'a str>);

#[test]
fn sites_are_found_in_source_order_with_their_numbers() {
    let found = find_sites(PROGRAM).unwrap();
    let summary: Vec<Summary> = found
        .sites
        .iter()
        .map(|s| {
            (
                s.number,
                s.method,
                s.line,
                s.weights.clone(),
                s.constant.as_deref(),
            )
        })
        .collect();
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
    assert_eq!(summary.len(), 6, "{summary:#?}");
    assert_eq!((summary[0].2, summary[0].4), (1, Some("ACCURACY")));
    assert!(close(&summary[0].3, &[0.3, 0.7]));
    assert_eq!((summary[1].2, summary[1].4), (3, Some("TABLE")));
    assert_eq!(summary[2].1, DrawMethod::Bernoulli);
    assert!(close(&summary[2].3, &[0.15, 0.85]));
    assert_eq!(summary[3].3, vec![0.2, 0.8]);
    assert_eq!(summary[4].3, vec![0.25; 4]);
    assert_eq!(summary[5].3, vec![0.1, 0.9]);
    // ACCURACY's two draws are one site.
    assert_eq!(found.sites[0].draws.len(), 2);
    let reasons: Vec<(usize, &str)> = found
        .unfittable
        .iter()
        .map(|u| (u.line, u.reason.as_str()))
        .collect();
    assert_eq!(reasons.len(), 3, "{reasons:#?}");
    assert_eq!(reasons[0].0, 6);
    assert!(reasons[0].1.contains("`p` is a variable"));
    assert!(reasons[1]
        .1
        .contains("`SHARED` is also used outside a draw"));
    assert!(reasons[2].1.contains("single possible alternative"));
}

#[test]
fn the_tagged_build_names_each_draws_site_and_keeps_its_lines() {
    let found = find_sites(PROGRAM).unwrap();
    let tagged = found.tagged(PROGRAM);
    assert_eq!(tagged.lines().count(), PROGRAM.lines().count());
    assert!(tagged.contains("let a = rng.__fit_bernoulli(2, 1.0 - 0.15);"));
    assert!(tagged.contains("rng.__fit_bernoulli(0, ACCURACY) || rng.__fit_bernoulli(0, ACCURACY)"));
    assert!(tagged.contains("rng.__fit_categorical(1, &TABLE)"));
    assert!(tagged.contains("rng.__fit_categorical(5, &vec![0.1, 0.9])"));
    assert!(
        tagged.contains("rng.bernoulli(p)"),
        "a computed draw is left alone"
    );
    assert_eq!(find_sites(&tagged).unwrap().sites.len(), 0);
}

#[test]
fn fitted_numbers_are_written_back_and_nothing_else_changes() {
    let found = find_sites(PROGRAM).unwrap();
    let values = vec![
        (0, vec![0.1, 0.9]),
        (1, vec![0.6, 0.3, 0.1]),
        (2, vec![0.4, 0.6]),
        (4, vec![0.1, 0.2, 0.3, 0.4]),
        (5, vec![0.123456, 0.876544]),
    ];
    let written = found.written(PROGRAM, &values, 4);
    assert!(written.starts_with("const ACCURACY: f64 = 0.9;\n"));
    assert!(written.contains("const TABLE: [f64; 3] = [0.6, 0.3, 0.1];"));
    assert!(written.contains("let a = rng.bernoulli(0.6);"));
    assert!(
        written.contains("rng.categorical(&[0.2, 0.8])"),
        "site 3 not asked"
    );
    assert!(written.contains("rng.categorical(&[0.1, 0.2, 0.3, 0.4])"));
    assert!(written.contains("rng.categorical(&vec![0.1235, 0.8765])"));
    // The write-back is found again, at the same places, with the new numbers.
    let again = find_sites(&written).unwrap();
    assert_eq!(again.sites.len(), found.sites.len());
    assert_eq!(again.sites[4].weights, vec![0.1, 0.2, 0.3, 0.4]);
    assert_eq!(literal(0.5, 4), "0.5");
    assert_eq!(literal(1.0, 4), "1.0");
    assert_eq!(literal(0.000_04, 4), "0.0");
}
