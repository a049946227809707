//! `pomdp-coder-bench learning`: one refinement step without the LLM's latency (render the
//! prompt, read the reply, validate, compile cold, score, store), timed step by step.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context};
use guest_sdk::ModelKind;

use pomdp_coder::app::learn::prompts::Prompts;
use pomdp_coder::app::learn::score::{self, KindData, Scored};
use pomdp_coder::domain::dataset;
use pomdp_coder::domain::Domain;
use pomdp_coder::edge::cli::{print_json, read_file, DomainArg};
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::builder::ProgramBuilder;
use pomdp_coder::guest::outcomes::Effort;
use pomdp_coder::guest::sandbox::Program;
use pomdp_coder::guest::source::reply::{Api, Proposal};
use pomdp_coder::llm::Message;
use pomdp_coder::store::learning::{ExchangeRow, NewRun, NodeRow};
use pomdp_coder::store::users::LOCAL_USER;
use pomdp_coder::store::Store;

/// `pomdp-coder-bench learning`: the steps of one refinement of a domain's model (Tiger's
/// observation model by default), the LLM's answer given (render the prompt, parse the reply,
/// validate and compile cold, score on the demos, store the exchange and the node), `steps`
/// times with distinct candidates. The parent and the candidates are the domain's oracle (the
/// candidates each with a distinct comment, so that each compiles cold).
pub fn bench_learning(
    data_dir: PathBuf,
    domain: &DomainArg,
    kind: Option<ModelKind>,
    steps: usize,
    json: bool,
) -> anyhow::Result<()> {
    let config = Config::new(data_dir);
    let rt = pomdp_coder::edge::cli::runtime()?;
    let registry = config.registry();
    let domain = match domain.given() {
        true => domain.resolve(&registry, &config, &rt)?,
        false => registry.builtin("tiger")?,
    };
    let programs = ProgramBuilder::new(&config.guest())?;
    let kind = kind.unwrap_or(if domain.spec.kinds.contains(&ModelKind::Observation) {
        ModelKind::Observation
    } else {
        domain.spec.kinds[0]
    });
    let oracle = read_file(&domain.oracle_path(), "oracle")?;
    let episodes = dataset::parse_jsonl(&read_file(&domain.demos_path(), "demos")?)?;
    rt.block_on(async {
        let bench =
            Refinement::prepare(&config, &programs, &domain, kind, &oracle, &episodes, steps)
                .await?;
        let mut totals = Vec::new();
        let mut stages: [Vec<Duration>; 5] = Default::default();
        for i in 0..steps {
            let start = Instant::now();
            let times = bench.step(i).await?;
            totals.push(start.elapsed());
            for (s, t) in stages.iter_mut().zip(times) {
                s.push(t);
            }
        }
        report(&domain, kind, steps, &totals, &stages, json);
        Ok::<_, anyhow::Error>(())
    })
    .context("bench learning")
}

/// What every refinement step of the benchmark works with: the stored run its exchanges and
/// nodes go to, the parent (the oracle) and its score, the data it is scored on.
struct Refinement<'a> {
    store: Store,
    run_id: String,
    programs: &'a ProgramBuilder,
    domain: &'a Domain,
    kind: ModelKind,
    oracle: &'a str,
    codec: Arc<Program>,
    data: KindData,
    effort: Effort,
    parent_scored: Scored,
    api: Api,
    /// Makes this run's candidates distinct, so that each compiles cold.
    nonce: u128,
}

impl<'a> Refinement<'a> {
    /// Stores the demonstrations and a run of `steps` refinements in the benchmark's own store,
    /// and scores the parent.
    async fn prepare(
        config: &Config,
        programs: &'a ProgramBuilder,
        domain: &'a Domain,
        kind: ModelKind,
        oracle: &'a str,
        episodes: &[dataset::Episode],
        steps: usize,
    ) -> anyhow::Result<Refinement<'a>> {
        let store = Store::open(&config.data_dir.join("bench-learning")).await?;
        let user = store.ensure_user(LOCAL_USER).await?;
        let ds = store
            .create_dataset(&user.id, domain.name(), "bench", episodes, "demos")
            .await?;
        let settings = serde_json::from_value(
            serde_json::json!({"budget": steps, "smoothing": 25.0, "seed": 0, "proposer": "tabular", "refines": true}),
        )?;
        let run = store
            .create_run(NewRun {
                user_id: &user.id,
                dataset_id: &ds.id,
                episodes: episodes.len() as i64,
                domain: domain.name(),
                kinds: &[pomdp_coder::logic::tree::Target::Kind(kind)],
                proposer: "bench",
                proposer_label: "bench",
                settings: &settings,
                max_active: None,
            })
            .await?;
        let codec = programs.codec(&domain.api).await?;
        let wire = {
            let mut c = codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
            dataset::encode(&mut c, episodes, &[])?
        };
        let data = KindData::new(kind, dataset::samples(kind, &wire), episodes.to_vec());
        let effort = Effort {
            paths: config.limits.enumeration_paths,
            samples: domain.samples_for(kind) as u32,
            seed: 0,
        };
        let built = programs.build(&domain.api, oracle, &[kind]).await?;
        let parent_program = built.program.map_err(|f| anyhow!("{}", f.diagnostics()))?;
        let parent_scored = score::score(&parent_program, &codec, &data, effort, 0)?;
        let nonce = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        Ok(Refinement {
            store,
            run_id: run.id,
            programs,
            domain,
            kind,
            oracle,
            codec,
            data,
            effort,
            parent_scored,
            api: Api::of(&domain.api.source),
            nonce,
        })
    }

    /// Refinement step `i`: the times of its stages (render the prompt, parse the reply,
    /// validate and compile cold, score, store).
    async fn step(&self, i: usize) -> anyhow::Result<[Duration; 5]> {
        let (domain, kind, oracle, nonce) = (self.domain, self.kind, self.oracle, self.nonce);
        let start = Instant::now();
        let prompts = Prompts::new(domain, pomdp_coder::logic::tree::Target::Kind(kind));
        let messages = prompts.refine(oracle, &self.parent_scored.counterexamples);
        let t_render = start.elapsed();
        let reply = format!(
            "The model, as the data shows it.\n\n```rust\n// candidate {nonce}-{i}\n{oracle}```\n"
        );
        let t0 = Instant::now();
        let proposal = pomdp_coder::guest::source::reply::read(&reply, kind, &self.api)
            .proposal
            .map_err(|e| anyhow!("{e}"))?;
        let t_parse = t0.elapsed();
        let t0 = Instant::now();
        let built = self
            .programs
            .build(&domain.api, &proposal.source, &[kind])
            .await?;
        if built.source != "compiled" {
            return Err(anyhow!(
                "the candidate was not compiled cold ({})",
                built.source
            ));
        }
        let program = built.program.map_err(|f| anyhow!("{}", f.diagnostics()))?;
        let t_compile = t0.elapsed();
        let t0 = Instant::now();
        let scored = score::score(&program, &self.codec, &self.data, self.effort, i as u64)?;
        let t_score = t0.elapsed();
        let t0 = Instant::now();
        self.store_step(i, &messages, reply, &proposal, &scored)
            .await?;
        let t_store = t0.elapsed();
        Ok([t_render, t_parse, t_compile, t_score, t_store])
    }

    /// Stores step `i`'s exchange and its node, as a learning run does.
    async fn store_step(
        &self,
        i: usize,
        messages: &[Message],
        reply: String,
        proposal: &Proposal,
        scored: &Scored,
    ) -> anyhow::Result<()> {
        let kind = self.kind;
        self.store
            .put_exchange(&ExchangeRow {
                run_id: self.run_id.clone(),
                kind: kind.name().into(),
                sequence: i as i64,
                attempt: 0,
                purpose: pomdp_coder::logic::tree::Purpose::Refine,
                prompt: serde_json::to_string(messages)?,
                response: Some(reply),
                error: None,
                proposer: "bench".into(),
                model: "bench".into(),
                prompt_tokens: None,
                completion_tokens: None,
                latency_ms: 0,
                created_at: String::new(),
                reading: Default::default(),
            })
            .await?;
        self.store
            .insert_node(
                &NodeRow {
                    run_id: self.run_id.clone(),
                    kind: kind.name().into(),
                    sequence: i as i64,
                    parent: None,
                    source: Some(proposal.source.clone()),
                    explanation: proposal.explanation.clone(),
                    outcome: pomdp_coder::guest::builder::Outcome::Ok,
                    diagnostics: String::new(),
                    coverage: scored.score.coverage,
                    train_coverage: scored.score.train_coverage,
                    test_coverage: scored.score.test_coverage,
                    test_log_likelihood: scored.score.test_log_likelihood,
                    exact: scored.exact,
                    alpha: 26.0,
                    beta: 1.0,
                    counterexamples: serde_json::to_string(&scored.counterexamples)?,
                    attempts: 1,
                    carried: false,
                    created_at: String::new(),
                    reading: Default::default(),
                    fit: None,
                },
                None,
            )
            .await?;
        Ok(())
    }
}

/// Prints the median and longest step and each stage's median (one JSON object with `json`).
fn report(
    domain: &Domain,
    kind: ModelKind,
    steps: usize,
    totals: &[Duration],
    stages: &[Vec<Duration>; 5],
    json: bool,
) {
    let ms = |d: Duration| d.as_secs_f64() * 1000.0;
    let median = |v: &[Duration]| {
        let mut v = v.to_vec();
        v.sort();
        v.get(v.len() / 2).copied().unwrap_or_default()
    };
    let names = [
        "render_prompt",
        "parse_reply",
        "validate_compile_cold",
        "score",
        "store",
    ];
    let mut stage_json = serde_json::Map::new();
    for (name, s) in names.iter().zip(stages) {
        stage_json.insert(format!("{name}_ms"), serde_json::json!(ms(median(s))));
    }
    let value = serde_json::json!({
        "steps": steps,
        "median_ms": ms(median(totals)),
        "max_ms": ms(totals.iter().copied().max().unwrap_or_default()),
        "stages_median": stage_json,
        "target_ms": 2000.0,
    });
    if json {
        print_json(&value);
    } else {
        println!(
            "one refinement step ({} {kind}, cold compile, LLM latency excluded): median {:.0} ms, max {:.0} ms over {steps} steps (target < 2000 ms)",
            domain.name(),
            ms(median(totals)),
            ms(totals.iter().copied().max().unwrap_or_default())
        );
        for (name, s) in names.iter().zip(stages) {
            println!("  {name}: {:.2} ms (median)", ms(median(s)));
        }
    }
}
