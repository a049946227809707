//! The corpus of replies under `tests/replies/` through the real path: each reply is the fake
//! LLM's (loopback HTTP) first answer in a learning run, read, validated, compiled by rustc, run
//! in wasmtime and scored on the domain's demos. A correct reply must score on its first try; a
//! broken one must get the prompt (bug fix or re-ask) that names its real problem, after which
//! the fake answers with the domain's oracle. And what reading changed is shown with the node,
//! over HTTP and by `pomdp-coder tree`.

use std::time::Duration;

use pomdp_coder::app::learn::ProposerSpec;
use pomdp_coder::edge::http::{Application, Options};
use pomdp_coder::guest::source::corpus::{self, CorpusReply, Expect};
use pomdp_coder::guest::source::reply::ChangeAction;

use crate::fake_llm::{Behaviour, FakeLlm};
use crate::{learning, support};

fn corpus() -> Vec<CorpusReply> {
    corpus::load(&support::project_dir().join("tests/replies")).expect("the corpus reads")
}

#[tokio::test]
async fn every_reply_of_the_corpus_gets_the_outcome_it_is_marked_with() {
    let replies = corpus();
    let domains: std::collections::BTreeSet<&str> =
        replies.iter().map(|r| r.domain.as_str()).collect();
    assert!(domains.len() >= 3, "the corpus covers {domains:?}");
    assert!(replies
        .iter()
        .any(|r| matches!(r.expect, Expect::Scores { .. })));
    assert!(replies
        .iter()
        .any(|r| !matches!(r.expect, Expect::Scores { .. })));
    let mut tasks = tokio::task::JoinSet::new();
    for reply in replies {
        tasks.spawn(async move {
            let name = reply.name.clone();
            check(reply).await.map_err(|e| format!("{name}: {e}"))
        });
    }
    let mut failures = Vec::new();
    while let Some(done) = tasks.join_next().await {
        if let Err(message) = done.expect("a corpus task") {
            failures.push(message);
        }
    }
    failures.sort();
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

fn oracle_reply(domain: &str) -> String {
    let domain = support::builtin(domain);
    format!(
        "The ground truth.\n\n```rust\n{}```\n",
        support::oracle_source(&domain)
    )
}

async fn check(reply: CorpusReply) -> Result<(), String> {
    let fake = FakeLlm::start(
        vec![Behaviour::reply(reply.text.clone())],
        Some(Behaviour::reply(oracle_reply(&reply.domain))),
    );
    let (learner, user, dataset) = learning::learner(
        &reply.domain,
        Some(learning::client(&fake, Duration::from_secs(60))),
    )
    .await;
    let run = learner
        .create_run(
            &user,
            learning::request(&dataset, reply.kind, ProposerSpec::Openai, 0),
        )
        .await
        .map_err(|e| e.to_string())?;
    let summary = learner.drive(&run.id).await.map_err(|e| e.to_string())?;
    if summary.state != pomdp_coder::app::learn::RunState::Succeeded {
        return Err(format!("the run {:?}: {:?}", summary.state, summary.error));
    }
    let nodes = learner.nodes(&user, &run.id).await.unwrap().unwrap();
    let exchanges = learner.exchanges(&user, &run.id).await.unwrap().unwrap();
    let node = nodes.first().ok_or("no node")?;
    let first = exchanges.first().ok_or("no exchange")?;
    let said: Vec<String> = first.reading.iter().map(|c| c.to_string()).collect();
    for expected in &reply.reading {
        if !said.iter().any(|s| s.contains(expected)) {
            return Err(format!(
                "reading it did not say `{expected}`; it said {said:#?}"
            ));
        }
    }
    let seen = fake.seen();
    match &reply.expect {
        Expect::Scores { coverage } => {
            if seen.len() != 1
                || node.attempts != 1
                || node.outcome != pomdp_coder::guest::builder::Outcome::Ok
            {
                return Err(format!(
                    "{} requests, {} attempts, outcome {}: {}\nsource:\n{}",
                    seen.len(),
                    node.attempts,
                    node.outcome,
                    node.diagnostics,
                    node.source.clone().unwrap_or_default()
                ));
            }
            if node.coverage.is_none_or(|c| (c - coverage).abs() > 1e-9) {
                return Err(format!(
                    "coverage {:?}, not {coverage}\nsource:\n{}",
                    node.coverage,
                    node.source.clone().unwrap_or_default()
                ));
            }
            // The node shows the reading of the reply its source came from.
            if node.reading != first.reading {
                return Err(format!("the node's reading {:?}", node.reading));
            }
            // A rewritten impl also builds inside a model set (each kind in its own module).
            if first
                .reading
                .iter()
                .any(|c| c.action == ChangeAction::Rewrote)
            {
                let id = summary.model_set_id.as_deref().ok_or("no model set")?;
                let set = learner.model_set(&user, id).await.unwrap().unwrap();
                let domain = support::builtin(&reply.domain);
                pomdp_coder::app::modelsets::program(&learning::shared().1, &domain, &set)
                    .await
                    .map_err(|e| format!("the model set does not build: {e}"))?;
            }
        }
        Expect::Fix { names } | Expect::Reask { names } => {
            let Some(next) = seen.get(1) else {
                return Err(format!(
                    "no second prompt: outcome {} after {} requests\nsource:\n{}",
                    node.outcome,
                    seen.len(),
                    node.source.clone().unwrap_or_default()
                ));
            };
            let prompt = next.last_message();
            let template = match reply.expect {
                Expect::Fix { .. } => "Fix the code.",
                _ => "I could not use your reply",
            };
            for name in names.iter().map(String::as_str).chain([template]) {
                if !prompt.contains(name) {
                    return Err(format!(
                        "the second prompt does not say `{name}`:\n{prompt}"
                    ));
                }
            }
            // The oracle's answer then scores.
            if node.outcome != pomdp_coder::guest::builder::Outcome::Ok || node.attempts != 2 {
                return Err(format!(
                    "after the oracle's answer: {} in {} attempts",
                    node.outcome, node.attempts
                ));
            }
        }
    }
    Ok(())
}

/// A reply that restates the API's types, learned by the command line with the scripted
/// proposer, then shown by `tree` and by the HTTP API.
#[tokio::test]
async fn what_reading_changed_is_shown_with_the_node_by_tree_and_the_api() {
    let config = support::config();
    let data = config.data_dir.clone();
    let reply = corpus()
        .into_iter()
        .find(|r| r.name == "tiger-observation-restated-types")
        .expect("the corpus has it");
    let script = data.join("script.txt");
    std::fs::write(&script, format!("=== observation\n{}", reply.text)).unwrap();
    let out = support::cli(&data)
        .args([
            "learn",
            "--domain",
            "tiger",
            "--kind",
            "observation",
            "--budget",
            "0",
        ])
        .arg(format!("--proposer=scripted:{}", script.display()))
        .arg("--json")
        .arg("--data")
        .arg(&data)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let run_id = summary["id"].as_str().unwrap().to_string();

    let out = support::cli(&data)
        .args(["tree", &run_id, "--data"])
        .arg(&data)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(
        text.contains("read: dropped `struct State` (line 8): the API defines it"),
        "{text}"
    );
    assert!(text.contains("read: dropped `enum Action`"), "{text}");

    let app = Application::build(
        config.clone(),
        "127.0.0.1:0",
        Options {
            local: true,
            ..Options::default()
        },
    )
    .await
    .unwrap();
    let base = format!("http://{}", app.local_addr().unwrap());
    let server = tokio::spawn(app.run());
    let get = |path: String| {
        let url = format!("{base}{path}");
        async move {
            reqwest::get(url)
                .await
                .unwrap()
                .json::<serde_json::Value>()
                .await
                .unwrap()
        }
    };
    let nodes = get(format!("/v1/learning-runs/{run_id}/nodes")).await;
    let reading = &nodes["nodes"][0]["reading"];
    assert_eq!(
        reading[0],
        serde_json::json!({"action": "dropped", "item": "use serde::{Deserialize, Serialize}", "line": 4, "reason": "the crate `serde` cannot be linked here, and only dropped items use it"}),
        "{nodes}"
    );
    assert_eq!(reading[1]["item"], "struct State", "{nodes}");
    assert_eq!(reading[1]["line"], 8);
    assert_eq!(reading[1]["reason"], "the API defines it");
    let exchanges = get(format!("/v1/learning-runs/{run_id}/exchanges")).await;
    assert_eq!(
        &exchanges["exchanges"][0]["reading"], reading,
        "{exchanges}"
    );
    server.abort();
}
