//! Fitting a program's probabilities by exact maximum likelihood, through both doors: the
//! route (`POST /v1/programs/{id}/fit`) on recorded Tiger episodes, the command (`pomdp-coder
//! fit`) on a recorded MiniGrid Corners dataset; a site no outcome depends on, a program that
//! does not enumerate, a program that did not build.

use serde_json::{json, Value};

use crate::http::TestApp;
use crate::support;

/// Tiger's observation model as an LLM might guess it: listening is right 60 % of the time.
const TIGER_06: &str = r#"fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => {
            // I guess listening is right more often than not.
            let correct = rng.bernoulli(0.6);
            let tiger_left = next_state.tiger_location == 0;
            if tiger_left == correct {
                Observation::HearLeft
            } else {
                Observation::HearRight
            }
        }
        // Opening a door: some noise is heard or not, which changes nothing.
        Action::OpenLeft | Action::OpenRight => {
            if rng.bernoulli(0.3) {
                Observation::None
            } else {
                Observation::None
            }
        }
    }
}
"#;

async fn record(app: &TestApp, token: &str, domain: &str, episodes: usize, seed: u64) -> String {
    let (status, dataset) = app
        .post(
            token,
            "/v1/datasets",
            json!({"domain": domain, "record": {"episodes": episodes, "seed": seed}}),
        )
        .await;
    assert_eq!(status, 201, "{dataset}");
    dataset["id"].as_str().unwrap().to_string()
}

async fn submit(app: &TestApp, token: &str, domain: &str, source: &str, dataset: &str) -> Value {
    let (status, program) = app
        .post(
            token,
            "/v1/programs",
            json!({"domain": domain, "kind": "observation", "source": source, "dataset": dataset}),
        )
        .await;
    assert_eq!(status, 201, "{program}");
    program
}

async fn fit(app: &TestApp, token: &str, program: &Value) -> Value {
    let path = format!("/v1/programs/{}/fit", program["id"].as_str().unwrap());
    let (status, fitted) = app.post(token, &path, json!({})).await;
    assert_eq!(status, 201, "{fitted}");
    fitted
}

/// The training half's listens: (right, all), counted from the stored episodes.
async fn listens(app: &TestApp, dataset: &str) -> (usize, usize) {
    let episodes = app.store.episodes(dataset).await.unwrap();
    let n = episodes.len();
    let (mut right, mut all) = (0, 0);
    for episode in &episodes[n / 2..] {
        for step in episode.iter().filter(|s| s.action == "LISTEN") {
            all += 1;
            let left = step.next_state["tiger_location"] == 0;
            right += usize::from((step.observation == "HEAR_LEFT") == left);
        }
    }
    (right, all)
}

fn site(fitted: &Value, number: usize) -> &Value {
    &fitted["report"]["fit"]["sites"][number]
}

/// Registers `tests/domains/patient-tiger` (Tiger's files with a demonstrator that listens ten
/// times before it opens) as the user's own.
async fn register_patient_tiger(app: &TestApp, token: &str) {
    let dir = support::project_dir().join("tests/domains/patient-tiger");
    let read = |file: &str| std::fs::read_to_string(dir.join(file)).unwrap();
    // Its API and its world are the built-in Tiger's, copied so the folder stands alone.
    let tiger = support::project_dir().join("domains/tiger");
    for file in ["api.rs", "oracle.rs"] {
        let original = std::fs::read_to_string(tiger.join(file)).unwrap();
        assert_eq!(read(file), original, "patient-tiger's {file} is Tiger's");
    }
    let files = json!({
        "domain_toml": read("domain.toml"),
        "api": read("api.rs"),
        "oracle": read("oracle.rs"),
        "expert": read("expert.rs"),
    });
    let (status, body) = app.post(token, "/v1/domains", files).await;
    assert_eq!(status, 201, "{body}");
}

/// Tiger's listen accuracy, guessed 0.6, fitted from recorded episodes: the fit is the exact
/// maximum-likelihood estimate (the training half's frequency), within three standard errors
/// of the truth, 0.85; where the recording holds enough listens it is within 0.03 of it and the
/// held-out log-likelihood within 1 % of the oracle's. Tiger's own demonstrator listens about
/// 1.75 times an episode: 100 episodes give a training half of about 85 listens (a standard
/// error near 0.04), so the tight check is made from 1000 of them; a demonstrator that listens
/// ten times (`patient-tiger`) gives about 500 listens from 100 episodes (a standard error of
/// 0.016), and the tight check is made from its 100. The door-noise site is on every path of
/// its outcome, so no outcome depends on it: it keeps its value and says so.
#[tokio::test]
async fn a_tiger_listen_accuracy_of_06_is_fitted_to_the_truth_and_the_oracles_likelihood() {
    let app = TestApp::start().await;
    let token = app.user("fitter").await;
    register_patient_tiger(&app, &token).await;
    let oracle = support::oracle_source(&support::tiger());
    for (domain, episodes, tight) in [
        ("tiger", 100, false),
        ("tiger", 1000, true),
        ("patient-tiger", 100, true),
    ] {
        let dataset = record(&app, &token, domain, episodes, 0).await;
        let guessed = submit(&app, &token, domain, TIGER_06, &dataset).await;
        assert_eq!(guessed["outcome"], "ok");
        let fitted = fit(&app, &token, &guessed).await;
        let report = &fitted["report"]["fit"];
        assert_eq!(report["fitted"], true, "{report}");
        assert_eq!(report["from_program"], guessed["id"]);
        let listen = site(&fitted, 0);
        assert_eq!(
            (listen["line"].as_u64(), listen["old"][0].as_f64()),
            (Some(5), Some(0.6))
        );
        let p = listen["new"][0].as_f64().unwrap();
        let (right, all) = listens(&app, &dataset).await;
        let mle = right as f64 / all as f64;
        assert!(
            (p - mle).abs() <= 5e-5,
            "fitted {p}, frequency {right}/{all}"
        );
        let se = (0.85 * 0.15 / all as f64).sqrt();
        assert!((p - 0.85).abs() <= 3.0 * se, "{p} from {all} listens");
        let door = site(&fitted, 1);
        assert_eq!(door["identified"], false, "{door}");
        assert_eq!(door["new"], door["old"]);
        assert_eq!(door["note"], "no recorded outcome depends on it");
        let source = fitted["source"].as_str().unwrap();
        assert!(source.contains(&format!("rng.bernoulli({p})")), "{source}");
        assert!(source.contains("rng.bernoulli(0.3)"), "{source}");
        // Fitting changes the numbers, never the coverage.
        assert_eq!(fitted["report"]["coverage"], guessed["report"]["coverage"]);

        // The oracle's own held-out log-likelihood, as a fit of the oracle reports it before.
        let truth = fit(
            &app,
            &token,
            &submit(&app, &token, domain, &oracle, &dataset).await,
        )
        .await;
        let best = truth["report"]["fit"]["test_log_likelihood"]["before"]
            .as_f64()
            .unwrap();
        let held_out = &report["test_log_likelihood"];
        let (before, after) = (
            held_out["before"].as_f64().unwrap(),
            held_out["after"].as_f64().unwrap(),
        );
        assert!(after > before, "{held_out}");
        assert!((best - before) / best.abs() > 0.05, "the guess was far off");
        if tight {
            assert!(
                (p - 0.85).abs() < 0.03,
                "{p} from {all} listens of {domain}"
            );
            assert!(
                (after - best).abs() / best.abs() < 0.01,
                "{after} vs {best}"
            );
        }
    }
}

/// A program that makes a continuous draw does not enumerate: 422, nothing stored; one that did
/// not build has nothing to fit: 409.
#[tokio::test]
async fn a_program_that_does_not_enumerate_or_build_is_left_unfitted() {
    let app = TestApp::start().await;
    let token = app.user("fitter").await;
    let dataset = record(&app, &token, "tiger", 10, 0).await;
    let continuous = TIGER_06.replace("rng.bernoulli(0.6)", "rng.uniform(0.0, 1.0) < 0.6");
    let program = submit(&app, &token, "tiger", &continuous, &dataset).await;
    assert_eq!(program["report"]["exact"], false);
    let path = format!("/v1/programs/{}/fit", program["id"].as_str().unwrap());
    let (_, before) = app.get(&token, "/v1/programs").await;
    let (status, error) = app.post(&token, &path, json!({})).await;
    assert_eq!(status, 422, "{error}");
    assert_eq!(error["code"], "not_enumerable");
    assert!(
        error["message"]
            .as_str()
            .unwrap()
            .contains("continuous draws"),
        "{error}"
    );
    let (_, after) = app.get(&token, "/v1/programs").await;
    assert_eq!(before, after, "nothing stored");

    let broken = submit(
        &app,
        &token,
        "tiger",
        &TIGER_06.replace("tiger_left ==", "tiger_left +"),
        &dataset,
    )
    .await;
    assert_eq!(broken["outcome"], "compile_error");
    let path = format!("/v1/programs/{}/fit", broken["id"].as_str().unwrap());
    let (status, error) = app.post(&token, &path, json!({})).await;
    assert_eq!(status, 409, "{error}");
    let good = submit(&app, &token, "tiger", TIGER_06, &dataset).await;
    let path = format!("/v1/programs/{}/fit", good["id"].as_str().unwrap());
    let (status, error) = app.post(&token, &path, json!({"epsilon": 0.5})).await;
    assert_eq!(
        (status.as_u16(), error["field"].as_str()),
        (422, Some("epsilon"))
    );
}

/// MiniGrid Corners' initial layout guessed with three draw sites (which corner, which way the
/// agent faces, whether it starts with a ball), fitted by the command line from 1000 recorded
/// episodes: each within 0.05 of the oracle's (a uniform corner and direction, never a ball).
#[test]
fn several_draw_sites_of_a_minigrid_layout_are_each_fitted_near_the_oracles_values() {
    let config = support::config();
    let data = &config.data_dir;
    let demos = data.join("corners.jsonl");
    let out = support::cli(data)
        .args([
            "demos",
            "--domain",
            "minigrid-corners",
            "--episodes",
            "1000",
            "--out",
        ])
        .arg(&demos)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let program = data.join("corners.rs");
    std::fs::write(&program, CORNERS).unwrap();
    let fitted_path = data.join("corners-fitted.rs");
    let out = support::cli(data)
        .args([
            "fit",
            "--domain",
            "minigrid-corners",
            "--kind",
            "initial",
            "--json",
        ])
        .arg("--program")
        .arg(&program)
        .arg("--dataset")
        .arg(&demos)
        .arg("--out")
        .arg(&fitted_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let answer: Value = serde_json::from_slice(&out.stdout).unwrap();
    let sites = answer["fit"]["sites"].as_array().unwrap();
    let truth: [&[f64]; 3] = [&[0.25; 4], &[0.25; 4], &[0.0]];
    assert_eq!(sites.len(), 3, "{answer}");
    for (site, truth) in sites.iter().zip(truth) {
        assert_eq!(site["identified"], true, "{site}");
        let new: Vec<f64> = serde_json::from_value(site["new"].clone()).unwrap();
        for (p, t) in new.iter().zip(truth) {
            assert!((p - t).abs() < 0.05, "{site}");
        }
    }
    assert_eq!(sites[2]["new"][0], 0.001, "kept inside [ε, 1 − ε]");
    let ll = &answer["fit"]["test_log_likelihood"];
    assert!(ll["after"].as_f64() > ll["before"].as_f64(), "{ll}");
    let written = std::fs::read_to_string(&fitted_path).unwrap();
    assert_eq!(written, answer["source"].as_str().unwrap());
    assert_eq!(written.lines().count(), CORNERS.lines().count());
    assert!(
        written.contains("Some(BALL) } else"),
        "the structure stays: {written}"
    );
    assert_eq!(answer["coverage"]["outcome"], "ok");
    assert_eq!(answer["coverage"]["coverage"], 1.0);
}

const CORNERS: &str = r#"// The goal in one of the four interior corners, the agent anywhere else, facing some way.
const CORNERS: [(i32, i32); 4] = [(1, 1), (1, 8), (8, 1), (8, 8)];

fn add_outer_walls(grid: &mut [Vec<u8>]) {
    let w = grid.len();
    for x in 0..w {
        let h = grid[x].len();
        for y in 0..h {
            if x == 0 || y == 0 || x == w - 1 || y == h - 1 {
                grid[x][y] = WALL;
            }
        }
    }
}

fn initial_func(empty_state: &State, rng: &mut Rng) -> State {
    let mut state = empty_state.clone();
    add_outer_walls(&mut state.grid);
    // The goal is more often near the start, I think.
    let (gx, gy) = CORNERS[rng.categorical(&[0.4, 0.3, 0.2, 0.1])];
    state.grid[gx as usize][gy as usize] = GOAL;
    let mut cells = Vec::new();
    for x in 1..=8 {
        for y in 1..=8 {
            if !CORNERS.contains(&(x, y)) {
                cells.push((x, y));
            }
        }
    }
    state.agent_pos = *rng.choice(&cells);
    state.agent_dir = rng.categorical(&[0.1, 0.2, 0.3, 0.4]) as u8;
    // Sometimes the agent may start with a ball.
    state.carrying = if rng.bernoulli(0.3) { Some(BALL) } else { None };
    state
}
"#;

/// A learning run with `fit`: each candidate that compiles is fitted before it is scored; the
/// node keeps the fitted source and its fit, and the refinement prompt shows the fitted value
/// beside the LLM's.
#[tokio::test]
async fn a_learning_run_with_fit_fits_each_candidate_and_shows_the_fitted_values() {
    use std::time::Duration;

    use guest_sdk::ModelKind;
    use pomdp_coder::app::learn::{ProposerSpec, RunRequest, RunState};

    use crate::fake_llm::{Behaviour, FakeLlm};
    use crate::learning::{client, learner, reply, request};

    // Right about listening, wrong about opening (it hears the left door): not full coverage.
    let half_wrong = TIGER_06.replace(
        "            if rng.bernoulli(0.3) {\n                Observation::None\n            } else {\n                Observation::None\n            }",
        "            Observation::HearLeft",
    );
    assert!(!half_wrong.contains("0.3"));
    let fake = FakeLlm::start(
        vec![
            Behaviour::reply(reply("Listening is right 60% of the time.", &half_wrong)),
            Behaviour::reply(reply("Opening hears nothing.", TIGER_06)),
        ],
        None,
    );
    let (learner, user, dataset) =
        learner("tiger", Some(client(&fake, Duration::from_secs(30)))).await;
    let run = learner
        .create_run(
            &user,
            RunRequest {
                fit: Some(true),
                ..request(&dataset, ModelKind::Observation, ProposerSpec::Openai, 5)
            },
        )
        .await
        .unwrap();
    assert!(run.settings.fit, "{:?}", run.settings);
    let summary = learner.drive(&run.id).await.unwrap();
    assert_eq!(summary.state, RunState::Succeeded, "{summary:?}");
    let nodes = learner.nodes(&user, &run.id).await.unwrap().unwrap();
    assert_eq!(nodes.len(), 2);
    let fit = nodes[0].fit.as_ref().expect("the root was fitted");
    let listen = &fit.sites[0];
    assert_eq!((listen.line, listen.old.as_slice()), (5, &[0.6][..]));
    let p = listen.new[0];
    assert!(p != 0.6 && listen.identified, "{fit:?}");
    let source = nodes[0].source.as_deref().unwrap();
    assert!(source.contains(&format!("rng.bernoulli({p})")), "{source}");
    assert!(nodes[0].coverage.unwrap() < 1.0);
    assert_eq!(fit.sites.len(), 1);

    let seen = fake.seen();
    let refine = seen[1].last_message();
    assert!(
        refine.contains("fitted to the real data by maximum likelihood"),
        "{refine}"
    );
    assert!(
        refine.contains(&format!("line 5: bernoulli 0.6 -> {p}")),
        "{refine}"
    );
    assert!(
        refine.contains(&format!("rng.bernoulli({p})")),
        "the fitted code is shown"
    );
    assert_eq!(nodes[1].coverage, Some(1.0));
    let second = nodes[1].fit.as_ref().expect("the child was fitted");
    assert_eq!(
        second.sites[0].new,
        vec![p],
        "the same data, the same estimate"
    );
    assert!(!second.sites[1].identified, "{second:?}");
    // Without `fit` the prompt says nothing of fitting (the paper's method).
    let first = seen[0].last_message();
    assert!(!first.contains("fitted"), "{first}");
}

/// A joint run on episodes seen without their states, with `fit`: the candidate (the four
/// functions, listening guessed right 60 % of the time) is fitted to the episodes' evidence by
/// Baum–Welch, and its reward (the geometric mean predictive probability) rises above the same
/// candidate's unfitted.
#[tokio::test]
async fn a_joint_run_on_observation_only_episodes_fits_its_candidate_to_the_evidence() {
    use guest_sdk::ModelKind;
    use pomdp_coder::app::learn::{ProposerSpec, RunRequest, RunState};
    use pomdp_coder::domain::demos::{self, Recording};
    use pomdp_coder::domain::observed::ObservedStep;
    use pomdp_coder::logic::tree::Target;

    let (learner, user, _) = crate::learning::learner("tiger", None).await;
    let (_, programs) = crate::learning::shared();
    let tiger = std::sync::Arc::new(support::tiger());
    let recording = Recording::resolve(&tiger, None, None, 1000, 0).unwrap();
    let episodes = demos::record(programs, tiger.clone(), recording, None)
        .await
        .unwrap();
    let dataset = learner
        .store()
        .create_observed_dataset(
            &user,
            "tiger",
            "seen",
            &ObservedStep::episodes(&episodes),
            "demos",
        )
        .await
        .unwrap();
    let guessed =
        support::oracle_source(&tiger).replace("rng.bernoulli(0.85)", "rng.bernoulli(0.6)");
    let script = format!("=== all\nListening is right 60% of the time.\n\n```rust\n{guessed}```\n");
    let mut rewards = Vec::new();
    for fit in [false, true] {
        let run = learner
            .create_run(
                &user,
                RunRequest {
                    dataset_id: Some(dataset.id.clone()),
                    kinds: None,
                    proposer: ProposerSpec::Scripted(script.clone()),
                    budget: Some(0),
                    smoothing: None,
                    seed: Some(1),
                    continue_from: None,
                    record: None,
                    floor: None,
                    given: None,
                    parallel: None,
                    max_tokens: None,
                    fit: Some(fit),
                },
            )
            .await
            .unwrap();
        let summary = learner.drive(&run.id).await.unwrap();
        assert_eq!(summary.state, RunState::Succeeded, "{summary:?}");
        let nodes = learner.nodes(&user, &run.id).await.unwrap().unwrap();
        assert_eq!(nodes.len(), 1);
        assert!(summary.kinds.contains_key(&Target::All));
        rewards.push(nodes[0].coverage.unwrap());
        if !fit {
            assert!(nodes[0].fit.is_none());
            continue;
        }
        let report = nodes[0]
            .fit
            .as_ref()
            .expect("the joint candidate was fitted");
        assert_eq!(report.kind, None::<ModelKind>);
        assert_eq!((report.train_samples, report.test_samples), (500, 500));
        let listen = &report.sites[0];
        assert_eq!(listen.old, vec![0.6]);
        assert!(listen.identified, "{report:?}");
        let p = listen.new[0];
        assert!((p - 0.85).abs() < 0.03, "fitted {p} from the evidence");
        let held_out = report.test_log_likelihood.unwrap();
        assert!(held_out.after > held_out.before, "{held_out:?}");
        assert!(nodes[0]
            .source
            .as_deref()
            .unwrap()
            .contains(&format!("rng.bernoulli({p})")));
        // (Every Tiger episode ends by opening a door, whose reward tells the tiger's side: the
        // posterior over the hidden states is nearly a point, and EM needs few iterations.)
        assert!(report.converged, "{report:?}");
    }
    assert!(
        rewards[1] > rewards[0],
        "the reward rises by fitting: {rewards:?}"
    );
}
