//! Use cases over a built program: its coverage of a dataset, its outcome distribution for one
//! condition, both as the JSON the command line and the HTTP API print.
//!
//! These functions are blocking (they run guests); async callers wrap them in `spawn_blocking`.

use guest_sdk::ModelKind;
use serde_json::{json, Value};

use crate::coverage::{self, CoverageReport, Distribution};
use crate::dataset::{self, Episode, WireStep};
use crate::programs::ProgramFailure;
use crate::sandbox::{ConditionRunner, GuestInstance, Program, RunFailure};

/// How hard to look at each condition.
#[derive(Clone, Copy, Debug)]
pub struct Effort {
    /// Most choice paths enumerated per condition before falling back to sampling.
    pub paths: usize,
    /// Samples drawn per condition when sampling.
    pub samples: u32,
    pub seed: u64,
}

/// The outcome distribution of `program` (kind `kind`) for one encoded condition.
pub fn distribution(
    instance: &mut GuestInstance,
    kind: ModelKind,
    condition: &[u8],
    effort: Effort,
) -> Result<Distribution, RunFailure> {
    let mut runner = ConditionRunner {
        instance,
        op: kind.op(),
        condition,
        max_alternatives: effort.paths,
    };
    coverage::outcome_distribution(&mut runner, effort.paths, effort.samples)
}

/// The coverage of `program` (kind `kind`) over encoded episodes.
pub fn coverage(
    program: &Program,
    kind: ModelKind,
    episodes: &[Vec<WireStep>],
    effort: Effort,
) -> Result<CoverageReport, RunFailure> {
    let samples = dataset::samples(kind, episodes);
    let mut instance = program.instantiate(effort.seed)?;
    coverage::score(
        &samples,
        |condition| distribution(&mut instance, kind, condition, effort),
        5,
    )
}

/// A coverage report as JSON, with the uncovered samples shown in the dataset's own JSON and
/// the model's outcomes decoded by `codec`.
pub fn coverage_json(
    kind: ModelKind,
    report: &CoverageReport,
    episodes: &[Episode],
    codec: &mut GuestInstance,
) -> Value {
    let uncovered: Vec<Value> = report
        .uncovered
        .iter()
        .map(|u| {
            let (condition, outcome) = dataset::sample_json(kind, episodes, &u.sample);
            let model_outcomes: Vec<Value> = u
                .model_outcomes
                .iter()
                .map(|(bytes, p)| {
                    let value = dataset::to_json(codec, dataset::outcome_type(kind), bytes)
                        .unwrap_or(Value::Null);
                    json!({"outcome": value, "probability": p})
                })
                .collect();
            json!({
                "episode": u.sample.episode,
                "step": u.sample.step,
                "split": u.sample.split,
                "condition": condition,
                "outcome": outcome,
                "model_outcomes": model_outcomes,
            })
        })
        .collect();
    json!({
        "outcome": "ok",
        "kind": kind,
        "coverage": report.coverage,
        "train_coverage": report.train_coverage,
        "test_coverage": report.test_coverage,
        "samples": report.samples,
        "train_samples": report.train_samples,
        "test_samples": report.test_samples,
        "conditions": report.conditions,
        "exact": report.exact,
        "log_likelihood": report.log_likelihood,
        "uncovered": uncovered,
        "diagnostics": "",
    })
}

/// The coverage report of a build's result on encoded episodes, as JSON: the coverage with its
/// counterexamples (in the dataset's JSON, decoded by `codec`), or the failure (at build time or
/// while running) with its diagnostics.
pub fn report_json(
    built: &Result<std::sync::Arc<Program>, ProgramFailure>,
    kind: ModelKind,
    wire: &[Vec<WireStep>],
    episodes: &[Episode],
    codec: &mut GuestInstance,
    effort: Effort,
) -> Value {
    match built {
        Err(failure) => failure_json(kind, failure.outcome(), &failure.diagnostics()),
        Ok(program) => match coverage(program, kind, wire, effort) {
            Ok(report) => coverage_json(kind, &report, episodes, codec),
            Err(failure) => failure_json(kind, failure.outcome(), &failure.to_string()),
        },
    }
}

/// The JSON of a failed program (rejected, not compiled, or failed while running).
pub fn failure_json(kind: ModelKind, outcome: &str, diagnostics: &str) -> Value {
    json!({
        "outcome": outcome,
        "kind": kind,
        "coverage": null,
        "train_coverage": null,
        "test_coverage": null,
        "samples": 0,
        "exact": false,
        "uncovered": [],
        "diagnostics": diagnostics,
    })
}

/// A distribution as JSON: `{exact, outcomes: [{outcome, probability} | {outcome, count}]}`.
pub fn distribution_json(kind: ModelKind, d: &Distribution, codec: &mut GuestInstance) -> Value {
    let mut decode = |bytes: &[u8]| {
        dataset::to_json(codec, dataset::outcome_type(kind), bytes).unwrap_or(Value::Null)
    };
    match d {
        Distribution::Exact { paths, .. } => {
            let outcomes: Vec<Value> = d
                .ranked()
                .iter()
                .map(|(o, p)| json!({"outcome": decode(o), "probability": p}))
                .collect();
            json!({"exact": true, "method": "enumeration", "paths": paths, "outcomes": outcomes})
        }
        Distribution::Sampled {
            counts,
            samples,
            reason,
        } => {
            let mut ranked: Vec<(&Vec<u8>, &u32)> = counts.iter().collect();
            ranked.sort_by(|a, b| b.1.cmp(a.1).then_with(|| a.0.cmp(b.0)));
            let outcomes: Vec<Value> = ranked
                .iter()
                .map(|(o, c)| json!({"outcome": decode(o), "count": c}))
                .collect();
            json!({"exact": false, "method": "sampling", "samples": samples, "reason": reason, "outcomes": outcomes})
        }
    }
}
