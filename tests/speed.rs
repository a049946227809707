//! Learning at the LLM's speed, against the fake chat-completions server with a delay:
//! candidates of a kind in flight at once (`parallel`), the trees they make (the same for the
//! same replies, however the replies arrive), token budgets that stop a run in its own state
//! and resume it, and the LLM's request slots shared fairly between users.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::time::{Duration, Instant};

use guest_sdk::ModelKind;
use pomdp_coder::app::learn::{Learner, ProposerSpec, RunSummary};
use pomdp_coder::llm::Message;
use pomdp_coder::store::jobs::RunState;
use pomdp_coder::store::learning::NodeRow;

use crate::fake_llm::{Behaviour, FakeLlm, Responder};
use crate::learning::{client, learner, reply, request, WRONG_OBSERVATION};

/// Three wrong observation models of different coverage (each deterministic): the true side,
/// the other side, always left.
const CANDIDATES: [&str; 3] = [
    WRONG_OBSERVATION,
    "fn observation_func(next_state: &State, action: Action, _rng: &mut Rng) -> Observation {
    match action {
        Action::Listen if next_state.tiger_location == 0 => Observation::HearRight,
        Action::Listen => Observation::HearLeft,
        _ => Observation::None,
    }
}
",
    "fn observation_func(_next_state: &State, action: Action, _rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => Observation::HearLeft,
        _ => Observation::None,
    }
}
",
];

fn digest(text: &str) -> u64 {
    let mut h = DefaultHasher::new();
    text.hash(&mut h);
    h.finish()
}

/// A fake whose reply is one of [`CANDIDATES`], chosen by the prompt alone, after `delay` plus
/// up to `jitter` chosen by the prompt too (so replies arrive out of the order they were asked).
fn candidates_fake(delay: Duration, jitter: u64) -> FakeLlm {
    FakeLlm::start(
        vec![],
        Some(Behaviour::Respond(Responder::new(move |seen| {
            let d = digest(&seen.last_message());
            Behaviour::Reply {
                text: reply("A guess.", CANDIDATES[(d % 3) as usize]),
                delay: delay + Duration::from_millis(if jitter == 0 { 0 } else { d % jitter }),
            }
        }))),
    )
}

/// A node as a replay must reproduce it: sequence, parent, coverage, Beta, source.
type Shape = (i64, Option<i64>, Option<f64>, f64, f64, Option<String>);

/// A tree as the store holds it.
fn tree_of(nodes: &[NodeRow]) -> Vec<Shape> {
    nodes
        .iter()
        .map(|n| {
            (
                n.sequence,
                n.parent,
                n.coverage,
                n.alpha,
                n.beta,
                n.source.clone(),
            )
        })
        .collect()
}

async fn run_to_end(
    learner: &Learner,
    user: &str,
    request: pomdp_coder::app::learn::RunRequest,
) -> RunSummary {
    let run = learner.create_run(user, request).await.unwrap();
    learner.drive(&run.id).await.unwrap()
}

#[tokio::test]
async fn parallel_proposals_hold_k_requests_in_flight_and_refine_distinct_parents() {
    let delay = Duration::from_millis(300);
    let mut walls = Vec::new();
    let mut trees = Vec::new();
    for parallel in [1, 4] {
        let fake = candidates_fake(delay, 0);
        let mut c = pomdp_coder::llm::LlmConfig::new(&fake.base_url, "fake-model");
        c.max_concurrent = 8;
        let llm = std::sync::Arc::new(pomdp_coder::llm::ChatClient::new(c).unwrap());
        let (learner, user, ds) = learner("tiger", Some(llm)).await;
        let mut r = request(&ds, ModelKind::Observation, ProposerSpec::Openai, 11);
        r.parallel = Some(parallel);
        let start = Instant::now();
        let summary = run_to_end(&learner, &user, r).await;
        walls.push(start.elapsed());
        assert_eq!(summary.state, RunState::Succeeded, "{:?}", summary.error);
        assert_eq!(
            fake.peak(),
            parallel,
            "the most requests the endpoint held at once"
        );
        let nodes = learner.store().nodes(&summary.id, None).await.unwrap();
        // The first node and 11 refinements, in a stable order, one exchange each.
        let sequences: Vec<i64> = nodes.iter().map(|n| n.sequence).collect();
        assert_eq!(sequences, (0..12).collect::<Vec<i64>>());
        assert_eq!(fake.seen().len(), 12);
        trees.push(nodes);
    }
    // The rule: node n is chosen from the nodes before n − 3 with the 3 after them in flight,
    // and never refines a parent that has a child in flight while another node has none.
    let nodes = &trees[1];
    let initial: Vec<Option<i64>> = nodes[..4].iter().map(|n| n.parent).collect();
    assert_eq!(
        initial, [None; 4],
        "the first 4 go out at once, all fresh proposals"
    );
    for n in 4..nodes.len() {
        let known = n - 3;
        let out: Vec<i64> = nodes[known..n].iter().filter_map(|x| x.parent).collect();
        let free = (0..known as i64).any(|p| !out.contains(&p));
        let parent = nodes[n].parent.expect("a refinement");
        assert!(parent < known as i64, "node {n} refines a node it knew");
        if free {
            assert!(
                !out.contains(&parent),
                "node {n} refines {parent}, which has a child in flight, while a node had none"
            );
        }
    }
    eprintln!(
        "12 nodes at 300 ms a reply: sequential {:?}, parallel 4 {:?} ({:.2} of it)",
        walls[0],
        walls[1],
        walls[1].as_secs_f64() / walls[0].as_secs_f64()
    );
    assert!(
        walls[1] < walls[0] / 2,
        "four in flight take {:?}, one at a time {:?}",
        walls[1],
        walls[0]
    );
}

#[tokio::test]
async fn trees_depend_on_the_replies_alone_and_parallel_one_replays_the_sequential_loop() {
    // Replies arrive out of order: each waits up to 40 ms, by its prompt.
    let fake = candidates_fake(Duration::ZERO, 40);
    let (learner, user, ds) = learner("tiger", Some(client(&fake, Duration::from_secs(30)))).await;
    let store = learner.store().clone();
    let nodes = |id: String| {
        let store = store.clone();
        async move { store.nodes(&id, None).await.unwrap() }
    };
    let replay = |id: &str, parallel: Option<usize>| {
        let mut r = request(
            &ds,
            ModelKind::Observation,
            ProposerSpec::Replay(id.into()),
            0,
        );
        (r.dataset_id, r.budget, r.seed, r.kinds) = (None, None, None, None);
        r.parallel = parallel;
        r
    };

    // The paper's sequential loop, and its replay with `parallel: 1` said out loud.
    let sequential = run_to_end(
        &learner,
        &user,
        request(&ds, ModelKind::Observation, ProposerSpec::Openai, 8),
    )
    .await;
    assert_eq!(sequential.settings.parallel, 1);
    let again = run_to_end(&learner, &user, replay(&sequential.id, Some(1))).await;
    assert_eq!(again.state, RunState::Succeeded, "{:?}", again.error);
    let seq_tree = tree_of(&nodes(sequential.id.clone()).await);
    assert_eq!(tree_of(&nodes(again.id).await), seq_tree);
    let sources: std::collections::BTreeSet<_> = seq_tree.iter().map(|n| n.5.clone()).collect();
    assert!(
        sources.len() > 1,
        "the replies differ, so the tree has choices to make"
    );

    // Three in flight, twice live (replies arriving in other orders) and once replayed: one tree.
    let mut parallel = request(&ds, ModelKind::Observation, ProposerSpec::Openai, 8);
    parallel.parallel = Some(3);
    let first = run_to_end(&learner, &user, parallel.clone()).await;
    let second = run_to_end(&learner, &user, parallel).await;
    let replayed = run_to_end(&learner, &user, replay(&first.id, None)).await;
    assert_eq!(replayed.state, RunState::Succeeded, "{:?}", replayed.error);
    assert_eq!(
        replayed.settings.parallel, 3,
        "a replay keeps the replayed run's"
    );
    let tree = tree_of(&nodes(first.id.clone()).await);
    assert_eq!(tree.len(), 9);
    assert_eq!(tree_of(&nodes(second.id).await), tree);
    assert_eq!(tree_of(&nodes(replayed.id).await), tree);
    // Replaying it one at a time asks other prompts than the ones it recorded: refused.
    let one = run_to_end(&learner, &user, replay(&first.id, Some(1))).await;
    assert_eq!(one.state, RunState::Failed);
}

#[tokio::test]
async fn a_token_budget_stops_a_run_in_its_own_state_and_a_larger_one_finishes_it() {
    let fake = FakeLlm::start(
        vec![],
        Some(Behaviour::Measured {
            text: reply("Listening reveals the tiger.", WRONG_OBSERVATION),
            delay: Duration::from_millis(20),
        }),
    );
    let (learner, user, ds) = learner("tiger", Some(client(&fake, Duration::from_secs(30)))).await;
    let mut r = request(&ds, ModelKind::Observation, ProposerSpec::Openai, 7);
    r.parallel = Some(2);
    r.max_tokens = Some(0);
    let refused = learner.create_run(&user, r.clone()).await.unwrap_err();
    assert!(refused.to_string().contains("max_tokens"), "{refused}");

    // What one exchange costs here, from a run without a budget.
    let free = run_to_end(
        &learner,
        &user,
        request(&ds, ModelKind::Observation, ProposerSpec::Openai, 0),
    )
    .await;
    let one = free.kinds[&pomdp_coder::logic::tree::Target::Kind(ModelKind::Observation)].tokens;
    assert!(
        one > 500,
        "a prompt of Tiger's samples is long: {one} tokens"
    );
    let asked_before = fake.seen().len();

    // Room for about three and a half exchanges of eight.
    r.max_tokens = Some(one * 7 / 2);
    let stopped = run_to_end(&learner, &user, r).await;
    assert_eq!(
        stopped.state,
        RunState::BudgetExhausted,
        "{:?}",
        stopped.error
    );
    assert!(stopped
        .error
        .as_deref()
        .unwrap_or("")
        .contains("max_tokens"));
    let kind = &stopped.kinds[&pomdp_coder::logic::tree::Target::Kind(ModelKind::Observation)];
    assert_eq!(kind.state, RunState::BudgetExhausted);
    // The estimate is the endpoint's rate on the prompt's characters: a prompt escaped
    // differently can be off by a few tokens (1% allowed).
    assert!(
        kind.tokens <= one * 7 / 2 * 101 / 100,
        "{} spent of {}",
        kind.tokens,
        one * 7 / 2
    );
    let exchanges = learner.store().exchanges(&stopped.id, None).await.unwrap();
    assert!(
        (2..8).contains(&exchanges.len()),
        "{} exchanges",
        exchanges.len()
    );
    assert_eq!(
        fake.seen().len() - asked_before,
        exchanges.len(),
        "nothing asked unstored"
    );
    let nodes = learner.store().nodes(&stopped.id, None).await.unwrap();
    assert!(nodes.len() <= exchanges.len());

    // A budget it has already spent is refused; a larger one finishes without asking again.
    let too_small = learner
        .resume_with(&user, &stopped.id, Some(kind.tokens), None)
        .await
        .unwrap_err();
    assert!(too_small.to_string().contains("must exceed"), "{too_small}");
    learner
        .resume_with(&user, &stopped.id, Some(one * 100), None)
        .await
        .unwrap()
        .unwrap();
    let finished = learner.drive(&stopped.id).await.unwrap();
    assert_eq!(finished.state, RunState::Succeeded, "{:?}", finished.error);
    assert_eq!(finished.settings.max_tokens, Some(one * 100));
    let all = learner.store().exchanges(&stopped.id, None).await.unwrap();
    assert_eq!(all.len(), 8, "the first node and 7 refinements");
    assert_eq!(
        fake.seen().len() - asked_before,
        8,
        "no exchange asked twice"
    );
    // A finished run does not resume.
    let done = learner
        .resume_with(&user, &stopped.id, None, None)
        .await
        .unwrap_err();
    assert!(done.to_string().contains("succeeded"), "{done}");
}

#[tokio::test]
async fn two_users_share_the_llm_slots_while_one_asks_for_many() {
    use pomdp_coder::guest::fair::as_user;
    let delay = Duration::from_millis(300);
    let fake = FakeLlm::start(
        vec![],
        Some(Behaviour::Respond(Responder::new(move |seen| {
            Behaviour::Reply {
                text: seen.last_message(),
                delay,
            }
        }))),
    );
    let mut c = pomdp_coder::llm::LlmConfig::new(&fake.base_url, "fake-model");
    c.max_concurrent = 2;
    let client = std::sync::Arc::new(pomdp_coder::llm::ChatClient::new(c).unwrap());

    // Alice keeps 8 requests asking (24 in all) on 2 slots; Bob, once she is under way, asks
    // 3 one after another.
    let alice = {
        let client = client.clone();
        tokio::spawn(as_user("alice", async move {
            let asks = (0..8).map(|lane| {
                let client = client.clone();
                async move {
                    for i in 0..3 {
                        let text = format!("alice {lane}.{i}");
                        client.complete(&[Message::user(text)]).await.unwrap();
                    }
                }
            });
            futures_util::future::join_all(asks).await;
        }))
    };
    tokio::time::sleep(delay * 2).await;
    let bob = as_user("bob", async {
        let mut waits = Vec::new();
        for i in 0..3 {
            let start = Instant::now();
            client
                .complete(&[Message::user(format!("bob {i}"))])
                .await
                .unwrap();
            waits.push(start.elapsed());
        }
        waits
    })
    .await;
    assert!(
        !alice.is_finished(),
        "Bob was through while Alice still asked"
    );
    alice.await.unwrap();
    assert_eq!(fake.peak(), 2, "LLM_MAX_CONCURRENT held");
    eprintln!("Bob's requests, queue and answer, at {delay:?} a reply: {bob:?}");

    // A freed slot goes to the user with fewer requests out, but only to a user who is waiting:
    // Bob asks again just after his answer, so the slot his answer freed (and the other one, if
    // it freed at the same moment) may go to Alice. Between two of Bob's requests the server
    // then sees at most 4 of Alice's: one sent with his, two in the round he missed, one sent
    // with his next. First come, first served would put her 6 waiting ahead of him every time.
    let order: Vec<String> = fake.seen().iter().map(|s| s.last_message()).collect();
    let bobs: Vec<usize> = (0..order.len())
        .filter(|&i| order[i].starts_with("bob"))
        .collect();
    assert_eq!(bobs.len(), 3);
    for pair in bobs.windows(2) {
        let between = pair[1] - pair[0] - 1;
        assert!(
            between <= 4,
            "{between} of Alice's requests between two of Bob's: {order:?}"
        );
    }
}

#[tokio::test]
async fn retry_after_is_honoured_with_several_requests_in_flight() {
    let script: Vec<Behaviour> = (0..4)
        .map(|i| Behaviour::Status {
            status: if i % 2 == 0 { 429 } else { 503 },
            retry_after: Some(1),
        })
        .collect();
    let fake = FakeLlm::start(script, Some(Behaviour::reply("hello")));
    let mut c = pomdp_coder::llm::LlmConfig::new(&fake.base_url, "fake-model");
    c.max_concurrent = 4;
    c.backoff = Duration::from_millis(10);
    let client = pomdp_coder::llm::ChatClient::new(c).unwrap();
    let start = Instant::now();
    let hi = [Message::user("hi")];
    let asks = (0..4).map(|_| client.complete(&hi));
    let answers = futures_util::future::join_all(asks).await;
    for answer in answers {
        let answer = answer.unwrap();
        assert_eq!((answer.content.as_str(), answer.attempts), ("hello", 2));
    }
    assert!(
        start.elapsed() >= Duration::from_secs(1),
        "every retry waited its Retry-After"
    );
    assert_eq!(fake.seen().len(), 8);
}

/// A real `pomdp-coder learn --parallel 4` child killed with SIGKILL while four requests are out,
/// then resumed: the tree is the one an unbroken run makes, no node lost or duplicated, and only
/// the requests in flight at the kill asked again.
#[test]
fn a_parallel_run_killed_with_sigkill_resumes_to_the_tree_of_an_unbroken_one() {
    use std::io::BufRead;
    let fake = candidates_fake(Duration::from_millis(300), 0);
    let learn = |data: &std::path::Path| {
        let mut command = crate::support::cli(data);
        command
            .args(["learn", "--domain", "tiger", "--kind", "observation"])
            .args(["--budget", "9", "--parallel", "4", "--data"])
            .arg(data)
            .env("LLM_BASE_URL", &fake.base_url)
            .env("LLM_MODEL", "fake-model")
            .env("LLM_MAX_CONCURRENT", "8");
        command
    };
    let rt = tokio::runtime::Runtime::new().unwrap();
    let stored = |data: &std::path::Path, id: &str| {
        rt.block_on(async {
            let store = pomdp_coder::store::Store::open(data).await.unwrap();
            (
                store.nodes(id, None).await.unwrap(),
                store.exchanges(id, None).await.unwrap(),
            )
        })
    };
    let run_id_of = |line: &str| {
        line.strip_prefix("run ")
            .and_then(|rest| rest.split(':').next())
            .map(str::to_string)
    };

    // Unbroken, in a data folder of its own.
    let whole = crate::support::config().data_dir;
    let out = learn(&whole).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let whole_id = text.lines().find_map(run_id_of).expect("a run id");
    let (whole_nodes, _) = stored(&whole, &whole_id);
    assert_eq!(whole_nodes.len(), 10);

    // Killed once the fifth node's request is out (four in flight), then resumed.
    let data = crate::support::config().data_dir;
    let mut child = learn(&data)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut run_id = None;
    for line in std::io::BufReader::new(child.stdout.take().unwrap()).lines() {
        let line = line.unwrap();
        run_id = run_id.or_else(|| run_id_of(&line));
        if line.starts_with("[observation] node 4 exchange 0") {
            break;
        }
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let run_id = run_id.expect("the run's id was printed");
    let asked_at_kill = fake.seen().len() - 10;
    let (nodes_at_kill, exchanges_at_kill) = stored(&data, &run_id);
    assert!(nodes_at_kill.len() < 10, "killed mid-run");
    let out = crate::support::cli(&data)
        .args(["learn", "--resume", &run_id, "--json", "--data"])
        .arg(&data)
        .env("LLM_BASE_URL", &fake.base_url)
        .env("LLM_MODEL", "fake-model")
        .env("LLM_MAX_CONCURRENT", "8")
        .env("LLM_PRICE_PROMPT", "2.5")
        .env("LLM_PRICE_COMPLETION", "10")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Every exchange's tokens (the fake reports 100 and 50), and their cost at the prices.
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["settings"]["parallel"], 4);
    let usage = &summary["usage"];
    assert_eq!(usage["prompt_tokens"].as_i64(), Some(1000));
    assert_eq!(usage["completion_tokens"].as_i64(), Some(500));
    let cost = usage["cost"].as_f64().expect("a cost at the prices given");
    assert!(
        (cost - (1000.0 * 2.5 + 500.0 * 10.0) / 1e6).abs() < 1e-12,
        "{cost}"
    );
    let (nodes, exchanges) = stored(&data, &run_id);
    assert_eq!(
        tree_of(&nodes),
        tree_of(&whole_nodes),
        "the unbroken run's tree"
    );
    assert_eq!(exchanges.len(), 10);
    // Only what was out at the kill and not stored is asked again (at most the 4 in flight).
    let asked = fake.seen().len() - 10;
    let again = asked - 10;
    assert!(
        again <= 4 && again == asked_at_kill - exchanges_at_kill.len(),
        "{asked} requests for 10 exchanges, {} stored of {asked_at_kill} asked at the kill",
        exchanges_at_kill.len()
    );
}

/// An experiment's budget is shared by its learning runs: one that cannot hold the next request
/// stops the experiment in its own state, and a resume with a larger budget ends with the same
/// episodes as an experiment that never stopped, asking no exchange twice.
#[tokio::test]
async fn an_experiment_stops_at_its_token_budget_and_resumes_to_the_unbroken_results() {
    use crate::experiments::{client, experiment_llm_with, experiments_with, request};
    use pomdp_coder::app::experiments::spec::ProposerChoice;
    let fake = experiment_llm_with(&["tiger"], 0, |text| Behaviour::Measured {
        text,
        delay: Duration::from_millis(10),
    });
    let config = crate::support::config();
    let store = pomdp_coder::store::Store::open(&config.data_dir)
        .await
        .unwrap();
    let user = store.ensure_user("local").await.unwrap().id;
    let x = experiments_with(&config, store.clone(), Some(client(&fake)));
    let req = |max_tokens: Option<i64>| {
        let mut r = request(&["tiger"], &["ours-offline"], 2, 1);
        r.proposer = Some(ProposerChoice::Openai);
        r.max_tokens = max_tokens;
        r
    };
    let spent = |id: String| {
        let store = store.clone();
        async move {
            let mut exchanges = Vec::new();
            for run in store.experiment_runs(&id).await.unwrap() {
                exchanges.extend(store.exchanges(&run.run_id, None).await.unwrap());
            }
            let tokens: i64 = exchanges
                .iter()
                .map(|e| e.prompt_tokens.unwrap_or(0) + e.completion_tokens.unwrap_or(0))
                .sum();
            (exchanges.len(), tokens)
        }
    };
    let episodes = |id: String| {
        let store = store.clone();
        async move {
            let rows = store.experiment_episodes(&id, false).await.unwrap();
            rows.iter()
                .map(|e| (e.method.clone(), e.seed, e.episode, e.discounted_return))
                .collect::<Vec<_>>()
        }
    };

    // Unbroken: two learning runs (a seed each), every kind answered at once.
    let whole = x
        .create(&user, req(None), Default::default(), "test", None)
        .await
        .unwrap();
    let status = x.drive(&whole.id, None).await.unwrap();
    assert_eq!(status.state, RunState::Succeeded, "{:?}", status.error);
    let (whole_exchanges, whole_tokens) = spent(whole.id.clone()).await;
    assert!(whole_exchanges >= 2, "{whole_exchanges} exchanges");

    // Room for about half of it: stopped in its own state, the cell too.
    let asked = fake.seen().len();
    let half = x
        .create(
            &user,
            req(Some(whole_tokens / 2)),
            Default::default(),
            "test",
            None,
        )
        .await
        .unwrap();
    let stopped = x.drive(&half.id, None).await.unwrap();
    assert_eq!(
        stopped.state,
        RunState::BudgetExhausted,
        "{:?}",
        stopped.error
    );
    assert!(stopped
        .error
        .as_deref()
        .unwrap_or("")
        .contains("max_tokens"));
    assert!(stopped
        .cells
        .iter()
        .any(|c| c.state.as_str() == "budget_exhausted"));
    let (some, tokens) = spent(half.id.clone()).await;
    // Estimates at the endpoint's rate can be off by a few tokens (1% allowed).
    assert!(
        tokens <= whole_tokens / 2 * 101 / 100,
        "{tokens} spent of {}",
        whole_tokens / 2
    );
    assert!(some < whole_exchanges);
    assert_eq!(
        fake.seen().len() - asked,
        some,
        "nothing asked that was not stored"
    );

    // A resume with a larger budget: the same episodes as the unbroken one, nothing asked twice.
    let refused = x
        .resume_with(&user, &half.id, Some(tokens), None)
        .await
        .unwrap_err();
    assert!(refused.to_string().contains("must exceed"), "{refused}");
    x.resume_with(&user, &half.id, Some(whole_tokens * 10), None)
        .await
        .unwrap()
        .unwrap();
    let finished = x.drive(&half.id, None).await.unwrap();
    assert_eq!(finished.state, RunState::Succeeded, "{:?}", finished.error);
    assert_eq!(
        spent(half.id.clone()).await,
        (whole_exchanges, whole_tokens)
    );
    assert_eq!(
        fake.seen().len() - asked,
        whole_exchanges,
        "no exchange asked twice"
    );
    assert_eq!(
        episodes(half.id.clone()).await,
        episodes(whole.id.clone()).await
    );
}

/// The budget's routes over HTTP: a hand-written (scripted) run stopped at its budget (its
/// answers report no tokens, so they are counted by their characters) and resumed with a larger
/// one; every refusal with its status, code and field.
#[tokio::test]
async fn budgets_and_resumes_over_http_answer_with_their_status_code_and_field() {
    use crate::http::TestApp;
    use serde_json::json;
    let app = TestApp::start().await;
    let token = app.user("carol").await;
    let (status, dataset) = app
        .post(
            &token,
            "/v1/datasets",
            json!({"domain": "tiger", "demos": true}),
        )
        .await;
    assert_eq!(status, 201, "{dataset}");
    let script = (0..6)
        .map(|_| {
            format!(
                "=== observation\n{}",
                reply("Listening reveals the tiger.", WRONG_OBSERVATION)
            )
        })
        .collect::<String>();
    let run = |extra: serde_json::Value| {
        let mut body = json!({"dataset_id": dataset["id"], "kinds": ["observation"],
            "proposer": {"scripted": script}, "budget": 5});
        for (k, v) in extra.as_object().unwrap() {
            body[k] = v.clone();
        }
        body
    };
    for (extra, field) in [
        (json!({"parallel": 0}), "parallel"),
        (json!({"parallel": 65}), "parallel"),
        (json!({"max_tokens": 0}), "max_tokens"),
    ] {
        let (status, body) = app.post(&token, "/v1/learning-runs", run(extra)).await;
        assert_eq!(
            (status.as_u16(), body["field"].as_str()),
            (422, Some(field)),
            "{body}"
        );
    }
    let wait = |id: String| {
        let app = &app;
        let token = token.clone();
        async move {
            for _ in 0..600 {
                let (_, summary) = app.get(&token, &format!("/v1/learning-runs/{id}")).await;
                if !["queued", "running"].contains(&summary["state"].as_str().unwrap()) {
                    return summary;
                }
                tokio::time::sleep(Duration::from_millis(100)).await;
            }
            panic!("run {id} did not stop");
        }
    };

    // Room for about two of the six exchanges, two in flight at a time.
    let (status, created) = app
        .post(
            &token,
            "/v1/learning-runs",
            run(json!({"max_tokens": 3000, "parallel": 2})),
        )
        .await;
    assert_eq!(status, 201, "{created}");
    assert_eq!(created["settings"]["parallel"], 2);
    let id = created["id"].as_str().unwrap().to_string();
    let stopped = wait(id.clone()).await;
    assert_eq!(stopped["state"], "budget_exhausted", "{stopped}");
    let spent = stopped["usage"]["tokens"].as_i64().unwrap();
    assert_eq!(spent, 0, "a scripted answer reports no tokens: {stopped}");
    let (_, exchanges) = app
        .get(&token, &format!("/v1/learning-runs/{id}/exchanges"))
        .await;
    let asked = exchanges["exchanges"].as_array().unwrap().len();
    assert!((1..6).contains(&asked), "{asked} exchanges");

    let resume = |id: &str, body: serde_json::Value| {
        let (app, token, path) = (
            &app,
            token.clone(),
            format!("/v1/learning-runs/{id}/resume"),
        );
        async move { app.post(&token, &path, body).await }
    };
    let (status, body) = resume(&id, json!({"max_tokens": 10})).await;
    assert_eq!(
        (status.as_u16(), body["field"].as_str()),
        (422, Some("max_tokens")),
        "{body}"
    );
    let (status, body) = resume(&id, json!({"max_tokens": "many"})).await;
    assert_eq!(status.as_u16(), 422, "{body}");
    let (status, body) = resume("no-such-run", json!({})).await;
    assert_eq!(
        (status.as_u16(), body["code"].as_str()),
        (404, Some("not_found")),
        "{body}"
    );
    let (status, body) = resume(&id, json!({"max_tokens": 1_000_000})).await;
    assert_eq!(status.as_u16(), 202, "{body}");
    let finished = wait(id.clone()).await;
    assert_eq!(finished["state"], "succeeded", "{finished}");
    assert_eq!(finished["settings"]["max_tokens"], 1_000_000);
    assert_eq!(finished["kinds"]["observation"]["nodes"], 6);
    let (status, body) = resume(&id, json!({})).await;
    assert_eq!(
        (status.as_u16(), body["code"].as_str()),
        (409, Some("conflict")),
        "{body}"
    );

    // An experiment's budget is checked as a run's.
    let (status, body) = app
        .post(&token, "/v1/experiments", json!({"domains": ["tiger"], "methods": ["random"], "seeds": 1, "episodes": 1, "max_tokens": -5}))
        .await;
    assert_eq!(
        (status.as_u16(), body["field"].as_str()),
        (422, Some("max_tokens")),
        "{body}"
    );
    let (status, body) = app
        .post(
            &token,
            "/v1/experiments/no-such-experiment/resume",
            json!({}),
        )
        .await;
    assert_eq!(status.as_u16(), 404, "{body}");
}

/// Cells that wait on the LLM hold no CPU turn: one turn (`jobs: 1`) and four seeds of
/// ours-offline, and the four seeds' learning runs ask the endpoint at once.
#[tokio::test]
async fn an_experiments_cells_waiting_on_the_llm_leave_the_cpu_to_the_others() {
    use crate::experiments::{experiment_llm_with, experiments_with, request};
    use pomdp_coder::app::experiments::spec::ProposerChoice;
    let fake = experiment_llm_with(&["tiger"], 0, |text| Behaviour::Reply {
        text,
        delay: Duration::from_millis(2000),
    });
    let config = crate::support::config();
    let store = pomdp_coder::store::Store::open(&config.data_dir)
        .await
        .unwrap();
    let user = store.ensure_user("local").await.unwrap().id;
    let mut c = pomdp_coder::llm::LlmConfig::new(&fake.base_url, "fake-model");
    c.max_concurrent = 32;
    let llm = std::sync::Arc::new(pomdp_coder::llm::ChatClient::new(c).unwrap());
    let x = experiments_with(&config, store.clone(), Some(llm));
    let mut r = request(&["tiger"], &["ours-offline"], 4, 1);
    r.proposer = Some(ProposerChoice::Openai);
    r.jobs = Some(1);
    let row = x
        .create(&user, r, Default::default(), "test", None)
        .await
        .unwrap();
    let status = x.drive(&row.id, None).await.unwrap();
    assert_eq!(status.state, RunState::Succeeded, "{:?}", status.error);
    let kinds = crate::support::builtin("tiger").spec.kinds.len();
    assert_eq!(fake.seen().len(), 4 * kinds, "one answer a kind a seed");
    assert!(
        fake.peak() > kinds,
        "{} requests out at most: the seeds' runs waited for each other's turn",
        fake.peak()
    );
}
