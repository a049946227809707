//! `pomdp-coder demos`: demonstrations recorded in the domain's simulated world.

use std::path::PathBuf;

use anyhow::{anyhow, Context};
use clap::Args;

use super::{setup, DataDir, DomainArg};

/// Record demonstrations in the domain's simulated world (prints JSON lines).
#[derive(Args)]
pub struct DemosArgs {
    #[command(flatten)]
    pub domain: DomainArg,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long, default_value_t = crate::domain::demos::EPISODES)]
    pub episodes: usize,
    /// Who demonstrates: `expert` (the domain's `expert.rs`; the default where it ships
    /// one), `planner` (the domain's planner acting on the true state; the default
    /// otherwise) or `random`.
    #[arg(long)]
    pub policy: Option<String>,
    /// The share of steps on which a random action replaces the demonstrator's (default:
    /// the domain's `[demos] epsilon`, else 0.1).
    #[arg(long)]
    pub epsilon: Option<f64>,
    /// Write to this file instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print only what the agent saw: each step's `{action, observation, reward, done}`,
    /// without its states (an observation-only dataset, scored by `evidence`).
    #[arg(long)]
    pub observation_only: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// Runs `demos`.
pub fn run(args: DemosArgs) -> anyhow::Result<()> {
    let DemosArgs {
        domain,
        seed,
        episodes,
        policy,
        epsilon,
        out,
        observation_only,
        dir,
    } = args;
    let data_dir = dir.data;
    use crate::domain::demos::{Policy, Recording};
    let policy = match policy.as_deref() {
        None => None,
        Some(name) => Some(
            Policy::parse(name)
                .ok_or_else(|| anyhow!("unknown policy `{name}` (planner, expert or random)"))?,
        ),
    };
    let s = setup(data_dir, &domain)?;
    let recording = Recording::resolve(&s.domain, policy, epsilon, episodes, seed)?;
    let recorded = s.rt.block_on(crate::domain::demos::record(
        &s.programs,
        s.domain.clone(),
        recording,
        None,
    ))?;
    let mut text = String::new();
    for episode in &recorded {
        let line = if observation_only {
            let seen: Vec<_> = episode
                .iter()
                .map(crate::domain::observed::ObservedStep::seen)
                .collect();
            serde_json::to_string(&seen)?
        } else {
            serde_json::to_string(episode)?
        };
        text.push_str(&line);
        text.push('\n');
    }
    match out {
        Some(path) => std::fs::write(&path, text)
            .with_context(|| format!("cannot write {}", path.display()))?,
        None => print!("{text}"),
    }
    Ok(())
}
