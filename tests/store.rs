//! The store's contract, on whichever backend the tests run on (SQLite by default, PostgreSQL
//! when `POMDP_CODER_TEST_POSTGRES` names a server, as `.ci/run`'s second pass does): rows read
//! back as written, writes keyed so a retry never duplicates, caps that hold when two pools (two
//! processes) create at once, the clock's spelling, and clear errors for a database it cannot
//! use.

use guest_sdk::ModelKind;
use pomdp_coder::domain::observed::ObservedStep;
use pomdp_coder::logic::tree::Target;
use pomdp_coder::store::experiments::{EpisodeRow, NewExperiment};
use pomdp_coder::store::jobs::{Jobs, RunState};
use pomdp_coder::store::learning::{ExchangeRow, NewRun, NodeRow, ReadingChanges};
use pomdp_coder::store::sessions::SessionRow;
use pomdp_coder::store::{Db, Store, StoreError};
use serde_json::json;

use crate::support;

/// Two pools on one fresh database, as two processes would hold.
async fn two_pools() -> (Store, Store) {
    let config = support::config();
    (
        config.open_store().await.unwrap(),
        config.open_store().await.unwrap(),
    )
}

/// Episode 0 of Tiger's oracle cell, seed 0, of experiment `experiment_id`.
fn tiger_episode(experiment_id: &str) -> EpisodeRow {
    EpisodeRow {
        experiment_id: experiment_id.to_string(),
        domain: "tiger".into(),
        method: "oracle".into(),
        seed: 0,
        episode: 0,
        world_seed: -1,
        total_return: 9.0,
        discounted_return: 8.5,
        steps: 2,
        success: true,
        random_actions: 0,
        models: "oracle".into(),
        model_set_id: None,
        llm_calls: 0,
        tokens: 0,
        failure: None,
        initial_state: "0".into(),
        trajectory: None,
        wall_ms: 1,
        planner_ms: 1,
        created_at: String::new(),
    }
}

/// `2026-12-20T07:30:00.123Z`, as both backends' clocks are stored.
fn is_timestamp(text: &str) -> bool {
    let b = text.as_bytes();
    b.len() == 24
        && text.ends_with('Z')
        && b[4] == b'-'
        && b[10] == b'T'
        && b[19] == b'.'
        && text[..4].parse::<u32>().is_ok()
        && text[20..23].parse::<u32>().is_ok()
}

fn session(id: &str, user_id: &str) -> SessionRow {
    SessionRow {
        id: id.to_string(),
        user_id: user_id.to_string(),
        domain: "tiger".into(),
        models: pomdp_coder::guest::modelset::Models::Oracle,
        settings: support::tiger()
            .episode_settings(&pomdp_coder::logic::settings::Overrides {
                max_steps: Some(10),
                ..Default::default()
            })
            .unwrap(),
        seed: -7,
        world_seed: Some(i64::MAX),
        world_state: Some(vec![0, 1, 255]),
        world_models: Some("a-model-set".into()),
        belief: vec![1, 2, 3],
        steps: 0,
        done: false,
        rejuvenations_left: 4,
        closed_at: None,
        created_at: String::new(),
        updated_at: String::new(),
    }
}

#[tokio::test]
async fn rows_read_back_as_written_with_the_clock_spelled_alike() {
    let (store, _) = two_pools().await;
    let (user, token) = store.create_user("ada", true).await.unwrap();
    assert!(user.is_admin && is_timestamp(&user.created_at), "{user:?}");
    assert_eq!(
        store.authenticate(&token).await.unwrap(),
        Some(user.clone())
    );
    assert!(matches!(
        store.create_user("ada", false).await,
        Err(StoreError::Conflict(_))
    ));
    assert_eq!(store.revoke_tokens("ada").await.unwrap(), Some(1));
    assert_eq!(store.authenticate(&token).await.unwrap(), None);

    // A dataset counts its episodes and steps in SQL (a JSON function on each backend).
    let episode = json!([
        {"state": 0, "action": 0, "observation": 0, "reward": -1.0, "done": false, "next_state": 0},
        {"state": 0, "action": 1, "observation": 1, "reward": 10.0, "done": true, "next_state": 1}
    ]);
    let steps: Vec<ObservedStep> = serde_json::from_value(episode).unwrap();
    let dataset = store
        .create_observed_dataset(
            &user.id,
            "tiger",
            "seen",
            std::slice::from_ref(&steps),
            "test",
        )
        .await
        .unwrap();
    assert_eq!((dataset.episodes, dataset.steps), (1, 2));
    assert!(dataset.observation_only && is_timestamp(&dataset.created_at));
    assert_eq!(
        store
            .add_episodes(&dataset.id, &[steps.clone(), steps], "test")
            .await
            .unwrap(),
        3
    );
    let listed = store.datasets(&user.id).await.unwrap();
    assert_eq!((listed[0].episodes, listed[0].steps), (3, 6));

    // A session's bytes, extreme integers and booleans.
    let row = store
        .insert_session(&session("s1", &user.id), Some(5))
        .await
        .unwrap();
    assert_eq!(row.world_seed, Some(i64::MAX));
    assert_eq!(row.seed, -7);
    assert_eq!(row.world_state, Some(vec![0, 1, 255]));
    assert_eq!(row.world_models.as_deref(), Some("a-model-set"));
    assert!(!row.done && is_timestamp(&row.updated_at));
}

#[tokio::test]
async fn caps_hold_when_two_processes_create_at_once() {
    let (first, second) = two_pools().await;
    let (user, _) = first.create_user("jo", false).await.unwrap();
    // Sessions: 12 creates at once through both pools, a cap of 4.
    let creates = (0..12).map(|i| {
        let store = if i % 2 == 0 { &first } else { &second };
        let row = session(&format!("s{i}"), &user.id);
        async move { store.insert_session(&row, Some(4)).await }
    });
    let results = futures_util::future::join_all(creates).await;
    let made = results.iter().filter(|r| r.is_ok()).count();
    assert_eq!(made, 4, "{results:?}");
    for refused in results.iter().filter_map(|r| r.as_ref().err()) {
        assert!(
            matches!(refused, StoreError::LimitReached(m) if m.contains("4 of your sessions")),
            "{refused}"
        );
    }
    assert_eq!(first.open_sessions(&user.id).await.unwrap(), 4);

    // Experiments: the same through the jobs' cap.
    let creates = (0..10).map(|i| {
        let store = if i % 2 == 0 { &first } else { &second };
        let user_id = user.id.clone();
        async move {
            store
                .create_experiment(NewExperiment {
                    user_id: &user_id,
                    spec: "{}",
                    proposer: "none",
                    proposer_label: "none",
                    command: "test",
                    max_active: Some(2),
                })
                .await
        }
    });
    let made = futures_util::future::join_all(creates)
        .await
        .into_iter()
        .filter(|r| r.is_ok())
        .count();
    assert_eq!(made, 2);
    assert_eq!(
        first
            .unfinished_jobs(Jobs::Experiments)
            .await
            .unwrap()
            .len(),
        2
    );
}

#[tokio::test]
async fn writes_are_keyed_so_a_retry_never_duplicates() {
    let (store, other) = two_pools().await;
    let (user, _) = store.create_user("kim", false).await.unwrap();

    // A session step is stored once; the second writer of one position is refused.
    let mut row = store
        .insert_session(&session("s", &user.id), None)
        .await
        .unwrap();
    row.steps = 1;
    row.belief = vec![9];
    store
        .record_session_step(&row, 0, &json!({"action": 1}))
        .await
        .unwrap();
    assert!(matches!(
        other
            .record_session_step(&row, 0, &json!({"action": 2}))
            .await,
        Err(StoreError::Conflict(_))
    ));
    assert_eq!(
        store.session_steps("s").await.unwrap(),
        vec![(0, json!({"action": 1}))]
    );
    assert_eq!(
        store.session_step_belief("s", 0).await.unwrap(),
        Some(Some(vec![9]))
    );

    // A node is inserted once, with its parent's Beta; an answered exchange is never replaced.
    let dataset = store
        .create_dataset(&user.id, "tiger", "d", &[], "test")
        .await
        .unwrap();
    let run = store
        .create_run(NewRun {
            user_id: &user.id,
            dataset_id: &dataset.id,
            episodes: 0,
            domain: "tiger",
            kinds: &[Target::Kind(ModelKind::Observation)],
            proposer: "scripted",
            proposer_label: "hand-written (scripted)",
            settings: &support::run_settings(),
            max_active: None,
        })
        .await
        .unwrap();
    assert_eq!(run.state, RunState::Queued);
    let node = |sequence: i64, parent: Option<i64>| NodeRow {
        run_id: run.id.clone(),
        kind: "observation".into(),
        sequence,
        parent,
        source: Some("fn f() {}".into()),
        explanation: String::new(),
        outcome: pomdp_coder::guest::builder::Outcome::Ok,
        diagnostics: String::new(),
        coverage: Some(0.5),
        train_coverage: Some(0.25),
        test_coverage: None,
        test_log_likelihood: Some(-1.5),
        exact: true,
        alpha: 1.0,
        beta: 1.0,
        counterexamples: "[]".into(),
        attempts: 1,
        carried: false,
        created_at: String::new(),
        reading: ReadingChanges::default(),
        fit: None,
    };
    assert!(store.insert_node(&node(0, None), None).await.unwrap());
    assert!(store
        .insert_node(&node(1, Some(0)), Some((1.5, 2.5)))
        .await
        .unwrap());
    assert!(!other
        .insert_node(&node(1, Some(0)), Some((9.0, 9.0)))
        .await
        .unwrap());
    let nodes = store.nodes(&run.id, None).await.unwrap();
    assert_eq!(nodes.len(), 2);
    assert_eq!((nodes[0].alpha, nodes[0].beta), (1.5, 2.5));
    assert!(nodes[1].exact && nodes[1].test_coverage.is_none());

    let exchange = |response: Option<&str>| ExchangeRow {
        run_id: run.id.clone(),
        kind: "observation".into(),
        sequence: 2,
        attempt: 0,
        purpose: pomdp_coder::logic::tree::Purpose::Refine,
        prompt: "[]".into(),
        response: response.map(str::to_string),
        error: None,
        proposer: "test".into(),
        model: "m".into(),
        prompt_tokens: Some(10),
        completion_tokens: None,
        latency_ms: 3,
        created_at: String::new(),
        reading: ReadingChanges::default(),
    };
    store.put_exchange(&exchange(None)).await.unwrap();
    store.put_exchange(&exchange(Some("first"))).await.unwrap();
    other.put_exchange(&exchange(Some("second"))).await.unwrap();
    let exchanges = store.exchanges(&run.id, Some("observation")).await.unwrap();
    assert_eq!(exchanges.len(), 1);
    assert_eq!(exchanges[0].response.as_deref(), Some("first"));

    // A finished run's model set is made once.
    let set = store.finish_run(&run, &Default::default()).await.unwrap();
    let again = other.finish_run(&run, &Default::default()).await.unwrap();
    assert_eq!(set.id, again.id);
    assert_eq!(
        store.run_any(&run.id).await.unwrap().unwrap().state,
        RunState::Succeeded
    );

    // An experiment's episode is stored once: a second insert of its key is an error.
    let experiment = store
        .create_experiment(NewExperiment {
            user_id: &user.id,
            spec: "{}",
            proposer: "none",
            proposer_label: "none",
            command: "test",
            max_active: None,
        })
        .await
        .unwrap();
    let episode = tiger_episode(&experiment.id);
    store
        .insert_experiment_episode(&episode, None)
        .await
        .unwrap();
    assert!(other
        .insert_experiment_episode(&episode, None)
        .await
        .is_err());

    // A cancel wins over a late state.
    assert!(store
        .cancel_job(Jobs::Experiments, &user.id, &experiment.id)
        .await
        .unwrap());
    other
        .set_job_state(Jobs::Experiments, &experiment.id, RunState::Running, None)
        .await
        .unwrap();
    assert_eq!(
        store
            .experiment_any(&experiment.id)
            .await
            .unwrap()
            .unwrap()
            .state,
        RunState::Cancelled
    );
}

/// A database the store cannot use is refused with what to do, never a bare driver error.
#[test]
fn a_database_it_cannot_use_is_refused_with_a_clear_error() {
    // Nothing listens on port 1.
    let out = support::cli(&support::config().data_dir)
        .args([
            "admin",
            "users",
            "--database",
            "postgres://pomdp:secret@127.0.0.1:1/lab",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot reach the PostgreSQL database at postgres://pomdp@127.0.0.1:1/lab"),
        "{err}"
    );
    assert!(
        !err.contains("secret"),
        "the password is never printed: {err}"
    );
    let out = support::cli(&support::config().data_dir)
        .args(["admin", "users", "--database", "mysql://somewhere/lab"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("postgres://"), "{err}");
}

/// A database migrated by a newer pomdp-coder (a migration this one does not know) is refused,
/// saying so, and left as it was.
#[tokio::test]
async fn a_database_migrated_by_a_newer_binary_is_refused_saying_so() {
    let config = support::config();
    let store = config.open_store().await.unwrap();
    let future =
        "INSERT INTO _sqlx_migrations (version, description, success, checksum, execution_time) \
                  VALUES (9999, 'from the future', TRUE, $1, 0)";
    match store.db() {
        Db::Sqlite(pool) => sqlx::query(future)
            .bind(vec![0u8; 48])
            .execute(pool)
            .await
            .map(drop),
        Db::Postgres(pool) => sqlx::query(future)
            .bind(vec![0u8; 48])
            .execute(pool)
            .await
            .map(drop),
    }
    .unwrap();
    let refused = config.open_store().await.unwrap_err();
    let message = refused.to_string();
    assert!(
        message.contains("the database has migration 9999, which this pomdp-coder does not know"),
        "{message}"
    );
}

/// Work items on both backends: a claim holds an item until its lease runs out; a lapsed lease
/// hands the item to another worker with the next attempt, and the superseded attempt's writes
/// (an episode, a renewal, its end) are refused and counted; an item whose lease lapsed
/// `max_deaths` times is failed with that reason, and its experiment ends failed.
#[tokio::test]
async fn a_lapsed_lease_is_claimed_again_and_an_item_that_keeps_losing_it_fails() {
    use pomdp_coder::store::work::{Fence, Lease, NewItem};
    let (store, other) = two_pools().await;
    let (user, _) = store.create_user("wes", false).await.unwrap();
    let experiment = store
        .create_experiment(NewExperiment {
            user_id: &user.id,
            spec: "{}",
            proposer: "none",
            proposer_label: "none",
            command: "test",
            max_active: None,
        })
        .await
        .unwrap();
    let id = experiment.id.clone();
    let item = NewItem {
        domain: "tiger".into(),
        seed: 0,
        methods: "oracle".into(),
    };
    store
        .enqueue_work(&id, std::slice::from_ref(&item), false)
        .await
        .unwrap();
    store
        .set_job_state(Jobs::Experiments, &id, RunState::Running, None)
        .await
        .unwrap();
    // Long enough that a loaded machine does not let it lapse between two statements.
    let lease = Lease {
        seconds: 3,
        max_deaths: 2,
    };
    let fence = |worker: &str, attempt: i64| Fence {
        item: item.id(&id),
        attempt,
        worker: worker.to_string(),
    };
    let (a, _) = store.claim_work("a", lease, None).await.unwrap();
    let a = a.expect("a claims the queued item");
    assert_eq!((a.attempt, a.worker.as_deref()), (1, Some("a")));
    assert!(
        other
            .claim_work("b", lease, None)
            .await
            .unwrap()
            .0
            .is_none(),
        "a live lease is not claimed"
    );
    assert!(store.renew_lease(&fence("a", 1), 3).await.unwrap());

    tokio::time::sleep(std::time::Duration::from_millis(3300)).await;
    let (b, ended) = other.claim_work("b", lease, None).await.unwrap();
    let b = b.expect("b claims the lapsed item");
    assert_eq!((b.attempt, b.deaths, ended.len()), (2, 1, 0));
    let episode = tiger_episode(&id);
    let late = store
        .insert_experiment_episode(&episode, Some(&fence("a", 1)))
        .await
        .unwrap_err();
    assert!(matches!(late, StoreError::Superseded(_)), "{late}");
    assert!(!store.renew_lease(&fence("a", 1), 3).await.unwrap());
    assert!(!store
        .finish_work(&fence("a", 1), RunState::Succeeded, None)
        .await
        .unwrap());
    assert!(store
        .experiment_episodes(&id, false)
        .await
        .unwrap()
        .is_empty());
    other
        .insert_experiment_episode(&episode, Some(&fence("b", 2)))
        .await
        .unwrap();
    let row = &store.experiment_work(&id).await.unwrap()[0];
    assert_eq!((row.refused, row.worker.as_deref()), (2, Some("b")));

    // b stalls too: the second lapse fails the item instead of handing it out again.
    tokio::time::sleep(std::time::Duration::from_millis(3300)).await;
    let (c, ended) = store.claim_work("c", lease, None).await.unwrap();
    assert!(c.is_none());
    assert_eq!(ended, vec![id.clone()]);
    let row = &store.experiment_work(&id).await.unwrap()[0];
    assert_eq!((row.state, row.deaths), (RunState::Failed, 2));
    assert!(
        row.error
            .as_deref()
            .unwrap()
            .contains("lease ran out 2 times"),
        "{row:?}"
    );
    let (state, error) = store
        .finish_experiment_if_done(&id)
        .await
        .unwrap()
        .expect("its last item ended");
    assert_eq!(state, RunState::Failed);
    assert!(error.unwrap().contains("lease ran out 2 times"));
    // Resuming queues it again, its lapses forgotten.
    store
        .enqueue_work(&id, std::slice::from_ref(&item), true)
        .await
        .unwrap();
    store
        .set_job_state(Jobs::Experiments, &id, RunState::Running, None)
        .await
        .unwrap();
    let (again, _) = store.claim_work("c", lease, None).await.unwrap();
    let again = again.expect("queued again");
    assert_eq!((again.attempt, again.deaths), (3, 0));
}
