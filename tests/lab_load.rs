//! The service under a lab's load: sessions evicted from a small live-session cache come back
//! from the store exactly as they were, sessions that read their model set's answers other
//! sessions filled play as if alone, and one user's compiles do not hold another's back.

use serde_json::{json, Value};

use crate::http::TestApp;
use crate::support;

/// The answers of each step of `id`, planned then stepped, one pair per call.
async fn plan_and_step(app: &TestApp, token: &str, id: &str) -> Value {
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
    json!({"plan": plan["action"], "step": step})
}

/// A budget no session fits in: every request on one session evicts the others.
const EVICT_ALL: usize = 1;

#[tokio::test]
async fn sessions_evicted_by_the_memory_budget_come_back_as_they_were() {
    sessions_in_turns_play_as_one_alone(
        json!({"domain": "tiger", "world": {"seed": 11}, "seed": 4, "particles": 300}),
        EVICT_ALL,
    )
    .await;
}

/// A session's planner reads the answers its program's sessions keep (the shared answers live
/// while some session of the program does): a Lava session restored for every request, whose
/// answers come and go, must plan exactly as the one kept.
#[tokio::test]
async fn a_minigrid_session_plans_the_same_whether_its_planner_remembered_or_not() {
    sessions_in_turns_play_as_one_alone(
        json!({"domain": "minigrid-lava", "world": {"seed": 3}, "seed": 8}),
        EVICT_ALL,
    )
    .await;
}

/// The answers of each step of a session made by `create`, played to its end.
async fn play_to_end(app: &TestApp, token: &str, create: &Value) -> Vec<Value> {
    let (status, session) = app.post(token, "/v1/sessions", create.clone()).await;
    assert_eq!(status, 201, "{session}");
    let id = session["id"].as_str().unwrap();
    let mut played = Vec::new();
    loop {
        let pair = plan_and_step(app, token, id).await;
        let ended = pair["step"]["ended"] == true;
        played.push(pair);
        if ended {
            return played;
        }
    }
}

/// Lava sessions read the answers of their program that other sessions filled, in those
/// sessions' order (other worlds, other beliefs): each plays exactly as it does on a server of
/// its own.
#[tokio::test]
async fn minigrid_sessions_on_answers_other_episodes_filled_play_as_alone() {
    let lava = |world: u64, seed: u64| json!({"domain": "minigrid-lava", "world": {"seed": world}, "seed": seed});
    let shared = TestApp::start_with(support::config()).await;
    let token = shared.user("lab").await;
    // A session that stays live keeps the program's answers alive between the episodes.
    let (status, keeper) = shared.post(&token, "/v1/sessions", lava(1, 1)).await;
    assert_eq!(status, 201, "{keeper}");
    for (world, seed) in [(9, 7), (10, 8)] {
        play_to_end(&shared, &token, &lava(world, seed)).await;
    }
    for (world, seed) in [(5, 2), (6, 3), (7, 4)] {
        let on_shared = play_to_end(&shared, &token, &lava(world, seed)).await;
        let alone_app = TestApp::start_with(support::config()).await;
        let alone_token = alone_app.user("alone").await;
        let alone = play_to_end(&alone_app, &alone_token, &lava(world, seed)).await;
        assert_eq!(
            on_shared, alone,
            "world {world}: a session on shared answers played otherwise than alone"
        );
    }
}

/// Three sessions made by `create`: the first played alone to its end, the other two in turns
/// under a live-session cache of `cache_bytes` (with [`EVICT_ALL`], each of their requests
/// restores it from the store); every answer of the two matches the first's.
async fn sessions_in_turns_play_as_one_alone(create: Value, cache_bytes: usize) {
    let mut config = support::config();
    config.service.session_cache_bytes = cache_bytes;
    let app = TestApp::start_with(config).await;
    let token = app.user("lab").await;
    let mut ids = Vec::new();
    for _ in 0..3 {
        let (status, session) = app.post(&token, "/v1/sessions", create.clone()).await;
        assert_eq!(status, 201, "{session}");
        ids.push(session["id"].as_str().unwrap().to_string());
    }
    // The first played alone (it is never evicted while it is the one answered); the other two
    // in turns, so each of their requests restores it from the store.
    let mut alone = Vec::new();
    loop {
        let pair = plan_and_step(&app, &token, &ids[0]).await;
        let ended = pair["step"]["ended"] == true;
        alone.push(pair);
        if ended {
            break;
        }
    }
    let mut turns = vec![Vec::new(), Vec::new()];
    for _ in 0..alone.len() {
        for (k, id) in ids[1..].iter().enumerate() {
            turns[k].push(plan_and_step(&app, &token, id).await);
        }
    }
    for played in &turns {
        assert_eq!(
            played, &alone,
            "a session played in turns did not play as the one alone"
        );
    }
    let (status, view) = app.get(&token, &format!("/v1/sessions/{}", ids[2])).await;
    assert_eq!(status, 200, "{view}");
    assert_eq!(view["history"].as_array().unwrap().len(), alone.len());
}

#[tokio::test]
async fn one_users_queue_of_compiles_does_not_hold_back_another_users_first() {
    let mut config = support::config();
    config.limits.max_concurrent_compiles = 1;
    let app = TestApp::start_with(config).await;
    let (busy, other) = (app.user("busy").await, app.user("other").await);
    let oracle =
        std::fs::read_to_string(support::project_dir().join("domains/tiger/oracle.rs")).unwrap();
    // Each variant is a new source, so a real compile (not the artifact cache).
    let program = |variant: &str| json!({"domain": "tiger", "kind": "transition", "source": format!("{oracle}\n// {variant}\n")});
    // The domain's libraries and codec built first, so the queue below is of candidates only.
    let (status, body) = app.post(&busy, "/v1/programs", program("warm")).await;
    assert_eq!(status, 201, "{body}");
    let finished = std::sync::Mutex::new(Vec::new());
    let submit = |token: &str, who: &'static str, variant: String| {
        let (app, finished, body) = (&app, &finished, program(&variant));
        let token = token.to_string();
        async move {
            let (status, answer) = app.post(&token, "/v1/programs", body).await;
            assert_eq!(
                (status.as_u16(), &answer["outcome"]),
                (201, &json!("ok")),
                "{answer}"
            );
            finished.lock().unwrap().push(who);
        }
    };
    const BUSY: usize = 8;
    let queue = futures_util::future::join_all(
        (0..BUSY).map(|i| submit(&busy, "busy", format!("busy {i}"))),
    );
    let first = async {
        // Once the busy user's compiles are queued behind the one slot.
        tokio::time::sleep(std::time::Duration::from_millis(400)).await;
        let done_before = finished.lock().unwrap().len();
        submit(&other, "other", "other".to_string()).await;
        done_before
    };
    let (_, done_before) = tokio::join!(queue, first);
    let finished = finished.into_inner().unwrap();
    assert!(
        BUSY - done_before >= 3,
        "the busy user's queue had drained before the other user asked: {finished:?}"
    );
    let position = finished.iter().position(|w| *w == "other").unwrap();
    // First come, first served would finish it after every busy compile still queued (3 or
    // more); fair shares give it the slot after the busy user's running compile.
    assert!(
        position - done_before <= 2,
        "{done_before} busy compiles had finished when the other user asked, and it finished in position {position}: {finished:?}"
    );
}
