//! `pomdp-coder tree`: a learning run's candidate trees, as text or JSON.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::anyhow;
use clap::Args;

use super::print_json;
use crate::app::learn::views::NodeView;
use crate::app::learn::RunState;
use crate::edge::config::Config;
use crate::guest::builder::ProgramBuilder;
use crate::store::users::LOCAL_USER;

use super::learn::{learner, pct};

/// `pomdp-coder tree`.
#[derive(Args)]
pub struct TreeArgs {
    /// The run's id.
    #[arg(value_name = "RUN_ID", required_unless_present = "run")]
    run_id: Option<String>,
    /// The run's id (same as the positional argument).
    #[arg(long)]
    run: Option<String>,
    /// Print the nodes as JSON.
    #[arg(long)]
    json: bool,
    /// The data folder.
    #[arg(
        long = "data",
        alias = "data-dir",
        env = "POMDP_CODER_DATA",
        default_value = "./data"
    )]
    data: PathBuf,
}

/// Runs `tree`.
/// Runs `tree`.
pub fn run(args: TreeArgs) -> anyhow::Result<()> {
    let run_id = args
        .run
        .or(args.run_id)
        .ok_or_else(|| anyhow!("name the run: pomdp-coder tree RUN_ID"))?;
    let rt = super::runtime()?;
    rt.block_on(async {
        // The data folder's SQLite file, or the PostgreSQL database POMDP_CODER_DATABASE_URL names.
        let config = Config::new(args.data.clone());
        let store = config.open_store().await?;
        let user = store.ensure_user(LOCAL_USER).await?;
        let registry = Arc::new(config.registry());
        let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
        let learner = learner(store.clone(), &registry, &programs)?;
        let summary = learner
            .status(&user.id, &run_id)
            .await?
            .ok_or_else(|| anyhow!("no learning run {run_id} in {}", args.data.display()))?;
        let nodes = learner.nodes(&user.id, &run_id).await?.unwrap_or_default();
        if args.json {
            print_json(&serde_json::json!({ "run": summary, "nodes": nodes }));
            return Ok(());
        }
        println!(
            "run {} {} ({}), domain {}",
            summary.id,
            RunState::as_str(summary.state),
            summary.proposer_label,
            summary.domain
        );
        for (kind, k) in &summary.kinds {
            println!(
                "{kind}: {}{}",
                RunState::as_str(k.state),
                k.best_node
                    .map(|b| format!(", best node {b}"))
                    .unwrap_or_default()
            );
            let kind_nodes: Vec<&NodeView> =
                nodes.iter().filter(|n| n.kind == kind.name()).collect();
            print_subtree(&kind_nodes, None, 1, k.best_node);
        }
        Ok(())
    })
}

/// A state's name, as the API spells it.
fn print_subtree(nodes: &[&NodeView], parent: Option<i64>, depth: usize, best: Option<usize>) {
    for n in nodes.iter().filter(|n| n.parent == parent) {
        let explanation = n
            .explanation
            .lines()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("")
            .trim();
        let mut explanation: String = explanation.chars().take(80).collect();
        if explanation.is_empty() && n.outcome != crate::guest::builder::Outcome::Ok {
            explanation = n.diagnostics.lines().next().unwrap_or("").to_string();
        }
        println!(
            "{}#{} {}parent {}: {}, coverage {} (train {}, test {}), Beta({:.1}, {:.1}), {} exchanges  {}",
            "  ".repeat(depth),
            n.sequence,
            if best == Some(n.sequence as usize) { "[best] " } else { "" },
            n.parent.map(|p| format!("#{p}")).unwrap_or_else(|| "-".into()),
            n.outcome,
            pct(n.coverage),
            pct(n.train_coverage),
            pct(n.test_coverage),
            n.alpha,
            n.beta,
            n.attempts,
            explanation
        );
        for change in &n.reading {
            println!("{}    read: {change}", "  ".repeat(depth));
        }
        print_subtree(nodes, Some(n.sequence), depth + 1, best);
    }
}
