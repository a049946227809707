//! Use cases over a built program: its coverage of a dataset ([`CoverageAnswer`]) and its outcome
//! distribution for one condition ([`DistributionAnswer`]), typed, for the command line and the
//! HTTP API alike.
//!
//! These functions are blocking (they run guests); async callers run them on the sandbox pool (`guest::pool`).

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use crate::app::fit::report::FitReport;
use crate::domain::dataset::{self, Episode, WireStep};
use crate::guest::builder::{Outcome, ProgramFailure};
use crate::guest::outcomes::{distribution, Effort};
use crate::guest::sandbox::{GuestInstance, Program, RunFailure};
use crate::guest::source::reply::{self, Change, ReplyProblem};
use crate::logic::coverage::{self, CoverageReport, Distribution, Split};
use crate::logic::schema::ModelKindSchema;

/// Submitted source read as an LLM's reply is (the one reading of untrusted source, whatever
/// its entry): the source to validate and what reading changed, or why it is not a program of
/// `kinds`, against the text of the domain's `api.rs` (a registration's is not a domain yet).
/// Blocking (it parses on the validator's large-stack thread).
pub fn read_submitted(
    api_source: &str,
    source: &str,
    kinds: &[ModelKind],
) -> Result<(String, Vec<Change>), ReplyProblem> {
    let api = reply::Api::of(api_source);
    let reading = reply::read_program(source, kinds, &api);
    reading.proposal.map(|p| (p.source, reading.changes))
}

/// Why a submitted source that does not read as a program of `kinds` was refused, in words.
pub fn unreadable(kinds: &[ModelKind], problem: &ReplyProblem) -> String {
    let names: Vec<String> = kinds
        .iter()
        .map(|k| format!("`{}`", k.function_name()))
        .collect();
    match problem {
        ReplyProblem::NoCode | ReplyProblem::Refusal(_) => format!(
            "the source holds no Rust items (it must define {})",
            names.join(", ")
        ),
        ReplyProblem::WrongFunction(_) => match kinds {
            [kind] => format!(
                "the source does not define `{}`, the function of a {kind} program: `{}`",
                kind.function_name(),
                kind.signature()
            ),
            _ => format!("the source does not define {}", names.join(", ")),
        },
    }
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

/// One sample a program does not cover, shown in the dataset's own JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct UncoveredSample {
    pub episode: usize,
    pub step: usize,
    #[schema(value_type = SplitSchema)]
    pub split: Split,
    /// The condition, in the domain's JSON (`{}`, `{state, action}`, `{next_state, action}` or
    /// `{state, action, next_state}`).
    #[schema(value_type = Object)]
    pub condition: Value,
    /// The outcome the dataset has.
    #[schema(value_type = Value)]
    pub outcome: Value,
    /// The program's own most likely outcomes for the condition.
    pub model_outcomes: Vec<WeightedOutcome>,
}

/// The half of the demonstrations a sample is in (the first half is the test split).
#[derive(ToSchema)]
#[schema(as = Split)]
#[serde(rename_all = "lowercase")]
#[allow(dead_code)]
pub(crate) enum SplitSchema {
    Train,
    Test,
}

/// An outcome with its probability (exact) or its share of the samples drawn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct WeightedOutcome {
    #[schema(value_type = Value)]
    pub outcome: Value,
    pub probability: f64,
}

/// A program's coverage of a dataset, or why it has none: what `pomdp-coder coverage --json`
/// prints and `POST /v1/programs` stores as the program's `report`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CoverageAnswer {
    /// `ok`, or the failure (at build time or while running).
    pub outcome: Outcome,
    #[schema(value_type = ModelKindSchema)]
    pub kind: ModelKind,
    /// Fraction of the samples covered (null when the program failed or there are none).
    pub coverage: Option<f64>,
    pub train_coverage: Option<f64>,
    pub test_coverage: Option<f64>,
    pub samples: usize,
    pub train_samples: usize,
    pub test_samples: usize,
    /// Distinct conditions evaluated.
    pub conditions: usize,
    /// Every condition's distribution was enumerated exactly.
    pub exact: bool,
    /// The log-likelihood of the covered samples, when exact.
    pub log_likelihood: Option<f64>,
    pub uncovered: Vec<UncoveredSample>,
    /// The failure's diagnostics (empty when `ok`).
    pub diagnostics: String,
    /// What reading the submitted source changed before it was validated (as for an LLM's
    /// reply: restated API items dropped, an `impl` on an API type rewritten, ...); absent when
    /// nothing changed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reading: Vec<Change>,
    /// The fit that made this program's numbers from another's (`POST /v1/programs/{id}/fit`,
    /// `pomdp-coder fit`); absent for a program as it was submitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<FitReport>,
}

impl CoverageAnswer {
    /// The answer for a coverage report, the uncovered samples shown in the dataset's own JSON
    /// and the model's outcomes decoded by `codec`.
    pub fn of_report(
        kind: ModelKind,
        report: &CoverageReport,
        episodes: &[Episode],
        codec: &mut GuestInstance,
    ) -> CoverageAnswer {
        let uncovered = report
            .uncovered
            .iter()
            .map(|u| {
                let (condition, outcome) = dataset::sample_json(kind, episodes, &u.sample);
                UncoveredSample {
                    episode: u.sample.episode,
                    step: u.sample.step,
                    split: u.sample.split,
                    condition,
                    outcome,
                    model_outcomes: u
                        .model_outcomes
                        .iter()
                        .map(|(bytes, p)| WeightedOutcome {
                            outcome: dataset::to_json(codec, dataset::outcome_type(kind), bytes)
                                .unwrap_or(Value::Null),
                            probability: *p,
                        })
                        .collect(),
                }
            })
            .collect();
        CoverageAnswer {
            outcome: Outcome::Ok,
            kind,
            coverage: report.coverage,
            train_coverage: report.train_coverage,
            test_coverage: report.test_coverage,
            samples: report.samples,
            train_samples: report.train_samples,
            test_samples: report.test_samples,
            conditions: report.conditions,
            exact: report.exact,
            log_likelihood: report.log_likelihood,
            uncovered,
            diagnostics: String::new(),
            reading: Vec::new(),
            fit: None,
        }
    }

    /// The answer of a program that failed (rejected, not compiled, or failed while running).
    pub fn failed(kind: ModelKind, outcome: Outcome, diagnostics: &str) -> CoverageAnswer {
        CoverageAnswer {
            outcome,
            kind,
            coverage: None,
            train_coverage: None,
            test_coverage: None,
            samples: 0,
            train_samples: 0,
            test_samples: 0,
            conditions: 0,
            exact: false,
            log_likelihood: None,
            uncovered: Vec::new(),
            diagnostics: diagnostics.to_string(),
            reading: Vec::new(),
            fit: None,
        }
    }

    /// The coverage of a build's result on encoded episodes: the coverage with its
    /// counterexamples, or the failure (at build time or while running) with its diagnostics.
    /// One pipeline for the command line and `POST /v1/programs`.
    pub fn of_build(
        built: &Result<std::sync::Arc<Program>, ProgramFailure>,
        kind: ModelKind,
        wire: &[Vec<WireStep>],
        episodes: &[Episode],
        codec: &mut GuestInstance,
        effort: Effort,
    ) -> CoverageAnswer {
        match built {
            Err(failure) => CoverageAnswer::failed(kind, failure.outcome(), &failure.diagnostics()),
            Ok(program) => match coverage(program, kind, wire, effort) {
                Ok(report) => CoverageAnswer::of_report(kind, &report, episodes, codec),
                Err(failure) => {
                    CoverageAnswer::failed(kind, failure.outcome(), &failure.to_string())
                }
            },
        }
    }
}

/// How a distribution was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum DistributionMethod {
    /// Every choice path enumerated: exact probabilities.
    Enumeration,
    /// Too many paths (or a continuous draw): counts of samples.
    Sampling,
}

/// One outcome of a distribution: its probability (enumeration) or its count (sampling).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct OutcomeShare {
    #[schema(value_type = Value)]
    pub outcome: Value,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub probability: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub count: Option<u32>,
}

/// A program's outcome distribution for one condition, or why it has none: what
/// `pomdp-coder sample --json` prints and `POST /v1/programs/{id}/distribution` answers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct DistributionAnswer {
    /// `ok`, or the failure while running.
    pub outcome: Outcome,
    pub exact: bool,
    /// Null when the program failed.
    pub method: Option<DistributionMethod>,
    /// Choice paths enumerated (enumeration).
    pub paths: Option<usize>,
    /// Samples drawn (sampling).
    pub samples: Option<u32>,
    /// Why the program was sampled rather than enumerated.
    pub reason: Option<String>,
    /// Most likely first.
    pub outcomes: Vec<OutcomeShare>,
    /// The failure's diagnostics (empty when `ok`).
    pub diagnostics: String,
}

impl DistributionAnswer {
    /// The answer for a distribution, its outcomes decoded by `codec`.
    pub fn of(kind: ModelKind, d: &Distribution, codec: &mut GuestInstance) -> DistributionAnswer {
        let mut decode = |bytes: &[u8]| {
            dataset::to_json(codec, dataset::outcome_type(kind), bytes).unwrap_or(Value::Null)
        };
        match d {
            Distribution::Exact { paths, .. } => DistributionAnswer {
                outcome: Outcome::Ok,
                exact: true,
                method: Some(DistributionMethod::Enumeration),
                paths: Some(*paths),
                samples: None,
                reason: None,
                outcomes: d
                    .ranked()
                    .iter()
                    .map(|(o, p)| OutcomeShare {
                        outcome: decode(o),
                        probability: Some(*p),
                        count: None,
                    })
                    .collect(),
                diagnostics: String::new(),
            },
            Distribution::Sampled {
                counts,
                samples,
                reason,
            } => {
                let mut ranked: Vec<(&Vec<u8>, &u32)> = counts.iter().collect();
                ranked.sort_by(|a, b| b.1.cmp(a.1).then_with(|| a.0.cmp(b.0)));
                DistributionAnswer {
                    outcome: Outcome::Ok,
                    exact: false,
                    method: Some(DistributionMethod::Sampling),
                    paths: None,
                    samples: Some(*samples),
                    reason: Some(reason.clone()),
                    outcomes: ranked
                        .iter()
                        .map(|(o, c)| OutcomeShare {
                            outcome: decode(o),
                            probability: None,
                            count: Some(**c),
                        })
                        .collect(),
                    diagnostics: String::new(),
                }
            }
        }
    }

    /// The answer of a program that failed.
    pub fn failed(outcome: Outcome, diagnostics: String) -> DistributionAnswer {
        DistributionAnswer {
            outcome,
            exact: false,
            method: None,
            paths: None,
            samples: None,
            reason: None,
            outcomes: Vec::new(),
            diagnostics,
        }
    }

    /// The distribution of `program` (kind `kind`) for an encoded condition, or its failure:
    /// one pipeline for the command line and the HTTP route.
    pub fn of_program(
        program: &Program,
        kind: ModelKind,
        condition: &[u8],
        codec: &mut GuestInstance,
        effort: Effort,
    ) -> DistributionAnswer {
        let result = program
            .instantiate(effort.seed)
            .and_then(|mut instance| distribution(&mut instance, kind, condition, effort));
        match result {
            Ok(d) => DistributionAnswer::of(kind, &d, codec),
            Err(f) => DistributionAnswer::failed(f.outcome(), f.to_string()),
        }
    }
}
