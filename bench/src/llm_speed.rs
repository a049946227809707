//! `pomdp-coder-bench learning --delays 1,5`: learning wall time against a slow LLM, with K
//! candidates of each kind in flight, against the ideal (requests × delay ÷ requests in flight).
//!
//! The LLM is a fake chat-completions endpoint on loopback, started here: it waits the delay
//! and answers with hand-written replies, the domain's oracle and mechanical mutants of it (one
//! numeric literal changed each), chosen by the prompt. So that every tree spends its budget,
//! the data is the domain's demonstrations with the first step of each episode given outcomes
//! of other steps ([`unexplained`]), and only replies that leave some of it uncovered are
//! served. No figure
//! here is a real LLM's: the delay stands for its latency. Every run is a real learning run
//! (prompts, reading, compiles, scoring, store), every kind at once.

use std::collections::hash_map::DefaultHasher;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context};
use axum::extract::State;
use axum::Json;
use guest_sdk::ModelKind;
use parking_lot::Mutex;

use pomdp_coder::app::learn::score::{self, KindData};
use pomdp_coder::app::learn::{Learner, ProposerSpec, RunRequest};
use pomdp_coder::domain::dataset;
use pomdp_coder::domain::registry::Registry;
use pomdp_coder::domain::Domain;
use pomdp_coder::edge::cli::{print_json, read_file, DomainArg};
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::llm::{ChatClient, LlmConfig};
use pomdp_coder::store::jobs::RunState;
use pomdp_coder::store::users::LOCAL_USER;
use pomdp_coder::store::Store;

/// Mutants kept per kind (the replies a fake chooses among).
const MUTANTS_PER_KIND: usize = 4;

/// What the bench measures, as asked on the command line.
pub struct Plan {
    pub delays: Vec<f64>,
    pub parallel: Vec<usize>,
    /// Refinements per kind (nodes: one more).
    pub budget: usize,
    /// `LLM_MAX_CONCURRENT` of the client.
    pub concurrency: usize,
}

/// The fake endpoint's state: the replies per kind, the delay, requests in flight.
struct Fake {
    replies: HashMap<ModelKind, Vec<String>>,
    delay: Mutex<Duration>,
    in_flight: Mutex<(usize, usize)>,
}

/// Runs the benchmark: for each delay and each K, a learning run of every kind against the
/// fake, its wall time against the ideal; the figures as lines, or one JSON object with `json`.
pub fn bench_llm_speed(
    data_dir: PathBuf,
    domain: &DomainArg,
    plan: Plan,
    json: bool,
) -> anyhow::Result<()> {
    let config = Config::new(data_dir);
    let rt = pomdp_coder::edge::cli::runtime()?;
    let registry = Arc::new(config.registry());
    let domain = match domain.given() {
        true => domain.resolve(&registry, &config, &rt)?,
        false => registry.builtin("tiger")?,
    };
    let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
    let oracle = read_file(&domain.oracle_path(), "oracle")?;
    let mut episodes = dataset::parse_jsonl(&read_file(&domain.demos_path(), "demos")?)?;
    unexplained(&mut episodes);
    rt.block_on(async {
        let replies = uncovering_replies(&config, &programs, &domain, &oracle, &episodes).await?;
        let fake = Arc::new(Fake {
            replies,
            delay: Mutex::new(Duration::ZERO),
            in_flight: Mutex::new((0, 0)),
        });
        let runs = Runs {
            config: &config,
            registry: &registry,
            programs: &programs,
            domain: &domain,
            episodes: &episodes,
            plan: &plan,
            base_url: serve(fake.clone()).await?,
            fake: &fake,
            json,
        };
        let mut rows = Vec::new();
        for &delay in &plan.delays {
            *fake.delay.lock() = Duration::from_secs_f64(delay);
            for &k in &plan.parallel {
                rows.push(runs.run(delay, k).await?);
            }
        }
        let value = serde_json::json!({
            "domain": domain.name(),
            "endpoint": "a fake chat-completions endpoint on loopback (hand-written replies: mutants of the oracle)",
            "budget": plan.budget,
            "nodes_per_kind": plan.budget + 1,
            "concurrency": plan.concurrency,
            "runs": rows,
        });
        if json {
            print_json(&value);
        } else {
            println!(
                "({}: every kind at once, budget {} ({} nodes a kind), LLM_MAX_CONCURRENT {}; the LLM is a fake endpoint on loopback answering hand-written replies after the delay; ideal = requests × delay ÷ min(kinds × K, concurrency); rounds = a kind's requests ÷ K, rounded up, the least any schedule of K at a time needs)",
                domain.name(),
                plan.budget,
                plan.budget + 1,
                plan.concurrency
            );
        }
        Ok::<_, anyhow::Error>(())
    })
    .context("bench learning --delays")
}

/// The replies the fake serves, per kind: the oracle and its mutants that build and leave
/// something of the kind's data uncovered (at most [`MUTANTS_PER_KIND`]).
async fn uncovering_replies(
    config: &Config,
    programs: &ProgramBuilder,
    domain: &Domain,
    oracle: &str,
    episodes: &[dataset::Episode],
) -> anyhow::Result<HashMap<ModelKind, Vec<String>>> {
    let codec = programs.codec(&domain.api).await?;
    let wire = {
        let mut c = codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
        dataset::encode(&mut c, episodes, &[])?
    };
    let mut replies = HashMap::new();
    for &kind in &domain.spec.kinds {
        let data = KindData::new(kind, dataset::samples(kind, &wire), episodes.to_vec());
        let effort = pomdp_coder::guest::outcomes::Effort {
            paths: config.limits.enumeration_paths,
            samples: domain.samples_for(kind) as u32,
            seed: 0,
        };
        let mut kept = Vec::new();
        let mutants = crate::evidence::literal_mutants(oracle)
            .into_iter()
            .map(|m| m.1);
        for mutant in std::iter::once(oracle.to_string()).chain(mutants) {
            let built = programs.build(&domain.api, &mutant, &[kind]).await?;
            let Ok(program) = built.program else { continue };
            let Ok(scored) = score::score(&program, &codec, &data, effort, 0) else {
                continue;
            };
            if !scored.score.is_complete() {
                kept.push(format!("A guess.\n\n```rust\n{mutant}```\n"));
            }
            if kept.len() == MUTANTS_PER_KIND {
                break;
            }
        }
        if kept.is_empty() {
            return Err(anyhow!(
                "no mutant of {}'s oracle leaves its {kind} data uncovered",
                domain.name()
            ));
        }
        replies.insert(kind, kept);
    }
    Ok(replies)
}

/// What every timed run works with: the domain and its data, the plan, and the fake serving
/// at `base_url`.
struct Runs<'a> {
    config: &'a Config,
    registry: &'a Arc<Registry>,
    programs: &'a Arc<ProgramBuilder>,
    domain: &'a Domain,
    episodes: &'a [dataset::Episode],
    plan: &'a Plan,
    fake: &'a Fake,
    base_url: String,
    json: bool,
}

impl Runs<'_> {
    /// One learning run of every kind with `k` candidates in flight, in a fresh store, against
    /// the fake answering after `delay` seconds: its row of figures (printed too, without
    /// `json`).
    async fn run(&self, delay: f64, k: usize) -> anyhow::Result<serde_json::Value> {
        let (domain, plan, fake) = (self.domain, self.plan, self.fake);
        let kinds = domain.spec.kinds.len();
        *fake.in_flight.lock() = (0, 0);
        let store = Store::open(
            &self
                .config
                .data_dir
                .join(format!("bench-llm-speed-{}", uuid::Uuid::new_v4())),
        )
        .await?;
        let user = store.ensure_user(LOCAL_USER).await?;
        let ds = store
            .create_dataset(&user.id, domain.name(), "demos", self.episodes, "demos")
            .await?;
        let mut llm = LlmConfig::new(&self.base_url, "fake-model");
        llm.max_concurrent = plan.concurrency;
        let client = Arc::new(ChatClient::new(llm)?);
        let learner = Learner::new(
            store.clone(),
            self.programs.clone(),
            self.registry.clone(),
            Some(client),
        );
        let request = RunRequest {
            dataset_id: Some(ds.id.clone()),
            kinds: None,
            proposer: ProposerSpec::Openai,
            budget: Some(plan.budget),
            smoothing: None,
            seed: Some(0),
            continue_from: None,
            record: None,
            floor: None,
            given: None,
            parallel: Some(k),
            max_tokens: None,
            fit: None,
        };
        let run = learner.create_run(&user.id, request).await?;
        let start = Instant::now();
        let summary = learner.drive(&run.id).await?;
        let wall = start.elapsed().as_secs_f64();
        if summary.state != RunState::Succeeded {
            return Err(anyhow!(
                "the run at K = {k} ended {}: {}",
                summary.state,
                summary.error.unwrap_or_default()
            ));
        }
        let exchanges = store.exchanges(&run.id, None).await?;
        let requests = exchanges.len();
        let out = (kinds * k).min(plan.concurrency);
        let ideal = requests as f64 * delay / out as f64;
        // What any schedule of K at a time needs: a kind's requests in rounds of K.
        let mut per_kind: HashMap<&str, usize> = HashMap::new();
        for e in &exchanges {
            *per_kind.entry(e.kind.as_str()).or_default() += 1;
        }
        let rounds = per_kind.values().map(|n| n.div_ceil(k)).max().unwrap_or(0);
        let rounds_ideal = rounds as f64 * delay;
        let peak = fake.in_flight.lock().1;
        if !self.json {
            println!(
                "delay {delay} s, K = {k:>2}: {requests} requests, {peak:>2} in flight at most, {wall:>6.1} s against the ideal {ideal:>6.1} s: efficiency {:.2} (against {rounds} rounds of K: {:.2})",
                ideal / wall,
                rounds_ideal / wall
            );
        }
        Ok(serde_json::json!({
            "delay_s": delay, "parallel": k, "kinds": kinds, "requests": requests,
            "in_flight_bound": out, "peak_in_flight": peak, "wall_s": wall,
            "ideal_s": ideal, "efficiency": ideal / wall,
            "rounds": rounds, "rounds_ideal_s": rounds_ideal,
            "rounds_efficiency": rounds_ideal / wall,
        }))
    }
}

/// Gives the first step of each episode an outcome no model of the data explains whole: the
/// first other next state of the data, and the observation and reward of the first step taken
/// with another action (the oracle included, no model then covers every sample).
fn unexplained(episodes: &mut [dataset::Episode]) {
    let steps: Vec<dataset::Step> = episodes.iter().flatten().cloned().collect();
    for step in episodes.iter_mut().filter_map(|e| e.first_mut()) {
        if let Some(other) = steps.iter().find(|s| s.next_state != step.next_state) {
            step.next_state = other.next_state.clone();
        }
        if let Some(other) = steps.iter().find(|s| s.action != step.action) {
            step.observation = other.observation.clone();
            step.reward = other.reward;
        }
    }
}

/// Serves the fake on a loopback port of its own; its base URL.
async fn serve(fake: Arc<Fake>) -> anyhow::Result<String> {
    let app = axum::Router::new()
        .route("/v1/chat/completions", axum::routing::post(answer))
        .with_state(fake);
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await?;
    let port = listener.local_addr()?.port();
    tokio::spawn(async move {
        let _ = axum::serve(listener, app).await;
    });
    Ok(format!("http://127.0.0.1:{port}/v1"))
}

/// One reply: the asked kind's mutant chosen by the prompt, after the delay.
async fn answer(
    State(fake): State<Arc<Fake>>,
    Json(body): Json<serde_json::Value>,
) -> Json<serde_json::Value> {
    {
        let mut f = fake.in_flight.lock();
        f.0 += 1;
        f.1 = f.1.max(f.0);
    }
    let prompt: String = body["messages"]
        .as_array()
        .map(|m| {
            m.iter()
                .filter_map(|m| m["content"].as_str())
                .collect::<Vec<_>>()
                .join("\n")
        })
        .unwrap_or_default();
    let delay = *fake.delay.lock();
    tokio::time::sleep(delay).await;
    // The rules name the one function the prompt asks for.
    let kind = ModelKind::ALL
        .into_iter()
        .find(|k| prompt.contains(&format!("implement the `{}` function", k.function_name())));
    let text = match kind.and_then(|k| fake.replies.get(&k)) {
        Some(replies) => {
            let mut h = DefaultHasher::new();
            prompt.hash(&mut h);
            replies[(h.finish() % replies.len() as u64) as usize].clone()
        }
        None => "I cannot tell which function is asked for.".to_string(),
    };
    fake.in_flight.lock().0 -= 1;
    let (p, c) = (prompt.len().div_ceil(4), text.len().div_ceil(4));
    Json(serde_json::json!({
        "model": "fake-model",
        "choices": [{"index": 0, "message": {"role": "assistant", "content": text}}],
        "usage": {"prompt_tokens": p, "completion_tokens": c},
    }))
}
