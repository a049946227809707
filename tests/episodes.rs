//! Planning episodes through the real sandbox: the oracle as the model set behind the planning
//! core's `Model` trait, exact belief updates on Tiger, an impossible observation emptying the
//! belief, and seeded episodes that succeed within the domain's max steps.

use std::sync::Arc;
use std::time::Instant;

use guest_sdk::abi::{TYPE_ACTION, TYPE_OBSERVATION, TYPE_STATE};
use guest_sdk::ModelKind;
use pomdp_coder::app::episode::{self, Choice, Episode, EpisodeMeans, EpisodeResult, Standing};
use pomdp_coder::domain::dataset;
use pomdp_coder::domain::world::SeededWorld;
use pomdp_coder::domain::Domain;
use pomdp_coder::guest::model::SandboxModel;
use pomdp_coder::guest::outcomes::Effort;
use pomdp_coder::guest::sandbox::{GuestInstance, Program};
use pomdp_coder::logic::coverage::Distribution;
use pomdp_coder::logic::plan::PlannerKind;
use pomdp_coder::logic::plan::{self, Belief, FilterSettings, Method, UpdateOutcome};
use pomdp_coder::logic::settings::{EpisodeSettings, Overrides, PlannerSettings};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

use crate::support::{self, programs};

fn builtin(name: &str) -> Domain {
    support::builtin(name)
}

/// The domain's oracle built with all four kinds.
async fn oracle(domain: &Domain) -> Arc<Program> {
    let source = support::oracle_source(domain);
    let built = programs()
        .build(&domain.api, &source, &ModelKind::ALL)
        .await
        .expect("the compiler itself works");
    built.program.unwrap_or_else(|f| {
        panic!(
            "{}: the oracle does not build ({}):\n{}",
            domain.name(),
            f.outcome(),
            f.diagnostics()
        )
    })
}

fn wire(codec: &mut GuestInstance, ty: u32, value: Value) -> Vec<u8> {
    dataset::to_wire(codec, ty, &value).unwrap_or_else(|e| panic!("{value}: {e}"))
}

/// `episodes` seeded episodes (seeds 0..episodes) run in parallel, with how long they took.
async fn episodes(
    domain: &Domain,
    settings: EpisodeSettings,
    count: u64,
) -> (Vec<EpisodeResult>, f64) {
    let program = oracle(domain).await;
    let start = Instant::now();
    let runs: Vec<_> = (0..count)
        .map(|seed| {
            let (domain, program) = (domain.clone(), program.clone());
            tokio::task::spawn_blocking(move || {
                episode::run_episode(&domain, &program, &settings, seed)
                    .unwrap_or_else(|e| panic!("{} seed {seed}: {e}", domain.name()))
            })
        })
        .collect();
    let mut results = Vec::new();
    for run in runs {
        results.push(run.await.expect("episode thread"));
    }
    (results, start.elapsed().as_secs_f64())
}

fn report(name: &str, results: &[EpisodeResult], seconds: f64) -> EpisodeMeans {
    let means = EpisodeMeans::of(results);
    eprintln!(
        "{name}: success rate {:.2}, mean discounted return {:.4}, mean steps {:.1}, {seconds:.1} s \
         for {} episodes",
        means.success_rate,
        means.mean_discounted_return,
        means.mean_steps,
        results.len()
    );
    means
}

#[tokio::test]
async fn tiger_with_the_oracle_succeeds_in_at_least_9_of_10_episodes() {
    let domain = builtin("tiger");
    // The domain's own settings (3000 particles): the planner expands the belief's two distinct
    // states and the filter propagates each distinct state once, so this takes seconds.
    let settings = domain.episode_settings(&Overrides::default()).unwrap();
    let (results, seconds) = episodes(&domain, settings, 10).await;
    let means = report("tiger", &results, seconds);
    for r in &results {
        assert!(r.steps <= domain.spec.max_steps);
        assert_eq!(r.trajectory.len(), r.steps);
        assert_eq!(
            r.success,
            r.done && r.trajectory.last().unwrap().reward > 0.0
        );
        let discounted: f64 = r
            .trajectory
            .iter()
            .enumerate()
            .map(|(t, s)| 0.98f64.powi(t as i32) * s.reward)
            .sum();
        assert!((r.discounted_return - discounted).abs() < 1e-12);
        // The oracle's belief never empties on its own world.
        assert_eq!(r.empty_beliefs, 0);
    }
    let successes = results.iter().filter(|r| r.success).count();
    assert!(successes >= 9, "{successes}/10 successes: {means:?}");

    // Same seed, same episode.
    let program = oracle(&domain).await;
    let again = tokio::task::spawn_blocking(move || {
        episode::run_episode(&domain, &program, &settings, 3).expect("episode")
    })
    .await
    .unwrap();
    assert_eq!(again, results[3]);
}

/// Tiger's oracle as a `SandboxModel`, with a codec instance and the exact initial belief.
async fn tiger_model(seed: u64) -> (SandboxModel, GuestInstance, Belief) {
    let domain = builtin("tiger");
    let program = oracle(&domain).await;
    tokio::task::spawn_blocking(move || {
        let codec = program.instantiate(0).expect("codec instance");
        let mut instance = program.instantiate(seed).expect("instance");
        let effort = Effort {
            paths: 64,
            samples: 0,
            seed,
        };
        let initial = pomdp_coder::guest::outcomes::distribution(
            &mut instance,
            ModelKind::Initial,
            &[],
            effort,
        )
        .expect("initial distribution");
        let Distribution::Exact { probabilities, .. } = initial else {
            panic!("Tiger's initial model enumerates: {initial:?}");
        };
        let belief = Belief::from_weighted(probabilities);
        (SandboxModel::new(instance), codec, belief)
    })
    .await
    .unwrap()
}

#[tokio::test]
async fn listen_hear_left_puts_exactly_085_on_tiger_left() {
    let (mut model, mut codec, initial) = tiger_model(5).await;
    tokio::task::spawn_blocking(move || {
        let left = wire(&mut codec, TYPE_STATE, json!({"tiger_location": 0}));
        let right = wire(&mut codec, TYPE_STATE, json!({"tiger_location": 1}));
        assert_eq!(initial.probability(&left), 0.5);
        assert_eq!(initial.probability(&right), 0.5);
        let listen = wire(&mut codec, TYPE_ACTION, json!("LISTEN"));
        let hear_left = wire(&mut codec, TYPE_OBSERVATION, json!("HEAR_LEFT"));
        let settings = FilterSettings {
            particles: 3000,
            max_rejuvenations: 250_000,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let outcome = plan::update(
            &initial,
            &listen,
            &hear_left,
            &[],
            &mut model,
            &settings,
            &mut rng,
        )
        .expect("update");
        assert_eq!(outcome.method(), Method::Weighted);
        assert_eq!(outcome.kept(), 3000);
        assert_eq!(outcome.rejuvenation_attempts(), 0);
        let belief = outcome.belief().expect("a belief");
        assert!(
            (belief.probability(&left) - 0.85).abs() < 1e-12,
            "{}",
            belief.probability(&left)
        );

        // The sampled initial belief is uniform within sampling error.
        let sampled = plan::initial_belief(&mut model, 3000).expect("initial belief");
        assert_eq!(sampled.len(), 2);
        assert!((sampled.probability(&left) - 0.5).abs() < 0.05);
    })
    .await
    .unwrap();
}

#[tokio::test]
async fn an_impossible_observation_empties_the_belief_and_a_rebuilt_one_works() {
    let (mut model, mut codec, initial) = tiger_model(9).await;
    tokio::task::spawn_blocking(move || {
        let right = wire(&mut codec, TYPE_STATE, json!({"tiger_location": 1}));
        let open_left = wire(&mut codec, TYPE_ACTION, json!("OPEN_LEFT"));
        let listen = wire(&mut codec, TYPE_ACTION, json!("LISTEN"));
        let hear_left = wire(&mut codec, TYPE_OBSERVATION, json!("HEAR_LEFT"));
        let hear_right = wire(&mut codec, TYPE_OBSERVATION, json!("HEAR_RIGHT"));
        let settings = FilterSettings {
            particles: 200,
            max_rejuvenations: 300,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        // After OPEN_LEFT the oracle only ever observes NONE.
        let outcome = plan::update(
            &initial,
            &open_left,
            &hear_left,
            &[],
            &mut model,
            &settings,
            &mut rng,
        )
        .expect("update");
        assert_eq!(
            outcome,
            UpdateOutcome::Empty {
                method: Method::Weighted,
                attempts: 300
            }
        );
        assert!(outcome.belief().is_none());

        // The session's fallback: a belief rebuilt from the initial model, a fresh history.
        let rebuilt = plan::initial_belief(&mut model, 200).expect("initial belief");
        let outcome = plan::update(
            &rebuilt,
            &listen,
            &hear_right,
            &[],
            &mut model,
            &settings,
            &mut rng,
        )
        .expect("update");
        assert_eq!(outcome.method(), Method::Weighted);
        let belief = outcome.belief().expect("a belief after the rebuild");
        let p = belief.probability(&right);
        // 0.85 from an exactly uniform prior; the rebuilt prior is sampled from 200 particles.
        assert!((p - 0.85).abs() < 0.05, "{p}");
    })
    .await
    .unwrap();
}

#[tokio::test]
async fn minigrid_empty_with_the_oracle_succeeds_in_every_episode() {
    let domain = builtin("minigrid-empty");
    // The domain's planner settings (10 particles, 1000 expansions, 1 rollout, λ = α = 1).
    let settings = domain.episode_settings(&Overrides::default()).unwrap();
    let (results, seconds) = episodes(&domain, settings, 10).await;
    let means = report("minigrid-empty", &results, seconds);
    for r in &results {
        assert!(
            r.success,
            "an episode failed: {} steps, {means:?}, trajectory {:?}",
            r.steps,
            r.trajectory
                .iter()
                .map(|s| s.action.clone())
                .collect::<Vec<_>>()
        );
    }
}

/// MiniGrid Lava with the released code's settings: at least 9 of 10 episodes reach the goal,
/// and none ends in lava (an episode that ends without success stepped into lava).
#[tokio::test]
async fn minigrid_lava_with_the_oracle_succeeds_and_never_walks_into_lava() {
    let domain = builtin("minigrid-lava");
    let settings = domain.episode_settings(&Overrides::default()).unwrap();
    let (results, seconds) = episodes(&domain, settings, 10).await;
    let means = report("minigrid-lava", &results, seconds);
    for r in &results {
        assert!(!r.done || r.success, "walked into lava: {means:?}");
        assert!(r.steps <= domain.spec.max_steps);
    }
    let successes = results.iter().filter(|r| r.success).count();
    assert!(successes >= 9, "{successes}/10 successes: {means:?}");
}

/// MiniGrid Corners: the goal in an unknown corner; at least 9 of 10 episodes find it.
#[tokio::test]
async fn minigrid_corners_with_the_oracle_finds_the_goal() {
    let domain = builtin("minigrid-corners");
    let settings = domain.episode_settings(&Overrides::default()).unwrap();
    let (results, seconds) = episodes(&domain, settings, 10).await;
    let means = report("minigrid-corners", &results, seconds);
    let successes = results.iter().filter(|r| r.success).count();
    assert!(successes >= 9, "{successes}/10 successes: {means:?}");
}

/// What one step of an [`Episode`] did: the action's index, whether it was random, the
/// observation and the filter's report (as JSON).
type Played = (usize, bool, Value, Value);

/// Plays `episode` in `world` until it ends or has taken `until` steps.
fn play(
    episode: &mut Episode,
    model: &mut SandboxModel,
    world: &mut SeededWorld,
    codec: &mut GuestInstance,
    actions: &[Value],
    until: usize,
) -> Vec<Played> {
    let mut played = Vec::new();
    while !episode.ended() && episode.steps() < until {
        let choice = episode.plan(model).expect("plan");
        let index = choice.index();
        let step = world.step(episode.steps(), &actions[index]).expect("step");
        let observation = wire(codec, TYPE_OBSERVATION, step.observation.clone());
        let action = episode.actions()[index].clone();
        let report = episode
            .observe(model, &action, &observation, step.done)
            .expect("filter");
        played.push((
            index,
            matches!(choice, Choice::Random(_)),
            step.observation,
            serde_json::to_value(report).unwrap(),
        ));
    }
    played
}

/// An episode handed over after k steps (a fresh model instance and world given the belief,
/// the history and the counters, as a stored session is restored) goes on exactly as the one
/// that was not interrupted: every draw is seeded by its step, not by the draws before it.
#[tokio::test]
async fn an_episode_resumed_from_where_it_stood_goes_on_as_if_uninterrupted() {
    for name in ["tiger", "minigrid-empty"] {
        resumed_goes_on_as_if_uninterrupted(builtin(name)).await;
    }
}

async fn resumed_goes_on_as_if_uninterrupted(domain: Domain) {
    let program = oracle(&domain).await;
    tokio::task::spawn_blocking(move || {
        let settings = domain
            .episode_settings(&Overrides {
                particles: Some(200),
                ..Overrides::default()
            })
            .unwrap();
        let mut codec = program.instantiate(0).unwrap();
        let json_actions = domain.spec.actions.clone();
        let actions: Vec<Vec<u8>> = json_actions
            .iter()
            .map(|a| wire(&mut codec, TYPE_ACTION, a.clone()))
            .collect();
        let mut handed_over = 0;
        for seed in 0..3u64 {
            let start = |model: &mut SandboxModel| {
                Episode::start(domain.name(), settings, seed, actions.clone(), model).unwrap()
            };
            let mut model = SandboxModel::instantiate(&program, 11).unwrap();
            let mut episode = start(&mut model);
            let mut world = SeededWorld::start(&program, 100 + seed).unwrap();
            let whole = play(
                &mut episode,
                &mut model,
                &mut world,
                &mut codec,
                &json_actions,
                usize::MAX,
            );

            for k in [1, 2, 3] {
                let mut model = SandboxModel::instantiate(&program, 99).unwrap();
                let mut episode = start(&mut model);
                let mut world = SeededWorld::start(&program, 100 + seed).unwrap();
                let before = play(
                    &mut episode,
                    &mut model,
                    &mut world,
                    &mut codec,
                    &json_actions,
                    k,
                );
                if episode.ended() {
                    continue;
                }
                let standing = Standing {
                    belief: episode.belief().clone(),
                    history: episode.history().to_vec(),
                    lost: episode.lost(),
                    steps: episode.steps(),
                    done: episode.done(),
                    rejuvenations_left: episode.rejuvenations_left(),
                };
                let state = world.state_wire().to_vec();
                let mut model = SandboxModel::instantiate(&program, 7).unwrap();
                let mut episode =
                    Episode::resume(domain.name(), settings, seed, actions.clone(), standing)
                        .unwrap();
                let mut world = SeededWorld::resume(&program, 100 + seed, state).unwrap();
                let after = play(
                    &mut episode,
                    &mut model,
                    &mut world,
                    &mut codec,
                    &json_actions,
                    usize::MAX,
                );
                assert_eq!(
                    [before, after].concat(),
                    whole,
                    "{}: seed {seed}, handed over at {k}",
                    domain.name()
                );
                handed_over += 1;
            }
        }
        assert!(
            handed_over >= 3,
            "{}: only {handed_over} episodes lasted past a hand-over",
            domain.name()
        );
    })
    .await
    .unwrap();
}

/// A domain without actions is refused where an episode starts, for the command line and the
/// sessions alike (nothing could be planned or drawn at random).
#[tokio::test]
async fn an_episode_without_actions_is_refused() {
    let domain = builtin("tiger");
    let program = oracle(&domain).await;
    tokio::task::spawn_blocking(move || {
        let mut model = SandboxModel::instantiate(&program, 0).unwrap();
        let settings = domain.episode_settings(&Overrides::default()).unwrap();
        let refused = Episode::start("tiger", settings, 0, Vec::new(), &mut model)
            .err()
            .expect("refused");
        assert!(
            refused.to_string().contains("lists no actions"),
            "{refused}"
        );
    })
    .await
    .unwrap();
}

/// POMCP through the same episode runner: Tiger succeeds, and the same seed gives the same
/// episode.
#[tokio::test]
async fn pomcp_plays_tiger_deterministically() {
    let domain = builtin("tiger");
    let settings = domain
        .episode_settings(&Overrides {
            planner: PlannerSettings {
                kind: Some(PlannerKind::Pomcp),
                ..PlannerSettings::default()
            },
            budget: Some(500),
            ..Overrides::default()
        })
        .unwrap();
    let (results, seconds) = episodes(&domain, settings, 10).await;
    let means = report("tiger (pomcp)", &results, seconds);
    let successes = results.iter().filter(|r| r.success).count();
    assert!(successes >= 8, "{successes}/10 successes: {means:?}");
    let program = oracle(&domain).await;
    let again = tokio::task::spawn_blocking(move || {
        episode::run_episode(&domain, &program, &settings, 2).expect("episode")
    })
    .await
    .unwrap();
    assert_eq!(again, results[2]);
}

#[test]
fn the_episode_command_prints_json_and_refuses_what_does_not_exist_yet() {
    let config = support::config();
    let out = support::cli(&config.data_dir)
        .args([
            "episode",
            "--domain",
            "tiger",
            "--episodes",
            "2",
            "--seed",
            "4",
        ])
        .args(["--particles", "100", "--json"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let value: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let listed = value["episodes"].as_array().expect("episodes");
    assert_eq!(listed.len(), 2);
    for e in listed {
        for key in ["return", "discounted_return", "success", "steps"] {
            assert!(!e[key].is_null(), "{key} missing in {e}");
        }
    }
    for key in [
        "mean_return",
        "mean_discounted_return",
        "success_rate",
        "mean_steps",
    ] {
        assert!(value[key].is_number(), "{key} missing in {value}");
    }

    // POMCP with one setting overridden by JSON.
    let out = support::cli(&config.data_dir)
        .args(["episode", "--domain", "tiger", "--episodes", "1", "--json"])
        .args([
            "--planner",
            "pomcp",
            "--planner-settings",
            r#"{"simulations": 200}"#,
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let value: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(value["episodes"].as_array().map(Vec::len), Some(1));

    for (flag, value, mention) in [
        ("--models", "m-123", "no model set `m-123`"),
        ("--planner", "dfs", "unknown planner `dfs`"),
        (
            "--planner-settings",
            r#"{"simulations": 5}"#,
            "`simulations` is not a setting of the belief-search planner",
        ),
    ] {
        let out = support::cli(&config.data_dir)
            .args(["episode", "--domain", "tiger", flag, value])
            .output()
            .unwrap();
        assert!(!out.status.success());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(mention), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
}

/// `episode --models ID` plans with a model set that `learn` made: here one whose observation
/// model (hand-written, wrongly) says listening always hears the tiger's true side, so the agent
/// opens a door after a single LISTEN in every episode (the oracle listens at least twice).
#[test]
fn the_episode_command_plans_with_a_model_set_that_learn_made() {
    let config = support::config();
    let data = &config.data_dir;
    let reply = crate::learning::reply(
        "Listening always hears the tiger's true side.",
        crate::learning::WRONG_OBSERVATION,
    );
    let script = data.join("always-right.txt");
    std::fs::create_dir_all(data).unwrap();
    std::fs::write(
        &script,
        format!("=== observation\n{reply}=== observation\n{reply}"),
    )
    .unwrap();
    let out = support::cli(data)
        .args([
            "learn",
            "--domain",
            "tiger",
            "--kind",
            "observation",
            "--budget",
            "1",
        ])
        .arg(format!("--proposer=scripted:{}", script.display()))
        .args(["--json", "--data"])
        .arg(data)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: Value = serde_json::from_slice(&out.stdout).expect("the run's summary");
    let set = summary["model_set_id"]
        .as_str()
        .expect("a model set")
        .to_string();

    let episodes = |models: &str| -> Vec<Value> {
        let out = support::cli(data)
            .args(["episode", "--domain", "tiger", "--models", models])
            .args(["--episodes", "4", "--particles", "300", "--json"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let value: Value = serde_json::from_slice(&out.stdout).unwrap();
        value["episodes"].as_array().unwrap().clone()
    };
    let steps = |episodes: &[Value]| -> Vec<u64> {
        episodes
            .iter()
            .map(|e| e["steps"].as_u64().unwrap())
            .collect()
    };
    assert_eq!(steps(&episodes(&set)), [2, 2, 2, 2]);
    assert!(steps(&episodes("oracle")).iter().all(|&s| s >= 3));
}

/// The paper's outer loop from the command line: `episode --models SET --relearn` plays an
/// episode with a learned model set (the LLM on loopback first answers with a wrong observation
/// model, which opens a door after one LISTEN), adds the trajectory to the run's dataset, learns
/// again from the run's trees (the LLM now answers with the right model), and plays the next
/// episode with the new model set, which listens more than once.
#[test]
fn episode_relearn_adds_each_trajectory_and_plans_the_next_episode_with_the_relearned_models() {
    use crate::fake_llm::{Behaviour, FakeLlm};
    use crate::learning::{reply, RIGHT_OBSERVATION, WRONG_OBSERVATION};
    let wrong = reply("Listening always hears the true side.", WRONG_OBSERVATION);
    let right = reply("Listening is right 85% of the time.", RIGHT_OBSERVATION);
    // The first run (budget 1) asks twice; the relearning run's first question gets the fix.
    let fake = FakeLlm::start(
        vec![Behaviour::reply(wrong.clone()), Behaviour::reply(wrong)],
        Some(Behaviour::reply(right)),
    );
    let config = support::config();
    let data = &config.data_dir;
    let cli = || {
        let mut command = support::cli(data);
        command
            .env("LLM_BASE_URL", &fake.base_url)
            .env("LLM_MODEL", "fake-model");
        command
    };
    let out = cli()
        .args([
            "learn",
            "--domain",
            "tiger",
            "--kind",
            "observation",
            "--budget",
            "1",
        ])
        .args(["--json", "--data"])
        .arg(data)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let first: Value = serde_json::from_slice(&out.stdout).unwrap();
    let set = first["model_set_id"].as_str().unwrap().to_string();

    let out = cli()
        .args([
            "episode",
            "--domain",
            "tiger",
            "--models",
            &set,
            "--relearn",
        ])
        .args(["--episodes", "2", "--particles", "300", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let value: Value = serde_json::from_slice(&out.stdout).unwrap();
    let episodes = value["episodes"].as_array().unwrap();
    assert_eq!(episodes[0]["models"], set.as_str());
    assert_eq!(
        episodes[0]["steps"], 2,
        "the wrong model opens after one LISTEN: {value}"
    );
    let relearned = &episodes[0]["relearned"];
    assert_eq!(episodes[1]["models"], relearned["model_set_id"]);
    assert_ne!(episodes[1]["models"], set.as_str());
    assert!(episodes[1]["steps"].as_u64().unwrap() >= 3, "{value}");
    assert!(
        episodes[1]["relearned"].is_null(),
        "no relearning after the last episode"
    );
    assert_eq!(
        fake.seen().len(),
        3,
        "two questions, then one for the relearning"
    );

    // The relearning run learned from the demonstrations and the first episode.
    let rt = tokio::runtime::Runtime::new().unwrap();
    rt.block_on(async {
        let store = pomdp_coder::store::Store::open(data).await.unwrap();
        let run = store
            .run_any(relearned["run_id"].as_str().unwrap())
            .await
            .unwrap()
            .expect("the relearning run");
        assert_eq!(run.episodes, 11, "ten demonstrations and the first episode");
        assert_eq!(run.state, pomdp_coder::store::jobs::RunState::Succeeded);
    });
}
