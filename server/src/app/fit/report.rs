//! What a fit reports: each draw site with its old and new values and whether the data identify
//! it, the draws that could not be fitted and why, EM's iterations, and the log-likelihood of
//! each half before and after. Stored with a fitted program (`report.fit`) and a learning node.

use std::collections::{BTreeMap, BTreeSet};

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{FitTimings, Fitted};
use crate::guest::source::fit::{DrawMethod, DrawSite, Sites, Unfittable};
use crate::logic::fit::{self as em, FitOutcome, FitSettings};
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
    /// The kind fitted; absent for a candidate of the four functions (a joint tree's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<ModelKindSchema>)]
    pub kind: Option<ModelKind>,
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
    /// Samples of each half (episodes, for data without states: each one's probability is its
    /// evidence).
    pub train_samples: usize,
    pub test_samples: usize,
    /// Samples (episodes) no path of the program produces (left out of the likelihoods;
    /// fitting never changes which).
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
        kind: Option<ModelKind>,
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

/// The sites a fit weighs (those whose run-time weights were their literals): a source site's
/// number to its place in the fit, and each one's literal weights.
pub(super) fn active(
    sites: &Sites,
    mismatched: &BTreeSet<u32>,
) -> (BTreeMap<u32, usize>, Vec<em::Site>) {
    let kept: Vec<&DrawSite> = sites
        .sites
        .iter()
        .filter(|s| !mismatched.contains(&s.number))
        .collect();
    let active = kept
        .iter()
        .enumerate()
        .map(|(i, s)| (s.number, i))
        .collect();
    let params = kept
        .iter()
        .map(|s| em::Site {
            weights: s.weights.clone(),
        })
        .collect();
    (active, params)
}

/// What a fit found, to be reported.
pub(super) struct Fit<'a> {
    pub kind: Option<ModelKind>,
    pub source: &'a str,
    pub settings: FitSettings,
    pub sites: &'a Sites,
    pub active: &'a BTreeMap<u32, usize>,
    pub outcome: &'a FitOutcome,
    /// Samples (or episodes) of the training and the held-out half.
    pub halves: (usize, usize),
}

/// A site's values as the report shows them: a `bernoulli`'s probability of `true`, a
/// `categorical`'s probabilities.
fn shown(site: &DrawSite, values: &[f64]) -> Vec<f64> {
    match site.method {
        DrawMethod::Bernoulli => vec![values[1]],
        DrawMethod::Categorical => values.to_vec(),
    }
}

/// The report of `fit` and the source with its identified sites' new numbers written back.
pub(super) fn assemble(fit: Fit<'_>) -> Fitted {
    let outcome = fit.outcome;
    let mut written = Vec::new();
    let reports = fit
        .sites
        .sites
        .iter()
        .map(|site| {
            let total: f64 = site.weights.iter().sum();
            // As probabilities, without the float noise of their sum (0.4 + 0.3 + 0.2 + 0.1).
            let old: Vec<f64> = site
                .weights
                .iter()
                .map(|w| (w / total * 1e12).round() / 1e12)
                .collect();
            let (values, identified, note) = match fit.active.get(&site.number) {
                None => (
                    old.clone(),
                    false,
                    Some("its weights at run time were not its literals".to_string()),
                ),
                Some(&i) => {
                    let f = &outcome.sites[i];
                    let note = match (f.met, f.identified) {
                        (_, true) => None,
                        (false, _) => Some("no recorded outcome's path goes through it".into()),
                        (true, false) => Some("no recorded outcome depends on it".into()),
                    };
                    let values = if f.identified {
                        f.values.clone()
                    } else {
                        old.clone()
                    };
                    (values, f.identified, note)
                }
            };
            if identified && values != old {
                written.push((site.number, values.clone()));
            }
            SiteReport {
                number: site.number,
                method: site.method,
                line: site.line,
                column: site.column,
                constant: site.constant.clone(),
                old: shown(site, &old),
                new: shown(site, &values),
                identified,
                note,
            }
        })
        .collect();
    let change = |before: f64, after: f64| Some(LikelihoodChange { before, after });
    let report = FitReport {
        kind: fit.kind,
        fitted: !written.is_empty(),
        reason: written
            .is_empty()
            .then(|| "the data leave every site's numbers as they were".to_string()),
        sites: reports,
        unfittable: fit.sites.unfittable.clone(),
        iterations: outcome.iterations,
        converged: outcome.converged,
        train_samples: fit.halves.0,
        test_samples: fit.halves.1,
        uncovered_train: outcome.uncovered_train,
        uncovered_test: outcome.uncovered_test,
        train_log_likelihood: change(outcome.before.train, outcome.after.train),
        test_log_likelihood: change(outcome.before.test, outcome.after.test),
        settings: fit.settings,
        from_program: None,
    };
    Fitted {
        source: fit
            .sites
            .written(fit.source, &written, fit.settings.decimals()),
        report,
        timings: FitTimings::default(),
    }
}
