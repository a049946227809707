//! Worker processes over one PostgreSQL database (issue 22): an experiment's cells are work
//! items that workers claim under leases; a worker killed mid-cell or stopped past its lease
//! loses the cell to another, a superseded attempt's writes are refused, and the results equal
//! one process's on SQLite. The tests that need PostgreSQL are `#[ignore]`d in the SQLite pass
//! and run by `tests/on-postgres` (`--include-ignored`); each fails, naming what it needs, when
//! run without a server.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use pomdp_coder::edge::http::Options;
use pomdp_coder::store::work::WorkRow;
use pomdp_coder::store::{Db, Store};
use serde_json::{json, Value};

use crate::http::{metric, metrics_of, TestApp};
use crate::support;

/// The PostgreSQL database of `config`, or a failure saying how to run the test.
fn postgres(config: &pomdp_coder::edge::config::Config) -> String {
    config.database_url.clone().unwrap_or_else(|| {
        panic!(
            "this test needs PostgreSQL: run it with tests/on-postgres (or set {})",
            support::TEST_POSTGRES
        )
    })
}

/// A worker process, killed when dropped (a failing test leaves none behind).
struct Worker {
    name: String,
    child: Child,
}

impl Worker {
    fn start(config: &pomdp_coder::edge::config::Config, name: &str, log: &Path) -> Worker {
        let child = support::cli_on(config)
            .args([
                "worker",
                "--jobs",
                "1",
                "--lease-seconds",
                "2",
                "--poll-ms",
                "100",
                "--name",
                name,
            ])
            .env("RUST_LOG", "info")
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(log.join(format!("{name}.log"))).unwrap())
            .spawn()
            .unwrap();
        Worker {
            name: name.to_string(),
            child,
        }
    }

    fn signal(&self, signal: &str) {
        let done = Command::new("kill")
            .args([signal, &self.child.id().to_string()])
            .status()
            .unwrap();
        assert!(done.success(), "kill {signal} {}", self.name);
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Waits (up to `seconds`) until `ready` gives a value.
async fn until<T, F: std::future::Future<Output = Option<T>>>(
    seconds: u64,
    what: &str,
    mut ready: impl FnMut() -> F,
) -> T {
    let start = Instant::now();
    loop {
        if let Some(value) = ready().await {
            return value;
        }
        assert!(
            start.elapsed() < Duration::from_secs(seconds),
            "timed out after {seconds} s waiting for {what}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// Episodes stored per cell (domain, method, seed) of experiment `id`.
async fn stored(store: &Store, id: &str) -> BTreeMap<(String, String, i64), i64> {
    let query = "SELECT domain, method, seed, COUNT(*) FROM experiment_episodes \
                 WHERE experiment_id = $1 GROUP BY domain, method, seed";
    let rows: Vec<(String, String, i64, i64)> = match store.db() {
        Db::Postgres(pool) => sqlx::query_as(query).bind(id).fetch_all(pool).await,
        Db::Sqlite(pool) => sqlx::query_as(query).bind(id).fetch_all(pool).await,
    }
    .unwrap();
    rows.into_iter()
        .map(|(d, m, s, n)| ((d, m, s), n))
        .collect()
}

/// Episodes stored of item `item`'s cells.
fn of_item(counts: &BTreeMap<(String, String, i64), i64>, item: &WorkRow) -> i64 {
    item.methods
        .split(',')
        .map(|m| {
            counts
                .get(&(item.domain.clone(), m.to_string(), item.seed))
                .copied()
                .unwrap_or(0)
        })
        .sum()
}

// MiniGrid Lava's planned episodes take about a tenth of a second each in a test build, so a
// planned cell lasts long enough to be caught in its middle.
const DOMAIN: &str = "minigrid-lava";
const EPISODES: usize = 12;
const SEEDS: usize = 3;
const METHODS: &str = "oracle,tabular,random";
const CELLS: usize = SEEDS * 3;

/// The grid run by three workers, one SIGKILLed while it holds a cell, another SIGSTOPped past
/// its lease and then let go on: every cell ends with its episodes stored once each (the
/// table's key says so), the killed and the stopped cells were claimed again, the stopped
/// worker's late result is refused, `/metrics` and the status say so, and the results file is
/// the one a single process writes on SQLite for the same grid and seeds.
#[tokio::test(flavor = "multi_thread")]
#[ignore = "needs PostgreSQL: tests/on-postgres runs it"]
async fn three_workers_one_killed_one_stopped_give_the_results_of_one_process_on_sqlite() {
    let config = support::config();
    let _url = postgres(&config);
    let app = TestApp::start_with_options(
        config.clone(),
        Options {
            local: true,
            no_work: true,
            ..Default::default()
        },
    )
    .await;
    let client = reqwest::Client::new();
    let created: Value = client
        .post(format!("{}/v1/experiments", app.base))
        .json(&json!({
            "domains": [DOMAIN],
            "methods": METHODS.split(',').collect::<Vec<_>>(),
            "seeds": SEEDS,
            "episodes": EPISODES,
        }))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let id = created["id"]
        .as_str()
        .unwrap_or_else(|| panic!("{created}"))
        .to_string();
    let store = &app.store;
    let items = until(30, "the items queued", || async {
        let items = store.experiment_work(&id).await.unwrap();
        (!items.is_empty()).then_some(items)
    })
    .await;
    assert_eq!(items.len(), CELLS, "one item a cell: {items:?}");

    let logs = config.data_dir.clone();
    let workers: Vec<Worker> = (0..3)
        .map(|i| Worker::start(&config, &format!("w{i}"), &logs))
        .collect();
    // A cell of w0 with some of its episodes stored, not all: SIGKILL.
    let held_mid_cell = |worker: &'static str| {
        let id = id.clone();
        move || {
            let id = id.clone();
            async move {
                let items = store.experiment_work(&id).await.unwrap();
                let counts = stored(store, &id).await;
                items.into_iter().find(|i| {
                    let n = of_item(&counts, i);
                    i.state.as_str() == "running"
                        && i.worker.as_deref() == Some(worker)
                        && n >= 1
                        && n < EPISODES as i64
                })
            }
        }
    };
    let killed = until(240, "w0 in the middle of a cell", held_mid_cell("w0")).await;
    let mut workers = workers.into_iter();
    let w0 = workers.next().unwrap();
    w0.signal("-KILL");
    drop(w0);
    // A cell of w1 in its middle: SIGSTOP until another worker has claimed it.
    let stopped = until(240, "w1 in the middle of a cell", held_mid_cell("w1")).await;
    let w1 = workers.next().unwrap();
    let _w2 = workers.next().unwrap();
    w1.signal("-STOP");
    let reclaimed = until(60, "w1's cell claimed again", || async {
        let items = store.experiment_work(&id).await.unwrap();
        items
            .into_iter()
            .find(|i| i.id == stopped.id && i.attempt > stopped.attempt)
    })
    .await;
    assert_ne!(reclaimed.worker.as_deref(), Some("w1"));
    w1.signal("-CONT");
    // Its heartbeat finds the lease gone, the cell stops, and what it reports is refused.
    until(60, "w1's late result refused", || async {
        let items = store.experiment_work(&id).await.unwrap();
        items
            .into_iter()
            .find(|i| i.id == stopped.id && i.refused >= 1)
    })
    .await;

    let status: Value = until(600, "the experiment to end", || async {
        let status: Value = client
            .get(format!("{}/v1/experiments/{id}", app.base))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        let state = status["state"].as_str().unwrap().to_string();
        (state != "running" && state != "queued").then_some(status)
    })
    .await;
    assert_eq!(status["state"], "succeeded", "{status:#}");
    for cell in status["cells"].as_array().unwrap() {
        assert_eq!(cell["state"], "done", "{cell}");
        assert_eq!(cell["episodes_done"], EPISODES, "{cell}");
    }
    // Exactly one row per episode of every cell: the key (experiment, domain, method, seed,
    // episode) refuses a second.
    let counts = stored(store, &id).await;
    assert_eq!(counts.len(), CELLS);
    assert!(counts.values().all(|&n| n == EPISODES as i64), "{counts:?}");
    let work = store.experiment_work(&id).await.unwrap();
    let find = |item: &WorkRow| work.iter().find(|w| w.id == item.id).unwrap().clone();
    let (killed, stopped) = (find(&killed), find(&stopped));
    assert!(
        killed.attempt >= 2 && killed.deaths >= 1,
        "the killed worker's cell was claimed again: {killed:?}"
    );
    assert!(
        stopped.attempt >= 2 && stopped.deaths >= 1 && stopped.refused >= 1,
        "the stopped worker's cell was claimed again and its late writes refused: {stopped:?}"
    );
    assert!(
        work.iter().all(|w| w.state.as_str() == "succeeded"),
        "{work:?}"
    );
    assert!(work.iter().any(|w| w.renewals > 0), "{work:?}");
    let shown = status["work"].as_array().unwrap();
    assert_eq!(shown.len(), CELLS);
    assert!(shown.iter().all(|w| w["worker"].is_string()), "{shown:?}");
    let metrics = metrics_of(&client, &app.base).await;
    let figure =
        |series: &str| metric(&metrics, series).unwrap_or_else(|| panic!("{series} in {metrics}"));
    assert!(figure("pomdp_coder_work_reclaimed") >= 2.0, "{metrics}");
    assert!(figure("pomdp_coder_work_lapsed_leases") >= 2.0, "{metrics}");
    assert!(
        figure("pomdp_coder_work_refused_writes") >= 1.0,
        "{metrics}"
    );
    assert!(
        figure("pomdp_coder_work_lease_renewals") >= 1.0,
        "{metrics}"
    );
    assert!(
        metrics.contains(&format!(
            "pomdp_coder_work_items{{state=\"succeeded\"}} {CELLS}"
        )),
        "{metrics}"
    );

    // The results file of the workers' experiment, and of one process on SQLite.
    let workers_out = config.data_dir.join("workers-out");
    let out = support::cli_on(&config)
        .args(["experiment", "--resume", &id, "--out"])
        .arg(&workers_out)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let alone = support::config().data_dir;
    let alone_out = alone.join("out");
    let out = support::cli(&alone)
        .env_remove("POMDP_CODER_DATABASE_URL")
        .args([
            "experiment",
            "--domains",
            DOMAIN,
            "--methods",
            METHODS,
            "--seeds",
            &SEEDS.to_string(),
            "--episodes",
            &EPISODES.to_string(),
            "--out",
        ])
        .arg(&alone_out)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        alone.join(pomdp_coder::store::DATABASE_FILE).is_file(),
        "the single process ran on its SQLite file"
    );
    let read = |dir: &Path| std::fs::read_to_string(dir.join("results.csv")).unwrap();
    assert_eq!(read(&workers_out), read(&alone_out));
    assert_eq!(
        read(&workers_out).lines().count(),
        1 + CELLS * EPISODES,
        "a header and one row per episode"
    );
}

/// A worker needs a shared PostgreSQL database: pointed at the data folder's SQLite file (no
/// `--database`), at a SQLite URL, or at a server that does not answer, it refuses, saying
/// what to do and never printing the password.
#[test]
fn a_worker_pointed_at_sqlite_or_nowhere_is_refused_saying_why() {
    let data = support::config().data_dir;
    let run = |args: &[&str]| {
        let out = support::cli(&data)
            .env_remove("POMDP_CODER_DATABASE_URL")
            .args(args)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?} was refused");
        String::from_utf8_lossy(&out.stderr).to_string()
    };
    let err = run(&["worker"]);
    assert!(err.contains("shared PostgreSQL database"), "{err}");
    assert!(err.contains("--database"), "{err}");
    let err = run(&["worker", "--database", "sqlite://data/pomdp-coder.sqlite"]);
    assert!(err.contains("needs a PostgreSQL database"), "{err}");
    let err = run(&[
        "worker",
        "--database",
        "postgres://lab:secret@127.0.0.1:1/lab",
    ]);
    assert!(
        err.contains("cannot reach the PostgreSQL database"),
        "{err}"
    );
    assert!(!err.contains("secret"), "{err}");
}

/// A worker migrates nothing: on a database a migration behind this binary it refuses, naming
/// both migrations and what to start first; once a server has migrated it, the worker starts.
#[tokio::test]
#[ignore = "needs PostgreSQL: tests/on-postgres runs it"]
async fn a_worker_refuses_a_database_at_an_older_migration() {
    let config = support::config();
    let url = postgres(&config);
    let store = Store::open_postgres(&url).await.unwrap();
    let Db::Postgres(pool) = store.db() else {
        unreachable!()
    };
    let (latest,): (i64,) = sqlx::query_as("SELECT MAX(version) FROM _sqlx_migrations")
        .fetch_one(pool)
        .await
        .unwrap();
    sqlx::query("DELETE FROM _sqlx_migrations WHERE version = $1")
        .bind(latest)
        .execute(pool)
        .await
        .unwrap();
    let out = support::cli_on(&config)
        .args(["worker", "--until-idle"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!(
            "is at migration {} and this pomdp-coder needs {latest}",
            latest - 1
        )),
        "{err}"
    );
    assert!(err.contains("pomdp-coder serve"), "{err}");
    // A server's open migrates it again (the table exists: the migration is only recorded).
    sqlx::query(
        "INSERT INTO _sqlx_migrations (version, description, success, checksum, execution_time) \
         SELECT $1, 'restored', TRUE, ''::bytea, 0",
    )
    .bind(latest)
    .execute(pool)
    .await
    .unwrap();
    let out = support::cli_on(&config)
        .args(["worker", "--until-idle"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A learning run created on a server that plays nothing (`--no-work`) is queued, driven by
/// another server's worker under a lease, and its events stream from the first server, relayed
/// through the database: its nodes as they are made, then its end.
#[tokio::test(flavor = "multi_thread")]
#[ignore = "needs PostgreSQL: tests/on-postgres runs it"]
async fn a_run_created_on_one_server_is_driven_by_another_and_streams_from_the_first() {
    let config = support::config();
    let _url = postgres(&config);
    let asked = TestApp::start_with_options(
        config.clone(),
        Options {
            no_work: true,
            ..Default::default()
        },
    )
    .await;
    let token = asked.user("ada").await;
    let (status, dataset) = asked
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    assert_eq!(status, 201, "{dataset}");
    let (status, run) = asked
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": dataset["id"], "kinds": ["observation", "reward"], "proposer": "tabular"}),
        )
        .await;
    assert_eq!(status, 201, "{run}");
    let id = run["id"].as_str().unwrap().to_string();
    // Nothing plays it until a server that works starts.
    let events = asked
        .client
        .get(format!("{}/v1/learning-runs/{id}/events", asked.base))
        .bearer_auth(&token)
        .send()
        .await
        .unwrap();
    assert_eq!(events.status(), 200);
    tokio::time::sleep(Duration::from_millis(500)).await;
    let item = asked.store.run_work(&id).await.unwrap().expect("queued");
    assert_eq!((item.state.as_str(), item.attempt), ("queued", 0));
    let works = TestApp::start_with(config.clone()).await;
    let text = tokio::time::timeout(Duration::from_secs(300), events.text())
        .await
        .expect("the stream ends with the run")
        .unwrap();
    assert!(text.starts_with("event: status"), "{text}");
    assert!(text.contains("event: node"), "{text}");
    let last = text
        .trim_end()
        .lines()
        .rev()
        .find(|l| l.starts_with("data: "))
        .unwrap();
    let last: Value = serde_json::from_str(last.trim_start_matches("data: ")).unwrap();
    assert_eq!(last["event"], "run", "{text}");
    assert_eq!(last["state"], "succeeded", "{text}");
    // The item ends just after the run does.
    let item = until(30, "the run's item to end", || async {
        let item = asked.store.run_work(&id).await.unwrap().unwrap();
        (item.state.as_str() != "running").then_some(item)
    })
    .await;
    assert_eq!(item.state.as_str(), "succeeded", "{item:?}");
    assert_eq!(item.attempt, 1, "{item:?}");
    assert!(item.worker.is_some(), "{item:?}");
    let (_, shown) = asked.get(&token, &format!("/v1/learning-runs/{id}")).await;
    assert_eq!(shown["state"], "succeeded", "{shown}");
    drop(works);
}

/// A domain registered through one server is found by another over the same database, and by
/// one started later, each writing its own folder from the stored files (no shared folder):
/// the other server plans a session in it; deleted through the first, it is gone from both.
#[tokio::test(flavor = "multi_thread")]
#[ignore = "needs PostgreSQL: tests/on-postgres runs it"]
async fn a_domain_registered_through_one_server_is_found_by_the_others_and_deleted_from_all() {
    let first_config = support::config();
    let url = postgres(&first_config);
    let on_same_database = || {
        let mut config = support::config();
        config.database_url = Some(url.clone());
        config
    };
    let first = TestApp::start_with(first_config).await;
    let second = TestApp::start_with(on_same_database()).await;
    let token = first.user("rhea").await;
    let read = |file: &str| {
        std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../tests/domains/rover")
                .join(file),
        )
        .unwrap()
    };
    let (status, registered) = first
        .post(
            &token,
            "/v1/domains",
            json!({"domain_toml": read("domain.toml"), "api": read("api.rs"), "oracle": read("oracle.rs")}),
        )
        .await;
    assert_eq!(status, 201, "{registered}");
    let found = until(30, "the second server to find the domain", || async {
        let (status, shown) = second.get(&token, "/v1/domains/rover").await;
        (status == 200).then_some(shown)
    })
    .await;
    assert_eq!(found["name"], "rover");
    // A server started after the registration writes it at its start.
    let third = TestApp::start_with(on_same_database()).await;
    let (status, _) = third.get(&token, "/v1/domains/rover").await;
    assert_eq!(status, 200);
    // The second server builds and plans in it from the stored sources.
    let (status, session) = second
        .post(
            &token,
            "/v1/sessions",
            json!({"domain": "rover", "models": "oracle", "world": {"seed": 1}}),
        )
        .await;
    assert_eq!(status, 201, "{session}");
    let (status, plan) = second
        .post(
            &token,
            &format!("/v1/sessions/{}/plan", session["id"].as_str().unwrap()),
            json!({}),
        )
        .await;
    assert_eq!(status, 200, "{plan}");
    let (status, _) = second
        .call(
            "DELETE",
            &token,
            &format!("/v1/sessions/{}", session["id"].as_str().unwrap()),
            None,
        )
        .await;
    assert!(status.is_success(), "{status}");
    // A second registration of the name through another server is refused.
    let (status, again) = third
        .post(
            &token,
            "/v1/domains",
            json!({"domain_toml": read("domain.toml"), "api": read("api.rs")}),
        )
        .await;
    assert_eq!(status, 409, "{again}");

    // Its closed session is stored work of it: deleted with it, as the answer says.
    let (status, refused) = first.delete(&token, "/v1/domains/rover").await;
    assert_eq!(status, 409, "{refused}");
    assert_eq!(refused["code"], "referenced", "{refused}");
    let (status, deleted) = first.delete(&token, "/v1/domains/rover?cascade=true").await;
    assert_eq!(status, 200, "{deleted}");
    assert_eq!(
        deleted["dependents"]["sessions"].as_array().map(Vec::len),
        Some(1),
        "{deleted}"
    );
    for server in [&second, &third] {
        until(30, "the deletion to reach the others", || async {
            let (status, _) = server.get(&token, "/v1/domains/rover").await;
            (status == 404).then_some(())
        })
        .await;
    }
}
