//! `pomdp-coder fit`: a program's probabilities fitted to a dataset by exact maximum likelihood
//! (`app::fit`), the sites, values and likelihoods printed and the fitted source written.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;

use super::{dataset, print_json, read_file, read_program, setup, Effort, ProgramArgs};
use crate::app::fit::program::fit_on_episodes;
use crate::app::fit::FitReport;
use crate::logic::fit::FitSettings;

/// Fit a program's probabilities to a dataset (EM over its enumerated choice paths).
#[derive(Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub target: ProgramArgs,
    /// The dataset (JSON lines of episodes with their states); the domain's demos.jsonl by
    /// default.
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
    /// Where to write the fitted source (default: printed after the report).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// A fitted probability stays inside [ε, 1 − ε].
    #[arg(long, default_value_t = FitSettings::default().epsilon)]
    pub epsilon: f64,
    /// EM stops when no probability moves by more than this.
    #[arg(long, default_value_t = FitSettings::default().tolerance)]
    pub tolerance: f64,
    #[arg(long = "max-iterations", default_value_t = FitSettings::default().max_iterations)]
    pub max_iterations: usize,
    /// Print `{fit, source, coverage}` as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `fit`.
pub fn run(args: FitArgs) -> anyhow::Result<()> {
    let FitArgs {
        target: ProgramArgs {
            domain,
            kind,
            program,
        },
        dataset: dataset_path,
        data_dir,
        out,
        epsilon,
        tolerance,
        max_iterations,
        json,
    } = args;
    let settings = FitSettings {
        epsilon,
        tolerance,
        max_iterations,
    }
    .checked()
    .map_err(|(field, message)| anyhow!("--{}: {message}", field.replace('_', "-")))?;
    let s = setup(data_dir, &domain)?;
    let (source, _) = read_program(&s.domain, &program, &[kind])?;
    let dataset_path = dataset_path.unwrap_or_else(|| s.domain.demos_path());
    let text = read_file(&dataset_path, "dataset")?;
    let episodes =
        dataset::parse_jsonl(&text).map_err(|e| anyhow!("{}: {e}", dataset_path.display()))?;
    let effort = Effort {
        paths: s.config.limits.enumeration_paths,
        samples: s.domain.samples_for(kind) as u32,
        seed: 0,
    };
    let answer =
        s.rt.block_on(fit_on_episodes(
            &s.programs,
            &s.domain,
            kind,
            source,
            episodes,
            settings,
            effort,
        ))
        .map_err(|e| anyhow!("{}: {e}", program.display()))?;
    if let Some(path) = &out {
        std::fs::write(path, &answer.fitted.source)
            .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
    }
    if json {
        print_json(&serde_json::json!({
            "fit": answer.fitted.report,
            "source": answer.fitted.source,
            "coverage": answer.coverage,
        }));
        return Ok(());
    }
    print_report(&answer.fitted.report);
    match &out {
        Some(path) => println!("fitted source written to {}", path.display()),
        None => println!("---- fitted source ----\n{}", answer.fitted.source),
    }
    Ok(())
}

fn print_report(report: &FitReport) {
    match &report.reason {
        Some(reason) => println!("not fitted: {reason}"),
        None => println!(
            "fitted {} site(s) of {} in {} EM iteration(s){}",
            report.sites.iter().filter(|s| s.old != s.new).count(),
            report.sites.len(),
            report.iterations,
            if report.converged {
                ""
            } else {
                " (not converged)"
            }
        ),
    }
    for line in report.site_lines() {
        println!("  {line}");
    }
    for u in &report.unfittable {
        println!("  line {}: not fittable: {}", u.line, u.reason);
    }
    let halves = [
        ("train", &report.train_log_likelihood, report.train_samples),
        ("held-out", &report.test_log_likelihood, report.test_samples),
    ];
    for (name, ll, n) in halves {
        if let Some(ll) = ll {
            println!(
                "  {name} log-likelihood ({n} samples): {:.4} -> {:.4}",
                ll.before, ll.after
            );
        }
    }
    if report.uncovered_train + report.uncovered_test > 0 {
        println!(
            "  uncovered samples (left out): {} train, {} held-out",
            report.uncovered_train, report.uncovered_test
        );
    }
}
