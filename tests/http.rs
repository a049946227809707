//! The REST service: the real server on a random port against a real SQLite file, spoken to over
//! HTTP. `TestApp` starts it in this process; `ChildServer` runs the real binary (for SIGKILL).

use std::path::PathBuf;
use std::time::Duration;

use pomdp_coder::edge::config::{Config, Rate};
use pomdp_coder::edge::http::{Application, Options};
use pomdp_coder::store::{Db, Store};
use reqwest::StatusCode;
use serde_json::{json, Value};
use sha2::{Digest, Sha256};

use crate::support;

/// The service, started in this process.
pub struct TestApp {
    pub base: String,
    pub config: Config,
    pub store: Store,
    pub client: reqwest::Client,
    server: tokio::task::JoinHandle<anyhow::Result<()>>,
}

impl TestApp {
    pub async fn start() -> TestApp {
        TestApp::start_with(support::config()).await
    }

    pub async fn start_with(config: Config) -> TestApp {
        TestApp::start_with_options(config, Options::default()).await
    }

    pub async fn start_with_options(config: Config, options: Options) -> TestApp {
        let app = Application::build(config.clone(), "127.0.0.1:0", options)
            .await
            .expect("the application builds");
        let base = format!("http://{}", app.local_addr().unwrap());
        let server = tokio::spawn(app.run());
        let store = config.open_store().await.unwrap();
        TestApp {
            base,
            config,
            store,
            client: reqwest::Client::new(),
            server,
        }
    }

    /// Stops this server and starts another on the same data folder.
    pub async fn restart(self) -> TestApp {
        self.server.abort();
        let _ = self.server.await;
        TestApp::start_with(self.config).await
    }

    /// A new user's token.
    pub async fn user(&self, name: &str) -> String {
        self.store.create_user(name, false).await.unwrap().1
    }

    pub async fn call(
        &self,
        method: &str,
        token: &str,
        path: &str,
        body: Option<Value>,
    ) -> (StatusCode, Value) {
        let mut request = self
            .client
            .request(method.parse().unwrap(), format!("{}{path}", self.base))
            .bearer_auth(token);
        if let Some(body) = body {
            request = request.json(&body);
        }
        let response = request.send().await.expect("the server answers");
        let (status, value) = crate::contract::checked(method, path, response).await;
        (StatusCode::from_u16(status).unwrap(), value)
    }

    pub async fn post(&self, token: &str, path: &str, body: Value) -> (StatusCode, Value) {
        self.call("POST", token, path, Some(body)).await
    }

    pub async fn get(&self, token: &str, path: &str) -> (StatusCode, Value) {
        self.call("GET", token, path, None).await
    }

    pub async fn delete(&self, token: &str, path: &str) -> (StatusCode, Value) {
        self.call("DELETE", token, path, None).await
    }

    /// A raw request with `body` bytes and a JSON content type.
    pub async fn raw(&self, token: &str, path: &str, body: Vec<u8>) -> (StatusCode, Value) {
        let response = self
            .client
            .post(format!("{}{path}", self.base))
            .bearer_auth(token)
            .header("content-type", "application/json")
            .body(body)
            .send()
            .await
            .unwrap();
        let (status, value) = crate::contract::checked("POST", path, response).await;
        (StatusCode::from_u16(status).unwrap(), value)
    }

    /// A hash of every row of every table: equal before and after means nothing was written.
    pub async fn checksum(&self) -> String {
        let mut hasher = Sha256::new();
        match self.store.db() {
            Db::Sqlite(pool) => {
                let tables: Vec<(String,)> = sqlx::query_as(
                    "SELECT name FROM sqlite_master WHERE type = 'table' \
                     AND name NOT LIKE '\\_sqlx%' ESCAPE '\\' ORDER BY name",
                )
                .fetch_all(pool)
                .await
                .unwrap();
                for (table,) in tables {
                    let columns: Vec<(String,)> =
                        sqlx::query_as(&format!("SELECT name FROM pragma_table_info('{table}')"))
                            .fetch_all(pool)
                            .await
                            .unwrap();
                    let row = columns
                        .iter()
                        .map(|(c,)| format!("quote(\"{c}\")"))
                        .collect::<Vec<_>>()
                        .join(" || ',' || ");
                    let rows: Vec<(String,)> =
                        sqlx::query_as(&format!("SELECT {row} FROM \"{table}\" ORDER BY rowid"))
                            .fetch_all(pool)
                            .await
                            .unwrap();
                    hasher.update(table.as_bytes());
                    for (r,) in rows {
                        hasher.update(r.as_bytes());
                    }
                }
            }
            Db::Postgres(pool) => {
                let tables: Vec<(String,)> = sqlx::query_as(
                    "SELECT table_name::text FROM information_schema.tables \
                     WHERE table_schema = 'public' AND table_name NOT LIKE '\\_sqlx%' \
                     ORDER BY table_name",
                )
                .fetch_all(pool)
                .await
                .unwrap();
                for (table,) in tables {
                    // A row as its text, in the order of that text (PostgreSQL has no rowid).
                    let rows: Vec<(String,)> = sqlx::query_as(&format!(
                        "SELECT t::text FROM \"{table}\" t ORDER BY t::text"
                    ))
                    .fetch_all(pool)
                    .await
                    .unwrap();
                    hasher.update(table.as_bytes());
                    for (r,) in rows {
                        hasher.update(r.as_bytes());
                    }
                }
            }
        }
        hex::encode(hasher.finalize())
    }
}

/// Plays a Tiger session to its end the way the README's curl walkthrough does: plan, step the
/// planned action, until done. Returns the steps' answers.
pub async fn play(app: &TestApp, token: &str, id: &str) -> Vec<Value> {
    let mut steps = Vec::new();
    for _ in 0..40 {
        let (status, plan) = app
            .post(token, &format!("/v1/sessions/{id}/plan"), json!({}))
            .await;
        assert_eq!(status, 200, "{plan}");
        let (status, step) = app
            .post(
                token,
                &format!("/v1/sessions/{id}/step"),
                json!({"action": plan["action"]}),
            )
            .await;
        assert_eq!(status, 200, "{step}");
        let ended = step["ended"] == true;
        steps.push(step);
        if ended {
            return steps;
        }
    }
    panic!("the session did not end in 40 steps");
}

#[tokio::test]
async fn the_server_answers_its_health_check_and_names_routes_in_its_openapi_document() {
    let app = TestApp::start().await;
    let (status, body) = app.get("", "/healthz").await;
    assert_eq!(status, 200);
    assert_eq!(body["status"], "ok");
    let (status, doc) = app.get("", "/v1/openapi.json").await;
    assert_eq!(status, 200);
    for path in [
        "/v1/sessions",
        "/v1/sessions/{id}/plan",
        "/v1/sessions/{id}/step",
        "/v1/datasets",
        "/v1/domains/{name}",
    ] {
        assert!(
            doc["paths"][path].is_object(),
            "{path} missing from the OpenAPI document"
        );
    }
    // Unknown routes answer in the error shape too.
    let (status, body) = app.get("", "/v1/nothing-here").await;
    assert_eq!(status, 404);
    assert_eq!(body["code"], "not_found");
}

#[tokio::test]
async fn the_readme_walkthrough_plays_a_tiger_episode_to_done_with_a_reward() {
    let app = TestApp::start().await;
    // As the README does it: the token comes from the command line.
    let out = support::cli_on(&app.config)
        .args(["admin", "create-user", "alice"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let token = String::from_utf8(out.stdout).unwrap().trim().to_string();
    assert!(token.starts_with("pc_"));

    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "models": "oracle", "world": {"seed": 1}}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let id = session["id"].as_str().unwrap().to_string();
    let steps = play(&app, &token, &id).await;
    let last = steps.last().unwrap();
    assert_eq!(last["done"], true, "{last}");
    assert!(last["reward"].is_number(), "{last}");
    // Every step before the last was a LISTEN with an observation and an updated belief.
    for step in &steps[..steps.len() - 1] {
        assert!(
            step["observation"] == "HEAR_LEFT" || step["observation"] == "HEAR_RIGHT",
            "{step}"
        );
        assert_eq!(step["filter"]["method"], "weighted");
    }
    let (status, shown) = app.get(&token, &format!("/v1/sessions/{id}")).await;
    assert_eq!(status, 200);
    assert_eq!(shown["history"].as_array().unwrap().len(), steps.len());
    assert!(shown["belief"]["picture"]
        .as_str()
        .unwrap()
        .contains("tiger"));
    // An ended session takes no more steps.
    let (status, body) = app
        .post(
            &token,
            &format!("/v1/sessions/{id}/step"),
            json!({"action": "LISTEN"}),
        )
        .await;
    assert_eq!(status, 409, "{body}");
}

#[tokio::test]
async fn a_listen_that_hears_left_puts_085_on_tiger_left_exactly() {
    let app = TestApp::start().await;
    let token = app.user("bob").await;
    // No world: the caller says what it heard.
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "seed": 5}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let id = session["id"].as_str().unwrap();
    let (status, step) = app
        .post(
            &token,
            &format!("/v1/sessions/{id}/step"),
            json!({"action": "LISTEN", "observation": "HEAR_LEFT"}),
        )
        .await;
    assert_eq!(status, 200, "{step}");
    let top = &step["belief"]["top"];
    let left = top
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["state"]["tiger_location"] == 0)
        .expect("tiger-left in the belief");
    // The prior is 3000 particles from the initial model; the update weights them exactly.
    let prior_left = session["belief"]["top"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["state"]["tiger_location"] == 0)
        .unwrap()["probability"]
        .as_f64()
        .unwrap();
    let expected = 0.85 * prior_left / (0.85 * prior_left + 0.15 * (1.0 - prior_left));
    let got = left["probability"].as_f64().unwrap();
    assert!(
        (got - expected).abs() < 0.03,
        "P(left) = {got}, expected {expected} (prior {prior_left})"
    );
    assert_eq!(step["filter"]["method"], "weighted");
}

#[tokio::test]
async fn users_cannot_see_or_touch_each_others_resources_and_strangers_get_401() {
    let app = TestApp::start().await;
    let alice = app.user("alice").await;
    let bob = app.user("bob").await;
    let (status, session) = app
        .post(
            &alice,
            "/v1/sessions",
            json!({"domain": "tiger", "world": {"seed": 2}}),
        )
        .await;
    assert_eq!(status, 201);
    let sid = session["id"].as_str().unwrap().to_string();
    let (status, dataset) = app
        .post(
            &alice,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    assert_eq!(status, 201, "{dataset}");
    assert_eq!(dataset["episodes"], 10);
    let did = dataset["id"].as_str().unwrap().to_string();

    let before = app.checksum().await;
    for (method, path, body) in [
        ("GET", format!("/v1/sessions/{sid}"), None),
        ("POST", format!("/v1/sessions/{sid}/plan"), Some(json!({}))),
        (
            "POST",
            format!("/v1/sessions/{sid}/step"),
            Some(json!({"action": "LISTEN"})),
        ),
        ("GET", format!("/v1/sessions/{sid}/belief"), None),
        ("DELETE", format!("/v1/sessions/{sid}"), None),
        ("GET", format!("/v1/datasets/{did}"), None),
        (
            "POST",
            format!("/v1/datasets/{did}/episodes"),
            Some(json!({"episodes": []})),
        ),
        ("DELETE", format!("/v1/datasets/{did}"), None),
    ] {
        let (status, body) = app.call(method, &bob, &path, body).await;
        assert_eq!(status, 404, "{method} {path}: {body}");
        assert_eq!(body["code"], "not_found");
    }
    let (_, listed) = app.get(&bob, "/v1/sessions").await;
    assert_eq!(listed["sessions"].as_array().unwrap().len(), 0);
    let (_, listed) = app.get(&bob, "/v1/datasets").await;
    assert_eq!(listed["datasets"].as_array().unwrap().len(), 0);

    for token in ["", "pc_not-a-token"] {
        let (status, body) = app.get(token, "/v1/sessions").await;
        assert_eq!(status, 401, "{body}");
        assert_eq!(body["code"], "unauthorized");
    }
    let response = app
        .client
        .get(format!("{}/v1/domains", app.base))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 401);
    // Non-admins cannot list users.
    let (status, _) = app.get(&bob, "/v1/admin/users").await;
    assert_eq!(status, 403);
    assert_eq!(
        app.checksum().await,
        before,
        "a refused request changed stored data"
    );
    // Alice still has all of hers.
    let (status, _) = app.get(&alice, &format!("/v1/sessions/{sid}")).await;
    assert_eq!(status, 200);
}

#[tokio::test]
async fn bad_requests_get_the_right_4xx_and_change_nothing() {
    let mut config = support::config();
    config.service.max_body_bytes = 64 << 10;
    let app = TestApp::start_with(config).await;
    let token = app.user("carol").await;
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "world": {"seed": 3}}),
        )
        .await;
    assert_eq!(status, 201);
    let sid = session["id"].as_str().unwrap().to_string();
    let (_, free) = app
        .post(&token, "/v1/sessions", json!({"domain": "tiger"}))
        .await;
    let free = free["id"].as_str().unwrap().to_string();
    let (status, dataset) = app
        .post(&token, "/v1/datasets", json!({"domain": "tiger"}))
        .await;
    assert_eq!(status, 201);
    let did = dataset["id"].as_str().unwrap().to_string();
    let demo_step = json!({"state": {"tiger_location": 0}, "action": "LISTEN", "observation": "HEAR_LEFT", "reward": 0.0, "done": false, "next_state": {"tiger_location": 0}});

    let before = app.checksum().await;
    let cases: Vec<(&str, String, Value, u16, &str)> = vec![
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": 5}),
            422,
            "invalid_body",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "no-such-domain"}),
            404,
            "unknown_domain",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "../../etc"}),
            404,
            "unknown_domain",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "tiger", "particles": -5}),
            422,
            "invalid_body",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "tiger", "particles": 0}),
            422,
            "invalid_field",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "tiger", "particles": 1_000_000_000u64}),
            422,
            "invalid_field",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "tiger", "planner": {"expansions": 10_000_000}}),
            422,
            "invalid_field",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "tiger", "planner": {"lambda": -1.0}}),
            422,
            "invalid_field",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "tiger", "planner": {"kind": "magic"}}),
            422,
            // Not one of the enum's values: the body does not fit the schema.
            "invalid_body",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "tiger", "models": "nope"}),
            422,
            "invalid_field",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "tiger", "unknown_field": 1}),
            422,
            "invalid_body",
        ),
        (
            "sessions",
            "/v1/sessions".into(),
            json!({"domain": "tiger", "world": {"seed": -1}}),
            422,
            "invalid_body",
        ),
        (
            "step",
            format!("/v1/sessions/{sid}/step"),
            json!({"action": "DANCE"}),
            422,
            "invalid_field",
        ),
        (
            "step",
            format!("/v1/sessions/{sid}/step"),
            json!({"action": 7}),
            422,
            "invalid_field",
        ),
        (
            "step",
            format!("/v1/sessions/{sid}/step"),
            json!({}),
            422,
            "invalid_body",
        ),
        (
            "step",
            format!("/v1/sessions/{sid}/step"),
            json!({"action": "LISTEN", "observation": "HEAR_LEFT"}),
            422,
            "invalid_field",
        ),
        (
            "step",
            format!("/v1/sessions/{free}/step"),
            json!({"action": "LISTEN"}),
            422,
            "invalid_field",
        ),
        (
            "step",
            format!("/v1/sessions/{free}/step"),
            json!({"action": "LISTEN", "observation": {"x": 1}}),
            422,
            "invalid_field",
        ),
        (
            "step",
            format!("/v1/sessions/{free}/step"),
            json!({"action": "LISTEN", "observation": "SEE_TIGER"}),
            422,
            "invalid_field",
        ),
        (
            "step",
            "/v1/sessions/00000000-0000-0000-0000-000000000000/step".into(),
            json!({"action": "LISTEN"}),
            404,
            "not_found",
        ),
        (
            "plan",
            "/v1/sessions/not-an-id/plan".into(),
            json!({}),
            404,
            "not_found",
        ),
        (
            "datasets",
            "/v1/datasets".into(),
            json!({"domain": "tiger", "episodes": [[{"state": 1}]]}),
            422,
            "invalid_body",
        ),
        (
            "datasets",
            "/v1/datasets".into(),
            json!({"domain": "tiger", "episodes": [[{"state": {"tiger_location": "left"}, "action": "LISTEN", "observation": "HEAR_LEFT", "reward": 0.0, "done": false, "next_state": {"tiger_location": 0}}]]}),
            422,
            "invalid_field",
        ),
        (
            "episodes",
            format!("/v1/datasets/{did}/episodes"),
            json!({"episodes": [[demo_step.clone()], [{"state": {"tiger_location": 0}, "action": "JUMP", "observation": "HEAR_LEFT", "reward": 0.0, "done": false, "next_state": {"tiger_location": 0}}]]}),
            422,
            "invalid_field",
        ),
        (
            "episodes",
            format!("/v1/datasets/{did}/episodes"),
            json!({"episodes": [[]]}),
            422,
            "invalid_field",
        ),
    ];
    for (what, path, body, status, code) in cases {
        let (got, answer) = app.post(&token, &path, body.clone()).await;
        assert_eq!(got.as_u16(), status, "{what} {path} {body}: {answer}");
        assert_eq!(answer["code"], code, "{what} {path} {body}: {answer}");
        assert!(
            answer["message"].as_str().is_some_and(|m| !m.is_empty()),
            "{answer}"
        );
    }
    // Malformed JSON, a missing content type, a huge body.
    let (status, answer) = app
        .raw(&token, "/v1/sessions", b"{\"domain\": ".to_vec())
        .await;
    assert_eq!(
        (status.as_u16(), answer["code"].as_str()),
        (400, Some("malformed_json")),
        "{answer}"
    );
    let response = app
        .client
        .post(format!("{}/v1/sessions", app.base))
        .bearer_auth(&token)
        .body("{}")
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 415);
    let huge =
        serde_json::to_vec(&json!({"episodes": vec![vec![demo_step.clone(); 200]; 10]})).unwrap();
    assert!(huge.len() > 64 << 10);
    let (status, answer) = app
        .raw(&token, &format!("/v1/datasets/{did}/episodes"), huge)
        .await;
    assert_eq!(
        (status.as_u16(), answer["code"].as_str()),
        (413, Some("body_too_large")),
        "{answer}"
    );
    // The field at fault is named.
    let (_, answer) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "particles": 0}),
        )
        .await;
    assert_eq!(answer["field"], "particles");
    assert_eq!(
        app.checksum().await,
        before,
        "a bad request changed stored data"
    );
    // And the good ones still work.
    let (status, _) = app
        .post(
            &token,
            &format!("/v1/sessions/{sid}/step"),
            json!({"action": "LISTEN"}),
        )
        .await;
    assert_eq!(status, 200);
}

#[tokio::test]
async fn limits_answer_429_with_the_error_body() {
    let mut config = support::config();
    config.service.caps.sessions = 2;
    config.service.rates.read = Rate::new(1, 8);
    let app = TestApp::start_with(config).await;
    let token = app.user("dave").await;
    for _ in 0..2 {
        let (status, body) = app
            .post(
                &token,
                "/v1/sessions",
                json!({"domain": "tiger", "particles": 100}),
            )
            .await;
        assert_eq!(status, 201, "{body}");
    }
    let (status, body) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "particles": 100}),
        )
        .await;
    assert_eq!(
        (status.as_u16(), body["code"].as_str()),
        (429, Some("too_many_sessions")),
        "{body}"
    );
    let mut limited = None;
    for _ in 0..20 {
        let (status, body) = app.get(&token, "/v1/sessions").await;
        if status == 429 {
            limited = Some(body);
            break;
        }
    }
    let body = limited.expect("the rate limit answered 429 within 20 quick requests");
    assert_eq!(body["code"], "rate_limited");
    // Another user is not limited by this one.
    let other = app.user("erin").await;
    let (status, _) = app.get(&other, "/v1/sessions").await;
    assert_eq!(status, 200);
}

#[tokio::test]
async fn an_ended_session_frees_its_slot_and_stays_readable() {
    let mut config = support::config();
    config.service.caps.sessions = 2;
    let app = TestApp::start_with(config).await;
    let token = app.user("lab").await;
    let create = |max_steps: usize| json!({"domain": "tiger", "particles": 100, "world": {"seed": 3}, "max_steps": max_steps});
    // One session played to its step limit, one ended by the world (opening a door is done).
    let (status, by_limit) = app.post(&token, "/v1/sessions", create(1)).await;
    assert_eq!(status, 201, "{by_limit}");
    let by_limit = by_limit["id"].as_str().unwrap().to_string();
    let (status, step) = app
        .post(
            &token,
            &format!("/v1/sessions/{by_limit}/step"),
            json!({"action": "LISTEN"}),
        )
        .await;
    assert_eq!(
        (status.as_u16(), &step["ended"]),
        (200, &json!(true)),
        "{step}"
    );
    let (status, by_done) = app.post(&token, "/v1/sessions", create(20)).await;
    assert_eq!(status, 201, "{by_done}");
    let by_done = by_done["id"].as_str().unwrap().to_string();
    let (status, step) = app
        .post(
            &token,
            &format!("/v1/sessions/{by_done}/step"),
            json!({"action": "OPEN_LEFT"}),
        )
        .await;
    assert_eq!(
        (status.as_u16(), &step["done"]),
        (200, &json!(true)),
        "{step}"
    );
    // Both ended, so two more fit under the cap of 2; the next is refused.
    for _ in 0..2 {
        let (status, body) = app.post(&token, "/v1/sessions", create(20)).await;
        assert_eq!(status, 201, "an ended session still held its slot: {body}");
    }
    let (status, refused) = app.post(&token, "/v1/sessions", create(20)).await;
    assert_eq!(
        (status.as_u16(), refused["code"].as_str()),
        (429, Some("too_many_sessions")),
        "{refused}"
    );
    let message = refused["message"].as_str().unwrap();
    assert!(
        message.contains("2 of your sessions are open") && message.contains("limit per user is 2"),
        "{message}"
    );
    assert!(
        message.contains("DELETE") && message.contains("end"),
        "{message}"
    );
    // The ended sessions are still readable, and listed, until deleted.
    for id in [&by_limit, &by_done] {
        let (status, view) = app.get(&token, &format!("/v1/sessions/{id}")).await;
        assert_eq!(
            (status.as_u16(), &view["ended"]),
            (200, &json!(true)),
            "{view}"
        );
    }
    let (_, list) = app.get(&token, "/v1/sessions").await;
    assert_eq!(list["sessions"].as_array().unwrap().len(), 4, "{list}");
    // Deleting an open one frees a slot.
    let open = list["sessions"][0]["id"].as_str().unwrap().to_string();
    let (status, _) = app
        .call("DELETE", &token, &format!("/v1/sessions/{open}"), None)
        .await;
    assert_eq!(status, 204);
    let (status, body) = app.post(&token, "/v1/sessions", create(20)).await;
    assert_eq!(status, 201, "{body}");
}

#[tokio::test]
async fn a_session_survives_a_restart_and_the_same_seeds_give_the_same_episode() {
    let app = TestApp::start().await;
    let token = app.user("frank").await;
    let create = json!({"domain": "tiger", "world": {"seed": 11}, "seed": 4, "particles": 500});
    let (_, first) = app.post(&token, "/v1/sessions", create.clone()).await;
    let first = first["id"].as_str().unwrap().to_string();
    // Two steps, then a restart in the middle of the episode.
    for _ in 0..2 {
        let (status, body) = app
            .post(
                &token,
                &format!("/v1/sessions/{first}/step"),
                json!({"action": "LISTEN"}),
            )
            .await;
        assert_eq!(status, 200, "{body}");
    }
    let (_, before) = app.get(&token, &format!("/v1/sessions/{first}")).await;
    let app = app.restart().await;
    let (status, after) = app.get(&token, &format!("/v1/sessions/{first}")).await;
    assert_eq!(status, 200, "{after}");
    assert_eq!(after["belief"], before["belief"]);
    assert_eq!(after["history"], before["history"]);
    let rest = play(&app, &token, &first).await;

    // A second session with the same seeds, never restarted, plays the same episode.
    let (_, second) = app.post(&token, "/v1/sessions", create).await;
    let second = second["id"].as_str().unwrap().to_string();
    for _ in 0..2 {
        app.post(
            &token,
            &format!("/v1/sessions/{second}/step"),
            json!({"action": "LISTEN"}),
        )
        .await;
    }
    let again = play(&app, &token, &second).await;
    assert_eq!(rest.len(), again.len());
    for (a, b) in rest.iter().zip(&again) {
        assert_eq!(a["observation"], b["observation"]);
        assert_eq!(a["reward"], b["reward"]);
        assert_eq!(a["belief"], b["belief"]);
    }
}

/// Takes a LISTEN step in session `id`.
async fn listen(app: &TestApp, id: &str, token: &str) {
    let (status, body) = app
        .post(
            token,
            &format!("/v1/sessions/{id}/step"),
            json!({"action": "LISTEN"}),
        )
        .await;
    assert_eq!(status, 200, "{body}");
}

/// The belief session `id` kept with step `k` (the top 5 states).
async fn past(app: &TestApp, token: &str, id: &str, k: usize) -> (StatusCode, Value) {
    app.get(token, &format!("/v1/sessions/{id}/steps/{k}/belief?top=5"))
        .await
}

/// Each step keeps the belief it left: `GET /v1/sessions/{id}/steps/{k}/belief` answers, for
/// every k, what the current belief was right after step k (checked against sessions with the
/// same seeds stopped after k + 1 steps), also after a restart; a step that does not exist, a
/// session that is not the caller's, and a step stored without a belief answer 404 with their
/// own codes.
#[tokio::test]
async fn every_step_keeps_the_belief_it_left_and_a_past_belief_reads_back() {
    let app = TestApp::start().await;
    let token = app.user("clio").await;
    let create = json!({"domain": "tiger", "world": {"seed": 5}, "seed": 2, "particles": 300});
    let (_, session) = app.post(&token, "/v1/sessions", create.clone()).await;
    let id = session["id"].as_str().unwrap().to_string();
    let (_, initial) = app
        .get(&token, &format!("/v1/sessions/{id}/belief?top=5"))
        .await;
    // The belief after step k, as the current belief of a twin session stopped there.
    let mut expected = Vec::new();
    for k in 0..3 {
        listen(&app, &id, &token).await;
        let (_, twin) = app.post(&token, "/v1/sessions", create.clone()).await;
        let twin = twin["id"].as_str().unwrap().to_string();
        for _ in 0..=k {
            listen(&app, &twin, &token).await;
        }
        let (status, belief) = app
            .get(&token, &format!("/v1/sessions/{twin}/belief?top=5"))
            .await;
        assert_eq!(status, 200, "{belief}");
        expected.push(belief);
        app.call("DELETE", &token, &format!("/v1/sessions/{twin}"), None)
            .await;
    }
    for (k, want) in expected.iter().enumerate() {
        let (status, got) = past(&app, &token, &id, k).await;
        assert_eq!(status, 200, "{got}");
        assert_eq!(&got, want, "the belief after step {k}");
    }
    // Listening moves the belief: what step 0 left is not the initial belief.
    assert_ne!(expected[0], initial);
    let (_, now) = app
        .get(&token, &format!("/v1/sessions/{id}/belief?top=5"))
        .await;
    assert_eq!(now, expected[2]);

    let app = app.restart().await;
    let (status, got) = past(&app, &token, &id, 0).await;
    assert_eq!(status, 200, "{got}");
    assert_eq!(got, expected[0], "after a restart");

    let (status, missing) = past(&app, &token, &id, 3).await;
    assert_eq!(status, 404, "{missing}");
    assert_eq!(missing["code"], "step_not_found");
    let other = app.user("eve").await;
    let (status, refused) = app
        .get(&other, &format!("/v1/sessions/{id}/steps/0/belief"))
        .await;
    assert_eq!(status, 404, "{refused}");
    assert_eq!(refused["code"], "not_found");
    // A step stored by a server from before beliefs were kept with steps.
    let forget = "UPDATE session_steps SET belief = NULL WHERE session_id = $1 AND position = 1";
    match app.store.db() {
        Db::Sqlite(pool) => sqlx::query(forget).bind(&id).execute(pool).await.map(drop),
        Db::Postgres(pool) => sqlx::query(forget).bind(&id).execute(pool).await.map(drop),
    }
    .unwrap();
    let (status, old) = past(&app, &token, &id, 1).await;
    assert_eq!(status, 404, "{old}");
    assert_eq!(old["code"], "belief_not_kept");
}

/// The real binary, serving on a random port.
pub(crate) struct ChildServer {
    child: std::process::Child,
    pub(crate) base: String,
}

impl ChildServer {
    pub(crate) fn start(data: &std::path::Path) -> ChildServer {
        ChildServer::start_with_env(data, &[])
    }

    pub(crate) fn start_with_env(data: &std::path::Path, env: &[(&str, &str)]) -> ChildServer {
        use std::io::BufRead;
        let mut child = support::cli(data)
            .args(["serve", "--addr", "127.0.0.1:0"])
            .envs(env.iter().copied())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let stdout = child.stdout.take().unwrap();
        let mut line = String::new();
        std::io::BufReader::new(stdout)
            .read_line(&mut line)
            .unwrap();
        let base = line
            .trim()
            .strip_prefix("listening on ")
            .unwrap_or_else(|| panic!("the server printed {line:?}"))
            .to_string();
        ChildServer { child, base }
    }

    pub(crate) fn kill(mut self) {
        // SIGKILL: no shutdown handler runs.
        self.child.kill().unwrap();
        self.child.wait().unwrap();
    }
}

#[tokio::test]
async fn a_session_survives_sigkill_of_the_server_with_every_acknowledged_step() {
    let config = support::config();
    let data: PathBuf = config.data_dir.clone();
    let server = ChildServer::start(&data);
    let store = Store::open(&data).await.unwrap();
    let token = store.create_user("gina", false).await.unwrap().1;
    let client = reqwest::Client::new();
    let post = |base: &str, path: &str, body: Value| {
        client
            .post(format!("{base}{path}"))
            .bearer_auth(&token)
            .json(&body)
            .timeout(Duration::from_secs(120))
            .send()
    };
    let session: Value = post(
        &server.base,
        "/v1/sessions",
        json!({"domain": "tiger", "world": {"seed": 8}, "seed": 1}),
    )
    .await
    .unwrap()
    .json()
    .await
    .unwrap();
    let id = session["id"].as_str().unwrap().to_string();
    let mut acknowledged = Vec::new();
    for _ in 0..3 {
        let step: Value = post(
            &server.base,
            &format!("/v1/sessions/{id}/step"),
            json!({"action": "LISTEN"}),
        )
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
        acknowledged.push(step["observation"].clone());
    }
    server.kill();

    let server = ChildServer::start(&data);
    let shown: Value = client
        .get(format!("{}/v1/sessions/{id}", server.base))
        .bearer_auth(&token)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let history: Vec<Value> = shown["history"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["observation"].clone())
        .collect();
    assert_eq!(history, acknowledged);
    let step = post(
        &server.base,
        &format!("/v1/sessions/{id}/step"),
        json!({"action": "LISTEN"}),
    )
    .await
    .unwrap();
    assert_eq!(step.status(), 200);
    let step: Value = step.json().await.unwrap();
    assert_eq!(step["step"], 3);
    server.kill();
}

/// A `pomdp-coder serve` killed with SIGKILL in the middle of a learning run (the LLM on loopback
/// answering each request after 300 ms) resumes the run when it starts again, and finishes it
/// with every node once.
#[tokio::test]
async fn a_learning_run_survives_sigkill_of_the_server_and_finishes_after_the_restart() {
    use crate::fake_llm::{Behaviour, FakeLlm};
    use crate::learning::{reply, WRONG_OBSERVATION};
    let fake = FakeLlm::start(
        vec![],
        Some(Behaviour::Reply {
            text: reply("Listening reveals the tiger.", WRONG_OBSERVATION),
            delay: Duration::from_millis(300),
        }),
    );
    let env = [
        ("LLM_BASE_URL", fake.base_url.as_str()),
        ("LLM_MODEL", "fake-model"),
    ];
    let data: PathBuf = support::config().data_dir;
    let server = ChildServer::start_with_env(&data, &env);
    let store = Store::open(&data).await.unwrap();
    let token = store.create_user("hana", false).await.unwrap().1;
    let client = reqwest::Client::new();
    let get = |base: &str, path: &str| {
        client
            .get(format!("{base}{path}"))
            .bearer_auth(&token)
            .timeout(Duration::from_secs(60))
            .send()
    };
    let post = |base: &str, path: &str, body: Value| {
        client
            .post(format!("{base}{path}"))
            .bearer_auth(&token)
            .json(&body)
            .timeout(Duration::from_secs(60))
            .send()
    };
    let dataset: Value = post(
        &server.base,
        "/v1/datasets",
        json!({"domain": "tiger", "demos": true}),
    )
    .await
    .unwrap()
    .json()
    .await
    .unwrap();
    let run: Value = post(
        &server.base,
        "/v1/learning-runs",
        json!({"dataset_id": dataset["id"], "kinds": ["observation"], "proposer": "openai", "budget": 5}),
    )
    .await
    .unwrap()
    .json()
    .await
    .unwrap();
    let id = run["id"].as_str().expect("a run id").to_string();
    let nodes_path = format!("/v1/learning-runs/{id}/nodes");
    let count = |nodes: &Value| nodes["nodes"].as_array().map_or(0, Vec::len);
    let mut stored = 0;
    for _ in 0..600 {
        let nodes: Value = get(&server.base, &nodes_path)
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        stored = count(&nodes);
        if stored >= 2 {
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    server.kill();
    assert!((2..6).contains(&stored), "{stored} nodes before the kill");

    // The restarted server resumes the run by itself.
    let server = ChildServer::start_with_env(&data, &env);
    let mut summary = Value::Null;
    for _ in 0..1200 {
        summary = get(&server.base, &format!("/v1/learning-runs/{id}"))
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        if summary["state"] != "queued" && summary["state"] != "running" {
            break;
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    assert_eq!(summary["state"], "succeeded", "{summary}");
    let nodes: Value = get(&server.base, &nodes_path)
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let mut sequences: Vec<i64> = nodes["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["sequence"].as_i64().expect("a sequence"))
        .collect();
    sequences.sort();
    assert_eq!(sequences, [0, 1, 2, 3, 4, 5], "{nodes}");
    server.kill();
}

#[tokio::test]
async fn metrics_count_requests_by_route_and_status() {
    let app = TestApp::start().await;
    let token = app.user("hal").await;
    app.get(&token, "/v1/domains").await;
    app.get("", "/v1/domains").await;
    let text = app
        .client
        .get(format!("{}/metrics", app.base))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert!(
        text.contains(
            "pomdp_coder_http_requests_total{route=\"/v1/domains\",method=\"GET\",status=\"200\"}"
        ),
        "{text}"
    );
    assert!(text.contains("status=\"401\""), "{text}");
    assert!(!text.contains(&token), "a token leaked into the metrics");
    let response = app
        .client
        .get(format!("{}/healthz", app.base))
        .send()
        .await
        .unwrap();
    assert!(response.headers().contains_key("x-request-id"));
}

/// The value of the sample `series` (a metric name with its labels, as `/metrics` writes it).
pub(crate) fn metric(text: &str, series: &str) -> Option<f64> {
    text.lines()
        .find_map(|line| line.strip_prefix(series)?.strip_prefix(' '))
        .and_then(|value| value.trim().parse().ok())
}

/// `GET path` of a child server with a token, as JSON.
async fn child_get(client: &reqwest::Client, base: &str, token: &str, path: &str) -> Value {
    client
        .get(format!("{base}{path}"))
        .bearer_auth(token)
        .timeout(Duration::from_secs(60))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap()
}

/// `POST path` of a child server with a token and a JSON body: the status and the answer.
async fn child_post(
    client: &reqwest::Client,
    base: &str,
    token: &str,
    path: &str,
    body: Value,
) -> (StatusCode, Value) {
    let response = client
        .post(format!("{base}{path}"))
        .bearer_auth(token)
        .json(&body)
        .timeout(Duration::from_secs(120))
        .send()
        .await
        .unwrap();
    let status = response.status();
    (status, response.json().await.unwrap_or(Value::Null))
}

pub(crate) async fn metrics_of(client: &reqwest::Client, base: &str) -> String {
    let response = client.get(format!("{base}/metrics")).send().await.unwrap();
    response.text().await.unwrap()
}

/// A learning run's id, whichever name the summary gives it.
fn run_id(run: &Value) -> String {
    run["id"]
        .as_str()
        .or(run["run_id"].as_str())
        .unwrap_or_else(|| panic!("a run id in {run}"))
        .to_string()
}

/// Eight learning runs asked for at once by one user, against a server whose limit is two runs
/// going per user (the default) and an LLM that never answers (so every accepted run stays
/// `running`): exactly two are accepted, the six others answer 429 and store nothing.
#[tokio::test]
async fn concurrent_learning_run_requests_never_pass_the_per_user_limit() {
    use crate::fake_llm::{Behaviour, FakeLlm};
    let fake = FakeLlm::start(vec![], Some(Behaviour::Hang));
    let env = [
        ("LLM_BASE_URL", fake.base_url.as_str()),
        ("LLM_MODEL", "fake-model"),
    ];
    let data: PathBuf = support::config().data_dir;
    let server = ChildServer::start_with_env(&data, &env);
    let store = Store::open(&data).await.unwrap();
    let token = store.create_user("ivy", false).await.unwrap().1;
    let client = reqwest::Client::new();
    let (status, dataset) = child_post(
        &client,
        &server.base,
        &token,
        "/v1/datasets",
        json!({"domain": "tiger", "demos": true}),
    )
    .await;
    assert_eq!(status, 201, "{dataset}");
    let request =
        json!({"dataset_id": dataset["id"], "kinds": ["observation"], "proposer": "openai"});
    let answers = futures_util::future::join_all((0..8).map(|_| {
        child_post(
            &client,
            &server.base,
            &token,
            "/v1/learning-runs",
            request.clone(),
        )
    }))
    .await;
    let accepted = answers.iter().filter(|(s, _)| *s == 201).count();
    let refused: Vec<&Value> = answers
        .iter()
        .filter(|(s, _)| *s == 429)
        .map(|(_, body)| body)
        .collect();
    assert_eq!((accepted, refused.len()), (2, 6), "{answers:?}");
    for body in refused {
        assert_eq!(body["code"], "too_many_runs", "{body}");
    }
    let runs = child_get(&client, &server.base, &token, "/v1/learning-runs").await;
    assert_eq!(runs["runs"].as_array().map(Vec::len), Some(2), "{runs}");
    let text = metrics_of(&client, &server.base).await;
    assert_eq!(
        metric(&text, "pomdp_coder_running_learning_runs"),
        Some(2.0),
        "{text}"
    );
    server.kill();
}

/// Twenty-four sessions and twenty-four experiments asked for at once by one user, against caps
/// of three open sessions and one experiment going: exactly three and one are accepted, the rest
/// answer 429 with the cap's code, and only the accepted ones are stored. (The caps are counted
/// where the rows are inserted, in one `BEGIN IMMEDIATE` transaction each.)
#[tokio::test]
async fn concurrent_creates_never_pass_the_session_and_experiment_caps() {
    let mut config = support::config();
    config.service.caps.sessions = 3;
    config.service.caps.experiments = 1;
    config.service.rates.sessions = Rate::new(1000, 1000);
    config.service.rates.write = Rate::new(1000, 1000);
    let app = TestApp::start_with(config).await;
    let token = app.user("max").await;
    let tally = |answers: &[(reqwest::StatusCode, Value)], code: &str| {
        let mut accepted = 0;
        for (status, body) in answers {
            match status.as_u16() {
                201 => accepted += 1,
                429 => assert_eq!(body["code"], code, "{body}"),
                other => panic!("{other}: {body}"),
            }
        }
        accepted
    };
    let sessions = futures_util::future::join_all((0..24).map(|_| {
        app.post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "particles": 100}),
        )
    }))
    .await;
    assert_eq!(tally(&sessions, "too_many_sessions"), 3, "{sessions:?}");
    let (_, listed) = app.get(&token, "/v1/sessions").await;
    assert_eq!(
        listed["sessions"].as_array().map(Vec::len),
        Some(3),
        "{listed}"
    );

    // Long enough (250 Lava episodes) to be going still when the last request is answered.
    let experiment =
        json!({"domains": ["minigrid-lava"], "methods": ["oracle"], "seeds": 5, "episodes": 50});
    let experiments = futures_util::future::join_all(
        (0..24).map(|_| app.post(&token, "/v1/experiments", experiment.clone())),
    )
    .await;
    assert_eq!(
        tally(&experiments, "too_many_experiments"),
        1,
        "{experiments:?}"
    );
    let (_, listed) = app.get(&token, "/v1/experiments").await;
    let listed = listed["experiments"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert_eq!(listed.len(), 1, "{listed:?}");
    let id = listed[0]["id"].as_str().unwrap().to_string();
    let (status, _) = app
        .post(&token, &format!("/v1/experiments/{id}/cancel"), json!({}))
        .await;
    assert_eq!(status, 200);
}

/// The store alone: sixteen concurrent creates through two pools on one file (as two processes
/// would) leave exactly `max_active` runs.
#[tokio::test]
async fn the_store_counts_active_runs_and_inserts_in_one_transaction() {
    use pomdp_coder::store::learning::NewRun;
    use pomdp_coder::store::StoreError;
    // Two pools on one database, as two processes would hold.
    let config = support::config();
    let (first, second) = (
        config.open_store().await.unwrap(),
        config.open_store().await.unwrap(),
    );
    let (user, _) = first.create_user("jo", false).await.unwrap();
    let dataset = first
        .create_dataset(&user.id, "tiger", "empty", &[], "test")
        .await
        .unwrap();
    let kinds = [pomdp_coder::logic::tree::Target::Kind(
        guest_sdk::ModelKind::Observation,
    )];
    let create = |store: Store| {
        let (user_id, dataset_id, kinds) = (user.id.clone(), dataset.id.clone(), kinds);
        async move {
            store
                .create_run(NewRun {
                    user_id: &user_id,
                    dataset_id: &dataset_id,
                    episodes: 0,
                    domain: "tiger",
                    kinds: &kinds,
                    proposer: "tabular",
                    proposer_label: "tabular",
                    settings: &support::run_settings(),
                    max_active: Some(3),
                })
                .await
        }
    };
    let results = futures_util::future::join_all((0..16).map(|i| {
        tokio::spawn(create(if i % 2 == 0 {
            first.clone()
        } else {
            second.clone()
        }))
    }))
    .await;
    let mut created = 0;
    for result in results {
        match result.unwrap() {
            Ok(_) => created += 1,
            Err(StoreError::LimitReached(message)) => {
                assert!(
                    message.contains("3 of your learning runs are queued or running"),
                    "{message}"
                )
            }
            Err(other) => panic!("{other}"),
        }
    }
    assert_eq!(created, 3);
    assert_eq!(first.runs(&user.id).await.unwrap().len(), 3);
}

/// Sessions, learning runs and LLM answers are counted in `/metrics` as they happen (a child
/// server: the registry is its own, so the figures are exact).
#[tokio::test]
async fn metrics_count_live_sessions_their_operations_learning_runs_and_llm_tokens() {
    use crate::fake_llm::{Behaviour, FakeLlm};
    use crate::learning::{reply, RIGHT_OBSERVATION};
    // The first answer waits, so that the run is seen going; it covers everything, so the run
    // ends after it.
    let answer = reply("Listening is right 85% of the time.", RIGHT_OBSERVATION);
    let fake = FakeLlm::start(
        vec![Behaviour::Reply {
            text: answer.clone(),
            delay: Duration::from_millis(1500),
        }],
        Some(Behaviour::reply(answer)),
    );
    let env = [
        ("LLM_BASE_URL", fake.base_url.as_str()),
        ("LLM_MODEL", "fake-model"),
    ];
    let data: PathBuf = support::config().data_dir;
    let server = ChildServer::start_with_env(&data, &env);
    let store = Store::open(&data).await.unwrap();
    let token = store.create_user("kim", false).await.unwrap().1;
    let client = reqwest::Client::new();
    let base = server.base.as_str();

    let text = metrics_of(&client, base).await;
    assert_eq!(
        metric(&text, "pomdp_coder_live_sessions"),
        Some(0.0),
        "{text}"
    );
    assert_eq!(
        metric(&text, "pomdp_coder_running_learning_runs"),
        Some(0.0),
        "{text}"
    );
    let (status, session) = child_post(
        &client,
        base,
        &token,
        "/v1/sessions",
        json!({"domain": "tiger", "world": {"seed": 3}, "particles": 200}),
    )
    .await;
    assert_eq!(status, 201, "{session}");
    let id = session["id"].as_str().unwrap().to_string();
    let (status, plan) = child_post(
        &client,
        base,
        &token,
        &format!("/v1/sessions/{id}/plan"),
        json!({}),
    )
    .await;
    assert_eq!(status, 200, "{plan}");
    for _ in 0..2 {
        let (status, step) = child_post(
            &client,
            base,
            &token,
            &format!("/v1/sessions/{id}/step"),
            json!({"action": "LISTEN"}),
        )
        .await;
        assert_eq!(status, 200, "{step}");
    }
    let text = metrics_of(&client, base).await;
    assert_eq!(
        metric(&text, "pomdp_coder_live_sessions"),
        Some(1.0),
        "{text}"
    );
    // The plan and the filter asked the model: its program's answers hold something.
    let shared = metric(&text, "pomdp_coder_shared_answer_bytes").unwrap_or_default();
    assert!(shared > 0.0, "{text}");
    let count = |text: &str, operation: &str| {
        metric(
            text,
            &format!("pomdp_coder_session_operation_seconds_count{{operation=\"{operation}\"}}"),
        )
    };
    assert_eq!(
        (
            count(&text, "create"),
            count(&text, "plan"),
            count(&text, "step")
        ),
        (Some(1.0), Some(1.0), Some(2.0)),
        "{text}"
    );
    let response = client
        .delete(format!("{base}/v1/sessions/{id}"))
        .bearer_auth(&token)
        .send()
        .await
        .unwrap();
    assert!(response.status().is_success(), "{response:?}");
    let text = metrics_of(&client, base).await;
    assert_eq!(
        metric(&text, "pomdp_coder_live_sessions"),
        Some(0.0),
        "{text}"
    );
    // No live session uses the program any more: its answers are gone.
    assert_eq!(
        metric(&text, "pomdp_coder_shared_answer_bytes"),
        Some(0.0),
        "{text}"
    );

    let (_, dataset) = child_post(
        &client,
        base,
        &token,
        "/v1/datasets",
        json!({"domain": "tiger", "demos": true}),
    )
    .await;
    let (status, run) = child_post(
        &client,
        base,
        &token,
        "/v1/learning-runs",
        json!({"dataset_id": dataset["id"], "kinds": ["observation"], "proposer": "openai", "budget": 2}),
    )
    .await;
    assert_eq!(status, 201, "{run}");
    let run_path = format!("/v1/learning-runs/{}", run_id(&run));
    let (mut seen_running, mut seen_asking) = (false, false);
    let mut summary = Value::Null;
    for _ in 0..1200 {
        let text = metrics_of(&client, base).await;
        seen_running |= metric(&text, "pomdp_coder_running_learning_runs") == Some(1.0);
        // The first answer waits 1.5 s: its request is seen out.
        seen_asking |= metric(&text, "pomdp_coder_llm_requests_in_flight") == Some(1.0);
        summary = child_get(&client, base, &token, &run_path).await;
        if summary["state"] != "queued" && summary["state"] != "running" {
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert_eq!(summary["state"], "succeeded", "{summary}");
    assert!(seen_running, "the running run never showed in /metrics");
    assert!(seen_asking, "the request out never showed in /metrics");
    assert_eq!(
        metric(
            &metrics_of(&client, base).await,
            "pomdp_coder_llm_requests_in_flight"
        ),
        Some(0.0)
    );
    // The gauge falls when the drive's task has ended, just after its final state is stored.
    let mut text = metrics_of(&client, base).await;
    for _ in 0..100 {
        if metric(&text, "pomdp_coder_running_learning_runs") == Some(0.0) {
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
        text = metrics_of(&client, base).await;
    }
    assert_eq!(
        metric(&text, "pomdp_coder_running_learning_runs"),
        Some(0.0),
        "{text}"
    );
    let calls = summary["kinds"]["observation"]["llm_calls"]
        .as_f64()
        .unwrap();
    assert!(calls >= 1.0, "{summary}");
    // The fake reports 100 prompt and 50 completion tokens per answer.
    assert_eq!(
        (
            metric(&text, "pomdp_coder_llm_tokens_total{direction=\"prompt\"}"),
            metric(
                &text,
                "pomdp_coder_llm_tokens_total{direction=\"completion\"}"
            ),
        ),
        (Some(100.0 * calls), Some(50.0 * calls)),
        "{text}"
    );
    server.kill();
}

/// Twenty clients create Tiger sessions with a simulated world and step LISTEN until each
/// ends, then the next, for 15 s: no answer is an error. (The figures under load are
/// `pomdp-coder-bench service`'s.)
#[tokio::test]
async fn twenty_clients_stepping_tiger_sessions_see_no_errors() {
    let mut config = support::config();
    config.service.caps.sessions = 1000;
    let app = TestApp::start_with(config).await;
    let token = app.user("load").await;
    // Compile the oracle once before the clock starts.
    let (status, _) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "world": {"seed": 0}}),
        )
        .await;
    assert_eq!(status, 201);
    let deadline = std::time::Instant::now() + Duration::from_secs(15);
    let clients = (0..20u64).map(|c| {
        let (app, token) = (&app, &token);
        async move {
            let (mut steps, mut errors) = (0usize, Vec::new());
            let mut seed = c * 1_000_003;
            while std::time::Instant::now() < deadline {
                seed += 1;
                let create = json!({"domain": "tiger", "world": {"seed": seed}, "seed": seed, "particles": 3000});
                let (status, created) = app.post(token, "/v1/sessions", create).await;
                if status != 201 {
                    errors.push(format!("create: {status} {created}"));
                    continue;
                }
                let id = created["id"].as_str().unwrap().to_string();
                while std::time::Instant::now() < deadline {
                    let (status, body) = app
                        .post(token, &format!("/v1/sessions/{id}/step"), json!({"action": "LISTEN"}))
                        .await;
                    if status != 200 {
                        errors.push(format!("step: {status} {body}"));
                        break;
                    }
                    steps += 1;
                    if body["ended"] == true {
                        break;
                    }
                }
                app.delete(token, &format!("/v1/sessions/{id}")).await;
            }
            (steps, errors)
        }
    });
    let results = futures_util::future::join_all(clients).await;
    let steps: usize = results.iter().map(|r| r.0).sum();
    let errors: Vec<&String> = results.iter().flat_map(|r| &r.1).collect();
    println!("load (debug build, loopback): {steps} steps by 20 clients in 15 s");
    assert!(errors.is_empty(), "{errors:?}");
    assert!(steps > 100, "{steps} steps");
}

/// A copy of Tiger under another name, as a user would register it.
fn tiger_registration(name: &str) -> Value {
    let dir = support::project_dir().join("domains/tiger");
    let read = |file: &str| std::fs::read_to_string(dir.join(file)).unwrap();
    let toml = read("domain.toml").replace("name = \"tiger\"", &format!("name = \"{name}\""));
    assert!(toml.contains(&format!("name = \"{name}\"")));
    json!({"domain_toml": toml, "api": read("api.rs"), "oracle": read("oracle.rs")})
}

/// A registered `oracle.rs` is read as an LLM's reply is (one reading of untrusted source): in
/// a fence, with an `impl` on an API type, it registers, runs the world, and the answer says
/// what reading changed.
#[tokio::test]
async fn a_registered_oracle_is_read_as_a_reply_is_and_reports_the_rewrite() {
    let app = TestApp::start().await;
    let alice = app.user("alice").await;
    let mut request = tiger_registration("llm-tiger");
    let oracle = request["oracle"].as_str().unwrap().to_string();
    request["oracle"] = json!(format!(
        "The oracle:\n```rust\n{oracle}\nimpl State {{\n    fn left(&self) -> bool {{ self.tiger_location == 0 }}\n}}\n```\n"
    ));
    let (status, body) = app.post(&alice, "/v1/domains", request).await;
    assert_eq!(status, 201, "{body}");
    assert!(
        support::reading_has(&body["oracle_reading"], "rewrote", "impl State"),
        "{body}"
    );
    let (status, session) = app
        .post(
            &alice,
            "/v1/sessions",
            json!({"domain": "llm-tiger", "models": "oracle", "world": {"seed": 1}}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    // Shown again, the domain has no reading to tell.
    let (_, shown) = app.get(&alice, "/v1/domains/llm-tiger").await;
    assert!(shown.get("oracle_reading").is_none(), "{shown}");
}

#[tokio::test]
async fn a_registered_domain_is_its_owners_only_plans_sessions_and_bad_ones_leave_nothing() {
    let app = TestApp::start().await;
    let (alice, bob) = (app.user("alice").await, app.user("bob").await);
    let user_root = app.config.data_dir.join("domains");

    let (status, body) = app
        .post(&alice, "/v1/domains", tiger_registration("my-tiger"))
        .await;
    assert_eq!(status, 201, "{body}");
    assert_eq!(body["name"], "my-tiger");
    assert_eq!(body["builtin"], false);

    // Alice sees it beside the built-in ones; Bob does not see it at all.
    let (_, list) = app.get(&alice, "/v1/domains").await;
    let names: Vec<&str> = list["domains"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["name"].as_str().unwrap())
        .collect();
    assert!(
        names.contains(&"my-tiger") && names.contains(&"tiger"),
        "{names:?}"
    );
    let (status, _) = app.get(&bob, "/v1/domains/my-tiger").await;
    assert_eq!(status, 404);
    let (status, body) = app
        .post(
            &bob,
            "/v1/sessions",
            json!({"domain": "my-tiger", "models": "oracle", "world": {"seed": 1}}),
        )
        .await;
    assert_eq!(
        (status.as_u16(), body["code"].as_str()),
        (404, Some("unknown_domain"))
    );

    // Its oracle runs the world and plans: an episode to done.
    let (status, session) = app
        .post(
            &alice,
            "/v1/sessions",
            json!({"domain": "my-tiger", "models": "oracle", "world": {"seed": 1}}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let steps = play(&app, &alice, session["id"].as_str().unwrap()).await;
    assert_eq!(steps.last().unwrap()["done"], true);

    // Names are unique per user and cannot shadow a built-in domain.
    for name in ["my-tiger", "tiger"] {
        let (status, body) = app
            .post(&alice, "/v1/domains", tiger_registration(name))
            .await;
        assert_eq!(
            (status.as_u16(), body["code"].as_str()),
            (409, Some("conflict")),
            "{body}"
        );
    }

    // Bad registrations: each a 422 naming its field, and no folder is left behind.
    let mut reading_host_files = tiger_registration("sneaky");
    reading_host_files["api"] = json!(format!(
        "{}\nconst SECRET: &str = include_str!(\"/etc/passwd\");\n",
        reading_host_files["api"].as_str().unwrap()
    ));
    let mut no_model = tiger_registration("no-model");
    no_model["oracle"] = json!("pub fn helper() -> u8 { 0 }\n");
    let mut bad_discount = tiger_registration("bad-discount");
    bad_discount["domain_toml"] = json!(bad_discount["domain_toml"]
        .as_str()
        .unwrap()
        .replace("discount = 0.98", "discount = 2.0"));
    let bad_name = tiger_registration("Bad Name");
    let cases = [
        (reading_host_files, "api"),
        (no_model, "oracle"),
        (bad_discount, "domain_toml"),
        (bad_name, "domain_toml"),
        (json!({"domain_toml": "name = ", "api": ""}), "domain_toml"),
    ];
    for (request, field) in cases {
        let (status, body) = app.post(&alice, "/v1/domains", request).await;
        assert_eq!(status, 422, "{body}");
        assert_eq!(body["field"], field, "{body}");
    }
    let mut left: Vec<String> = std::fs::read_dir(&user_root)
        .unwrap()
        .flatten()
        .flat_map(|user| std::fs::read_dir(user.path()).unwrap().flatten())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["my-tiger"], "only the registered domain is kept");

    // Deleting: not while a session is open on it, never a built-in one, only one's own.
    let session_path = format!("/v1/sessions/{}", session["id"].as_str().unwrap());
    let (status, body) = app
        .call("DELETE", &alice, "/v1/domains/my-tiger", None)
        .await;
    // (`in_use` while the session can still plan, `referenced` once it has ended.)
    assert_eq!(status, 409, "{body}");
    assert_eq!(
        body["dependents"]["sessions"],
        json!([session["id"]]),
        "{body}"
    );
    let (status, _) = app.call("DELETE", &alice, &session_path, None).await;
    assert!(status.is_success());
    let (status, _) = app.call("DELETE", &bob, "/v1/domains/my-tiger", None).await;
    assert_eq!(status, 404);
    let (status, _) = app.call("DELETE", &alice, "/v1/domains/tiger", None).await;
    assert_eq!(status, 403);
    // The closed session is still stored work of the domain: deleted only with it.
    let (status, body) = app
        .call("DELETE", &alice, "/v1/domains/my-tiger", None)
        .await;
    assert_eq!(
        (status.as_u16(), body["code"].as_str()),
        (409, Some("referenced")),
        "{body}"
    );
    assert_eq!(
        body["dependents"]["sessions"],
        json!([session["id"]]),
        "{body}"
    );
    let (status, body) = app
        .call("DELETE", &alice, "/v1/domains/my-tiger?cascade=true", None)
        .await;
    assert_eq!(status, 200, "{body}");
    assert_eq!(
        body["dependents"]["sessions"],
        json!([session["id"]]),
        "{body}"
    );
    let (status, _) = app.get(&alice, "/v1/domains/my-tiger").await;
    assert_eq!(status, 404);
    // The name is free again: registering it anew replaces the domain.
    let (status, body) = app
        .post(&alice, "/v1/domains", tiger_registration("my-tiger"))
        .await;
    assert_eq!(status, 201, "{body}");
}

/// Two servers over one database answer as one (issue 22): a session created on one and planned
/// and stepped alternately through both plays the episode a session of the same seeds plays on
/// one server (each server rebuilds a session the other stepped since it last held it), and the
/// per-user session cap holds across the two.
#[tokio::test]
async fn two_servers_over_one_database_play_one_episode_and_share_the_caps() {
    let mut config = support::config();
    config.service.caps.sessions = 3;
    let a = TestApp::start_with(config.clone()).await;
    let b = TestApp::start_with(config).await;
    let token = a.user("grace").await;
    let create = json!({"domain": "tiger", "models": "oracle", "seed": 3, "world": {"seed": 11}});
    let (status, alone) = a.post(&token, "/v1/sessions", create.clone()).await;
    assert_eq!(status, 201, "{alone}");
    let (status, shared) = a.post(&token, "/v1/sessions", create).await;
    assert_eq!(status, 201, "{shared}");
    let alone = play(&a, &token, alone["id"].as_str().unwrap()).await;

    let id = shared["id"].as_str().unwrap();
    let servers = [&b, &a];
    let mut steps = Vec::new();
    for i in 0..40 {
        let (status, plan) = servers[i % 2]
            .post(&token, &format!("/v1/sessions/{id}/plan"), json!({}))
            .await;
        assert_eq!(status, 200, "{plan}");
        let (status, step) = servers[(i + 1) % 2]
            .post(
                &token,
                &format!("/v1/sessions/{id}/step"),
                json!({"action": plan["action"]}),
            )
            .await;
        assert_eq!(status, 200, "step {i}: {step}");
        let ended = step["ended"] == true;
        steps.push(step);
        if ended {
            break;
        }
    }
    let played = |steps: &[Value]| -> Vec<Value> {
        steps
            .iter()
            .map(|s| {
                json!([
                    s["action"],
                    s["observation"],
                    s["reward"],
                    s["done"],
                    s["belief"]
                ])
            })
            .collect()
    };
    assert!(steps.len() > 1, "{steps:?}");
    assert_eq!(played(&steps), played(&alone));
    let (_, shown) = b.get(&token, &format!("/v1/sessions/{id}")).await;
    assert_eq!(shown["history"].as_array().unwrap().len(), steps.len());

    // Both sessions ended, so none counts; three creates at once through each server: the cap
    // of 3 holds across the two.
    let create = json!({"domain": "tiger", "models": "oracle"});
    let creates = (0..6).map(|i| {
        let server = if i % 2 == 0 { &a } else { &b };
        server.post(&token, "/v1/sessions", create.clone())
    });
    let statuses: Vec<u16> = futures_util::future::join_all(creates)
        .await
        .into_iter()
        .map(|(status, _)| status.as_u16())
        .collect();
    let mut sorted = statuses.clone();
    sorted.sort();
    assert_eq!(sorted, [201, 201, 201, 429, 429, 429], "{statuses:?}");
}
