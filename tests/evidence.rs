//! `pomdp-coder evidence` as a real process: the exact evidence of a model set over episodes
//! seen without their states, run in the sandbox (real rustc, real wasmtime).

use serde_json::{json, Value};

use crate::learning::WRONG_OBSERVATION;
use crate::support;

/// Writes `episodes` (lists of steps) as JSON lines into the test's data folder.
fn write_episodes(data: &std::path::Path, name: &str, episodes: &[Value]) -> std::path::PathBuf {
    let path = data.join(name);
    let text: Vec<String> = episodes.iter().map(|e| e.to_string()).collect();
    std::fs::write(&path, text.join("\n") + "\n").unwrap();
    path
}

fn step(action: &str, observation: &str, reward: f64, done: bool) -> Value {
    json!({"action": action, "observation": observation, "reward": reward, "done": done})
}

/// Runs `evidence` on Tiger with `extra` arguments; the JSON answer, or the failure's stderr.
fn evidence(data: &std::path::Path, extra: &[&str]) -> Result<Value, String> {
    let out = support::cli(data)
        .args(["evidence", "--domain", "tiger", "--json", "--data-dir"])
        .arg(data)
        .args(extra)
        .output()
        .unwrap();
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    Ok(serde_json::from_slice(&out.stdout).expect("one JSON object"))
}

/// The oracle's evidence of one short Tiger episode, by hand: the tiger is behind either door
/// with 1/2 and listening is right with 0.85. Listen, hear left: 1/2 · 0.85 + 1/2 · 0.15 = 0.5,
/// the belief then left 0.85. Listen, hear left: 0.85 · 0.85 + 0.15 · 0.15 = 0.745, the belief
/// left 0.7225 / 0.745. Open right for reward 1, done: only a tiger on the left pays 1, so
/// 0.7225 / 0.745. The product is 0.5 · 0.7225 = 0.36125. A model whose listening is always
/// right cannot explain the second episode's second hearing (left, then right), and says so.
#[test]
fn the_oracles_evidence_of_a_tiger_episode_is_the_one_computed_by_hand() {
    let config = support::config();
    let data = config.data_dir.clone();
    let episodes = write_episodes(
        &data,
        "tiger-seen.jsonl",
        &[
            json!([
                step("LISTEN", "HEAR_LEFT", 0.0, false),
                step("LISTEN", "HEAR_LEFT", 0.0, false),
                step("OPEN_RIGHT", "NONE", 1.0, true),
            ]),
            json!([
                step("LISTEN", "HEAR_LEFT", 0.0, false),
                step("LISTEN", "HEAR_RIGHT", 0.0, false),
                step("OPEN_LEFT", "NONE", 0.0, true),
            ]),
        ],
    );
    let answer = evidence(&data, &["--data", episodes.to_str().unwrap()]).unwrap();
    let first = &answer["episodes"][0];
    let predictive: Vec<f64> = serde_json::from_value(first["predictive"].clone()).unwrap();
    let expected = [0.5, 0.745, 0.7225 / 0.745];
    for (p, e) in predictive.iter().zip(expected) {
        assert!((p - e).abs() < 1e-12, "{predictive:?} against {expected:?}");
    }
    let log = first["log_evidence"].as_f64().unwrap();
    assert!((log - 0.36125f64.ln()).abs() < 1e-12, "{log}");
    assert_eq!(first["first_unexplained"], Value::Null);
    assert_eq!(answer["exact"], true);
    // The second episode: 0.5, then 0.85·0.15 + 0.15·0.85 = 0.255, then the belief is even and
    // opening the left door pays 0 only if the tiger is there: 1/2.
    let second: Vec<f64> =
        serde_json::from_value(answer["episodes"][1]["predictive"].clone()).unwrap();
    for (p, e) in second.iter().zip([0.5, 0.255, 0.5]) {
        assert!((p - e).abs() < 1e-12, "{second:?}");
    }
    // With two episodes, the first is the test half and the second the training half.
    assert!(
        (answer["test_log_evidence"].as_f64().unwrap() - 0.36125f64.ln()).abs() < 1e-12,
        "{answer}"
    );

    // Always-right listening: the second episode's second hearing is impossible.
    let wrong = data.join("always-right.rs");
    std::fs::write(&wrong, WRONG_OBSERVATION).unwrap();
    let answer = evidence(
        &data,
        &[
            "--data",
            episodes.to_str().unwrap(),
            "--observation",
            wrong.to_str().unwrap(),
        ],
    )
    .unwrap();
    assert_eq!(answer["log_evidence"], Value::Null, "{answer}");
    assert_eq!(answer["mean_predictive"], 0.0);
    let unexplained = &answer["episodes"][1]["first_unexplained"];
    assert_eq!(unexplained["step"], 1, "{answer}");
    assert_eq!(unexplained["observation"], "HEAR_RIGHT");
    assert_eq!(unexplained["action"], "LISTEN");
    // The first episode it explains: listening right, hearing left twice, leaves the tiger left.
    assert!(answer["episodes"][0]["log_evidence"].as_f64().unwrap() > 0.36125f64.ln());
    // A floor keeps the figure finite, and still names the step.
    let floored = evidence(
        &data,
        &[
            "--data",
            episodes.to_str().unwrap(),
            "--observation",
            wrong.to_str().unwrap(),
            "--floor",
            "1e-6",
        ],
    )
    .unwrap();
    assert!(floored["log_evidence"].as_f64().is_some(), "{floored}");
    assert_eq!(floored["episodes"][1]["first_unexplained"]["step"], 1);

    // A beam of one state: the figure is a lower bound, with the mass it dropped.
    let narrow = evidence(
        &data,
        &["--data", episodes.to_str().unwrap(), "--beam", "1"],
    )
    .unwrap();
    assert_eq!(narrow["exact"], false, "{narrow}");
    assert!(narrow["dropped_mass"].as_f64().unwrap() > 0.0);
    assert!(
        narrow["episodes"][0]["log_evidence"].as_f64().unwrap() < 0.36125f64.ln(),
        "{narrow}"
    );

    // The domain's own demonstrations read with their states left unread, and the same twice.
    let demos = evidence(&data, &[]).unwrap();
    assert!(demos["log_evidence"].as_f64().is_some(), "{demos}");
    let again = evidence(&data, &[]).unwrap();
    assert_eq!(demos["episodes"], again["episodes"], "bit-identical reruns");
}

/// An observation the domain's type does not have is refused, its line, step and field named.
#[test]
fn a_bad_observation_is_refused_with_its_step_named() {
    let config = support::config();
    let data = config.data_dir.clone();
    let episodes = write_episodes(
        &data,
        "tiger-bad.jsonl",
        &[json!([
            step("LISTEN", "HEAR_LEFT", 0.0, false),
            step("LISTEN", "A_SONG", 0.0, false),
        ])],
    );
    let err = evidence(&data, &["--data", episodes.to_str().unwrap()]).unwrap_err();
    assert!(err.contains("line 1, step 1, field `observation`"), "{err}");
    let err = evidence(&data, &["--floor", "2"]).unwrap_err();
    assert!(err.contains("--floor must be in (0, 1)"), "{err}");
}

/// The same evidence over HTTP (`POST /v1/programs/evidence`): the oracle's figure computed by
/// hand above, one kind's source in place of the oracle's naming its first unexplained step,
/// and bad requests refused with a stable code and the field, a bad observation with its
/// episode and step named.
#[tokio::test]
async fn the_evidence_over_http_answers_as_the_command_line_does() {
    let app = crate::http::TestApp::start().await;
    let token = app.user("ada").await;
    let episodes = json!([
        [
            step("LISTEN", "HEAR_LEFT", 0.0, false),
            step("LISTEN", "HEAR_LEFT", 0.0, false),
            step("OPEN_RIGHT", "NONE", 1.0, true),
        ],
        [
            step("LISTEN", "HEAR_LEFT", 0.0, false),
            step("LISTEN", "HEAR_RIGHT", 0.0, false),
        ],
    ]);
    let (status, answer) = app
        .post(
            &token,
            "/v1/programs/evidence",
            json!({"domain": "tiger", "episodes": episodes}),
        )
        .await;
    assert_eq!(status, 200, "{answer}");
    let log = answer["episodes"][0]["log_evidence"].as_f64().unwrap();
    assert!((log - 0.36125f64.ln()).abs() < 1e-12, "{answer}");
    assert_eq!(answer["exact"], true);

    let (status, answer) = app
        .post(
            &token,
            "/v1/programs/evidence",
            json!({"domain": "tiger", "episodes": episodes, "kinds": {"observation": WRONG_OBSERVATION}}),
        )
        .await;
    assert_eq!(status, 200, "{answer}");
    assert_eq!(answer["log_evidence"], Value::Null);
    assert_eq!(
        answer["episodes"][1]["first_unexplained"]["step"], 1,
        "{answer}"
    );

    let bad = json!([[step("LISTEN", "A_SONG", 0.0, false)]]);
    for (body, field, needle) in [
        (
            json!({"domain": "tiger", "episodes": bad}),
            "episodes",
            "episode 0, step 0, field `observation`",
        ),
        (
            json!({"domain": "tiger", "episodes": episodes, "floor": 0}),
            "floor",
            "(0, 1)",
        ),
        (
            json!({"domain": "tiger", "episodes": episodes, "kinds": {"observation": "fn helper() {}"}}),
            "kinds",
            "observation_func",
        ),
        (
            json!({"domain": "tiger", "episodes": []}),
            "episodes",
            "episode",
        ),
    ] {
        let (status, error) = app.post(&token, "/v1/programs/evidence", body).await;
        assert_eq!(status, 422, "{error}");
        assert_eq!(error["code"], "invalid_field", "{error}");
        assert_eq!(error["field"], field, "{error}");
        assert!(
            error["message"].as_str().unwrap().contains(needle),
            "{error}"
        );
    }
    let (status, error) = app
        .post(
            &token,
            "/v1/programs/evidence",
            json!({"domain": "no-such-domain", "episodes": episodes}),
        )
        .await;
    assert_eq!(status, 404, "{error}");
}

/// On MiniGrid Lava's demonstrations with their states removed, the oracle's evidence is higher
/// than that of a model set whose lava column is always the fourth (the demonstrations' worlds
/// put it anywhere from 2 to 7), and higher than that of one whose initial model also draws
/// column 8, a layout the world never makes.
#[test]
fn on_lava_the_oracle_explains_the_observations_better_than_its_mutants() {
    let config = support::config();
    let data = config.data_dir.clone();
    let lava = support::builtin("minigrid-lava");
    let demos = std::fs::read_to_string(lava.demos_path()).unwrap();
    let seen: Vec<Value> = demos
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let mut episode: Value = serde_json::from_str(line).unwrap();
            for step in episode.as_array_mut().unwrap() {
                let step = step.as_object_mut().unwrap();
                step.remove("state");
                step.remove("next_state");
            }
            episode
        })
        .collect();
    let episodes = write_episodes(&data, "lava-seen.jsonl", &seen);
    let oracle = support::oracle_source(&lava);
    let original = "let lava_x = rng.uniform_int(2, 7) as usize;";
    assert!(
        oracle.contains(original),
        "the oracle draws the lava column"
    );
    let mutant = |name: &str, replacement: &str| {
        let path = data.join(name);
        std::fs::write(&path, oracle.replace(original, replacement)).unwrap();
        path
    };
    let fixed = mutant("lava-fixed.rs", "let lava_x = 4usize;");
    let wider = mutant(
        "lava-wider.rs",
        "let lava_x = rng.uniform_int(2, 8) as usize;",
    );
    let total = |program: Option<&std::path::Path>| -> f64 {
        let mut command = support::cli(&data);
        command
            .args(["evidence", "--domain", "minigrid-lava", "--json", "--data"])
            .arg(&episodes)
            .arg("--data-dir")
            .arg(&data);
        if let Some(program) = program {
            command.arg("--program").arg(program);
        }
        let out = command.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let answer: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(answer["exact"], true, "{answer}");
        answer["log_evidence"].as_f64().unwrap_or(f64::NEG_INFINITY)
    };
    let (oracle, fixed, wider) = (total(None), total(Some(&fixed)), total(Some(&wider)));
    assert!(
        oracle.is_finite(),
        "the oracle explains its own world's demonstrations"
    );
    assert!(
        oracle > fixed,
        "oracle {oracle} against a fixed lava column {fixed}"
    );
    assert!(
        oracle > wider,
        "oracle {oracle} against an extra column {wider}"
    );
}
