//! A lab server that one user cannot take down and that never loses work to a delete (issue
//! 32): deletes refused while stored work refers to what they delete, and cascades that delete
//! exactly what they report, on every resource; a domain's registration and deletion killed
//! (SIGKILL) at each of their steps and found whole after a restart; per-user rates per route
//! class; the sandbox pool's wall budget, its cancellation when a client goes away, and the
//! memory budget on what guests return; connection hygiene (header timeout, streams per user,
//! local mode's host and origin checks, the metrics token).

use std::time::Duration;

use pomdp_coder::edge::config::{Rate, Secret};
use pomdp_coder::edge::http::Options;
use serde_json::{json, Value};

use crate::http::{metric, metrics_of, ChildServer, TestApp};
use crate::support;

/// Polls `path` until its `state` is no longer queued or running, and returns it.
async fn settled(app: &TestApp, token: &str, path: &str) -> Value {
    for _ in 0..1200 {
        let (_, body) = app.get(token, path).await;
        if body["state"] != "queued" && body["state"] != "running" {
            return body;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    panic!("{path} never settled");
}

fn ids(body: &Value, kind: &str) -> Vec<String> {
    let mut ids: Vec<String> = body["dependents"][kind]
        .as_array()
        .unwrap_or_else(|| panic!("dependents.{kind} in {body}"))
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    ids.sort();
    ids
}

/// A Tiger dataset, a tabular run on it, the model set it made, and a session planning with
/// that set: the dataset and the set cannot be deleted while the session plans; once it is
/// closed they are refused with 409 naming the run, the set and the session, until the cascade
/// deletes exactly those. Another dataset of the user is untouched.
#[tokio::test]
async fn a_dataset_in_use_is_not_deleted_and_its_cascade_deletes_exactly_what_it_names() {
    let app = TestApp::start().await;
    let token = app.user("ana").await;
    let (status, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    assert_eq!(status, 201, "{dataset}");
    let (_, other) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    let ds = dataset["id"].as_str().unwrap().to_string();
    let (status, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": ds, "kinds": ["observation"], "proposer": "tabular"}),
        )
        .await;
    assert_eq!(status, 201, "{run}");
    let run_id = run["id"].as_str().unwrap().to_string();
    let run = settled(&app, &token, &format!("/v1/learning-runs/{run_id}")).await;
    assert_eq!(run["state"], "succeeded", "{run}");
    let set = run["model_set_id"].as_str().unwrap().to_string();
    let (status, session) = app
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "tiger", "models": set, "particles": 100, "world": {"seed": 1}}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let sid = session["id"].as_str().unwrap().to_string();

    // While the session plans, neither the dataset nor the set goes, cascade or not.
    for path in [
        format!("/v1/datasets/{ds}"),
        format!("/v1/datasets/{ds}?cascade=true"),
        format!("/v1/model-sets/{set}"),
        format!("/v1/model-sets/{set}?cascade=true"),
    ] {
        let (status, body) = app.delete(&token, &path).await;
        assert_eq!(
            (status.as_u16(), body["code"].as_str()),
            (409, Some("in_use")),
            "{path}: {body}"
        );
        assert_eq!(ids(&body, "sessions"), [sid.as_str()], "{body}");
    }
    let (status, _) = app
        .post(&token, &format!("/v1/sessions/{sid}/plan"), json!({}))
        .await;
    assert_eq!(status, 200, "the session plans on with its model set");

    // Closed, the session is a dependent like the others.
    let (status, _) = app.delete(&token, &format!("/v1/sessions/{sid}")).await;
    assert_eq!(status, 204);
    let before = app.checksum().await;
    let (status, refused) = app.delete(&token, &format!("/v1/datasets/{ds}")).await;
    assert_eq!(
        (status.as_u16(), refused["code"].as_str()),
        (409, Some("referenced")),
        "{refused}"
    );
    assert_eq!(ids(&refused, "learning_runs"), [run_id.as_str()]);
    assert_eq!(ids(&refused, "model_sets"), [set.as_str()]);
    assert_eq!(ids(&refused, "sessions"), [sid.as_str()]);
    assert!(
        refused["message"].as_str().unwrap().contains(&run_id),
        "{refused}"
    );
    assert_eq!(
        app.checksum().await,
        before,
        "a refused delete wrote something"
    );

    let (status, deleted) = app
        .delete(&token, &format!("/v1/datasets/{ds}?cascade=true"))
        .await;
    assert_eq!(status, 200, "{deleted}");
    assert_eq!(deleted["id"], ds);
    assert_eq!(
        deleted["dependents"], refused["dependents"],
        "the cascade deleted what the 409 named"
    );
    for path in [
        format!("/v1/datasets/{ds}"),
        format!("/v1/learning-runs/{run_id}"),
        format!("/v1/learning-runs/{run_id}/nodes"),
        format!("/v1/model-sets/{set}"),
    ] {
        let (status, _) = app.get(&token, &path).await;
        assert_eq!(status, 404, "{path} outlived the cascade");
    }
    let (status, _) = app
        .get(
            &token,
            &format!("/v1/datasets/{}", other["id"].as_str().unwrap()),
        )
        .await;
    assert_eq!(status, 200, "another dataset went with it");
}

/// A program a model set was assembled from, and a learning run its model set refers to: each
/// refused with its referrers named, each deleted with exactly them by the cascade; a resource
/// nothing refers to is deleted at once; another user's is not found.
#[tokio::test]
async fn programs_runs_and_model_sets_follow_the_same_rule() {
    let app = TestApp::start().await;
    let token = app.user("bea").await;
    let source =
        std::fs::read_to_string(support::project_dir().join("domains/tiger/oracle.rs")).unwrap();
    let (status, program) = app
        .post(
            &token,
            "/v1/programs",
            json!({"domain": "tiger", "kind": "observation", "source": source}),
        )
        .await;
    assert_eq!(status, 201, "{program}");
    let pid = program["id"].as_str().unwrap().to_string();
    let (status, set) = app
        .post(
            &token,
            "/v1/model-sets",
            json!({"domain": "tiger", "programs": {"observation": pid}}),
        )
        .await;
    assert_eq!(status, 201, "{set}");
    let msid = set["id"].as_str().unwrap().to_string();
    let stranger = app.user("cy").await;
    let (status, _) = app
        .delete(&stranger, &format!("/v1/programs/{pid}?cascade=true"))
        .await;
    assert_eq!(status, 404, "another user's program");

    let (status, refused) = app.delete(&token, &format!("/v1/programs/{pid}")).await;
    assert_eq!(
        (status.as_u16(), refused["code"].as_str()),
        (409, Some("referenced")),
        "{refused}"
    );
    assert_eq!(ids(&refused, "model_sets"), [msid.as_str()]);
    let (status, deleted) = app
        .delete(&token, &format!("/v1/programs/{pid}?cascade=true"))
        .await;
    assert_eq!(status, 200, "{deleted}");
    assert_eq!(ids(&deleted, "model_sets"), [msid.as_str()]);
    for path in [
        format!("/v1/programs/{pid}"),
        format!("/v1/model-sets/{msid}"),
    ] {
        assert_eq!(app.get(&token, &path).await.0, 404, "{path}");
    }

    // A run whose model set refers to it: refused, then deleted with its set.
    let (_, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    let (_, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": dataset["id"], "kinds": ["reward"], "proposer": "tabular"}),
        )
        .await;
    let run_id = run["id"].as_str().unwrap().to_string();
    let run = settled(&app, &token, &format!("/v1/learning-runs/{run_id}")).await;
    let set = run["model_set_id"].as_str().unwrap().to_string();
    let (status, refused) = app
        .delete(&token, &format!("/v1/learning-runs/{run_id}"))
        .await;
    assert_eq!(status, 409, "{refused}");
    assert_eq!(ids(&refused, "model_sets"), [set.as_str()]);
    // The set on its own has nothing referring to it: it goes at once, and the run stays.
    let (status, deleted) = app.delete(&token, &format!("/v1/model-sets/{set}")).await;
    assert_eq!(status, 200, "{deleted}");
    assert_eq!(deleted["dependents"]["learning_runs"], json!([]));
    let (status, run) = app
        .get(&token, &format!("/v1/learning-runs/{run_id}"))
        .await;
    assert_eq!(status, 200);
    assert!(
        run["model_set_id"].is_null(),
        "the run still names its deleted set: {run}"
    );
    let (status, _) = app
        .delete(&token, &format!("/v1/learning-runs/{run_id}"))
        .await;
    assert_eq!(status, 200);
    // The dataset has nothing referring to it any more.
    let path = format!("/v1/datasets/{}", dataset["id"].as_str().unwrap());
    assert_eq!(app.delete(&token, &path).await.0, 200);
}

/// An experiment refers to the datasets and runs it made: the demonstrations it stored for its
/// learning method are refused while the experiment is stored, naming it and its run; the
/// experiment is deleted on its own (what it made stays), then the dataset with its run.
#[tokio::test]
async fn an_experiment_keeps_what_it_made_until_it_is_deleted() {
    let app = TestApp::start().await;
    let token = app.user("dee").await;
    let oracle =
        std::fs::read_to_string(support::project_dir().join("domains/tiger/oracle.rs")).unwrap();
    // Hand-written (scripted) replies: the oracle's functions for each kind.
    let script: String = ["initial", "transition", "observation", "reward"]
        .iter()
        .map(|kind| format!("=== {kind}\nThe oracle.\n\n```rust\n{oracle}```\n"))
        .collect();
    let (status, experiment) = app
        .post(
            &token,
            "/v1/experiments",
            json!({"domains": ["tiger"], "methods": ["oracle", "ours-offline"], "seeds": 1,
                   "episodes": 1, "proposer": {"scripted": script}}),
        )
        .await;
    assert_eq!(status, 201, "{experiment}");
    let id = experiment["id"].as_str().unwrap().to_string();
    let done = settled(&app, &token, &format!("/v1/experiments/{id}")).await;
    assert_eq!(done["state"], "succeeded", "{done}");
    let (_, datasets) = app.get(&token, "/v1/datasets").await;
    let made = datasets["datasets"][0]["id"].as_str().unwrap().to_string();
    let (status, refused) = app.delete(&token, &format!("/v1/datasets/{made}")).await;
    assert_eq!(status, 409, "{refused}");
    assert_eq!(ids(&refused, "experiments"), [id.as_str()], "{refused}");
    let runs = ids(&refused, "learning_runs");
    assert_eq!(runs.len(), 1, "{refused}");
    let (status, deleted) = app.delete(&token, &format!("/v1/experiments/{id}")).await;
    assert_eq!(status, 200, "{deleted}");
    assert_eq!(
        app.get(&token, &format!("/v1/experiments/{id}")).await.0,
        404
    );
    let (status, _) = app
        .get(&token, &format!("/v1/learning-runs/{}", runs[0]))
        .await;
    assert_eq!(status, 200, "the run the experiment made stays");
    let (status, deleted) = app
        .delete(&token, &format!("/v1/datasets/{made}?cascade=true"))
        .await;
    assert_eq!(status, 200, "{deleted}");
    assert_eq!(ids(&deleted, "learning_runs"), runs);
    assert_eq!(ids(&deleted, "experiments"), Vec::<String>::new());
}

fn blob_files() -> Value {
    let dir = support::project_dir().join("tests/domains/blob");
    let read = |file: &str| std::fs::read_to_string(dir.join(file)).unwrap();
    json!({"domain_toml": read("domain.toml"), "api": read("api.rs"), "oracle": read("oracle.rs")})
}

fn blob_episode() -> Value {
    json!([[{"state": {"data": [1]}, "action": "WAIT", "observation": {"size": 1},
             "reward": 0.0, "done": true, "next_state": {"data": [1]}}]])
}

/// A registered domain with a dataset of it: deleting the domain is refused naming the
/// dataset, the cascade deletes both, and the name can be registered again.
#[tokio::test]
async fn a_domain_with_stored_work_is_deleted_only_with_it() {
    let app = TestApp::start().await;
    let token = app.user("eve").await;
    let (status, body) = app.post(&token, "/v1/domains", blob_files()).await;
    assert_eq!(status, 201, "{body}");
    let (status, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "blob", "episodes": blob_episode()}),
        )
        .await;
    assert_eq!(status, 201, "{dataset}");
    let ds = dataset["id"].as_str().unwrap().to_string();
    let (status, refused) = app.delete(&token, "/v1/domains/blob").await;
    assert_eq!(
        (status.as_u16(), refused["code"].as_str()),
        (409, Some("referenced")),
        "{refused}"
    );
    assert_eq!(ids(&refused, "datasets"), [ds.as_str()]);
    assert_eq!(
        app.get(&token, "/v1/domains/blob").await.0,
        200,
        "a refused delete kept the domain"
    );
    let (status, deleted) = app.delete(&token, "/v1/domains/blob?cascade=true").await;
    assert_eq!(status, 200, "{deleted}");
    assert_eq!(ids(&deleted, "datasets"), [ds.as_str()]);
    assert_eq!(app.get(&token, "/v1/domains/blob").await.0, 404);
    assert_eq!(app.get(&token, &format!("/v1/datasets/{ds}")).await.0, 404);
    let (status, body) = app.post(&token, "/v1/domains", blob_files()).await;
    assert_eq!(status, 201, "registered again: {body}");
}

/// Whether the data folder's copy of `user_id`'s domain `name` and the store's row agree, and
/// which of the two states they agree on.
async fn registered_here(data: &std::path::Path, user_id: &str, name: &str) -> bool {
    let store = pomdp_coder::store::Store::open(data).await.unwrap();
    let row = store.domain_files(user_id, name).await.unwrap().is_some();
    let folder = data
        .join("domains")
        .join(user_id)
        .join(name)
        .join("domain.toml")
        .is_file();
    assert_eq!(
        row, folder,
        "the store says {row}, the folder says {folder}"
    );
    let staging = data.join("domains").join(".staging");
    let left = std::fs::read_dir(&staging).map(|d| d.count()).unwrap_or(0);
    assert_eq!(
        left,
        0,
        "half-done folders were left in {}",
        staging.display()
    );
    row
}

/// A registration and a deletion killed with SIGKILL at each of their steps: after a restart
/// the store and the folder agree, and the name is usable (registered, or free to register).
#[tokio::test]
async fn a_registration_or_deletion_killed_at_any_step_leaves_the_old_state_or_the_new() {
    let config = support::config();
    let data = config.data_dir.clone();
    let store = pomdp_coder::store::Store::open(&data).await.unwrap();
    let (user, token) = store.create_user("fay", false).await.unwrap();
    drop(store);
    let client = reqwest::Client::new();
    let send = |base: &str, method: reqwest::Method, path: &str, body: Option<Value>| {
        let mut request = client
            .request(method, format!("{base}{path}"))
            .bearer_auth(&token)
            .timeout(Duration::from_secs(300));
        if let Some(body) = body {
            request = request.json(&body);
        }
        request.send()
    };
    for point in [
        "register:checked",
        "register:row-saved",
        "register:published",
    ] {
        let dying = ChildServer::start_with_env(&data, &[("POMDP_CODER_CRASH_AT", point)]);
        let answer = send(
            &dying.base,
            reqwest::Method::POST,
            "/v1/domains",
            Some(blob_files()),
        )
        .await;
        assert!(
            answer.is_err(),
            "{point}: the server answered instead of dying"
        );
        dying.kill();
        let server = ChildServer::start(&data);
        let registered = registered_here(&data, &user.id, "blob").await;
        assert_eq!(registered, point != "register:checked", "{point}");
        let path = if registered {
            "/v1/domains/blob"
        } else {
            "/v1/domains"
        };
        let (method, body) = if registered {
            (reqwest::Method::DELETE, None)
        } else {
            (reqwest::Method::POST, Some(blob_files()))
        };
        let status = send(&server.base, method, path, body)
            .await
            .unwrap()
            .status();
        assert!(
            status.is_success(),
            "{point}: the name is not usable ({status})"
        );
        server.kill();
        // Back to no domain for the next point.
        if !registered {
            let server = ChildServer::start(&data);
            let gone = send(
                &server.base,
                reqwest::Method::DELETE,
                "/v1/domains/blob",
                None,
            )
            .await;
            assert!(gone.unwrap().status().is_success());
            server.kill();
        }
    }
    for point in ["delete:withdrawn", "delete:row-deleted"] {
        let server = ChildServer::start(&data);
        let made = send(
            &server.base,
            reqwest::Method::POST,
            "/v1/domains",
            Some(blob_files()),
        )
        .await;
        assert_eq!(made.unwrap().status(), 201, "{point}");
        server.kill();
        let dying = ChildServer::start_with_env(&data, &[("POMDP_CODER_CRASH_AT", point)]);
        let answer = send(
            &dying.base,
            reqwest::Method::DELETE,
            "/v1/domains/blob",
            None,
        )
        .await;
        assert!(
            answer.is_err(),
            "{point}: the server answered instead of dying"
        );
        dying.kill();
        let server = ChildServer::start(&data);
        let registered = registered_here(&data, &user.id, "blob").await;
        assert_eq!(registered, point == "delete:withdrawn", "{point}");
        if registered {
            let status = send(&server.base, reqwest::Method::GET, "/v1/domains/blob", None).await;
            assert_eq!(
                status.unwrap().status(),
                200,
                "{point}: the restored domain reads"
            );
            let gone = send(
                &server.base,
                reqwest::Method::DELETE,
                "/v1/domains/blob",
                None,
            )
            .await;
            assert!(gone.unwrap().status().is_success(), "{point}");
        } else {
            let again = send(
                &server.base,
                reqwest::Method::POST,
                "/v1/domains",
                Some(blob_files()),
            )
            .await;
            assert_eq!(again.unwrap().status(), 201, "{point}: the name is free");
            let gone = send(
                &server.base,
                reqwest::Method::DELETE,
                "/v1/domains/blob",
                None,
            )
            .await;
            assert!(gone.unwrap().status().is_success(), "{point}");
        }
        server.kill();
    }
}

/// One user's sandbox requests past their class's rate answer 429 with `Retry-After`; the same
/// user's reads and another user's sandbox requests go on.
#[tokio::test]
async fn rates_are_per_user_and_per_route_class_with_retry_after() {
    let mut config = support::config();
    config.service.rates.sandbox = Rate::new(1, 2);
    let app = TestApp::start_with(config).await;
    let (token, other) = (app.user("gil").await, app.user("hal").await);
    let episodes =
        json!([[{"action": "LISTEN", "observation": "HEAR_LEFT", "reward": 0.0, "done": false}]]);
    let evidence = json!({"domain": "tiger", "episodes": episodes});
    let mut limited = None;
    for _ in 0..6 {
        let response = app
            .client
            .post(format!("{}/v1/programs/evidence", app.base))
            .bearer_auth(&token)
            .json(&evidence)
            .send()
            .await
            .unwrap();
        if response.status() == 429 {
            let wait = response.headers()["retry-after"]
                .to_str()
                .unwrap()
                .to_string();
            limited = Some((wait, response.json::<Value>().await.unwrap()));
            break;
        }
    }
    let (wait, body) =
        limited.expect("six evidence requests at once passed a rate of 1/s, bursts of 2");
    assert_eq!(body["code"], "rate_limited", "{body}");
    assert!(
        wait.parse::<u64>().is_ok_and(|s| s >= 1),
        "Retry-After: {wait}"
    );
    assert!(
        body["message"].as_str().unwrap().contains("sandbox"),
        "{body}"
    );
    assert_eq!(
        app.get(&token, "/v1/domains").await.0,
        200,
        "reads have their own bucket"
    );
    let (status, body) = app.post(&other, "/v1/programs/evidence", evidence).await;
    assert_eq!(status, 200, "another user was limited: {body}");
}

/// A Tiger observation program that spins about as long as its fuel allows on every call and
/// makes a continuous draw (so its distributions are sampled, call after call).
const SPINNER: &str = r#"
fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    let mut x = (rng.uniform(0.0, 1.0) * 1.0e9) as u64 | 1;
    for _ in 0..2_000_000u32 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
    }
    match (action, x % 2) {
        (Action::Listen, 0) if next_state.tiger_location == 0 => Observation::HearLeft,
        (Action::Listen, _) => Observation::HearRight,
        _ => Observation::None,
    }
}
"#;

/// Submits [`SPINNER`] and returns its id.
async fn spinner(app: &TestApp, token: &str) -> String {
    let (status, program) = app
        .post(
            token,
            "/v1/programs",
            json!({"domain": "tiger", "kind": "observation", "source": SPINNER}),
        )
        .await;
    assert_eq!(status, 201, "{program}");
    assert_eq!(program["outcome"], "ok", "{program}");
    program["id"].as_str().unwrap().to_string()
}

fn listening() -> Value {
    json!({"condition": {"next_state": {"tiger_location": 0}, "action": "LISTEN"}, "samples": 100000})
}

/// A distribution far past the request's budget answers 422 `budget_exceeded` within about
/// the budget, and the pool is idle again; one whose client goes away stops within two seconds,
/// counted as cancelled.
#[tokio::test]
async fn sandbox_work_stops_at_its_budget_and_when_its_client_goes_away() {
    let mut config = support::config();
    config.service.request_budget = Duration::from_secs(2);
    let app = TestApp::start_with(config).await;
    let token = app.user("ida").await;
    let id = spinner(&app, &token).await;
    let path = format!("/v1/programs/{id}/distribution");
    let start = std::time::Instant::now();
    let (status, body) = app.post(&token, &path, listening()).await;
    let took = start.elapsed();
    assert_eq!(
        (status.as_u16(), body["code"].as_str()),
        (422, Some("budget_exceeded")),
        "{body}"
    );
    assert!(body["message"].as_str().unwrap().contains("2 s"), "{body}");
    assert!(
        took < Duration::from_secs(6),
        "the budget of 2 s took {took:?}"
    );

    let idle = |text: &str| metric(text, "pomdp_coder_sandbox_work_running") == Some(0.0);
    let cancelled = |text: &str| {
        metric(
            text,
            "pomdp_coder_sandbox_work_stopped_total{reason=\"cancelled\"}",
        )
        .unwrap_or(0.0)
    };
    let before = cancelled(&metrics_of(&app.client, &app.base).await);
    let gone = app
        .client
        .post(format!("{}{path}", app.base))
        .bearer_auth(&token)
        .json(&listening())
        .timeout(Duration::from_millis(700))
        .send()
        .await;
    assert!(gone.is_err(), "the distribution answered within 0.7 s");
    let left = std::time::Instant::now();
    loop {
        let text = metrics_of(&app.client, &app.base).await;
        if idle(&text) && cancelled(&text) > before {
            break;
        }
        assert!(
            left.elapsed() < Duration::from_secs(2),
            "still working 2 s after the client left:\n{text}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// A program whose every initial state is 64 KiB of distinct bytes, asked for 100 000 samples
/// against a 1 MiB budget of kept outcomes: the answer is the out-of-memory failure naming the
/// budget, at once, not gigabytes later.
#[tokio::test]
async fn a_distribution_of_large_distinct_outputs_stops_at_the_memory_budget() {
    let mut config = support::config();
    config.limits.outcome_bytes = 1 << 20;
    let app = TestApp::start_with(config).await;
    let token = app.user("jo").await;
    let (status, body) = app.post(&token, "/v1/domains", blob_files()).await;
    assert_eq!(status, 201, "{body}");
    let (_, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "blob", "episodes": blob_episode()}),
        )
        .await;
    let bomb = r#"
fn initial_func(_empty_state: &State, rng: &mut Rng) -> State {
    let x = rng.uniform(0.0, 1.0);
    let mut data = x.to_le_bytes().to_vec();
    data.resize(65536, 7);
    State { data }
}
"#;
    let (status, program) = app
        .post(
            &token,
            "/v1/programs",
            json!({"domain": "blob", "kind": "initial", "source": bomb, "dataset": dataset["id"]}),
        )
        .await;
    assert_eq!(status, 201, "{program}");
    let id = program["id"].as_str().unwrap();
    let start = std::time::Instant::now();
    let (status, answer) = app
        .post(
            &token,
            &format!("/v1/programs/{id}/distribution"),
            json!({"condition": {}, "samples": 100000}),
        )
        .await;
    assert_eq!(status, 200, "{answer}");
    assert_eq!(answer["outcome"], "out_of_memory", "{answer}");
    assert!(answer.to_string().contains("1 MiB"), "{answer}");
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{:?}",
        start.elapsed()
    );
}

/// Local mode answers loopback hosts only and refuses requests from other web origins.
#[tokio::test]
async fn local_mode_refuses_other_hosts_and_cross_origin_requests() {
    let options = Options {
        local: true,
        ..Options::default()
    };
    let app = TestApp::start_with_options(support::config(), options).await;
    let get = |host: &str, origin: Option<&str>| {
        let mut request = app
            .client
            .get(format!("{}/v1/domains", app.base))
            .header("host", host);
        if let Some(origin) = origin {
            request = request.header("origin", origin);
        }
        request.send()
    };
    let port = app.base.rsplit(':').next().unwrap().to_string();
    let ok = get(&format!("127.0.0.1:{port}"), None).await.unwrap();
    assert_eq!(ok.status(), 200);
    let same = get(
        &format!("localhost:{port}"),
        Some(&format!("http://localhost:{port}")),
    )
    .await;
    assert_eq!(same.unwrap().status(), 200);
    let rebound = get("attacker.example", None).await.unwrap();
    assert_eq!(rebound.status(), 403);
    let body: Value = rebound.json().await.unwrap();
    assert_eq!(body["code"], "not_loopback");
    let page = get(
        &format!("127.0.0.1:{port}"),
        Some("https://attacker.example"),
    )
    .await
    .unwrap();
    assert_eq!(page.status(), 403);
    let body: Value = page.json().await.unwrap();
    assert_eq!(body["code"], "cross_origin");
}

/// `/metrics` with a token answers only that token; a client that never finishes its headers
/// is cut off at the header timeout; a user holds at most the streams the cap allows.
#[tokio::test]
async fn the_metrics_token_the_header_timeout_and_the_stream_cap_hold() {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let mut config = support::config();
    config.service.metrics_token = Some(Secret("m3trics".into()));
    config.service.header_read_timeout = Duration::from_secs(1);
    let app = TestApp::start_with(config).await;
    let metrics = format!("{}/metrics", app.base);
    assert_eq!(app.client.get(&metrics).send().await.unwrap().status(), 401);
    let wrong = app
        .client
        .get(&metrics)
        .bearer_auth("nope")
        .send()
        .await
        .unwrap();
    assert_eq!(wrong.status(), 401);
    let right = app
        .client
        .get(&metrics)
        .bearer_auth("m3trics")
        .send()
        .await
        .unwrap();
    assert_eq!(right.status(), 200);

    let address = app.base.strip_prefix("http://").unwrap().to_string();
    let mut slow = tokio::net::TcpStream::connect(&address).await.unwrap();
    slow.write_all(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
        .await
        .unwrap();
    let mut buffer = Vec::new();
    let read = tokio::time::timeout(Duration::from_secs(5), slow.read_to_end(&mut buffer)).await;
    assert!(
        read.is_ok(),
        "the connection was still open 5 s after a 1 s header timeout"
    );

    // A learning run whose LLM never answers: its event stream stays open.
    use crate::fake_llm::{Behaviour, FakeLlm};
    let fake = FakeLlm::start(vec![], Some(Behaviour::Hang));
    drop(app);
    let mut config = support::config();
    config.service.max_streams_per_user = 1;
    let options = Options {
        llm: Some(pomdp_coder::llm::client::LlmConfig::new(
            &fake.base_url,
            "fake-model",
        )),
        ..Options::default()
    };
    let app = TestApp::start_with_options(config, options).await;
    let token = app.user("kim").await;
    let (_, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    let (status, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": dataset["id"], "kinds": ["observation"], "proposer": "openai"}),
        )
        .await;
    assert_eq!(status, 201, "{run}");
    let events = format!(
        "{}/v1/learning-runs/{}/events",
        app.base,
        run["id"].as_str().unwrap()
    );
    let first = app
        .client
        .get(&events)
        .bearer_auth(&token)
        .send()
        .await
        .unwrap();
    assert_eq!(first.status(), 200);
    let second = app
        .client
        .get(&events)
        .bearer_auth(&token)
        .send()
        .await
        .unwrap();
    assert_eq!(second.status(), 429);
    let body: Value = second.json().await.unwrap();
    assert_eq!(body["code"], "too_many_streams", "{body}");
    drop(first);
    // The slot comes back with the stream.
    let mut reopened = None;
    for _ in 0..100 {
        let again = app
            .client
            .get(&events)
            .bearer_auth(&token)
            .send()
            .await
            .unwrap();
        if again.status() == 200 {
            reopened = Some(again);
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert!(
        reopened.is_some(),
        "a closed stream did not give its slot back"
    );
}
