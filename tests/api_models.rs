//! Programs, model sets and learning runs over the REST API, on the real server. The learning run
//! uses the scripted proposer: hand-written replies (`prompts/scripted/tiger.txt`), labelled so.

use std::time::Duration;

use serde_json::{json, Value};

use crate::http::{play, TestApp};
use crate::support;

fn oracle() -> String {
    support::oracle_source(&support::tiger())
}

#[tokio::test]
async fn a_submitted_program_is_scored_stored_and_answers_its_distribution() {
    let app = TestApp::start().await;
    let token = app.user("ivy").await;
    let (status, program) = app
        .post(
            &token,
            "/v1/programs",
            json!({"domain": "tiger", "kind": "observation", "source": oracle()}),
        )
        .await;
    assert_eq!(status, 201, "{program}");
    assert_eq!(program["outcome"], "ok");
    assert_eq!(program["report"]["coverage"], 1.0);
    let id = program["id"].as_str().unwrap();

    let (status, d) = app
        .post(
            &token,
            &format!("/v1/programs/{id}/distribution"),
            json!({"condition": {"next_state": {"tiger_location": 0}, "action": "LISTEN"}}),
        )
        .await;
    assert_eq!(status, 200, "{d}");
    assert_eq!(d["exact"], true);
    let left = d["outcomes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["outcome"] == "HEAR_LEFT")
        .unwrap();
    assert!(
        (left["probability"].as_f64().unwrap() - 0.85).abs() < 1e-9,
        "{d}"
    );
    let (status, bad) = app
        .post(
            &token,
            &format!("/v1/programs/{id}/distribution"),
            json!({"condition": {"state": 1}}),
        )
        .await;
    assert_eq!(
        (status.as_u16(), bad["field"].as_str()),
        (422, Some("condition")),
        "{bad}"
    );

    // A rejected program is a stored result; source of the wrong kind is refused outright.
    let (status, rejected) = app
        .post(&token, "/v1/programs", json!({"domain": "tiger", "kind": "observation", "source": "fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation { unsafe { std::mem::zeroed() } }"}))
        .await;
    assert_eq!(status, 201);
    assert_eq!(rejected["outcome"], "rejected", "{rejected}");
    let before = app.checksum().await;
    let (status, wrong) = app
        .post(&token, "/v1/programs", json!({"domain": "tiger", "kind": "reward", "source": oracle().replace("fn reward_func", "fn not_reward")}))
        .await;
    assert_eq!(
        (status.as_u16(), wrong["field"].as_str()),
        (422, Some("source")),
        "{wrong}"
    );
    let (status, _) = app
        .post(
            &token,
            "/v1/programs",
            json!({"domain": "tiger", "kind": "dynamics", "source": oracle()}),
        )
        .await;
    assert_eq!(status, 422);
    assert_eq!(app.checksum().await, before);

    let other = app.user("jack").await;
    let (status, _) = app.get(&other, &format!("/v1/programs/{id}")).await;
    assert_eq!(status, 404);
    let (status, shown) = app.get(&token, &format!("/v1/programs/{id}")).await;
    assert_eq!(status, 200);
    assert_eq!(shown["source"], oracle());
}

/// `POST /v1/programs` reads the source as an LLM's reply is read: the same LLM-style source
/// that `coverage --program` takes (an `impl` on an API type, a restated type) builds and
/// scores, the report says what reading changed, and the stored source is the one that built.
#[tokio::test]
async fn a_submitted_program_is_read_as_a_reply_is_and_reports_the_rewrite() {
    let app = TestApp::start().await;
    let token = app.user("ivy").await;
    let (status, program) = app
        .post(
            &token,
            "/v1/programs",
            json!({"domain": "tiger", "kind": "observation", "source": support::LLM_STYLE_TIGER_OBSERVATION}),
        )
        .await;
    assert_eq!(status, 201, "{program}");
    assert_eq!(program["outcome"], "ok", "{program}");
    assert_eq!(program["report"]["coverage"], 1.0, "{program}");
    let reading = &program["report"]["reading"];
    assert!(
        support::reading_has(reading, "rewrote", "impl State"),
        "{program}"
    );
    assert!(
        support::reading_has(reading, "dropped", "struct State"),
        "{program}"
    );
    let id = program["id"].as_str().unwrap();
    let (_, shown) = app.get(&token, &format!("/v1/programs/{id}")).await;
    let source = shown["source"].as_str().unwrap();
    assert!(!source.contains("pub struct State"), "{source}");
    assert!(!source.contains("```"), "{source}");

    // Prose with no code is refused, and stores nothing.
    let before = app.checksum().await;
    let (status, refused) = app
        .post(
            &token,
            "/v1/programs",
            json!({"domain": "tiger", "kind": "observation", "source": "I would listen first."}),
        )
        .await;
    assert_eq!(
        (status.as_u16(), refused["field"].as_str()),
        (422, Some("source")),
        "{refused}"
    );
    assert_eq!(app.checksum().await, before);
}

#[tokio::test]
async fn a_model_set_assembled_from_a_program_plans_a_session() {
    let app = TestApp::start().await;
    let token = app.user("kim").await;
    let (_, program) = app
        .post(
            &token,
            "/v1/programs",
            json!({"domain": "tiger", "kind": "observation", "source": oracle()}),
        )
        .await;
    let (status, set) = app
        .post(
            &token,
            "/v1/model-sets",
            json!({"domain": "tiger", "programs": {"observation": program["id"]}}),
        )
        .await;
    assert_eq!(status, 201, "{set}");
    let set_id = set["id"].as_str().unwrap().to_string();
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "models": set_id, "world": {"seed": 3}, "particles": 300}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    assert_eq!(session["models"], set_id.as_str());
    let steps = play(&app, &token, session["id"].as_str().unwrap()).await;
    assert_eq!(steps.last().unwrap()["done"], true);
    // Someone else's model set is unknown to a session.
    let other = app.user("lee").await;
    let (status, body) = app
        .post(
            &other,
            "/v1/sessions",
            json!({"domain": "tiger", "models": set_id}),
        )
        .await;
    assert_eq!(
        (status.as_u16(), body["field"].as_str()),
        (422, Some("models")),
        "{body}"
    );
}

#[tokio::test]
async fn a_learning_run_started_over_http_finishes_with_a_model_set_a_session_can_use() {
    let app = TestApp::start().await;
    let token = app.user("max").await;
    let (status, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    assert_eq!(status, 201);
    let script =
        std::fs::read_to_string(support::project_dir().join("prompts/scripted/tiger.txt")).unwrap();
    let (status, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": dataset["id"], "kinds": ["observation"], "proposer": {"scripted": script}, "budget": 3}),
        )
        .await;
    assert_eq!(status, 201, "{run}");
    let id = run["id"].as_str().unwrap().to_string();
    assert_eq!(run["proposer_label"], "hand-written (scripted)");

    // Progress as server-sent events: the first is the run's status.
    let events = app
        .client
        .get(format!("{}/v1/learning-runs/{id}/events", app.base))
        .bearer_auth(&token)
        .send()
        .await
        .unwrap();
    assert_eq!(events.status(), 200);
    assert!(events.headers()["content-type"]
        .to_str()
        .unwrap()
        .starts_with("text/event-stream"));

    let mut summary = Value::Null;
    for _ in 0..600 {
        let (_, s) = app.get(&token, &format!("/v1/learning-runs/{id}")).await;
        if s["state"] != "queued" && s["state"] != "running" {
            summary = s;
            break;
        }
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    assert_eq!(summary["state"], "succeeded", "{summary}");
    assert_eq!(
        summary["kinds"]["observation"]["coverage"], 1.0,
        "{summary}"
    );
    let body = events.text().await.unwrap();
    assert!(body.starts_with("event: status"), "{body}");
    assert!(body.contains("event: node"), "{body}");

    let (_, nodes) = app
        .get(&token, &format!("/v1/learning-runs/{id}/nodes"))
        .await;
    assert!(!nodes["nodes"].as_array().unwrap().is_empty());
    let (_, exchanges) = app
        .get(&token, &format!("/v1/learning-runs/{id}/exchanges"))
        .await;
    assert!(!exchanges["exchanges"].as_array().unwrap().is_empty());
    let set_id = summary["model_set_id"].as_str().unwrap().to_string();
    let (status, set) = app.get(&token, &format!("/v1/model-sets/{set_id}")).await;
    assert_eq!(status, 200, "{set}");
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "models": set_id, "world": {"seed": 5}, "particles": 300}),
        )
        .await;
    assert_eq!(status, 201, "{session}");

    let other = app.user("ned").await;
    for path in [
        format!("/v1/learning-runs/{id}"),
        format!("/v1/learning-runs/{id}/nodes"),
        format!("/v1/model-sets/{set_id}"),
    ] {
        let (status, _) = app.get(&other, &path).await;
        assert_eq!(status, 404, "{path}");
    }
    let (status, _) = app
        .post(&other, &format!("/v1/learning-runs/{id}/cancel"), json!({}))
        .await;
    assert_eq!(status, 404);
    // A finished run cannot be cancelled.
    let (status, _) = app
        .post(&token, &format!("/v1/learning-runs/{id}/cancel"), json!({}))
        .await;
    assert_eq!(status, 409);
    // Without an LLM configured, an openai run is refused.
    let (status, body) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": dataset["id"], "proposer": "openai"}),
        )
        .await;
    assert_eq!(status, 422, "{body}");
}
