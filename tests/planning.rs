//! Planning on a user's own domain without tuning (issue 16): the two test domains under
//! `tests/domains/` (`corridor`, a far docking reward behind noisy moves; `classic-tiger`, the
//! textbook Tiger with its −100 penalty), whose `domain.toml` has no `[planner]` table, played
//! with the default planner; the paper's planner shown blind in the corridor; and a session that
//! says what its planner saw and warns when it plans blind.

use std::path::PathBuf;
use std::sync::Arc;

use guest_sdk::ModelKind;
use pomdp_coder::app::episode::{self, EpisodeResult};
use pomdp_coder::domain::Domain;
use pomdp_coder::guest::sandbox::Program;
use pomdp_coder::logic::plan::{PlannerChoice, PlannerKind};
use pomdp_coder::logic::settings::{EpisodeSettings, Overrides, PlannerSettings};
use serde_json::{json, Value};

use crate::http::TestApp;
use crate::support::{self, programs};

fn test_domain_dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/domains")
        .join(name)
}

fn test_domain(name: &str) -> Domain {
    Domain::load(&test_domain_dir(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

async fn oracle(domain: &Domain) -> Arc<Program> {
    let source = support::oracle_source(domain);
    let built = programs()
        .build(&domain.api, &source, &ModelKind::ALL)
        .await
        .expect("the compiler itself works");
    built.program.unwrap_or_else(|f| {
        panic!(
            "{}: the oracle does not build: {}",
            domain.name(),
            f.diagnostics()
        )
    })
}

/// Episodes seeded 0..count, run in parallel.
async fn episodes(domain: &Domain, settings: EpisodeSettings, count: u64) -> Vec<EpisodeResult> {
    let program = oracle(domain).await;
    let runs: Vec<_> = (0..count)
        .map(|seed| {
            let (domain, program) = (domain.clone(), program.clone());
            tokio::task::spawn_blocking(move || {
                episode::run_episode(&domain, &program, &settings, seed)
                    .unwrap_or_else(|e| panic!("{} seed {seed}: {e}", domain.name()))
            })
        })
        .collect();
    let mut results = Vec::new();
    for run in runs {
        results.push(run.await.expect("episode thread"));
    }
    results
}

#[tokio::test]
async fn the_corridor_docks_with_the_default_planner_where_the_papers_planner_is_blind() {
    let domain = test_domain("corridor");
    assert!(domain.spec.planner.is_none(), "no [planner] table");
    let settings = domain.episode_settings(&Overrides::default()).unwrap();
    assert_eq!(settings.planner.kind(), PlannerKind::Lookahead);
    let results = episodes(&domain, settings, 6).await;
    for r in &results {
        assert!(
            r.success,
            "did not dock: {} steps, {:?}",
            r.steps,
            r.trajectory.iter().map(|s| &s.action).collect::<Vec<_>>()
        );
        // Docking is the last action, in the last cell.
        let last = r.trajectory.last().unwrap();
        assert_eq!(last.action, json!("DOCK"));
        assert_eq!(last.state["position"], 11);
        assert_eq!(r.blind_plans, 0, "the MDP's values reach the dock");
        assert!(r.steps <= 20, "{} steps", r.steps);
    }

    // The paper's planner, at its defaults: the dock is beyond every expansion, every plan is
    // blind, and the robot never docks.
    let paper = domain
        .episode_settings(&Overrides {
            planner: PlannerSettings {
                kind: Some(PlannerKind::BeliefSearch),
                ..PlannerSettings::default()
            },
            ..Overrides::default()
        })
        .unwrap();
    assert!(matches!(paper.planner, PlannerChoice::BeliefSearch(_)));
    let results = episodes(&domain, paper, 1).await;
    assert!(!results[0].success);
    assert_eq!(results[0].steps, domain.spec.max_steps);
    assert_eq!(results[0].blind_plans, results[0].steps);
}

/// Classic Tiger with the default planner: every door it opens is the one away from the side it
/// heard more often since the last opening, never on one hearing alone, and the mean discounted
/// return over 60 steps is well above what acting without listening would give (every opening
/// blind is worth −45 on average).
#[tokio::test]
async fn classic_tiger_listens_until_it_is_sure_and_opens_the_treasure_door() {
    let domain = test_domain("classic-tiger");
    assert!(domain.spec.planner.is_none(), "no [planner] table");
    let results = episodes(
        &domain,
        domain.episode_settings(&Overrides::default()).unwrap(),
        8,
    )
    .await;
    let mut openings = 0;
    for r in &results {
        assert_eq!(r.steps, 60);
        let mut net = 0i32; // HEAR_LEFT minus HEAR_RIGHT since the last opening
        for step in &r.trajectory {
            match step.action.as_str().unwrap() {
                "LISTEN" => {
                    net += if step.observation == json!("HEAR_LEFT") {
                        1
                    } else {
                        -1
                    }
                }
                door => {
                    openings += 1;
                    let away = if door == "OPEN_RIGHT" { net } else { -net };
                    assert!(away >= 2, "opened {door} after a net {net} of hearings");
                    net = 0;
                }
            }
        }
    }
    let mean = results.iter().map(|r| r.discounted_return).sum::<f64>() / results.len() as f64;
    eprintln!("classic-tiger: {openings} openings, mean discounted return {mean:.2}");
    assert!(openings >= 8 * 5, "it opens doors: {openings}");
    assert!(mean > 5.0, "mean discounted return {mean}");
}

fn registration(name: &str) -> Value {
    let dir = test_domain_dir(name);
    let read = |file: &str| std::fs::read_to_string(dir.join(file)).unwrap();
    json!({"domain_toml": read("domain.toml"), "api": read("api.rs"), "oracle": read("oracle.rs")})
}

/// A session on a registered domain without `[planner]`: the plan answer names the default
/// planner and what it saw (a reward within reach, a positive value, its depth). A session with
/// the paper's planner sees no reward, and warns after three blind steps, in the plan answer and
/// in the session.
#[tokio::test]
async fn a_session_says_what_its_planner_saw_and_warns_when_it_plans_blind() {
    let app = TestApp::start().await;
    let token = app.user("dora").await;
    let (status, body) = app
        .post(&token, "/v1/domains", registration("corridor"))
        .await;
    assert_eq!(status, 201, "{body}");
    let (_, shown) = app.get(&token, "/v1/domains/corridor").await;
    assert_eq!(shown["planner"], Value::Null);
    assert_eq!(shown["default_planner"]["kind"], "lookahead");

    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "corridor", "world": {"seed": 2}, "seed": 2}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    assert_eq!(session["settings"]["planner"]["kind"], "lookahead");
    let id = session["id"].as_str().unwrap().to_string();
    let (status, plan) = app
        .post(&token, &format!("/v1/sessions/{id}/plan"), json!({}))
        .await;
    assert_eq!(status, 200, "{plan}");
    assert_eq!(plan["planner"], "lookahead");
    assert_eq!(plan["action"], "RIGHT", "{plan}");
    assert_eq!(plan["reward_in_reach"], true, "{plan}");
    assert_eq!(plan["rewards_seen"], json!([0.0, 1.0]), "{plan}");
    let value = plan["value"].as_f64().unwrap();
    assert!(value > 0.0 && value < 1.0, "{plan}");
    assert!(plan["depth"].as_u64().unwrap() >= 1, "{plan}");
    assert_eq!(plan["blind_steps"], 0);
    assert!(plan["warning"].is_null());

    let (status, blind) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "corridor", "world": {"seed": 2}, "seed": 2,
                   "planner": {"kind": "belief_search", "expansions": 200}}),
        )
        .await;
    assert_eq!(status, 201, "{blind}");
    let id = blind["id"].as_str().unwrap().to_string();
    for k in 0..4 {
        let (status, plan) = app
            .post(&token, &format!("/v1/sessions/{id}/plan"), json!({}))
            .await;
        assert_eq!(status, 200, "{plan}");
        assert_eq!(plan["planner"], "belief_search");
        assert_eq!(plan["reward_in_reach"], false, "{plan}");
        assert_eq!(plan["rewards_seen"], json!([0.0, 0.0]), "{plan}");
        assert_eq!(plan["blind_steps"], k + 1, "{plan}");
        assert_eq!(plan["warning"].is_string(), k + 1 >= 3, "{plan}");
        let (status, step) = app
            .post(
                &token,
                &format!("/v1/sessions/{id}/step"),
                json!({"action": plan["action"]}),
            )
            .await;
        assert_eq!(status, 200, "{step}");
    }
    let (_, view) = app.get(&token, &format!("/v1/sessions/{id}")).await;
    assert_eq!(view["planning"]["blind_steps"], 4, "{view}");
    let warning = view["planning"]["warning"].as_str().expect("a warning");
    assert!(warning.contains("no reward within reach"), "{warning}");

    // The blind run is kept with the steps: a restarted server says the same.
    let app = app.restart().await;
    let (_, view) = app.get(&token, &format!("/v1/sessions/{id}")).await;
    assert_eq!(view["planning"]["blind_steps"], 4, "{view}");
}

/// The command line runs a domain folder without `[planner]` (it used to refuse it: "missing
/// field `planner`"), and `--planner lookahead` plans a built-in domain with the default planner.
#[test]
fn the_episode_command_plays_a_domain_without_a_planner_table() {
    let config = support::config();
    let out = support::cli(&config.data_dir)
        .arg("episode")
        .arg("--domain-dir")
        .arg(test_domain_dir("corridor"))
        .args(["--episodes", "2", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let value: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(value["success_rate"], 1.0, "{value}");
    for e in value["episodes"].as_array().unwrap() {
        assert_eq!(e["blind_plans"], 0, "{e}");
    }

    let out = support::cli(&config.data_dir)
        .args(["episode", "--domain", "tiger", "--planner", "lookahead"])
        .args(["--episodes", "3", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let value: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(value["success_rate"], 1.0, "{value}");
}
