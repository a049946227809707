//! Learning runs against a fake LLM on loopback (`fake_llm`): refinement with counterexamples,
//! re-asks and bug fixes, retries and timeouts, a child process killed with SIGKILL and
//! resumed, the tabular baseline, and replay.

use std::io::BufRead;
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use guest_sdk::ModelKind;
use pomdp_coder::app::learn::{Learner, ProposerSpec, RunRequest, RunState};
use pomdp_coder::domain::dataset;
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::llm::{ApiKey, ChatClient, LlmConfig, LlmError, Message};
use pomdp_coder::logic::tree::Purpose;
use pomdp_coder::logic::tree::Target;
use pomdp_coder::store::Store;

use crate::fake_llm::{Behaviour, FakeLlm};
use crate::support;

/// One config and one set of programs for every learning test of this process (the domain
/// libraries and the artifact cache are built once).
pub(crate) fn shared() -> &'static (Config, Arc<ProgramBuilder>) {
    static SHARED: OnceLock<(Config, Arc<ProgramBuilder>)> = OnceLock::new();
    SHARED.get_or_init(|| {
        let config = support::config();
        let programs = Arc::new(ProgramBuilder::new(&config.guest()).expect("programs"));
        (config, programs)
    })
}

pub(crate) const WRONG_OBSERVATION: &str = "\
fn observation_func(next_state: &State, action: Action, _rng: &mut Rng) -> Observation {
    // Listening always hears the tiger's true side.
    match action {
        Action::Listen => {
            if next_state.tiger_location == 0 {
                Observation::HearLeft
            } else {
                Observation::HearRight
            }
        }
        _ => Observation::None,
    }
}
";

pub(crate) const RIGHT_OBSERVATION: &str = "\
fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => {
            let correct = rng.bernoulli(0.85);
            if (next_state.tiger_location == 0) == correct {
                Observation::HearLeft
            } else {
                Observation::HearRight
            }
        }
        _ => Observation::None,
    }
}
";

pub(crate) fn reply(explanation: &str, code: &str) -> String {
    format!("{explanation}\n\n```rust\n{code}```\n")
}

pub(crate) fn client(fake: &FakeLlm, timeout: Duration) -> Arc<ChatClient> {
    let mut c = LlmConfig::new(&fake.base_url, "fake-model");
    c.api_key = Some(ApiKey::new("sk-test-secret-key"));
    c.timeout = timeout;
    c.backoff = Duration::from_millis(50);
    Arc::new(ChatClient::new(c).unwrap())
}

/// A learner on a fresh database with a user and a dataset of `domain`'s demos.
pub(crate) async fn learner(
    domain: &str,
    llm: Option<Arc<ChatClient>>,
) -> (Learner, String, String) {
    let (config, programs) = shared();
    let file = config
        .data_dir
        .join(format!("learning-{}.sqlite", uuid::Uuid::new_v4()));
    let store = Store::open_file(&file).await.unwrap();
    let user = store.ensure_user("alice").await.unwrap();
    let domain = crate::support::builtin(domain);
    let text = std::fs::read_to_string(domain.demos_path()).unwrap();
    let episodes = dataset::parse_jsonl(&text).unwrap();
    let ds = store
        .create_dataset(&user.id, domain.name(), "demos", &episodes, "demos")
        .await
        .unwrap();
    let registry = Arc::new(config.registry());
    let learner = Learner::new(store, programs.clone(), registry, llm);
    (learner, user.id, ds.id)
}

pub(crate) fn request(
    dataset: &str,
    kind: ModelKind,
    proposer: ProposerSpec,
    budget: usize,
) -> RunRequest {
    RunRequest {
        dataset_id: Some(dataset.to_string()),
        kinds: Some(vec![kind]),
        proposer,
        budget: Some(budget),
        smoothing: None,
        seed: Some(3),
        continue_from: None,
        record: None,
        floor: None,
        given: None,
        parallel: None,
        max_tokens: None,
        fit: None,
    }
}

#[tokio::test]
async fn a_wrong_model_refined_with_its_counterexamples_reaches_full_coverage_and_replays() {
    let fake = FakeLlm::start(
        vec![
            Behaviour::reply(reply("Listening reveals the tiger.", WRONG_OBSERVATION)),
            Behaviour::reply(reply(
                "Listening is right 85% of the time.",
                RIGHT_OBSERVATION,
            )),
        ],
        None,
    );
    let (learner, user, dataset) =
        learner("tiger", Some(client(&fake, Duration::from_secs(30)))).await;
    let run = learner
        .create_run(
            &user,
            request(&dataset, ModelKind::Observation, ProposerSpec::Openai, 5),
        )
        .await
        .unwrap();
    assert_eq!(run.state, pomdp_coder::store::jobs::RunState::Queued);
    let mut events = learner.subscribe();
    let summary = learner.drive(&run.id).await.unwrap();
    assert_eq!(summary.state, RunState::Succeeded, "{summary:?}");
    let kind = &summary.kinds[&Target::Kind(ModelKind::Observation)];
    assert_eq!(kind.best_node, Some(1));
    assert_eq!(kind.coverage, Some(1.0));
    assert_eq!(
        (kind.train_coverage, kind.test_coverage),
        (Some(1.0), Some(1.0))
    );
    assert_eq!((kind.nodes, kind.llm_calls, kind.tokens), (2, 2, 300));
    assert!(summary.model_set_id.is_some());

    // The tree: a root that covers some, a child of it that covers all, each with its exchange.
    let nodes = learner.nodes(&user, &run.id).await.unwrap().unwrap();
    assert_eq!(nodes.len(), 2);
    assert_eq!(nodes[0].parent, None);
    assert!(nodes[0].coverage.unwrap() < 1.0);
    assert_eq!(nodes[1].parent, Some(0));
    assert_eq!(nodes[1].coverage, Some(1.0));
    assert!(nodes[1].explanation.starts_with("Listening is right 85%"));
    // The paper's update: the parent's Beta took the child's coverage.
    let c0 = nodes[0].coverage.unwrap();
    assert!((nodes[0].alpha - (1.0 + 25.0 * c0 + 25.0)).abs() < 1e-9);
    let exchanges = learner.exchanges(&user, &run.id).await.unwrap().unwrap();
    assert_eq!(exchanges.len(), 2);
    assert_eq!(
        (exchanges[0].purpose, exchanges[1].purpose),
        (Purpose::Initial, Purpose::Refine)
    );
    assert_eq!(exchanges[1].model, "fake-model");
    assert_eq!(exchanges[1].prompt_tokens, Some(100));

    // The second prompt shows the root's counterexamples: real outcomes it called impossible,
    // and its own outcomes for the same condition.
    let seen = fake.seen();
    assert_eq!(seen.len(), 2);
    let second = seen[1].last_message();
    let counterexamples = &nodes[0].counterexamples;
    assert!(!counterexamples.is_empty());
    for c in counterexamples {
        let line = format!("{} -> {}", c.condition, c.real[0]);
        assert!(second.contains(&line), "missing `{line}` in:\n{second}");
    }
    assert!(second.contains("impossible under your model"));
    assert!(second.contains("(probability 1.0000)"));
    assert!(second.contains("Listening always hears the tiger's true side."));
    let first = seen[0].last_message();
    assert!(first.contains("Below are a few samples"));
    assert!(first.contains("fn observation_func(next_state: &State"));

    // The key went to the LLM as a bearer token and nowhere else.
    assert_eq!(
        seen[0].authorization.as_deref(),
        Some("Bearer sk-test-secret-key")
    );
    let (config, _) = shared();
    for entry in std::fs::read_dir(&config.data_dir).unwrap() {
        let path = entry.unwrap().path();
        if path.to_string_lossy().contains("learning-") {
            // Other tests' stores share the folder and may be removed between the listing and
            // the read (their -wal and -shm files go when they close): a file gone holds nothing.
            let bytes = match std::fs::read(&path) {
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
                read => read.unwrap(),
            };
            assert!(!bytes.windows(18).any(|w| w == b"sk-test-secret-key"));
        }
    }
    assert!(!format!("{learner:?}").contains("sk-test"));

    // Progress events were sent.
    let mut saw_node = false;
    while let Ok(e) = events.try_recv() {
        saw_node |= matches!(
            e,
            pomdp_coder::app::learn::LearnEvent::Node { sequence: 1, .. }
        );
    }
    assert!(saw_node);

    // Another user sees nothing of it.
    let bob = learner.store().ensure_user("bob").await.unwrap();
    assert!(learner.status(&bob.id, &run.id).await.unwrap().is_none());
    assert!(learner.nodes(&bob.id, &run.id).await.unwrap().is_none());
    assert_eq!(learner.cancel(&bob.id, &run.id).await.unwrap(), None);

    // Driving a finished run again changes nothing.
    let again = learner.drive(&run.id).await.unwrap();
    assert_eq!(again.kinds, summary.kinds);

    // Replay: the same tree and the same best program, with no LLM request.
    let replay = learner
        .create_run(
            &user,
            RunRequest {
                dataset_id: None,
                kinds: None,
                proposer: ProposerSpec::Replay(run.id.clone()),
                budget: None,
                smoothing: None,
                seed: None,
                continue_from: None,
                record: None,
                floor: None,
                given: None,
                parallel: None,
                max_tokens: None,
                fit: None,
            },
        )
        .await
        .unwrap();
    let replayed = learner.drive(&replay.id).await.unwrap();
    assert_eq!(replayed.state, RunState::Succeeded, "{replayed:?}");
    assert_eq!(fake.seen().len(), 2);
    let replay_nodes = learner.nodes(&user, &replay.id).await.unwrap().unwrap();
    let shape = |n: &pomdp_coder::app::learn::views::NodeView| {
        (
            n.sequence,
            n.parent,
            n.source.clone(),
            n.coverage,
            n.alpha,
            n.beta,
            n.counterexamples.clone(),
        )
    };
    assert_eq!(
        nodes.iter().map(shape).collect::<Vec<_>>(),
        replay_nodes.iter().map(shape).collect::<Vec<_>>()
    );
    let sets = |id: String| {
        let learner = learner.clone();
        let user = user.clone();
        async move {
            let set = learner
                .store()
                .model_set(&user, &id)
                .await
                .unwrap()
                .unwrap();
            set.programs
                .source(guest_sdk::ModelKind::Observation)
                .map(str::to_string)
        }
    };
    assert_eq!(
        sets(summary.model_set_id.unwrap()).await,
        sets(replayed.model_set_id.unwrap()).await
    );
    assert!(replayed.proposer_label.starts_with("replay of run"));
}

#[tokio::test]
async fn unusable_replies_are_reasked_and_failures_get_the_bug_fix_prompt() {
    let does_not_compile = "fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {\n    let x: u32 = \"not a number\";\n    Observation::None\n}\n";
    let panics = "fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {\n    if action == Action::Listen {\n        panic!(\"deliberate failure while listening\");\n    }\n    Observation::None\n}\n";
    let fake = FakeLlm::start(
        vec![
            Behaviour::reply("I think the tiger growls. I will write the code later."),
            Behaviour::reply(reply("A first try.", does_not_compile)),
            Behaviour::reply(reply("Fixed the types.", panics)),
            Behaviour::reply(reply("No more panics.", RIGHT_OBSERVATION)),
        ],
        None,
    );
    let (learner, user, dataset) =
        learner("tiger", Some(client(&fake, Duration::from_secs(30)))).await;
    let run = learner
        .create_run(
            &user,
            request(&dataset, ModelKind::Observation, ProposerSpec::Openai, 3),
        )
        .await
        .unwrap();
    let summary = learner.drive(&run.id).await.unwrap();
    assert_eq!(summary.state, RunState::Succeeded, "{summary:?}");
    let seen = fake.seen();
    assert_eq!(seen.len(), 4);

    // A reply without code is asked again, in the same conversation.
    assert_eq!(seen[1].messages(), 4);
    assert!(seen[1].last_message().contains("no fenced code block"));
    // A compile error gets the bug-fix prompt with rustc's diagnostics on the candidate's lines.
    let fix = seen[2].last_message();
    assert!(fix.contains("does not compile"), "{fix}");
    assert!(fix.contains("candidate.rs:2"), "{fix}");
    assert!(fix.contains("mismatched types"), "{fix}");
    // A failure while running gets it with the failure's message.
    let fix = seen[3].last_message();
    assert!(fix.contains("failed while running"), "{fix}");
    assert!(fix.contains("deliberate failure while listening"), "{fix}");

    let nodes = learner.nodes(&user, &run.id).await.unwrap().unwrap();
    assert_eq!(nodes.len(), 1);
    assert_eq!((nodes[0].attempts, nodes[0].coverage), (4, Some(1.0)));
    let exchanges = learner.exchanges(&user, &run.id).await.unwrap().unwrap();
    let purposes: Vec<Purpose> = exchanges.iter().map(|e| e.purpose).collect();
    assert_eq!(
        purposes,
        [Purpose::Initial, Purpose::Reask, Purpose::Fix, Purpose::Fix]
    );
}

#[tokio::test]
async fn rate_limits_and_server_errors_are_retried_honouring_retry_after() {
    let fake = FakeLlm::start(
        vec![
            Behaviour::Status {
                status: 429,
                retry_after: Some(1),
            },
            Behaviour::Status {
                status: 503,
                retry_after: None,
            },
            Behaviour::reply("hello"),
        ],
        None,
    );
    let client = client(&fake, Duration::from_secs(10));
    let start = Instant::now();
    let answer = client.complete(&[Message::user("hi")]).await.unwrap();
    assert_eq!(answer.content, "hello");
    assert_eq!(answer.attempts, 3);
    assert!(
        start.elapsed() >= Duration::from_secs(1),
        "Retry-After was not honoured"
    );
    assert_eq!(
        (answer.prompt_tokens, answer.completion_tokens),
        (Some(100), Some(50))
    );
    assert_eq!(fake.seen().len(), 3);

    // A client error is not retried, and its message carries no key.
    let fake = FakeLlm::start(
        vec![Behaviour::Status {
            status: 401,
            retry_after: None,
        }],
        None,
    );
    let err = client_for(&fake)
        .complete(&[Message::user("hi")])
        .await
        .unwrap_err();
    assert!(
        matches!(
            err,
            LlmError::Status {
                status: 401,
                attempts: 1,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(!err.to_string().contains("sk-test"));
    assert!(!format!("{:?}", client_for(&fake)).contains("sk-test"));
}

fn client_for(fake: &FakeLlm) -> Arc<ChatClient> {
    client(fake, Duration::from_secs(10))
}

#[tokio::test]
async fn an_llm_that_never_answers_times_out_and_the_run_records_it() {
    let fake = FakeLlm::start(vec![], Some(Behaviour::Hang));
    let (learner, user, dataset) =
        learner("tiger", Some(client(&fake, Duration::from_millis(500)))).await;
    let run = learner
        .create_run(
            &user,
            request(&dataset, ModelKind::Reward, ProposerSpec::Openai, 2),
        )
        .await
        .unwrap();
    let start = Instant::now();
    let summary = learner.drive(&run.id).await.unwrap();
    assert!(start.elapsed() < Duration::from_secs(20));
    assert_eq!(summary.state, RunState::Failed);
    let error = summary.error.unwrap();
    assert!(error.contains("did not answer"), "{error}");
    assert_eq!(
        summary.kinds[&Target::Kind(ModelKind::Reward)].state,
        RunState::Failed
    );
    let exchanges = learner.exchanges(&user, &run.id).await.unwrap().unwrap();
    assert_eq!(exchanges.len(), 1);
    assert!(exchanges[0].response.is_none());
    assert!(exchanges[0]
        .error
        .as_deref()
        .unwrap()
        .contains("did not answer"));
    // Not resumable on its own (it failed), and driving it again fails the same clean way.
    assert!(learner.resumable_runs().await.unwrap().is_empty());
    let again = learner.drive(&run.id).await.unwrap();
    assert_eq!(again.state, RunState::Failed);
    assert_eq!(
        learner
            .exchanges(&user, &run.id)
            .await
            .unwrap()
            .unwrap()
            .len(),
        1
    );
}

#[tokio::test]
async fn the_tabular_baseline_covers_its_training_data_only() {
    let (learner, user, dataset) = learner("minigrid-empty", None).await;
    let run = learner
        .create_run(
            &user,
            request(&dataset, ModelKind::Transition, ProposerSpec::Tabular, 25),
        )
        .await
        .unwrap();
    let summary = learner.drive(&run.id).await.unwrap();
    assert_eq!(summary.state, RunState::Succeeded, "{summary:?}");
    assert_eq!(summary.proposer_label, "tabular (training counts)");
    let kind = &summary.kinds[&Target::Kind(ModelKind::Transition)];
    assert_eq!(kind.nodes, 1, "the table is not refined");
    assert_eq!(kind.train_coverage, Some(1.0));
    let test = kind.test_coverage.unwrap();
    assert!(test < 1.0, "test coverage {test}");
    // Without an LLM configured, `openai` runs are refused up front.
    let err = learner
        .create_run(
            &user,
            request(&dataset, ModelKind::Transition, ProposerSpec::Openai, 1),
        )
        .await
        .unwrap_err();
    assert!(err.to_string().contains("LLM_BASE_URL"));
}

/// The tabular baseline's tables evaluated natively (`guest::table`, what the experiments plan
/// with) answer as the tabular program written from the same counts answers in the sandbox: the
/// same draws from the same seed, again after a reseed, and the same exact distributions, for
/// every kind, on every condition of both halves of the demonstrations (the test half's include
/// conditions the training half never saw, answered by the fallback). Tiger's listening and its
/// initial state are stochastic rows; MiniGrid Empty's test half has unseen conditions.
#[tokio::test]
async fn the_native_tables_draw_and_enumerate_as_the_tabular_program_does() {
    use pomdp_coder::guest::model::{ProgramCalls, SandboxModel};
    use pomdp_coder::guest::table::TableModels;
    use pomdp_coder::logic::coverage::Split;

    let (_, programs) = shared();
    for name in ["tiger", "minigrid-empty"] {
        let domain = support::builtin(name);
        let (_, wire) = support::demos(&domain).await;
        let samples = ModelKind::ALL.map(|kind| dataset::samples(kind, &wire));
        let train = |kind: ModelKind| -> Vec<_> {
            samples[kind.index()]
                .iter()
                .filter(|s| s.split == Split::Train)
                .cloned()
                .collect()
        };
        let sources: Vec<(ModelKind, String)> = ModelKind::ALL
            .iter()
            .map(|&kind| (kind, pomdp_coder::llm::tabular::program(kind, &train(kind))))
            .collect();
        let parts: Vec<(ModelKind, &str)> = sources.iter().map(|(k, s)| (*k, s.as_str())).collect();
        let combined = pomdp_coder::guest::modelset::combine(&parts).unwrap();
        let program = programs
            .build(&domain.api, &combined, &ModelKind::ALL)
            .await
            .unwrap()
            .program
            .unwrap_or_else(|f| panic!("{name}: {}", f.diagnostics()));
        let tables = Arc::new(TableModels::count(train));
        let mut guest = SandboxModel::instantiate(&program, 11).unwrap();
        let mut native = tables.model(11);
        let (mut unseen, mut stochastic) = (0, 0);
        for (kind, samples) in ModelKind::ALL.iter().zip(&samples) {
            let table = tables.table(*kind);
            for s in samples {
                unseen += table
                    .rows()
                    .iter()
                    .all(|(c, _)| *c != s.condition.as_slice()) as usize;
                stochastic += (table.counts(&s.condition).unwrap().len() > 1) as usize;
                assert_eq!(
                    native.enumerate(*kind, &s.condition).unwrap(),
                    guest.enumerate(*kind, &s.condition).unwrap(),
                    "{name} {kind}"
                );
                for _ in 0..3 {
                    assert_eq!(
                        native.call(*kind, &s.condition).unwrap(),
                        guest.call(*kind, &s.condition).unwrap(),
                        "{name} {kind}"
                    );
                }
            }
        }
        guest.reseed(5);
        native.reseed(5);
        for (kind, samples) in ModelKind::ALL.iter().zip(&samples) {
            for s in samples.iter().take(20) {
                assert_eq!(
                    native.call(*kind, &s.condition).unwrap(),
                    guest.call(*kind, &s.condition).unwrap(),
                    "{name} {kind} after a reseed"
                );
            }
        }
        match name {
            "tiger" => assert!(stochastic > 0, "tiger has stochastic rows"),
            _ => assert!(unseen > 0, "{name}'s test half has unseen conditions"),
        }
    }
}

/// A real `pomdp-coder learn` child killed with SIGKILL mid-run, then resumed to the end: no
/// node lost or duplicated, and no answered exchange asked again.
#[test]
fn a_run_killed_with_sigkill_resumes_without_losing_or_duplicating_nodes() {
    let fake = FakeLlm::start(
        vec![],
        Some(Behaviour::Reply {
            text: reply("Listening reveals the tiger.", WRONG_OBSERVATION),
            delay: Duration::from_millis(300),
        }),
    );
    let config = support::config();
    let data = config.data_dir.clone();
    let mut child = support::cli(&data)
        .args([
            "learn",
            "--domain",
            "tiger",
            "--kind",
            "observation",
            "--budget",
            "5",
        ])
        .arg("--data")
        .arg(&data)
        .env("LLM_BASE_URL", &fake.base_url)
        .env("LLM_MODEL", "fake-model")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let mut run_id = None;
    for line in std::io::BufReader::new(stdout).lines() {
        let line = line.unwrap();
        if let Some(rest) = line.strip_prefix("run ") {
            if run_id.is_none() {
                run_id = rest.split(':').next().map(str::to_string);
            }
        }
        if line.starts_with("[observation] node 2 exchange 0") {
            break;
        }
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let run_id = run_id.expect("the run's id was printed");
    let rt = tokio::runtime::Runtime::new().unwrap();
    let (state, stored) = rt.block_on(async {
        let store = Store::open(&data).await.unwrap();
        let run = store.run_any(&run_id).await.unwrap().unwrap();
        (run.state, store.nodes(&run_id, None).await.unwrap().len())
    });
    assert_eq!(
        state,
        pomdp_coder::store::jobs::RunState::Running,
        "the child was killed mid-run"
    );
    // Killed right after node 2's answer was stored: likely before node 2 itself was.
    assert!(
        (2..6).contains(&stored),
        "{stored} nodes stored at the kill"
    );

    let out = support::cli(&data)
        .args(["learn", "--resume", &run_id, "--json"])
        .arg("--data")
        .arg(&data)
        .env("LLM_BASE_URL", &fake.base_url)
        .env("LLM_MODEL", "fake-model")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["state"], "succeeded");
    assert_eq!(summary["kinds"]["observation"]["nodes"], 6);

    let (nodes, exchanges) = rt.block_on(async {
        let store = Store::open(&data).await.unwrap();
        (
            store.nodes(&run_id, None).await.unwrap(),
            store.exchanges(&run_id, None).await.unwrap(),
        )
    });
    let sequences: Vec<i64> = nodes.iter().map(|n| n.sequence).collect();
    assert_eq!(sequences, [0, 1, 2, 3, 4, 5]);
    assert!(exchanges.iter().all(|e| e.response.is_some()));
    assert_eq!(exchanges.len(), 6);
    // At most the one request in flight at the kill was asked twice.
    let asked = fake.seen().len();
    assert!(asked == 6 || asked == 7, "{asked} requests for 6 exchanges");

    // `tree` prints every node.
    let out = support::cli(&data)
        .args(["tree", &run_id, "--data"])
        .arg(&data)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for s in 0..6 {
        assert!(text.contains(&format!("#{s} ")), "{text}");
    }
    assert!(text.contains("Listening reveals the tiger."));
}

#[tokio::test]
async fn cancelling_a_run_stops_it_while_it_waits_for_the_llm() {
    let fake = FakeLlm::start(vec![], Some(Behaviour::Hang));
    let (learner, user, dataset) =
        learner("tiger", Some(client(&fake, Duration::from_secs(60)))).await;
    let run = learner
        .create_run(
            &user,
            request(&dataset, ModelKind::Initial, ProposerSpec::Openai, 2),
        )
        .await
        .unwrap();
    assert_eq!(learner.resumable_runs().await.unwrap().len(), 1);
    let driver = {
        let learner = learner.clone();
        let id = run.id.clone();
        tokio::spawn(async move { learner.drive(&id).await })
    };
    while fake.seen().is_empty() {
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    assert!(matches!(
        learner.drive(&run.id).await,
        Err(pomdp_coder::app::learn::LearnError::Busy(_))
    ));
    assert_eq!(learner.cancel(&user, &run.id).await.unwrap(), Some(true));
    let summary = tokio::time::timeout(Duration::from_secs(10), driver)
        .await
        .expect("the driver stops promptly")
        .unwrap()
        .unwrap();
    assert_eq!(summary.state, RunState::Cancelled);
    assert_eq!(
        summary.kinds[&Target::Kind(ModelKind::Initial)].state,
        RunState::Cancelled
    );
    assert!(learner.resumable_runs().await.unwrap().is_empty());
    assert_eq!(learner.cancel(&user, &run.id).await.unwrap(), Some(false));
}

#[tokio::test]
async fn relearning_with_more_episodes_reuses_the_tree_and_refines_only_when_coverage_drops() {
    let (learner, user, _) = learner("tiger", None).await;
    let domain = support::tiger();
    let episodes =
        dataset::parse_jsonl(&std::fs::read_to_string(domain.demos_path()).unwrap()).unwrap();
    // The demos in which listening never misled: the wrong model covers all of them.
    let truthful = |e: &dataset::Episode| {
        e.iter().all(|s| {
            s.action != "LISTEN"
                || (s.observation == "HEAR_LEFT") == (s.next_state["tiger_location"] == 0)
        })
    };
    let (good, bad): (Vec<_>, Vec<_>) = episodes.into_iter().partition(truthful);
    assert!(good.len() >= 2 && !bad.is_empty());
    let store = learner.store().clone();
    let ds = store
        .create_dataset(&user, "tiger", "online", &good, "demos")
        .await
        .unwrap();
    let script = |replies: &[&str]| {
        let mut text = String::new();
        for r in replies {
            text.push_str("=== observation\n");
            text.push_str(r);
        }
        ProposerSpec::Scripted(text)
    };
    let wrong = reply("Listening reveals the tiger.", WRONG_OBSERVATION);
    let right = reply("Listening is right 85% of the time.", RIGHT_OBSERVATION);
    let first = learner
        .create_run(
            &user,
            request(&ds.id, ModelKind::Observation, script(&[&wrong]), 5),
        )
        .await
        .unwrap();
    let summary = learner.drive(&first.id).await.unwrap();
    assert_eq!(
        summary.kinds[&Target::Kind(ModelKind::Observation)].coverage,
        Some(1.0)
    );
    assert_eq!(summary.proposer_label, "hand-written (scripted)");

    let continuing = |proposer: ProposerSpec| RunRequest {
        dataset_id: None,
        kinds: None,
        proposer,
        budget: Some(5),
        smoothing: None,
        seed: Some(3),
        continue_from: Some(first.id.clone()),
        record: None,
        floor: None,
        given: None,
        parallel: None,
        max_tokens: None,
        fit: None,
    };
    // The same data: the carried tree still covers everything, so nothing is asked.
    let same = learner
        .create_run(
            &user,
            continuing(ProposerSpec::Scripted("=== reward\nnot used\n".into())),
        )
        .await
        .unwrap();
    let summary = learner.drive(&same.id).await.unwrap();
    assert_eq!(summary.state, RunState::Succeeded, "{summary:?}");
    let nodes = learner.nodes(&user, &same.id).await.unwrap().unwrap();
    assert_eq!(nodes.len(), 1);
    assert!(nodes[0].carried && nodes[0].coverage == Some(1.0));
    assert!(learner
        .exchanges(&user, &same.id)
        .await
        .unwrap()
        .unwrap()
        .is_empty());

    // More episodes: the carried root no longer covers them and is refined.
    store.add_episodes(&ds.id, &bad, "demos").await.unwrap();
    let more = learner
        .create_run(&user, continuing(script(&[&right])))
        .await
        .unwrap();
    let summary = learner.drive(&more.id).await.unwrap();
    assert_eq!(summary.state, RunState::Succeeded, "{summary:?}");
    let nodes = learner.nodes(&user, &more.id).await.unwrap().unwrap();
    assert_eq!(nodes.len(), 2);
    assert!(nodes[0].carried && nodes[0].coverage.unwrap() < 1.0);
    assert_eq!((nodes[1].parent, nodes[1].coverage), (Some(0), Some(1.0)));
    assert!(!nodes[1].carried);
    let exchanges = learner.exchanges(&user, &more.id).await.unwrap().unwrap();
    assert_eq!(exchanges.len(), 1);
    assert_eq!(exchanges[0].purpose, Purpose::Refine);
}
