//! A domain of one's own, end to end: `tests/domains/rover/`, written only for these tests (not
//! one of the nine; its types are `Rover`, `Drive` and `Beacon` behind the contract's aliases,
//! its rewards can be negative, and only the step limit ends its episodes). Registered over HTTP
//! and named with `--domain-dir` on the command line, it records demonstrations with the
//! generic planner demonstrator, learns every kind against the fake LLM on loopback and with the
//! tabular proposer, and plans with the learned model set, exactly like a built-in domain.

use std::path::{Path, PathBuf};
use std::time::Duration;

use pomdp_coder::edge::http::Options;
use pomdp_coder::llm::client::LlmConfig;
use reqwest::StatusCode;
use serde_json::{json, Value};

use crate::fake_llm::{Behaviour, FakeLlm};
use crate::http::TestApp;
use crate::support;

/// The test domain's folder.
fn rover_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/domains/rover")
}

fn read(file: &str) -> String {
    std::fs::read_to_string(rover_dir().join(file)).unwrap()
}

/// Each kind's function of the rover's oracle, answered as a chat model would.
fn oracle_replies() -> Behaviour {
    let oracle = read("oracle.rs");
    let function = |name: &str| -> String {
        let start = oracle
            .find(&format!("fn {name}("))
            .unwrap_or_else(|| panic!("oracle.rs defines {name}"));
        let rest = &oracle[start..];
        let end = rest.find("\n}\n").expect("the function ends") + 3;
        rest[..end].to_string()
    };
    Behaviour::ByPrompt(
        [
            "initial_func",
            "transition_func",
            "observation_func",
            "reward_func",
        ]
        .iter()
        .map(|name| {
            (
                format!("fn {name}("),
                format!(
                    "This is the model the samples show.\n\n```rust\n{}```\n",
                    function(name)
                ),
            )
        })
        .collect(),
    )
}

/// The fake LLM answering every kind of the rover with the oracle's function.
fn fake_llm() -> FakeLlm {
    FakeLlm::start(vec![], Some(oracle_replies()))
}

/// Polls run `id` until it ends.
async fn finished(app: &TestApp, token: &str, id: &str) -> Value {
    for _ in 0..1200 {
        let (status, run) = app.get(token, &format!("/v1/learning-runs/{id}")).await;
        assert_eq!(status, StatusCode::OK, "{run}");
        if run["state"] != "queued" && run["state"] != "running" {
            return run;
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    panic!("run {id} did not finish");
}

#[tokio::test]
async fn a_registered_domain_records_learns_plans_and_is_deleted_over_http() {
    let fake = fake_llm();
    let mut llm = LlmConfig::new(fake.base_url.clone(), "fake-model");
    llm.timeout = Duration::from_secs(30);
    let app = TestApp::start_with_options(
        support::config(),
        Options {
            llm: Some(llm),
            ..Options::default()
        },
    )
    .await;
    let alice = app.user("alice-rover").await;
    let bob = app.user("bob-rover").await;

    let (status, registered) = app
        .post(
            &alice,
            "/v1/domains",
            json!({"domain_toml": read("domain.toml"), "api": read("api.rs"), "oracle": read("oracle.rs")}),
        )
        .await;
    assert_eq!(status, StatusCode::CREATED, "{registered}");

    // Bad input is refused with the field named, and stores nothing.
    let before = app.checksum().await;
    for (body, code, field) in [
        (
            json!({"domain": "rover", "record": {"policy": "telepathy"}}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("record.policy"),
        ),
        (
            json!({"domain": "rover", "record": {"policy": "expert"}}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("record.policy"),
        ),
        (
            json!({"domain": "rover", "record": {"episodes": 0}}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("record.episodes"),
        ),
        (
            json!({"domain": "rover", "record": {"epsilon": 1.5}}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("record.epsilon"),
        ),
        (
            json!({"domain": "Rover", "demos": true}),
            StatusCode::NOT_FOUND,
            Some("domain"),
        ),
        (
            json!({"domain": "ro/ver", "demos": true}),
            StatusCode::NOT_FOUND,
            Some("domain"),
        ),
    ] {
        let (status, answer) = app.post(&alice, "/v1/datasets", body.clone()).await;
        assert_eq!(status, code, "{body} -> {answer}");
        assert_eq!(answer["field"].as_str(), field, "{body} -> {answer}");
        if status == StatusCode::NOT_FOUND {
            assert_eq!(answer["code"], "unknown_domain", "{answer}");
        }
    }
    let upper = read("domain.toml").replacen("name = \"rover\"", "name = \"Rover\"", 1);
    let (status, answer) = app
        .post(
            &alice,
            "/v1/domains",
            json!({"domain_toml": upper, "api": read("api.rs")}),
        )
        .await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{answer}");
    assert_eq!(answer["field"], "domain_toml");
    assert!(answer["message"].as_str().unwrap().contains("lowercase"));
    assert_eq!(
        app.checksum().await,
        before,
        "a refused request stored something"
    );

    // Demonstrations recorded by the domain's planner acting on the true state.
    let (status, dataset) = app
        .post(
            &alice,
            "/v1/datasets",
            json!({"domain": "rover", "record": {"policy": "planner", "episodes": 6, "seed": 1}}),
        )
        .await;
    assert_eq!(status, StatusCode::CREATED, "{dataset}");
    assert_eq!(dataset["episodes"], 6);
    // The step limit (8) ends every episode: nothing else does.
    assert_eq!(dataset["steps"], 48, "{dataset}");
    let dataset_id = dataset["id"].as_str().unwrap().to_string();

    // Episodes of another domain do not fit the rover's types.
    let tiger: Vec<Value> = std::fs::read_to_string(support::tiger().demos_path())
        .unwrap()
        .lines()
        .take(1)
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let before = app.checksum().await;
    let (status, answer) = app
        .post(
            &alice,
            &format!("/v1/datasets/{dataset_id}/episodes"),
            json!({ "episodes": tiger }),
        )
        .await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{answer}");
    assert!(
        answer["field"]
            .as_str()
            .unwrap()
            .starts_with("episodes[0][0]"),
        "{answer}"
    );
    assert_eq!(app.checksum().await, before);

    // Every kind learned against the LLM on loopback, and with the tabular proposer.
    let mut model_sets = Vec::new();
    for proposer in ["openai", "tabular"] {
        let (status, run) = app
            .post(
                &alice,
                "/v1/learning-runs",
                json!({"dataset_id": dataset_id, "proposer": proposer, "budget": 2}),
            )
            .await;
        assert_eq!(status, StatusCode::CREATED, "{run}");
        let id = run["id"].as_str().unwrap().to_string();
        let run = finished(&app, &alice, &id).await;
        assert_eq!(run["state"], "succeeded", "{run}");
        for kind in ["initial", "transition", "observation", "reward"] {
            let coverage = run["kinds"][kind]["coverage"].as_f64().unwrap();
            if proposer == "openai" {
                assert_eq!(coverage, 1.0, "{kind}: {run}");
            } else {
                assert!(coverage > 0.5, "{kind}: {run}");
            }
        }
        model_sets.push(run["model_set_id"].as_str().unwrap().to_string());
        // Nobody else sees the run.
        let (status, _) = app.get(&bob, &format!("/v1/learning-runs/{id}")).await;
        assert_eq!(status, StatusCode::NOT_FOUND);
    }
    assert!(fake.seen().len() >= 4);

    // A session with the learned model set plays to the step limit.
    let (status, session) = app
        .post(
            &alice,
            "/v1/sessions",
            json!({"domain": "rover", "models": model_sets[0], "world": {"seed": 4}, "seed": 2}),
        )
        .await;
    assert_eq!(status, StatusCode::CREATED, "{session}");
    let sid = session["id"].as_str().unwrap().to_string();
    let mut rewards = Vec::new();
    for step in 0..8 {
        let (status, plan) = app
            .post(&alice, &format!("/v1/sessions/{sid}/plan"), json!({}))
            .await;
        assert_eq!(status, StatusCode::OK, "{plan}");
        let (status, answer) = app
            .post(
                &alice,
                &format!("/v1/sessions/{sid}/step"),
                json!({"action": plan["action"]}),
            )
            .await;
        assert_eq!(status, StatusCode::OK, "{answer}");
        assert_eq!(answer["done"], false);
        assert_eq!(answer["ended"], step == 7, "{answer}");
        rewards.push(answer["reward"].as_f64().unwrap());
    }
    // It drives (costly, negative) and charges at the far end (+5), without the episode ending.
    assert!(rewards.contains(&-1.0), "{rewards:?}");
    assert!(rewards.contains(&5.0), "{rewards:?}");

    // The second user can reach none of it.
    for path in [
        "/v1/domains/rover".to_string(),
        format!("/v1/datasets/{dataset_id}"),
        format!("/v1/sessions/{sid}"),
        format!("/v1/model-sets/{}", model_sets[0]),
    ] {
        let (status, answer) = app.get(&bob, &path).await;
        assert_eq!(status, StatusCode::NOT_FOUND, "{path}: {answer}");
    }
    let (status, answer) = app
        .post(
            &bob,
            "/v1/datasets",
            json!({"domain": "rover", "record": {"episodes": 1}}),
        )
        .await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    assert_eq!(answer["code"], "unknown_domain");

    // The domain is not deleted while a session plans on it, nor, once the session is
    // closed, without its stored work; the cascade deletes exactly that work.
    let (status, answer) = app.call("DELETE", &alice, "/v1/domains/rover", None).await;
    assert_eq!(
        (status, answer["code"].as_str()),
        (StatusCode::CONFLICT, Some("in_use")),
        "{answer}"
    );
    let (status, _) = app
        .call("DELETE", &alice, &format!("/v1/sessions/{sid}"), None)
        .await;
    assert_eq!(status, StatusCode::NO_CONTENT);
    let (status, refused) = app.call("DELETE", &alice, "/v1/domains/rover", None).await;
    assert_eq!(
        (status, refused["code"].as_str()),
        (StatusCode::CONFLICT, Some("referenced")),
        "{refused}"
    );
    assert!(
        refused["dependents"]["datasets"]
            .as_array()
            .unwrap()
            .contains(&json!(dataset_id)),
        "{refused}"
    );
    let (status, deleted) = app
        .call("DELETE", &alice, "/v1/domains/rover?cascade=true", None)
        .await;
    assert_eq!(status, StatusCode::OK, "{deleted}");
    assert_eq!(
        deleted["dependents"], refused["dependents"],
        "the cascade deleted what the 409 named"
    );
    let (status, answer) = app.get(&alice, "/v1/domains/rover").await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    assert_eq!(answer["code"], "unknown_domain");
    // Its dataset went with it.
    let (status, answer) = app.get(&alice, &format!("/v1/datasets/{dataset_id}")).await;
    assert_eq!(status, StatusCode::NOT_FOUND, "{answer}");
}

/// Runs the binary with `args` against `data`, the LLM on loopback; its stdout, after checking
/// that it succeeded.
fn cli_ok(data: &Path, fake: &FakeLlm, args: &[&str]) -> String {
    let out = support::cli(data)
        .env("LLM_BASE_URL", &fake.base_url)
        .env("LLM_MODEL", "fake-model")
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn a_domain_folder_works_through_the_command_line_like_a_built_in_domain() {
    let fake = fake_llm();
    let config = support::config();
    let data = config.data_dir.clone();
    let dir = rover_dir();
    let dir = dir.to_str().unwrap();
    let demos = data.join("rover-demos.jsonl");
    let demos_arg = demos.to_str().unwrap();

    // Demonstrations by the planner acting on the true state: it charges at the far end.
    cli_ok(
        &data,
        &fake,
        &[
            "demos",
            "--domain-dir",
            dir,
            "--policy",
            "planner",
            "--episodes",
            "4",
        ],
    );
    cli_ok(
        &data,
        &fake,
        &[
            "demos",
            "--domain-dir",
            dir,
            "--policy",
            "planner",
            "--episodes",
            "4",
            "--epsilon",
            "0",
            "--out",
            demos_arg,
        ],
    );
    let text = std::fs::read_to_string(&demos).unwrap();
    let episodes: Vec<Vec<Value>> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(episodes.len(), 4);
    for episode in &episodes {
        assert_eq!(episode.len(), 8, "only the step limit ends an episode");
        let charged = episode.iter().filter(|s| s["reward"] == 5.0).count();
        assert_eq!(charged, 2, "the planner charges twice: {episode:?}");
    }
    // The oracle covers them exactly.
    for kind in ["initial", "transition", "observation", "reward"] {
        let out = cli_ok(
            &data,
            &fake,
            &[
                "coverage",
                "--domain-dir",
                dir,
                "--kind",
                kind,
                "--program",
                &format!("{dir}/oracle.rs"),
                "--dataset",
                demos_arg,
                "--json",
            ],
        );
        let report: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(report["coverage"], 1.0, "{kind}: {report}");
    }
    // The same seed records the same episodes; the random policy others.
    let again = cli_ok(
        &data,
        &fake,
        &[
            "demos",
            "--domain-dir",
            dir,
            "--policy",
            "planner",
            "--episodes",
            "4",
            "--epsilon",
            "0",
        ],
    );
    assert_eq!(again, text);
    let random = cli_ok(
        &data,
        &fake,
        &[
            "demos",
            "--domain-dir",
            dir,
            "--policy",
            "random",
            "--episodes",
            "4",
        ],
    );
    assert_ne!(random, text);

    // Learning, the tree, episodes with the learned model set, and the outer loop.
    let out = cli_ok(
        &data,
        &fake,
        &[
            "learn",
            "--domain-dir",
            dir,
            "--dataset",
            demos_arg,
            "--proposer",
            "openai",
            "--budget",
            "1",
            "--json",
        ],
    );
    let summary: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(summary["state"], "succeeded", "{summary}");
    assert_eq!(summary["domain"], "rover");
    let run = summary["id"].as_str().unwrap().to_string();
    let set = summary["model_set_id"].as_str().unwrap().to_string();
    let tree: Value =
        serde_json::from_str(&cli_ok(&data, &fake, &["tree", &run, "--json"])).unwrap();
    assert_eq!(tree["nodes"].as_array().unwrap().len(), 4, "{tree}");
    let out = cli_ok(
        &data,
        &fake,
        &[
            "episode",
            "--domain-dir",
            dir,
            "--models",
            &set,
            "--episodes",
            "2",
            "--json",
        ],
    );
    let played: Value = serde_json::from_str(&out).unwrap();
    for e in played["episodes"].as_array().unwrap() {
        assert_eq!(e["steps"], 8, "{played}");
        assert!(e["return"].as_f64().unwrap() > 0.0, "{played}");
    }
    let out = cli_ok(
        &data,
        &fake,
        &[
            "episode",
            "--domain-dir",
            dir,
            "--models",
            &set,
            "--relearn",
            "--episodes",
            "2",
            "--json",
        ],
    );
    let relearned: Value = serde_json::from_str(&out).unwrap();
    let first = &relearned["episodes"][0];
    assert!(
        first["relearned"]["model_set_id"].is_string(),
        "{relearned}"
    );
    assert_eq!(
        relearned["episodes"][1]["models"],
        first["relearned"]["model_set_id"]
    );

    // A domain named by a name nobody has is one sentence, and so is a folder shadowing a
    // built-in name.
    let out = support::cli(&data)
        .args(["learn", "--domain", "no-such-domain"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("unknown domain `no-such-domain`"),
        "{stderr}"
    );
    let shadow = tempfile::tempdir().unwrap();
    for file in ["domain.toml", "api.rs", "oracle.rs"] {
        std::fs::copy(rover_dir().join(file), shadow.path().join(file)).unwrap();
    }
    let toml = read("domain.toml").replacen("name = \"rover\"", "name = \"tiger\"", 1);
    std::fs::write(shadow.path().join("domain.toml"), toml).unwrap();
    let out = support::cli(&data)
        .args(["demos", "--domain-dir"])
        .arg(shadow.path())
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("built-in domain's name"), "{stderr}");
    let out = support::cli(&data)
        .args(["demos", "--domain", "tiger", "--policy", "oracle-of-delphi"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown policy"));
}

/// `play` in a pseudo-terminal: the keys typed record an episode that fits the domain's types
/// (keys that mean nothing are ignored), and `q` in the middle of the next one writes nothing.
#[test]
fn play_records_what_is_typed_on_a_terminal_and_q_mid_episode_writes_nothing() {
    use std::io::{Read, Write};
    use std::os::fd::FromRawFd;
    use std::sync::{Arc, Mutex};

    let config = support::config();
    let data = config.data_dir.clone();
    let out = data.join("played.jsonl");
    let (mut master, mut slave) = (0, 0);
    // SAFETY: openpty writes the two descriptors it opens into the integers given.
    let opened = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            std::ptr::null(),
        )
    };
    assert_eq!(opened, 0, "openpty");
    // SAFETY: both descriptors were just opened and are owned here alone.
    let (master, slave) = unsafe {
        (
            std::fs::File::from_raw_fd(master),
            std::fs::File::from_raw_fd(slave),
        )
    };
    let mut child = support::cli(&data)
        .args(["play", "--domain-dir"])
        .arg(rover_dir())
        .args(["--episodes", "2", "--seed", "3", "--out"])
        .arg(&out)
        .stdin(slave.try_clone().unwrap())
        .stdout(slave.try_clone().unwrap())
        .stderr(slave)
        .spawn()
        .unwrap();
    let screen = Arc::new(Mutex::new(String::new()));
    let mut reader = master.try_clone().unwrap();
    let shown = screen.clone();
    let drain = std::thread::spawn(move || {
        let mut buf = [0u8; 4096];
        while let Ok(n) = reader.read(&mut buf) {
            if n == 0 {
                break;
            }
            shown
                .lock()
                .unwrap()
                .push_str(&String::from_utf8_lossy(&buf[..n]));
        }
    });
    let prompts = || screen.lock().unwrap().matches("[q] quit").count();
    let wait_for = |n: usize| {
        for _ in 0..600 {
            if prompts() >= n {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        panic!("no prompt {n}: {}", screen.lock().unwrap());
    };
    let mut master = master;
    wait_for(1);
    // East four times (with keys that mean nothing between), then plug four times: 8 steps,
    // the step limit; then two steps of the second episode and q.
    let mut steps = 0;
    for key in "x2?222!3333".bytes() {
        master.write_all(&[key]).unwrap();
        if b"23".contains(&key) {
            steps += 1;
            wait_for(steps + 1);
        }
    }
    master.write_all(b"22q").unwrap();
    let status = child.wait().unwrap();
    // The child's last words reach the screen once the terminal is drained (it reads end of
    // file when the child has closed its side).
    for _ in 0..100 {
        if drain.is_finished() {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(status.success(), "{status}: {}", screen.lock().unwrap());
    let text = screen.lock().unwrap().clone();
    assert!(
        text.contains("[1] west") && text.contains("[3] plug"),
        "{text}"
    );
    assert!(text.contains("not written"), "{text}");

    let written = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = written.lines().collect();
    assert_eq!(
        lines.len(),
        1,
        "only the finished episode is written: {written}"
    );
    let episode: Vec<Value> = serde_json::from_str(lines[0]).unwrap();
    let actions: Vec<&str> = episode
        .iter()
        .map(|s| s["action"].as_str().unwrap())
        .collect();
    assert_eq!(
        actions,
        ["east", "east", "east", "east", "plug", "plug", "plug", "plug"]
    );
    // It fits the domain's types: the oracle covers it.
    let report = support::cli(&data)
        .args(["coverage", "--domain-dir"])
        .arg(rover_dir())
        .args(["--kind", "transition", "--program"])
        .arg(rover_dir().join("oracle.rs"))
        .arg("--dataset")
        .arg(&out)
        .arg("--json")
        .output()
        .unwrap();
    let report: Value = serde_json::from_slice(&report.stdout).unwrap();
    assert_eq!(report["coverage"], 1.0, "{report}");
}

/// A learning run over HTTP on a registered domain without demonstrations names `record`
/// instead of a dataset: the demonstrations are recorded by the domain's demonstrator (rover has
/// no `expert.rs`: its planner on the true state), stored as a dataset of the caller's, and the
/// run learns from them. A refused request (a bad count, both a dataset and a recording) leaves
/// no dataset behind.
#[tokio::test]
async fn a_learning_run_records_its_demonstrations_when_it_names_record() {
    let app = TestApp::start().await;
    let token = app.user("rita-rover").await;
    let (status, registered) = app
        .post(
            &token,
            "/v1/domains",
            json!({"domain_toml": read("domain.toml"), "api": read("api.rs"), "oracle": read("oracle.rs")}),
        )
        .await;
    assert_eq!(status, 201, "{registered}");

    let before = app.checksum().await;
    for (request, field) in [
        (
            json!({"record": {"domain": "rover", "episodes": 0}, "proposer": "tabular"}),
            Some("record.episodes"),
        ),
        (
            json!({"record": {"domain": "rover"}, "dataset_id": "d", "proposer": "tabular"}),
            None,
        ),
    ] {
        let (status, body) = app.post(&token, "/v1/learning-runs", request).await;
        assert!(status.is_client_error(), "{status}: {body}");
        if let Some(field) = field {
            assert_eq!(body["field"], field, "{body}");
        }
    }
    assert_eq!(
        app.checksum().await,
        before,
        "a refused request stores nothing"
    );

    let (status, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"record": {"domain": "rover", "episodes": 3, "seed": 4}, "proposer": "tabular"}),
        )
        .await;
    assert_eq!(status, 201, "{run}");
    let run = finished(&app, &token, run["id"].as_str().unwrap()).await;
    assert_eq!(run["state"], "succeeded", "{run}");
    let (_, datasets) = app.get(&token, "/v1/datasets").await;
    let datasets = datasets["datasets"].as_array().unwrap();
    assert_eq!(datasets.len(), 1, "{datasets:?}");
    assert_eq!(datasets[0]["id"], run["dataset_id"], "{run}");
    assert_eq!(datasets[0]["episodes"], 3, "{datasets:?}");
    assert!(
        datasets[0]["name"]
            .as_str()
            .unwrap()
            .contains("recorded by the planner policy (seed 4)"),
        "{datasets:?}"
    );
}

/// `domains register FOLDER` and `domains delete NAME` are the registration and deletion the
/// HTTP routes make, for the local user: the domain is listed and usable by name, a second
/// registration of the name is refused, stored work on it stands in the way of a plain delete,
/// and `--cascade` deletes that work too.
#[test]
fn a_domain_is_registered_and_deleted_from_the_command_line() {
    let config = support::config();
    let data = config.data_dir.clone();
    let run = |args: &[&str]| {
        let out = support::cli(&data).args(args).output().unwrap();
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).to_string(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let folder = rover_dir();
    let folder = folder.to_str().unwrap();
    let (ok, out, err) = run(&["domains", "register", folder, "--json"]);
    assert!(ok, "{err}");
    let answer: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(answer["registered"], "rover", "{answer}");
    let (ok, out, _) = run(&["domains", "--json"]);
    assert!(ok);
    let listed: Value = serde_json::from_str(&out).unwrap();
    assert!(
        listed["domains"]
            .as_array()
            .unwrap()
            .iter()
            .any(|d| d["name"] == "rover"),
        "{listed}"
    );
    let (ok, _, err) = run(&["domains", "register", folder]);
    assert!(!ok && err.contains("already exists"), "{err}");

    // Stored work on it: a learning run (its dataset, its model set) by name.
    let demos = data.join("rover-demos.jsonl");
    let demos = demos.to_str().unwrap();
    let (ok, _, err) = run(&[
        "demos",
        "--domain",
        "rover",
        "--policy",
        "planner",
        "--episodes",
        "2",
        "--out",
        demos,
    ]);
    assert!(ok, "{err}");
    let (ok, _, err) = run(&[
        "learn",
        "--domain",
        "rover",
        "--dataset",
        demos,
        "--proposer",
        "tabular",
        "--json",
    ]);
    assert!(ok, "{err}");
    let (ok, _, err) = run(&["domains", "delete", "rover"]);
    assert!(!ok && err.contains("nothing was deleted"), "{err}");
    let (ok, _, _) = run(&["domains", "--json"]);
    assert!(ok);
    let (ok, out, err) = run(&["domains", "delete", "rover", "--cascade", "--json"]);
    assert!(ok, "{err}");
    let deleted: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(deleted["deleted"], "rover");
    assert_eq!(
        deleted["dependents"]["learning_runs"]
            .as_array()
            .map(Vec::len),
        Some(1),
        "{deleted}"
    );
    let (ok, _, err) = run(&["domains", "delete", "rover"]);
    assert!(!ok && err.contains("no domain `rover`"), "{err}");

    // A dataset file given to `--data` (the folder's flag) is refused, naming the right one.
    let (ok, _, err) = run(&["domains", "--data", demos]);
    assert!(!ok && err.contains("--dataset FILE"), "{err}");
}
