//! `pomdp-coder coverage`: a program's coverage of a dataset, with its uncovered samples.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;

use super::{
    dataset, print_json, read_file, read_program, setup, CoverageAnswer, Effort, Outcome,
    ProgramArgs,
};

/// Score a program's coverage of a dataset.
#[derive(Args)]
pub struct CoverageArgs {
    #[command(flatten)]
    pub target: ProgramArgs,
    /// The dataset (JSON lines of episodes); the domain's demos.jsonl by default.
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
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long)]
    pub json: bool,
}

/// Runs `coverage`.
pub fn run(args: CoverageArgs) -> anyhow::Result<()> {
    let CoverageArgs {
        target: ProgramArgs {
            domain,
            kind,
            program,
        },
        dataset: dataset_path,
        data_dir,
        seed,
        json,
    } = args;
    let s = setup(data_dir, &domain)?;
    let (source, reading) = read_program(&s.domain, &program, &[kind])?;
    let dataset_path = dataset_path.unwrap_or_else(|| s.domain.demos_path());
    let text = read_file(&dataset_path, "dataset")?;
    let episodes =
        dataset::parse_jsonl(&text).map_err(|e| anyhow!("{}: {e}", dataset_path.display()))?;
    let codec = s.rt.block_on(s.programs.codec(&s.domain.api))?;
    let mut codec = codec.instantiate(seed).map_err(|e| anyhow!("{e}"))?;
    let lines = line_numbers(&text);
    let wire = dataset::encode(&mut codec, &episodes, &lines)
        .map_err(|e| anyhow!("{}: {e}", dataset_path.display()))?;
    let built =
        s.rt.block_on(s.programs.build(&s.domain.api, &source, &[kind]))?;
    let effort = Effort {
        paths: s.config.limits.enumeration_paths,
        samples: s.domain.samples_for(kind) as u32,
        seed,
    };
    let answer = CoverageAnswer {
        reading,
        ..CoverageAnswer::of_build(&built.program, kind, &wire, &episodes, &mut codec, effort)
    };
    if json {
        print_json(&serde_json::to_value(&answer)?);
    } else {
        print_coverage(&answer);
    }
    Ok(())
}

/// The line number of each non-blank line, in order (episode i is on `lines[i]`).
fn line_numbers(text: &str) -> Vec<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, _)| i + 1)
        .collect()
}

fn print_coverage(answer: &CoverageAnswer) {
    if answer.outcome != Outcome::Ok {
        println!("outcome: {}\n{}", answer.outcome, answer.diagnostics);
        return;
    }
    let pct = |v: Option<f64>| {
        v.map(|c| format!("{:.1}%", 100.0 * c))
            .unwrap_or_else(|| "-".into())
    };
    println!(
        "coverage {} (train {}, test {}) over {} samples, {} ({} distinct conditions)",
        pct(answer.coverage),
        pct(answer.train_coverage),
        pct(answer.test_coverage),
        answer.samples,
        if answer.exact { "exact" } else { "sampled" },
        answer.conditions,
    );
    for u in answer.uncovered.iter().take(10) {
        let model: Vec<String> = u
            .model_outcomes
            .iter()
            .map(|o| format!("{} ({:.3})", o.outcome, o.probability))
            .collect();
        println!(
            "  uncovered: episode {} step {}: {} -> {} (model: {})",
            u.episode,
            u.step,
            u.condition,
            u.outcome,
            model.join(", ")
        );
    }
}
