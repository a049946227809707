//! Experiments end to end: the real `pomdp-coder experiment` command and the real server, with
//! the fake chat-completions server on loopback answering learning prompts with each domain's
//! oracle (so learning stops at full coverage after one answer per kind) and direct-LLM prompts
//! with an action. Grids are tiny (two domains, two seeds, two episodes) to keep CI cheap.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use pomdp_coder::app::experiments::direct_llm::MAX_REASKS;
use pomdp_coder::app::experiments::policy::{run_policy_episode, BehaviorCloning};
use pomdp_coder::app::experiments::{ExperimentRequest, Experiments, Method, ProposerChoice};
use pomdp_coder::app::learn::{Learner, RunState};
use pomdp_coder::domain::Domain;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::llm::{ChatClient, LlmConfig};

use pomdp_coder::store::Store;
use reqwest::StatusCode;
use serde_json::{json, Value};

use crate::fake_llm::{Behaviour, FakeLlm, Responder};
use crate::http::{ChildServer, TestApp};
use crate::support;

/// The documented columns (README, "Experiments").
const RESULTS_COLUMNS: &str = "method,domain,seed,episode,world_seed,return,discounted_return,normalized_return,steps,success,random_actions,model_set,llm_calls,tokens,failure";
const SUMMARY_COLUMNS: &str = "domain,method,mean_normalized_return,standard_error,success_rate,episodes,mean_discounted_return,random_actions,failures,proposer";
const NODES_COLUMNS: &str = "domain,kind,phase,mean,std,runs";
const COVERAGE_COLUMNS: &str = "domain,method,kind,split,mean,std,runs";

fn domain(name: &str) -> Arc<Domain> {
    let config = pomdp_coder::edge::config::Config::new(std::env::temp_dir());
    config.registry().builtin(name).expect("a built-in domain")
}

/// A fake LLM for experiments: learning prompts of `domains` get the domain's whole oracle (full
/// coverage at the first answer), direct-LLM prompts get `next_action:int = action`.
fn experiment_llm(domains: &[&str], action: usize, delay: Duration) -> FakeLlm {
    experiment_llm_with(domains, action, move |text| Behaviour::Reply {
        text,
        delay,
    })
}

/// [`experiment_llm`] with each reply made into a behaviour by `answer` (its usage, its delay).
pub(crate) fn experiment_llm_with(
    domains: &[&str],
    action: usize,
    answer: impl Fn(String) -> Behaviour + Send + Sync + 'static,
) -> FakeLlm {
    let oracles: Vec<(String, String)> = domains
        .iter()
        .map(|d| {
            let d = domain(d);
            (
                d.spec.description.trim().to_string(),
                support::oracle_source(&d),
            )
        })
        .collect();
    let responder = Responder::new(move |seen| {
        let prompt = seen.last_message();
        let text = if prompt.contains("next_action:int") {
            format!("```\nnext_action:int = {action}\n```\nThis action is the safest one now.")
        } else if let Some((_, oracle)) = oracles.iter().find(|(d, _)| prompt.contains(d.as_str()))
        {
            format!("The world as the samples show it.\n\n```rust\n{oracle}```\n")
        } else {
            return Behaviour::Status {
                status: 500,
                retry_after: None,
            };
        };
        answer(text)
    });
    FakeLlm::start(vec![], Some(Behaviour::Respond(responder)))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn first_line(path: &Path) -> String {
    read(path).lines().next().unwrap_or_default().to_string()
}

/// `pomdp-coder experiment ARGS --data DATA` with the fake LLM configured.
fn experiment_cli(data: &Path, fake: Option<&FakeLlm>, args: &[&str]) -> std::process::Command {
    let mut command = support::cli(data);
    command.arg("experiment").args(args).arg("--data").arg(data);
    match fake {
        Some(fake) => command
            .env("LLM_BASE_URL", &fake.base_url)
            .env("LLM_MODEL", "fake-model"),
        None => command.env_remove("LLM_BASE_URL").env_remove("LLM_MODEL"),
    };
    command
}

fn run_ok(mut command: std::process::Command) -> Value {
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "the experiment failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("--json prints one JSON object")
}

#[test]
fn every_method_runs_a_small_grid_on_common_worlds_with_the_documented_outputs() {
    let fake = experiment_llm(&["tiger", "minigrid-empty"], 2, Duration::ZERO);
    let config = support::config();
    let data = config.data_dir.clone();
    let out = data.join("out");
    let summary = run_ok(experiment_cli(
        &data,
        Some(&fake),
        &[
            "--domains",
            "tiger,minigrid-empty",
            "--methods",
            "all",
            "--seeds",
            "2",
            "--episodes",
            "2",
            "--proposer",
            "openai",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ],
    ));
    assert_eq!(summary["experiment"]["state"], "succeeded");
    assert_eq!(summary["experiment"]["episodes_done"], 2 * 10 * 2 * 2);
    let results: Value = serde_json::from_str(&read(&out.join("results.json"))).unwrap();
    assert_eq!(results["proposer_label"], "LLM (fake-model)");
    let rows = results["episodes"].as_array().unwrap();
    assert_eq!(rows.len(), 80);

    // The oracle's normalized return is exactly 1, on both domains.
    for s in results["summary"].as_array().unwrap() {
        if s["method"] == "oracle" {
            assert_eq!(s["mean_normalized_return"].as_f64(), Some(1.0), "{s}");
        }
    }
    // Every method met the same world at (domain, seed, episode).
    let mut worlds: BTreeMap<(String, u64, u64), Vec<&Value>> = BTreeMap::new();
    for r in rows {
        let key = (
            r["domain"].as_str().unwrap().to_string(),
            r["seed"].as_u64().unwrap(),
            r["episode"].as_u64().unwrap(),
        );
        worlds.entry(key).or_default().push(r);
    }
    assert_eq!(worlds.len(), 2 * 2 * 2);
    for ((domain, seed, episode), rows) in &worlds {
        let methods: BTreeSet<&str> = rows.iter().map(|r| r["method"].as_str().unwrap()).collect();
        assert_eq!(methods.len(), 10, "{domain} {seed} {episode}: {methods:?}");
        assert!(!methods.contains("uniform-prior"));
        for r in rows {
            assert_eq!(r["world_seed"].as_u64(), Some(seed * 10_000 + episode));
            assert_eq!(
                r["initial_state"], rows[0]["initial_state"],
                "{domain} {seed} {episode}"
            );
        }
    }
    for r in rows {
        let steps = r["steps"].as_i64().unwrap();
        match r["method"].as_str().unwrap() {
            "random" => assert_eq!(r["random_actions"].as_i64(), Some(steps)),
            "direct-llm" => {
                // One answer per step, each 150 tokens (the fake's usage).
                assert_eq!(r["llm_calls"].as_i64(), Some(steps), "{r}");
                assert_eq!(r["tokens"].as_i64(), Some(150 * steps));
                assert_eq!(r["random_actions"], 0);
            }
            "ours" | "ours-fitted" | "ours-offline" | "ours-observations" => {
                assert!(
                    r["model_set"].as_str().unwrap().starts_with("sha256:"),
                    "{r}"
                );
            }
            "tabular" => {
                assert!(
                    r["model_set"]
                        .as_str()
                        .unwrap()
                        .starts_with("table:sha256:"),
                    "{r}"
                );
            }
            "ours-online" if r["episode"] == 0 => assert_eq!(r["model_set"], "random"),
            _ => {}
        }
    }
    // The learned models are the oracle's: ours plans as well as the oracle on every world, and
    // so does ours-observations, learned without the states.
    for r in rows
        .iter()
        .filter(|r| r["method"] == "ours" || r["method"] == "ours-observations")
    {
        let oracle = rows
            .iter()
            .find(|o| {
                o["method"] == "oracle"
                    && o["world_seed"] == r["world_seed"]
                    && o["domain"] == r["domain"]
            })
            .unwrap();
        assert_eq!(r["success"], oracle["success"], "{r}");
    }
    // Each learning prompt was asked once per kind and run (4 offline runs, 4 offline-fitted
    // runs, 4 ours-online runs, the ours and ours-fitted continuations asked nothing), every direct-LLM step once, and each joint run of
    // ours-observations its root, then on Tiger 25 refinements (no model explains a noisy
    // hearing with certainty, so the tree spends the default budget) and on MiniGrid Empty
    // none (the oracle predicts every step with probability 1: a perfect reward ends the tree).
    let direct_steps: i64 = rows
        .iter()
        .filter(|r| r["method"] == "direct-llm")
        .map(|r| r["steps"].as_i64().unwrap())
        .sum();
    assert_eq!(
        fake.seen().len() as i64,
        4 * 4 + 4 * 4 + 4 * 4 + 2 * 26 + 2 + direct_steps
    );

    // The files and their documented columns.
    assert_eq!(first_line(&out.join("results.csv")), RESULTS_COLUMNS);
    assert_eq!(read(&out.join("results.csv")).lines().count(), 81);
    assert_eq!(first_line(&out.join("summary.csv")), SUMMARY_COLUMNS);
    assert_eq!(read(&out.join("summary.csv")).lines().count(), 21);
    assert!(read(&out.join("summary.csv")).contains("tiger,oracle,1,"));
    assert_eq!(first_line(&out.join("nodes.csv")), NODES_COLUMNS);
    assert_eq!(first_line(&out.join("coverage.csv")), COVERAGE_COLUMNS);
    let nodes = read(&out.join("nodes.csv"));
    assert!(nodes.contains("tiger,observation,offline,1,0,2"), "{nodes}");
    assert!(nodes.contains("tiger,observation,online,0,0,2"), "{nodes}");
    // ours-fitted's runs: one node each offline (its candidate fitted, still covering all).
    assert!(
        nodes.contains("tiger,observation,offline-fitted,1,0,2"),
        "{nodes}"
    );
    assert!(read(&out.join("nodes.md")).contains("| Offline-fitted Observation |"));
    let coverage = read(&out.join("coverage.csv"));
    assert!(
        coverage.contains("minigrid-empty,ours,transition,test,1,0,2"),
        "{coverage}"
    );
    assert!(read(&out.join("nodes.md")).contains("| Offline Observation | 1.00 ± 0.00 |"));
    assert!(read(&out.join("coverage.md")).contains("| Initial Train |"));
    let report = read(&out.join("report.md"));
    for needle in [
        "pomdp-coder experiment --domains tiger,minigrid-empty",
        "LLM (fake-model)",
        "fake-model",
        "git commit",
        "wall time",
        "figure.svg",
        "| tiger | oracle | 1.000",
    ] {
        assert!(
            report.contains(needle),
            "the report lacks {needle:?}:\n{report}"
        );
    }

    // The figure: SVG with one bar per (domain, method), a legend entry per method, labelled axes.
    let svg = read(&out.join("figure.svg"));
    let doc = roxmltree::Document::parse(&svg).expect("figure.svg parses as XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let bars: Vec<(String, String)> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("bar"))
        .map(|n| {
            (
                n.attribute("data-domain").unwrap().to_string(),
                n.attribute("data-method").unwrap().to_string(),
            )
        })
        .collect();
    assert_eq!(bars.len(), 20);
    assert_eq!(bars.iter().collect::<BTreeSet<_>>().len(), 20);
    let legend = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("legend-entry"))
        .count();
    assert_eq!(legend, 10);
    let texts: String = doc.descendants().filter_map(|n| n.text()).collect();
    assert!(texts.contains("normalized discounted return"));
    assert!(texts.contains("proposer: LLM (fake-model)"));
}

/// The library's use case, for tests that drive an experiment in this process.
pub(crate) fn experiments_with(
    config: &pomdp_coder::edge::config::Config,
    store: Store,
    llm: Option<Arc<ChatClient>>,
) -> Experiments {
    let programs = Arc::new(ProgramBuilder::new(&config.guest()).unwrap());
    let registry = Arc::new(config.registry());
    let learner = Learner::new(
        store.clone(),
        programs.clone(),
        registry.clone(),
        llm.clone(),
    );
    Experiments::new(
        store,
        programs,
        learner,
        registry,
        llm,
        config.project_dir.clone(),
    )
}

pub(crate) fn client(fake: &FakeLlm) -> Arc<ChatClient> {
    let mut c = LlmConfig::new(&fake.base_url, "fake-model");
    c.timeout = Duration::from_secs(30);
    Arc::new(ChatClient::new(c).unwrap())
}

pub(crate) fn request(
    domains: &[&str],
    methods: &[&str],
    seeds: usize,
    episodes: usize,
) -> ExperimentRequest {
    ExperimentRequest {
        domains: domains.iter().map(|d| d.to_string()).collect(),
        methods: Some(methods.iter().map(|m| m.to_string()).collect()),
        seeds: Some(seeds),
        episodes: Some(episodes),
        proposer: None,
        particles: None,
        expansions: None,
        budget: None,
        smoothing: None,
        jobs: None,
        parallel: None,
        max_tokens: None,
        demos: None,
    }
}

#[tokio::test]
async fn direct_llm_sends_the_papers_prompt_reasks_and_falls_back_to_a_counted_random_action() {
    let good = |n: usize| {
        Behaviour::reply(format!(
            "```\nnext_action:int = {n}\n```\nListening tells me more."
        ))
    };
    let mut script = vec![
        // Step 0: an answer with no action, then a good one.
        Behaviour::reply("I would listen at the doors."),
        good(2),
    ];
    // Step 1: nothing usable, every time.
    for _ in 0..=MAX_REASKS {
        script.push(Behaviour::reply("next_action:int = 9"));
    }
    let fake = FakeLlm::start(script, Some(good(2)));
    let config = support::config();
    let store = Store::open(&config.data_dir).await.unwrap();
    let user = store.ensure_user("local").await.unwrap();
    let x = experiments_with(&config, store.clone(), Some(client(&fake)));
    let mut req = request(&["tiger"], &["direct-llm"], 1, 1);
    req.proposer = Some(ProposerChoice::Openai);
    let row = x
        .create(&user.id, req, Default::default(), "test", None)
        .await
        .unwrap();
    let status = x.drive(&row.id, None).await.unwrap();
    assert_eq!(status.state, RunState::Succeeded, "{:?}", status.error);

    let seen = fake.seen();
    let first = &seen[0];
    assert_eq!(first.messages(), 1);
    let prompt = first.last_message();
    let tiger = domain("tiger");
    for needle in [
        "You are a robot exploring its environment.",
        tiger.spec.description.trim(),
        tiger.spec.goal.trim(),
        "0 = OPEN_LEFT, 1 = OPEN_RIGHT, 2 = LISTEN",
        "pub struct State",
        "Here are some example rollouts from the environment",
        "Initial state:",
        "this is the first step",
        "next_action:int = 0",
        "Explain your reasoning in one sentence.",
    ] {
        assert!(
            prompt.contains(needle),
            "the prompt lacks {needle:?}:\n{prompt}"
        );
    }
    // The re-ask goes on in the same conversation and says what was wrong.
    assert_eq!(seen[1].messages(), 3);
    assert!(seen[1]
        .last_message()
        .contains("I could not use your answer: it has no line `next_action:int = N`"));
    // Step 1 shows the history: the action taken and what was heard.
    let step1 = seen[2].last_message();
    assert!(
        step1.contains("Action:\n```\nnext_action = 2\n```\nObservation:\n\"HEAR_"),
        "{step1}"
    );
    assert!(!step1.contains("this is the first step"));
    for (i, s) in seen[2..2 + MAX_REASKS + 1].iter().enumerate() {
        assert_eq!(s.messages(), 1 + 2 * i);
    }
    assert!(seen[3]
        .last_message()
        .contains("9 is not an action number (0 to 2)"));

    let results = x.results(&user.id, &row.id).await.unwrap().unwrap();
    let direct: Vec<_> = results
        .episodes
        .iter()
        .filter(|r| r.method == Method::DirectLlm)
        .collect();
    assert_eq!(direct.len(), 1);
    let e = direct[0];
    // Step 1's action was random and counted; every other step parsed.
    assert_eq!(e.random_actions, 1, "{e:?}");
    assert_eq!(e.llm_calls as usize, seen.len());
    let stored = store.all_action_exchanges(&row.id).await.unwrap();
    assert_eq!(stored.len(), seen.len());
    assert!(stored.iter().all(|x| x.response.is_some()));
    assert_eq!(stored[1].attempt, 1);
    assert_eq!(
        stored.iter().filter(|x| x.step == 1).count(),
        MAX_REASKS + 1
    );

    // Driving it again asks nothing (it is finished), and so does a replay.
    x.drive(&row.id, None).await.unwrap();
    let mut replay = request(&[], &[], 1, 1);
    replay.methods = None;
    replay.proposer = Some(ProposerChoice::Replay(row.id.clone()));
    let again = x
        .create(&user.id, replay, Default::default(), "test", None)
        .await
        .unwrap();
    assert_eq!(
        x.drive(&again.id, None).await.unwrap().state,
        RunState::Succeeded
    );
    assert_eq!(fake.seen().len(), seen.len());
    let replayed = x.results(&user.id, &again.id).await.unwrap().unwrap();
    assert_eq!(replayed.episodes, results.episodes);
}

#[tokio::test]
async fn behavior_cloning_replays_a_seen_history_and_acts_randomly_on_an_unseen_one() {
    // Tiger's histories are few (its demonstrations see most of them); Corners' start anywhere,
    // so after the first step the history is one the demonstrations rarely saw.
    let mut seen_steps = 0;
    let mut unseen_steps = 0;
    for (name, worlds, max_steps) in [("tiger", 10, 20), ("minigrid-corners", 5, 12)] {
        let d = domain(name);
        let demos = pomdp_coder::domain::dataset::parse_jsonl(&read(&d.demos_path())).unwrap();
        let table = BehaviorCloning::train(&demos, &d.spec.actions).unwrap();
        assert!(
            table.lookup(&[]).is_some(),
            "{name}: the empty history is always seen"
        );
        let oracle = pomdp_coder::domain::oracle::program(support::programs(), &d)
            .await
            .unwrap();
        for world in 0..worlds {
            let mut policy = table.clone();
            let result = run_policy_episode(&d, &oracle, world, max_steps, &mut policy).unwrap();
            let mut history = Vec::new();
            let mut unseen = 0;
            for step in &result.trajectory {
                match table.lookup(&history) {
                    Some(a) => {
                        assert_eq!(step.action, d.spec.actions[a], "{name} world {world}");
                        seen_steps += 1;
                    }
                    None => {
                        unseen += 1;
                        unseen_steps += 1;
                    }
                }
                history.push(step.observation.clone());
            }
            assert_eq!(
                result.random_actions, unseen,
                "{name} world {world}: each unseen history is one counted random action"
            );
        }
    }
    assert!(
        seen_steps > 0 && unseen_steps > 0,
        "{seen_steps} seen, {unseen_steps} unseen"
    );
}

/// The stored episodes of an experiment: key → created_at.
async fn stored_episodes(store: &Store, id: &str) -> BTreeMap<(String, String, i64, i64), String> {
    store
        .experiment_episodes(id, false)
        .await
        .unwrap()
        .into_iter()
        .map(|e| ((e.domain, e.method, e.seed, e.episode), e.created_at))
        .collect()
}

/// Every answered exchange of an experiment (direct-LLM and learning): key → (response, created_at).
async fn answered(store: &Store, id: &str) -> BTreeMap<String, (String, String)> {
    let mut out = BTreeMap::new();
    for e in store.all_action_exchanges(id).await.unwrap() {
        if let Some(r) = e.response {
            out.insert(
                format!(
                    "{} {} {} {} {} {}",
                    e.domain, e.method, e.seed, e.episode, e.step, e.attempt
                ),
                (r, e.created_at),
            );
        }
    }
    for run in store.experiment_runs(id).await.unwrap() {
        for e in store.exchanges(&run.run_id, None).await.unwrap() {
            if let Some(r) = e.response {
                out.insert(
                    format!("{} {} {} {}", e.run_id, e.kind, e.sequence, e.attempt),
                    (r, e.created_at),
                );
            }
        }
    }
    out
}

#[test]
fn an_experiment_killed_with_sigkill_resumes_without_repeating_anything_and_replays_exactly() {
    let fake = experiment_llm(&["tiger"], 2, Duration::from_millis(40));
    let config = support::config();
    let data = config.data_dir.clone();
    let (out, replay_out) = (data.join("out"), data.join("replay"));
    let mut child = experiment_cli(
        &data,
        Some(&fake),
        &[
            "--domains",
            "tiger",
            "--methods",
            "ours,direct-llm",
            "--seeds",
            "2",
            "--episodes",
            "2",
            "--proposer",
            "openai",
            "--out",
            out.to_str().unwrap(),
        ],
    )
    .stdout(std::process::Stdio::null())
    .stderr(std::process::Stdio::piped())
    .spawn()
    .unwrap();
    let stderr = child.stderr.take().unwrap();
    let mut lines = std::io::BufRead::lines(std::io::BufReader::new(stderr));
    let first = lines.next().unwrap().unwrap();
    let id = first
        .strip_prefix("experiment ")
        .expect("the id comes first")
        .to_string();
    // Keep reading so the child never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});

    let rt = tokio::runtime::Runtime::new().unwrap();
    let store = rt.block_on(Store::open(&data)).unwrap();
    let start = Instant::now();
    loop {
        let done = rt.block_on(stored_episodes(&store, &id)).len();
        let direct = rt.block_on(store.all_action_exchanges(&id)).unwrap().len();
        if done >= 2 && direct >= 5 {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(240),
            "the experiment made no progress"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let asked_at_kill = fake.seen().len();
    let episodes_at_kill = rt.block_on(stored_episodes(&store, &id));
    let answered_at_kill = rt.block_on(answered(&store, &id));
    assert!(episodes_at_kill.len() < 12, "the kill came mid-experiment");
    let state = rt
        .block_on(store.experiment_any(&id))
        .unwrap()
        .unwrap()
        .state;
    assert_eq!(state, RunState::Running);

    let summary = run_ok(experiment_cli(
        &data,
        Some(&fake),
        &["--resume", &id, "--out", out.to_str().unwrap(), "--json"],
    ));
    assert_eq!(summary["experiment"]["state"], "succeeded");
    let episodes = rt.block_on(stored_episodes(&store, &id));
    assert_eq!(episodes.len(), 3 * 2 * 2);
    // No finished episode ran again: each is the row stored before the kill.
    for (key, created) in &episodes_at_kill {
        assert_eq!(episodes.get(key), Some(created), "{key:?} was stored again");
    }
    // No answered exchange was asked again: each is as it was, and the fake saw only the new
    // ones and those in flight at the kill.
    let answered_now = rt.block_on(answered(&store, &id));
    for (key, before) in &answered_at_kill {
        assert_eq!(answered_now.get(key), Some(before), "{key} was asked again");
    }
    let in_flight = asked_at_kill - answered_at_kill.len();
    assert!(
        in_flight <= 8,
        "{in_flight} requests were in flight at the kill"
    );
    assert_eq!(fake.seen().len(), answered_now.len() + in_flight);

    // A replay needs no LLM and reproduces the results exactly.
    let asked = fake.seen().len();
    let replayed = run_ok(experiment_cli(
        &data,
        None,
        &[
            "--proposer",
            &format!("replay:{id}"),
            "--out",
            replay_out.to_str().unwrap(),
            "--json",
        ],
    ));
    assert_eq!(replayed["experiment"]["state"], "succeeded");
    assert_eq!(fake.seen().len(), asked);
    assert_eq!(
        read(&out.join("results.csv")),
        read(&replay_out.join("results.csv"))
    );
    let original: Value = serde_json::from_str(&read(&out.join("results.json"))).unwrap();
    let again: Value = serde_json::from_str(&read(&replay_out.join("results.json"))).unwrap();
    assert_eq!(original["episodes"], again["episodes"]);
    assert!(again["proposer_label"]
        .as_str()
        .unwrap()
        .starts_with(&format!("replay of experiment {id}")));
    assert!(read(&replay_out.join("figure.svg")).contains("(replayed)"));
}

#[test]
fn bad_experiments_on_the_command_line_are_refused_with_one_sentence_before_anything_runs() {
    let config = support::config();
    let data = config.data_dir.clone();
    let cases: &[(&[&str], &str)] = &[
        (
            &["--domains", "tiger", "--methods", "randm"],
            "unknown method `randm`",
        ),
        (
            &["--domains", "tigre", "--methods", "random"],
            "unknown domain `tigre`",
        ),
        (
            &["--domains", "tiger", "--methods", "random", "--seeds", "0"],
            "seeds must be 1 to",
        ),
        (
            &["--domains", "tiger", "--methods", "uniform-prior"],
            "has no uniform_prior.rs",
        ),
        (
            &["--domains", "tiger", "--methods", "ours"],
            "ours need a proposer",
        ),
        (
            &[
                "--domains",
                "tiger",
                "--methods",
                "ours",
                "--proposer",
                "openai",
            ],
            "no LLM is configured",
        ),
        (
            &[
                "--domains",
                "tiger",
                "--methods",
                "ours",
                "--proposer",
                "gpt",
            ],
            "unknown proposer `gpt`",
        ),
        (
            &["--proposer", "replay:nonesuch"],
            "no experiment nonesuch to replay",
        ),
    ];
    for (args, message) in cases {
        let out = experiment_cli(&data, None, args).output().unwrap();
        assert!(!out.status.success(), "{args:?} was accepted");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert_eq!(
            stderr.trim().lines().count(),
            1,
            "{args:?}: one sentence, got {stderr}"
        );
    }
    let rt = tokio::runtime::Runtime::new().unwrap();
    let store = rt.block_on(Store::open(&data)).unwrap();
    let user = rt.block_on(store.ensure_user("local")).unwrap();
    assert!(rt.block_on(store.experiments(&user.id)).unwrap().is_empty());
    assert!(rt.block_on(store.datasets(&user.id)).unwrap().is_empty());
}

#[tokio::test]
async fn bad_experiment_requests_over_http_answer_4xx_naming_the_field_and_store_nothing() {
    let app = TestApp::start().await;
    let alice = app.user("alice-x").await;
    let bob = app.user("bob-x").await;
    // Bob's finished experiment, which Alice may not replay.
    let (status, created) = app
        .call(
            "POST",
            &bob,
            "/v1/experiments",
            Some(json!({"domains": ["tiger"], "methods": ["random"], "seeds": 1, "episodes": 1})),
        )
        .await;
    assert_eq!(status, StatusCode::CREATED, "{created}");
    let bobs = created["id"].as_str().unwrap().to_string();
    let before = app
        .store
        .experiments(&app.store.user_by_name("alice-x").await.unwrap().unwrap().id)
        .await
        .unwrap();
    assert!(before.is_empty());
    let cases = [
        (
            json!({"domains": ["tiger"], "methods": ["randm"]}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("methods"),
        ),
        (
            json!({"domains": ["tigre"]}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("domains"),
        ),
        (
            json!({"domains": ["tiger"], "seeds": 0}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("seeds"),
        ),
        (
            json!({"domains": []}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("domains"),
        ),
        (
            json!({"domains": ["tiger"], "methods": ["ours"]}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("proposer"),
        ),
        (
            json!({"domains": ["tiger"], "methods": ["direct-llm"], "proposer": {"scripted": "=== observation\nno actions\n"}}),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("proposer"),
        ),
        (
            json!({"proposer": {"replay": bobs}}),
            StatusCode::NOT_FOUND,
            None,
        ),
        (
            json!({"domains": ["tiger"], "colour": "blue"}),
            StatusCode::UNPROCESSABLE_ENTITY,
            None,
        ),
    ];
    for (body, expected, field) in cases {
        let (status, answer) = app
            .call("POST", &alice, "/v1/experiments", Some(body.clone()))
            .await;
        assert_eq!(status, expected, "{body}: {answer}");
        assert!(
            answer["message"].as_str().is_some_and(|m| !m.is_empty()),
            "{answer}"
        );
        if let Some(field) = field {
            assert_eq!(answer["field"], field, "{body}: {answer}");
        }
    }
    let alice_id = app.store.user_by_name("alice-x").await.unwrap().unwrap().id;
    assert!(app.store.experiments(&alice_id).await.unwrap().is_empty());
    assert!(app.store.datasets(&alice_id).await.unwrap().is_empty());
    // Another user's experiment is not found, whatever the route.
    for path in [
        "",
        "/results",
        "/summary.csv",
        "/figure.svg",
        "/report.md",
        "/events",
    ] {
        let (status, _) = app
            .call(
                "GET",
                &alice,
                &format!("/v1/experiments/{bobs}{path}"),
                None,
            )
            .await;
        assert_eq!(status, StatusCode::NOT_FOUND, "{path}");
    }
    let (status, _) = app
        .call(
            "POST",
            &alice,
            &format!("/v1/experiments/{bobs}/cancel"),
            None,
        )
        .await;
    assert_eq!(status, StatusCode::NOT_FOUND);
}

async fn get_text(
    client: &reqwest::Client,
    base: &str,
    token: &str,
    path: &str,
) -> (StatusCode, String, String) {
    let r = client
        .get(format!("{base}{path}"))
        .bearer_auth(token)
        .send()
        .await
        .unwrap();
    let status = r.status();
    let kind = r
        .headers()
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .unwrap_or_default()
        .to_string();
    (status, kind, r.text().await.unwrap())
}

#[tokio::test]
async fn an_experiment_is_a_job_over_http_with_its_outputs_and_a_killed_server_resumes_it() {
    let config = support::config();
    let data: PathBuf = config.data_dir.clone();
    let server = ChildServer::start(&data);
    let store = Store::open(&data).await.unwrap();
    let token = store.create_user("carol-x", false).await.unwrap().1;
    let client = reqwest::Client::new();
    // MiniGrid Lava's oracle plans for a second or two per episode: long enough to kill mid-way.
    let body = json!({"domains": ["minigrid-lava"], "methods": ["random"], "seeds": 2, "episodes": 3, "jobs": 1});
    let created: Value = client
        .post(format!("{}/v1/experiments", server.base))
        .bearer_auth(&token)
        .json(&body)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    // Queued when stored; its task may have started it already.
    assert!(
        created["state"] == "queued" || created["state"] == "running",
        "{created}"
    );
    assert_eq!(created["cells_total"], 2 * 2);
    let id = created["id"].as_str().unwrap().to_string();

    // Server-sent progress: the status first, then episodes as they finish.
    let mut events = client
        .get(format!("{}/v1/experiments/{id}/events", server.base))
        .bearer_auth(&token)
        .send()
        .await
        .unwrap();
    let mut text = String::new();
    while !text.contains("event: episode") {
        let chunk = tokio::time::timeout(Duration::from_secs(120), events.chunk())
            .await
            .expect("an event within two minutes")
            .unwrap()
            .expect("the stream goes on while the experiment runs");
        text.push_str(&String::from_utf8_lossy(&chunk));
    }
    assert!(text.starts_with("event: status"), "{text}");
    drop(events);
    server.kill();
    let at_kill = stored_episodes(&store, &id).await;
    assert!(
        !at_kill.is_empty() && at_kill.len() < 12,
        "{} episodes at the kill",
        at_kill.len()
    );

    // The restarted server resumes the experiment by itself.
    let server = ChildServer::start(&data);
    let start = Instant::now();
    let status = loop {
        let (code, _, text) = get_text(
            &client,
            &server.base,
            &token,
            &format!("/v1/experiments/{id}"),
        )
        .await;
        assert_eq!(code, StatusCode::OK);
        let status: Value = serde_json::from_str(&text).unwrap();
        if status["state"] == "succeeded" {
            break status;
        }
        assert!(start.elapsed() < Duration::from_secs(240), "{status}");
        tokio::time::sleep(Duration::from_millis(100)).await;
    };
    assert_eq!(status["episodes_done"], 12);
    assert!(status["cells"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["state"] == "done"));
    let after = stored_episodes(&store, &id).await;
    for (key, created) in &at_kill {
        assert_eq!(after.get(key), Some(created), "{key:?} ran again");
    }

    let (code, kind, text) = get_text(
        &client,
        &server.base,
        &token,
        &format!("/v1/experiments/{id}/results"),
    )
    .await;
    assert_eq!(code, StatusCode::OK);
    assert!(kind.starts_with("application/json"));
    let results: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(results["episodes"].as_array().unwrap().len(), 12);
    assert_eq!(results["proposer"], "none");
    let (code, kind, csv) = get_text(
        &client,
        &server.base,
        &token,
        &format!("/v1/experiments/{id}/summary.csv"),
    )
    .await;
    assert_eq!(
        (code, kind.as_str()),
        (StatusCode::OK, "text/csv; charset=utf-8")
    );
    assert_eq!(csv.lines().next(), Some(SUMMARY_COLUMNS));
    let (code, kind, svg) = get_text(
        &client,
        &server.base,
        &token,
        &format!("/v1/experiments/{id}/figure.svg"),
    )
    .await;
    assert_eq!((code, kind.as_str()), (StatusCode::OK, "image/svg+xml"));
    assert_eq!(
        roxmltree::Document::parse(&svg)
            .unwrap()
            .descendants()
            .filter(|n| n.attribute("class") == Some("bar"))
            .count(),
        2
    );
    let (code, kind, report) = get_text(
        &client,
        &server.base,
        &token,
        &format!("/v1/experiments/{id}/report.md"),
    )
    .await;
    assert_eq!(
        (code, kind.as_str()),
        (StatusCode::OK, "text/markdown; charset=utf-8")
    );
    assert!(report.contains("POST /v1/experiments"));
    // A finished experiment's events: its status, then the end of the stream.
    let (_, _, events) = get_text(
        &client,
        &server.base,
        &token,
        &format!("/v1/experiments/{id}/events"),
    )
    .await;
    assert!(events.starts_with("event: status"));
    let cancel = client
        .post(format!("{}/v1/experiments/{id}/cancel", server.base))
        .bearer_auth(&token)
        .send()
        .await
        .unwrap();
    assert_eq!(cancel.status(), StatusCode::CONFLICT);
    let (_, _, list) = get_text(&client, &server.base, &token, "/v1/experiments").await;
    let list: Value = serde_json::from_str(&list).unwrap();
    assert_eq!(list["experiments"][0]["id"], id.as_str());
    let (_, _, doc) = get_text(&client, &server.base, &token, "/v1/openapi.json").await;
    let doc: Value = serde_json::from_str(&doc).unwrap();
    for path in [
        "/v1/experiments",
        "/v1/experiments/{id}",
        "/v1/experiments/{id}/events",
        "/v1/experiments/{id}/results",
        "/v1/experiments/{id}/summary.csv",
        "/v1/experiments/{id}/figure.svg",
        "/v1/experiments/{id}/report.md",
        "/v1/experiments/{id}/cancel",
    ] {
        assert!(
            doc["paths"].get(path).is_some(),
            "{path} is not in the OpenAPI document"
        );
    }
    for schema in [
        "ExperimentRequest",
        "ExperimentStatus",
        "ResultsDocument",
        "ExperimentList",
    ] {
        assert!(
            doc["components"]["schemas"].get(schema).is_some(),
            "{schema}"
        );
    }
    server.kill();
}

/// A domain folder of the user's own (`--domain-dir`, the rover test domain with demonstrations
/// recorded by `demos`) runs the learning methods like a built-in domain: the tabular baseline
/// counts its demonstrations (its tables' sizes reported), and every method plays the same
/// worlds.
#[test]
fn a_domain_folder_runs_the_learning_methods_like_a_built_in_domain() {
    let config = support::config();
    let data = config.data_dir.clone();
    let dir = data.join("rover");
    std::fs::create_dir_all(&dir).unwrap();
    let rover = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/domains/rover");
    for file in ["domain.toml", "api.rs", "oracle.rs"] {
        std::fs::copy(rover.join(file), dir.join(file)).unwrap();
    }
    let out = support::cli(&data)
        .args(["demos", "--domain-dir"])
        .arg(&dir)
        .args(["--episodes", "4", "--out"])
        .arg(dir.join("demos.jsonl"))
        .arg("--data")
        .arg(&data)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let results = data.join("out");
    let summary = run_ok(experiment_cli(
        &data,
        None,
        &[
            "--domain-dir",
            dir.to_str().unwrap(),
            "--methods",
            "tabular,random,behavior-cloning",
            "--seeds",
            "1",
            "--episodes",
            "2",
            "--out",
            results.to_str().unwrap(),
            "--json",
        ],
    ));
    assert_eq!(summary["experiment"]["state"], "succeeded", "{summary}");
    let rows: Vec<&Value> = summary["summary"].as_array().unwrap().iter().collect();
    for method in ["oracle", "tabular", "random", "behavior-cloning"] {
        let row = rows
            .iter()
            .find(|r| r["method"] == method && r["domain"] == "rover")
            .unwrap_or_else(|| panic!("no {method} row: {summary}"));
        assert_eq!(row["episodes"], 2, "{row}");
    }
    let results: Value = serde_json::from_str(&read(&results.join("results.json"))).unwrap();
    let learned = results["episodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["method"] == "tabular")
        .all(|e| {
            e["model_set"]
                .as_str()
                .is_some_and(|m| m.starts_with("table:sha256:"))
                && e["failure"].is_null()
        });
    assert!(
        learned,
        "the tabular episodes plan with the counted tables: {results}"
    );
    // The tables' sizes are reported, a row a kind.
    let tables = results["tables"].as_array().unwrap();
    assert_eq!(tables.len(), 4, "{results}");
    assert!(tables
        .iter()
        .all(|t| t["domain"] == "rover" && t["samples"].as_u64().unwrap() > 0));
}

/// A domain folder without demonstrations (the rover test domain as it ships, no
/// `demos.jsonl`): the experiment records them itself with the domain's demonstrator (rover has
/// no `expert.rs`: its planner on the true state), `--demos` of them, stores them with the
/// experiment, runs every LLM-free method on them, and its report says by what and with which
/// seed. A resumed experiment learns from the same stored episodes.
#[test]
fn a_folder_without_demonstrations_has_them_recorded_by_the_experiment() {
    let config = support::config();
    let data = config.data_dir.clone();
    let dir = data.join("rover");
    std::fs::create_dir_all(&dir).unwrap();
    let rover = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/domains/rover");
    for file in ["domain.toml", "api.rs", "oracle.rs"] {
        std::fs::copy(rover.join(file), dir.join(file)).unwrap();
    }
    assert!(!dir.join("demos.jsonl").exists());
    let results = data.join("out");
    let summary = run_ok(experiment_cli(
        &data,
        None,
        &[
            "--domain-dir",
            dir.to_str().unwrap(),
            "--methods",
            "llm-free",
            "--seeds",
            "1",
            "--episodes",
            "2",
            "--demos",
            "3",
            "--out",
            results.to_str().unwrap(),
            "--json",
        ],
    ));
    assert_eq!(summary["experiment"]["state"], "succeeded", "{summary}");
    let rows = summary["summary"].as_array().unwrap();
    for method in ["oracle", "tabular", "random", "behavior-cloning"] {
        let row = rows
            .iter()
            .find(|r| r["method"] == method && r["domain"] == "rover")
            .unwrap_or_else(|| panic!("no {method} row: {summary}"));
        assert_eq!(
            (row["episodes"].as_u64(), row["failures"].as_u64()),
            (Some(2), Some(0)),
            "{row}"
        );
    }
    let report = read(&results.join("report.md"));
    assert!(
        report.contains("3 demonstrations recorded by the planner policy (seed 0"),
        "{report}"
    );
    assert!(
        !dir.join("demos.jsonl").exists(),
        "the folder is left as it was"
    );

    // The recording is stored once, with the experiment: resumed, it learns from the same
    // dataset (the report names it by its id) and records nothing new.
    let dataset_of = |report: &str| {
        let at = report
            .find("(dataset ")
            .expect("the report names the dataset");
        report[at..].split(')').next().unwrap().to_string()
    };
    let id = summary["experiment"]["id"].as_str().unwrap().to_string();
    let again = run_ok(experiment_cli(
        &data,
        None,
        &[
            "--resume",
            &id,
            "--out",
            results.to_str().unwrap(),
            "--json",
        ],
    ));
    assert_eq!(again["experiment"]["state"], "succeeded", "{again}");
    let report_again = read(&results.join("report.md"));
    assert_eq!(dataset_of(&report_again), dataset_of(&report));
    assert_eq!(
        report_again.matches("demonstrations recorded by").count(),
        1,
        "{report_again}"
    );
}
