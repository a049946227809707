//! `pomdp-coder evidence`: the exact evidence of a model set over episodes the agent saw without
//! their states (`app::evidence`), per episode and per step, with the first step it cannot
//! explain.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;

use super::{print_json, read_file, setup, DomainArg, ModelKind};
use crate::app::evidence::{ask, AskError, EvidenceQuestion, Sent};
use crate::domain::observed;
use crate::logic::evidence::EvidenceSettings;

/// The evidence of a model set over observation-only episodes.
#[derive(Args)]
pub struct EvidenceArgs {
    #[command(flatten)]
    pub domain: DomainArg,
    /// A program defining the four model functions (the domain's `oracle.rs` by default).
    #[arg(long)]
    pub program: Option<PathBuf>,
    /// A program for the initial model, in place of `--program`'s.
    #[arg(long)]
    pub initial: Option<PathBuf>,
    /// A program for the transition model, in place of `--program`'s.
    #[arg(long)]
    pub transition: Option<PathBuf>,
    /// A program for the observation model, in place of `--program`'s.
    #[arg(long)]
    pub observation: Option<PathBuf>,
    /// A program for the reward model, in place of `--program`'s.
    #[arg(long)]
    pub reward: Option<PathBuf>,
    /// The episodes (JSON lines of steps `{action, observation, reward, done}`; a step's `state`
    /// and `next_state`, if there, are not read); the domain's demos.jsonl by default.
    #[arg(long = "dataset", value_name = "FILE")]
    pub dataset: Option<PathBuf>,
    /// The data folder (caches).
    #[arg(
        long = "data",
        alias = "data-dir",
        env = "POMDP_CODER_DATA",
        default_value = "./data",
        value_parser = super::data_folder
    )]
    pub data_dir: PathBuf,
    /// The most states a belief keeps; past it the figures are lower bounds.
    #[arg(long, default_value_t = EvidenceSettings::default().beam)]
    pub beam: usize,
    /// The probability a step the models cannot explain counts (off: it counts 0, and the
    /// evidence is −∞ from there).
    #[arg(long)]
    pub floor: Option<f64>,
    /// Particles of the estimate made where a kind does not enumerate (a continuous draw, or
    /// more choice paths than the enumeration's bound).
    #[arg(long, default_value_t = EvidenceSettings::default().particles)]
    pub particles: usize,
    #[arg(long)]
    pub json: bool,
}

/// Runs `evidence`.
pub fn run(args: EvidenceArgs) -> anyhow::Result<()> {
    let settings = EvidenceSettings::checked(Some(args.beam), args.floor, Some(args.particles))
        .map_err(|(setting, message)| anyhow!("--{setting} {message}"))?;
    let s = setup(args.data_dir.clone(), &args.domain)?;
    let sent = |path: &PathBuf| -> anyhow::Result<Sent> {
        Ok(Sent {
            text: read_file(path, "program")?,
            label: path.display().to_string(),
        })
    };
    let mut kinds = Vec::new();
    for (kind, path) in [
        (ModelKind::Initial, &args.initial),
        (ModelKind::Transition, &args.transition),
        (ModelKind::Observation, &args.observation),
        (ModelKind::Reward, &args.reward),
    ] {
        if let Some(path) = path {
            kinds.push((kind, sent(path)?));
        }
    }
    let dataset_path = args
        .dataset
        .clone()
        .unwrap_or_else(|| s.domain.demos_path());
    let text = read_file(&dataset_path, "dataset")?;
    let (episodes, lines) =
        observed::parse_jsonl(&text).map_err(|e| anyhow!("{}: {e}", dataset_path.display()))?;
    let question = EvidenceQuestion {
        source: args.program.as_ref().map(sent).transpose()?,
        kinds,
        episodes,
        lines,
        settings,
    };
    let asked =
        s.rt.block_on(ask(&s.programs, &s.domain, "", question, None))
            .map_err(|e| match e {
                AskError::Episodes(e) => anyhow!("{}: {e}", dataset_path.display()),
                other => anyhow!("{other}"),
            })?;
    for (label, change) in &asked.reading {
        eprintln!("{label}: read as a reply is: {change}");
    }
    let answer = asked.answer;
    if args.json {
        print_json(&serde_json::to_value(&answer)?);
        return Ok(());
    }
    let figure = |v: Option<f64>| v.map_or_else(|| "-inf".to_string(), |v| format!("{v:.4}"));
    println!(
        "log-evidence {} over {} steps of {} episodes (train {}, test {}); mean predictive {:.4}; {}",
        figure(answer.log_evidence),
        answer.steps,
        answer.episodes.len(),
        figure(answer.train_log_evidence),
        figure(answer.test_log_evidence),
        answer.mean_predictive,
        match (answer.exact, answer.standard_error) {
            (true, _) => "exact".to_string(),
            (false, Some(se)) => format!(
                "{} of the episodes estimated by {} particles (a kind does not enumerate there): standard error {se:.4}",
                answer.estimated_episodes, answer.particles
            ),
            (false, None) => format!(
                "a lower bound (the beam of {} dropped {:.3e} of the belief's mass)",
                answer.beam, answer.dropped_mass
            ),
        }
    );
    for e in &answer.episodes {
        let unexplained = e.first_unexplained.as_ref().map_or(String::new(), |u| {
            format!(
                "; first unexplained: step {} ({} -> {}, reward {}, done {})",
                u.step, u.action, u.observation, u.reward, u.done
            )
        });
        println!(
            "episode {} ({:?}): {}{unexplained}",
            e.episode,
            e.split,
            figure(e.log_evidence)
        );
    }
    println!("{:.3} s", answer.seconds);
    Ok(())
}
