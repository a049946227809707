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
        .args(["evidence", "--domain", "tiger", "--json", "--data"])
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
    let answer = evidence(&data, &["--dataset", episodes.to_str().unwrap()]).unwrap();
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
            "--dataset",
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
            "--dataset",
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
        &["--dataset", episodes.to_str().unwrap(), "--beam", "1"],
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
    let err = evidence(&data, &["--dataset", episodes.to_str().unwrap()]).unwrap_err();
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
            .args([
                "evidence",
                "--domain",
                "minigrid-lava",
                "--json",
                "--dataset",
            ])
            .arg(&episodes)
            .arg("--data")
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

/// Tiger's demonstrations stored for `user` as an observation-only dataset, and their file.
async fn tiger_seen(
    learner: &pomdp_coder::app::learn::Learner,
    user: &str,
) -> (pomdp_coder::store::datasets::DatasetRow, std::path::PathBuf) {
    use pomdp_coder::domain::observed::ObservedStep;
    let demos = support::builtin("tiger").demos_path();
    let episodes =
        pomdp_coder::domain::dataset::parse_jsonl(&std::fs::read_to_string(&demos).unwrap())
            .unwrap();
    let dataset = learner
        .store()
        .create_observed_dataset(
            user,
            "tiger",
            "seen",
            &ObservedStep::episodes(&episodes),
            "demos",
        )
        .await
        .unwrap();
    (dataset, demos)
}

/// Tiger's ground truth with listening that always hears the tiger's true side.
fn tiger_oracle_and_always_right() -> (String, String) {
    let oracle = std::fs::read_to_string(support::builtin("tiger").dir.join("oracle.rs")).unwrap();
    let wrong = oracle.replace(
        "let correct = rng.bernoulli(0.85);",
        "let correct = true;\n            let _ = rng;",
    );
    assert_ne!(wrong, oracle);
    (oracle, wrong)
}

/// A scripted joint run (`=== all`, labelled hand-written) on Tiger's demonstrations with their
/// states removed: the first candidate's listening is always right, which episode 7 (a training
/// episode: hear right, then left) makes impossible, so its reward is 0 and its refinement shows
/// that step with the belief before it; the second is the ground truth, whose reward is the
/// geometric mean predictive probability that `evidence` computes, and it ends best. A request
/// that learns one kind alone from such a dataset, or asks the tabular baseline, is refused.
#[tokio::test]
async fn a_scripted_joint_run_on_what_the_tiger_agent_saw_ends_with_the_right_model_best() {
    use pomdp_coder::app::learn::{LearnError, ProposerSpec, RunRequest, RunState};
    use pomdp_coder::logic::tree::Target;

    let (learner, user, _) = crate::learning::learner("tiger", None).await;
    let (dataset, demos) = tiger_seen(&learner, &user).await;
    assert!(dataset.observation_only);
    let (oracle, wrong) = tiger_oracle_and_always_right();
    let script = format!(
        "=== all\nListening always hears the truth.\n\n```rust\n{wrong}```\n=== all\nListening is right 85% of the time.\n\n```rust\n{oracle}```\n"
    );
    let request = |proposer: ProposerSpec| RunRequest {
        dataset_id: Some(dataset.id.clone()),
        kinds: None,
        proposer,
        budget: Some(1),
        smoothing: None,
        seed: Some(3),
        continue_from: None,
        record: None,
        floor: None,
        given: None,
        parallel: None,
        max_tokens: None,
        fit: None,
    };
    for refused in [
        RunRequest {
            kinds: Some(vec![guest_sdk::ModelKind::Observation]),
            ..request(ProposerSpec::Scripted(script.clone()))
        },
        request(ProposerSpec::Tabular),
    ] {
        let e = learner.create_run(&user, refused).await.unwrap_err();
        assert!(
            matches!(
                e,
                LearnError::Invalid("kinds", _) | LearnError::BadRequest(_)
            ),
            "{e}"
        );
        assert!(e.to_string().contains("observation-only"), "{e}");
    }
    let run = learner
        .create_run(&user, request(ProposerSpec::Scripted(script)))
        .await
        .unwrap();
    let summary = learner.drive(&run.id).await.unwrap();
    assert_eq!(summary.state, RunState::Succeeded, "{summary:?}");
    assert_eq!(summary.proposer_label, "hand-written (scripted)");
    assert!(summary.settings.joint);
    assert_eq!(summary.kinds.len(), 1, "one joint tree: {summary:?}");
    let all = &summary.kinds[&Target::All];
    assert_eq!((all.best_node, all.nodes, all.llm_calls), (Some(1), 2, 2));

    let nodes = learner.nodes(&user, &run.id).await.unwrap().unwrap();
    assert!(nodes.iter().all(|n| n.kind == "all"));
    assert_eq!(nodes[0].coverage, Some(0.0), "always-right listening");
    assert_eq!(nodes[0].train_coverage, Some(0.0));
    assert_eq!(nodes[1].parent, Some(0));
    // The reward is what `evidence` says of the ground truth on the same episodes.
    let config = support::config();
    let answer = evidence(&config.data_dir, &["--dataset", demos.to_str().unwrap()]).unwrap();
    let mean = answer["mean_predictive"].as_f64().unwrap();
    assert!(mean > 0.0 && mean < 1.0, "{answer}");
    assert_eq!(nodes[1].coverage, Some(mean), "{answer}");
    assert_eq!(
        nodes[1].test_log_likelihood,
        answer["test_log_evidence"].as_f64(),
        "held-out evidence, the tie-breaker"
    );
    assert!(nodes[1].exact);

    // The wrong candidate's refinement shows the first step it cannot explain.
    let first = &nodes[0].counterexamples[0];
    assert_eq!(
        (&first.condition["episode"], &first.condition["step"]),
        (&json!(7), &json!(1)),
        "{first:?}"
    );
    assert_eq!(first.condition["predictive"], 0.0);
    assert_eq!(
        first.condition["belief"],
        json!([{"state": {"tiger_location": 1}, "probability": 1.0}])
    );
    assert_eq!(first.real[0]["observation"], "HEAR_LEFT");
    assert_eq!(first.model[0].outcome["observation"], "HEAR_RIGHT");
    assert_eq!(first.model[0].probability, 1.0);
    let exchanges = learner.exchanges(&user, &run.id).await.unwrap().unwrap();
    let initial = &exchanges[0].prompt[1].content;
    assert!(
        initial.contains("Nobody recorded the world's true states"),
        "{initial}"
    );
    assert!(
        initial.contains("\"LISTEN\" -> {\"done\":false,\"observation\":"),
        "{initial}"
    );
    let refine = &exchanges[1].prompt[1].content;
    assert!(
        refine.contains("Episode 7, step 1: the first step your model calls impossible."),
        "{refine}"
    );
    assert!(
        refine.contains("Listening always hears the truth.")
            || refine.contains("let correct = true;")
    );

    // The model set is the best candidate for every kind.
    let set = learner
        .model_set(&user, summary.model_set_id.as_deref().unwrap())
        .await
        .unwrap()
        .unwrap();
    for kind in guest_sdk::ModelKind::ALL {
        let source = set.programs.source(kind).unwrap();
        assert!(source.contains("rng.bernoulli(0.85)"), "{kind}: {source}");
    }
}

/// Observation-only datasets over HTTP: uploaded, recorded and appended as what the agent saw
/// (states never stored), shown without a state picture, a bad observation refused with its
/// step named and nothing stored; a full dataset still needs its states.
#[tokio::test]
async fn observation_only_datasets_hold_what_the_agent_saw() {
    let app = crate::http::TestApp::start().await;
    let token = app.user("ada").await;
    let seen = json!([[
        step("LISTEN", "HEAR_LEFT", 0.0, false),
        step("OPEN_RIGHT", "NONE", 1.0, true),
    ]]);
    let (status, made) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "observation_only": true, "episodes": seen}),
        )
        .await;
    assert_eq!(status, 201, "{made}");
    assert_eq!(
        (&made["observation_only"], &made["steps"]),
        (&json!(true), &json!(2))
    );
    let id = made["id"].as_str().unwrap();
    let full = json!([[{"state": {"tiger_location": 0}, "action": "LISTEN", "observation": "HEAR_LEFT", "reward": 0.0, "done": false, "next_state": {"tiger_location": 0}}]]);
    let (status, added) = app
        .post(
            &token,
            &format!("/v1/datasets/{id}/episodes"),
            json!({"episodes": full}),
        )
        .await;
    assert_eq!(status, 200, "{added}");
    assert_eq!(added["episodes"], 2);
    let (status, episode) = app
        .get(&token, &format!("/v1/datasets/{id}/episodes/1"))
        .await;
    assert_eq!(status, 200, "{episode}");
    let shown = &episode["steps"][0];
    assert_eq!(shown["state_picture"], Value::Null, "{episode}");
    assert!(
        shown["step"].get("state").is_none(),
        "the states were not stored: {episode}"
    );
    assert!(shown["observation_picture"].is_string());

    let (_, before) = app.get(&token, "/v1/datasets").await;
    let count = before["datasets"].as_array().unwrap().len();
    let bad = json!([[
        step("LISTEN", "HEAR_LEFT", 0.0, false),
        step("LISTEN", "A_SONG", 0.0, false)
    ]]);
    for (path, body, code, field) in [
        (
            "/v1/datasets".to_string(),
            json!({"domain": "tiger", "observation_only": true, "episodes": bad}),
            "invalid_field",
            "episodes[0][1].observation",
        ),
        (
            format!("/v1/datasets/{id}/episodes"),
            json!({"episodes": bad}),
            "invalid_field",
            "episodes[0][1].observation",
        ),
        (
            "/v1/datasets".to_string(),
            json!({"domain": "tiger", "episodes": seen}),
            "invalid_body",
            "episodes[0][0]",
        ),
        (
            "/v1/datasets".to_string(),
            json!({"domain": "tiger", "observation_only": false, "record": {"episodes": 1, "observation_only": true}}),
            "invalid_field",
            "record.observation_only",
        ),
    ] {
        let (status, error) = app.post(&token, &path, body).await;
        assert_eq!(status, 422, "{path}: {error}");
        assert_eq!(error["code"], code, "{error}");
        assert_eq!(error["field"], field, "{error}");
    }
    let (_, after) = app.get(&token, "/v1/datasets").await;
    assert_eq!(
        after["datasets"].as_array().unwrap().len(),
        count,
        "nothing stored"
    );
    let (_, kept) = app.get(&token, &format!("/v1/datasets/{id}")).await;
    assert_eq!(kept["episodes"], 2, "nothing appended: {kept}");

    // Recorded in the world as what the agent saw.
    let (status, recorded) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "record": {"episodes": 2, "seed": 1, "observation_only": true}}),
        )
        .await;
    assert_eq!(status, 201, "{recorded}");
    assert_eq!(recorded["observation_only"], true);
    let rid = recorded["id"].as_str().unwrap();
    let (_, episode) = app
        .get(&token, &format!("/v1/datasets/{rid}/episodes/0"))
        .await;
    assert!(
        episode["steps"][0]["step"].get("state").is_none(),
        "{episode}"
    );

    // One kind alone cannot be learned from it.
    let (status, refused) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"dataset_id": id, "kinds": ["observation"], "proposer": {"scripted": "=== observation\nx\n"}}),
        )
        .await;
    assert_eq!(status, 422, "{refused}");
    assert_eq!(refused["field"], "kinds", "{refused}");
    // A run on demonstrations recorded for it as what the agent saw learns jointly.
    let (status, run) = app
        .post(
            &token,
            "/v1/learning-runs",
            json!({"record": {"domain": "tiger", "episodes": 2, "observation_only": true},
                   "proposer": {"scripted": "=== all\nno code, for a run that is only created\n"}, "budget": 0}),
        )
        .await;
    assert_eq!(status, 201, "{run}");
    assert_eq!(run["settings"]["joint"], true, "{run}");
    assert!(run["kinds"].get("all").is_some(), "{run}");
    let (_, dataset) = app
        .get(
            &token,
            &format!("/v1/datasets/{}", run["dataset_id"].as_str().unwrap()),
        )
        .await;
    assert_eq!(dataset["observation_only"], true, "{dataset}");
}

/// The beam on a built-in domain: Tiger's belief holds two states from the start, so a beam of
/// one state drops mass at the first step; the figure is then reported as a lower bound (not
/// exact) below the exact one, with the dropped mass, and the default beam is exact.
#[test]
fn a_belief_past_the_beam_gives_a_lower_bound_and_the_mass_it_dropped() {
    let config = support::config();
    let demos = support::builtin("tiger").demos_path();
    let exact = evidence(&config.data_dir, &["--dataset", demos.to_str().unwrap()]).unwrap();
    assert_eq!(exact["exact"], true, "{exact}");
    assert_eq!(exact["dropped_mass"], 0.0);
    let narrow = evidence(
        &config.data_dir,
        &["--dataset", demos.to_str().unwrap(), "--beam", "1"],
    )
    .unwrap();
    assert_eq!(narrow["exact"], false, "{narrow}");
    assert_eq!(narrow["beam"], 1);
    let dropped = narrow["dropped_mass"].as_f64().unwrap();
    assert!(dropped > 0.0, "{narrow}");
    // A lower bound: −∞ (null) where the dropped state was the one a later step needed (an
    // episode that hears right, then left, then opens the right door for the reward). On the
    // first episode (right, right, open left) the second hearing's predictive probability is
    // 0.85 · 0.85 = 0.7225 against the exact 0.745, and the bound 0.5 · 0.7225 is tight: the
    // opening rules out the dropped state anyway.
    let (bound, truth) = (
        narrow["log_evidence"].as_f64().unwrap_or(f64::NEG_INFINITY),
        exact["log_evidence"].as_f64().unwrap(),
    );
    assert!(bound < truth, "a lower bound: {bound} < {truth}");
    let first = |answer: &Value| answer["episodes"][0]["log_evidence"].as_f64().unwrap();
    assert!(
        (first(&narrow) - (0.5f64 * 0.85 * 0.85 * 1.0).ln()).abs() < 1e-12,
        "{narrow}"
    );
    assert!((first(&exact) - 0.36125f64.ln()).abs() < 1e-12, "{exact}");
    let second = |answer: &Value| answer["episodes"][0]["predictive"][1].as_f64().unwrap();
    assert!((second(&narrow) - 0.7225).abs() < 1e-12, "{narrow}");
    assert!((second(&exact) - 0.745).abs() < 1e-12, "{exact}");
    // Each episode's dropped mass adds up to the total.
    let per_episode: f64 = narrow["episodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["dropped_mass"].as_f64().unwrap())
        .sum();
    assert!((per_episode - dropped).abs() < 1e-12);
}

/// Tiger's listening drawn from a continuous uniform (`rng.uniform(0.0, 1.0) < 0.85`, the same
/// model as the oracle's Bernoulli, but with no choices to enumerate): the episodes are estimated
/// by particles, said so with a standard error, and the estimate lies within four standard
/// errors of the exact figure computed by hand (0.36125 for the first episode); reruns give the
/// same figures to the bit.
#[test]
fn a_continuous_draw_is_estimated_by_particles_with_its_standard_error() {
    let config = support::config();
    let data = config.data_dir.clone();
    let episodes = write_episodes(
        &data,
        "tiger-continuous.jsonl",
        &[json!([
            step("LISTEN", "HEAR_LEFT", 0.0, false),
            step("LISTEN", "HEAR_LEFT", 0.0, false),
            step("OPEN_RIGHT", "NONE", 1.0, true),
        ])],
    );
    let continuous = data.join("continuous-listening.rs");
    std::fs::write(
        &continuous,
        "fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => {
            let correct = rng.uniform(0.0, 1.0) < 0.85;
            if (next_state.tiger_location == 0) == correct {
                Observation::HearLeft
            } else {
                Observation::HearRight
            }
        }
        _ => Observation::None,
    }
}
",
    )
    .unwrap();
    let args = [
        "--dataset",
        episodes.to_str().unwrap(),
        "--observation",
        continuous.to_str().unwrap(),
        "--particles",
        "4000",
    ];
    let answer = evidence(&data, &args).unwrap();
    assert_eq!(answer["exact"], false, "{answer}");
    assert_eq!(
        (&answer["estimated_episodes"], &answer["particles"]),
        (&json!(1), &json!(4000))
    );
    let se = answer["standard_error"].as_f64().unwrap();
    assert!(se > 0.0 && se < 0.1, "{answer}");
    let estimate = answer["log_evidence"].as_f64().unwrap();
    let truth = 0.36125f64.ln();
    assert!(
        (estimate - truth).abs() < 4.0 * se,
        "{estimate} against {truth} (standard error {se})"
    );
    assert_eq!(answer["episodes"][0]["standard_error"].as_f64(), Some(se));
    let again = evidence(&data, &args).unwrap();
    assert_eq!(again["log_evidence"], answer["log_evidence"]);
    assert_eq!(
        again["episodes"][0]["predictive"],
        answer["episodes"][0]["predictive"]
    );
    // The oracle itself enumerates: no estimate.
    let exact = evidence(&data, &["--dataset", episodes.to_str().unwrap()]).unwrap();
    assert_eq!(exact["standard_error"], Value::Null);
    assert_eq!(exact["estimated_episodes"], 0);
}

/// One kind learned from what the agent saw, the others given (`given: "oracle"`): on Tiger's
/// demonstrations without states, a scripted observation tree (always-right listening, then the
/// ground truth) scores each candidate by the evidence of the model set it makes with the
/// oracle's other kinds, so the right one's reward is the oracle's mean predictive probability;
/// its prompts ask for the observation function only; the model set holds it and takes the
/// others from the oracle. `given` on a dataset with states, or naming no model set, is refused.
#[tokio::test]
async fn one_kind_is_learned_from_what_the_agent_saw_with_the_others_given() {
    use pomdp_coder::app::learn::{LearnError, ProposerSpec, RunRequest, RunState};
    use pomdp_coder::logic::tree::Target;

    let (learner, user, full) = crate::learning::learner("tiger", None).await;
    let (seen, demos) = tiger_seen(&learner, &user).await;
    let script = format!(
        "=== observation\nListening always hears the truth.\n\n```rust\n{}```\n=== observation\nListening is right 85% of the time.\n\n```rust\n{}```\n",
        crate::learning::WRONG_OBSERVATION,
        crate::learning::RIGHT_OBSERVATION
    );
    let request = |dataset: &str, given: Option<&str>| RunRequest {
        dataset_id: Some(dataset.to_string()),
        kinds: Some(vec![guest_sdk::ModelKind::Observation]),
        proposer: ProposerSpec::Scripted(script.clone()),
        budget: Some(1),
        smoothing: None,
        seed: Some(3),
        continue_from: None,
        record: None,
        floor: None,
        given: given.map(|g| pomdp_coder::guest::modelset::Models::from(g.to_string())),
        parallel: None,
        max_tokens: None,
        fit: None,
    };
    for (refused, field) in [
        (request(&full, Some("oracle")), "given"),
        (request(&seen.id, Some("no-such-set")), "given"),
    ] {
        match learner.create_run(&user, refused).await {
            Err(LearnError::Invalid(f, _)) => assert_eq!(f, field),
            other => panic!("{other:?}"),
        }
    }
    let run = learner
        .create_run(&user, request(&seen.id, Some("oracle")))
        .await
        .unwrap();
    let summary = learner.drive(&run.id).await.unwrap();
    assert_eq!(summary.state, RunState::Succeeded, "{summary:?}");
    assert_eq!(
        summary.kinds.keys().copied().collect::<Vec<_>>(),
        [Target::Kind(guest_sdk::ModelKind::Observation)]
    );
    let nodes = learner.nodes(&user, &run.id).await.unwrap().unwrap();
    assert_eq!(nodes.len(), 2);
    assert_eq!(nodes[0].coverage, Some(0.0));
    let config = support::config();
    let answer = evidence(&config.data_dir, &["--dataset", demos.to_str().unwrap()]).unwrap();
    assert_eq!(
        nodes[1].coverage,
        answer["mean_predictive"].as_f64(),
        "{answer}"
    );
    assert!(nodes[1]
        .source
        .as_deref()
        .unwrap()
        .contains("rng.bernoulli(0.85)"));
    let exchanges = learner.exchanges(&user, &run.id).await.unwrap().unwrap();
    let initial = &exchanges[0].prompt[1].content;
    assert!(
        initial.contains("write only `observation_func`"),
        "{initial}"
    );
    assert!(initial.contains("\"LISTEN\" -> {\"done\":false,\"observation\":"));
    let refine = &exchanges[1].prompt[1].content;
    assert!(
        refine.contains("the first step your model calls impossible"),
        "{refine}"
    );
    let set = learner
        .model_set(&user, summary.model_set_id.as_deref().unwrap())
        .await
        .unwrap()
        .unwrap();
    assert_eq!(
        set.programs.source(guest_sdk::ModelKind::Observation),
        nodes[1].source.as_deref()
    );
    assert_eq!(
        set.programs.source(guest_sdk::ModelKind::Reward),
        None,
        "the oracle's"
    );
}
