//! The Gymnasium bridge (`clients/python/pomdp-coder-gym`) against a real server and the real
//! `minigrid` engine: the package's own tests (pytest, in the tests' Python environment) run
//! against one server started here, and the routes it stands on (`/v1/simulate/*`, a session's
//! `world.models`) are checked against the OpenAPI document.

use reqwest::StatusCode;
use serde_json::json;

use crate::http::TestApp;

/// The package's tests: the five MiniGrid domains checked against the engine (coverage 1.0 of
/// the oracle's four kinds, finite evidence, and the mismatches of a wrong adapter found), the
/// oracle's planner in the engine beside the server's world, a tabular model learned from the
/// engine planning in it, and `ModelEnv` (Gymnasium's checker, the same episodes as a session's
/// world for the same seeds).
#[tokio::test]
async fn the_gym_package_meets_the_real_minigrid_engine() {
    let python = crate::support::python_with_clients();
    let app = TestApp::start().await;
    let token = app.user("gym").await;
    let tests = crate::support::project_dir().join("clients/python/pomdp-coder-gym/tests");
    let out = tokio::process::Command::new(&python)
        .args([
            "-m",
            "pytest",
            "-q",
            "-x",
            "-p",
            "no:cacheprovider",
            "--durations=5",
        ])
        .arg(&tests)
        .env("POMDP_CODER_URL", &app.base)
        .env("POMDP_CODER_TOKEN", &token)
        .output()
        .await
        .expect("pytest runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{stdout}");
}

/// A reset seeded s draws the initial state of a session's world seeded s; a step from a state
/// is what that world's step draws; values that are no state or action of the domain, and model
/// sets that are not the caller's, are refused with the field named.
#[tokio::test]
async fn the_simulation_draws_what_a_sessions_world_draws() {
    let app = TestApp::start().await;
    let token = app.user("simulator").await;
    let (status, reset) = app
        .post(
            &token,
            "/v1/simulate/reset",
            json!({"domain": "tiger", "seed": 7}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{reset}");
    assert_eq!(reset["observed_with"], "OPEN_LEFT");
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "world": {"seed": 7}, "seed": 1}),
        )
        .await;
    assert_eq!(status, StatusCode::CREATED, "{session}");
    assert_eq!(session["world"], json!({"seed": 7, "models": "oracle"}));
    let mut state = reset["state"].clone();
    for k in 0..4 {
        let (status, step) = app
            .post(
                &token,
                "/v1/simulate/step",
                json!({"domain": "tiger", "seed": 7, "step": k, "state": state, "action": "LISTEN"}),
            )
            .await;
        assert_eq!(status, StatusCode::OK, "{step}");
        let (_, world) = app
            .post(
                &token,
                &format!("/v1/sessions/{}/step", session["id"].as_str().unwrap()),
                json!({"action": "LISTEN"}),
            )
            .await;
        assert_eq!(step["observation"], world["observation"], "step {k}");
        assert_eq!(step["reward"], world["reward"]);
        state = step["next_state"].clone();
    }
    for (body, field) in [
        (
            json!({"domain": "tiger", "seed": 1, "step": 0, "state": {"tiger": 9}, "action": "LISTEN"}),
            "state",
        ),
        (
            json!({"domain": "tiger", "seed": 1, "step": 0, "state": state, "action": "SING"}),
            "action",
        ),
        (
            json!({"domain": "tiger", "models": "no-such-set", "seed": 1, "step": 0, "state": state, "action": "LISTEN"}),
            "models",
        ),
    ] {
        let (status, error) = app.post(&token, "/v1/simulate/step", body).await;
        assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{error}");
        assert_eq!(error["field"], field, "{error}");
    }
    let (status, error) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "world": {"seed": 1, "models": "no-such-set"}}),
        )
        .await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{error}");
    assert_eq!(error["field"], "world.models", "{error}");
    let (status, domain) = app.get(&token, "/v1/domains/tiger").await;
    assert_eq!(status, StatusCode::OK);
    assert!(domain["oracle"]
        .as_str()
        .is_some_and(|s| s.contains("fn transition_func")));
}
