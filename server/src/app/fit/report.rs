//! What a fit reports: each draw site with its old and new values and whether the data identify
//! it, the draws that could not be fitted and why, EM's iterations, and the log-likelihood of
//! each half before and after. Stored with a fitted program (`report.fit`) and a learning node.

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::guest::source::fit::{DrawMethod, Unfittable};
use crate::logic::fit::FitSettings;
use crate::logic::schema::ModelKindSchema;

/// One draw site after the fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SiteReport {
    /// Its number: its place among the program's sites, in source order.
    pub number: u32,
    pub method: DrawMethod,
    /// Where its numbers are in the source (1-based).
    pub line: usize,
    pub column: usize,
    /// The `const` holding its numbers, when they are not written at the draw.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub constant: Option<String>,
    /// Its values before: a `bernoulli`'s probability of `true`, a `categorical`'s probabilities.
    pub old: Vec<f64>,
    /// Its values as written back (equal to `old` where it was not fitted).
    pub new: Vec<f64>,
    /// A training outcome's probability depends on it (else it keeps its value).
    pub identified: bool,
    /// Why it kept its value, when it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// A half's log-likelihood (of its covered samples) before and after the fit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct LikelihoodChange {
    pub before: f64,
    pub after: f64,
}

/// What fitting a program's probabilities found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct FitReport {
    #[schema(value_type = ModelKindSchema)]
    pub kind: ModelKind,
    /// Some number of the program changed.
    pub fitted: bool,
    /// Why nothing was fitted, when nothing was.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    pub sites: Vec<SiteReport>,
    /// The draws whose probabilities are not numbers of the source (left as they are).
    pub unfittable: Vec<Unfittable>,
    /// EM's iterations, and whether it converged within the settings' bound.
    pub iterations: usize,
    pub converged: bool,
    pub train_samples: usize,
    pub test_samples: usize,
    /// Samples no path of the program produces (left out of the likelihoods; fitting never
    /// changes which).
    pub uncovered_train: usize,
    pub uncovered_test: usize,
    /// The training half's log-likelihood (what is fitted), when the paths were enumerated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub train_log_likelihood: Option<LikelihoodChange>,
    /// The held-out half's log-likelihood (measured, not fitted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub test_log_likelihood: Option<LikelihoodChange>,
    pub settings: FitSettings,
    /// The program it was fitted from (`POST /v1/programs/{id}/fit`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_program: Option<String>,
}

impl FitReport {
    /// A report of nothing fitted, and why.
    pub fn unfitted(
        kind: ModelKind,
        reason: String,
        unfittable: Vec<Unfittable>,
        settings: FitSettings,
    ) -> FitReport {
        FitReport {
            kind,
            fitted: false,
            reason: Some(reason),
            sites: Vec::new(),
            unfittable,
            iterations: 0,
            converged: false,
            train_samples: 0,
            test_samples: 0,
            uncovered_train: 0,
            uncovered_test: 0,
            train_log_likelihood: None,
            test_log_likelihood: None,
            settings,
            from_program: None,
        }
    }

    /// One line per site, `line L: bernoulli 0.6 -> 0.8512` (what the refinement prompt and
    /// the command line show).
    pub fn site_lines(&self) -> Vec<String> {
        let values = |v: &[f64]| {
            let all: Vec<String> = v.iter().map(|p| format!("{p}")).collect();
            if all.len() == 1 {
                all[0].clone()
            } else {
                format!("[{}]", all.join(", "))
            }
        };
        self.sites
            .iter()
            .map(|s| {
                let name = match s.method {
                    DrawMethod::Bernoulli => "bernoulli",
                    DrawMethod::Categorical => "categorical",
                };
                let place = match &s.constant {
                    Some(c) => format!("line {} (`{c}`)", s.line),
                    None => format!("line {}", s.line),
                };
                match (&s.note, s.old == s.new) {
                    (Some(note), _) => format!("{place}: {name} {} kept ({note})", values(&s.old)),
                    (None, true) => format!("{place}: {name} {} (the data agree)", values(&s.old)),
                    (None, false) => {
                        format!("{place}: {name} {} -> {}", values(&s.old), values(&s.new))
                    }
                }
            })
            .collect()
    }
}
