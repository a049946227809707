//! Fitting a program's probabilities to a dataset by exact maximum likelihood, one use case for
//! the command line (`pomdp-coder fit`), the HTTP API (`POST /v1/programs/{id}/fit`) and the
//! learning loop (`fit: true`).
//!
//! The program's draw sites are found in its source (`guest::source::fit`); its *fitting build*
//! (each site's draws naming their site) is compiled like any program and enumerated at every
//! condition of the data in the sandbox; EM over the paths (`logic::fit`) sets each identified
//! site's numbers from the training half; the numbers are written back into the source. A
//! program that does not build is refused; one that does not enumerate on the data is refused
//! with the reason (nothing exact can be fitted); a program with nothing to fit is reported as
//! such, its source unchanged. Only states-recorded data are fitted here: observation-only
//! episodes would need EM against the forward algorithm's evidence (see README).

pub mod program;
pub mod report;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::time::{Duration, Instant};

use guest_sdk::ModelKind;

use crate::guest::builder::{Outcome, ProgramBuilder};
use crate::guest::sandbox::{ConditionRunner, Program, RunFailure};
use crate::guest::setup::DomainApi;
use crate::guest::source::fit::{find_sites, Sites};
use crate::logic::coverage::{Sample, Split};
use crate::logic::fit::{self as em, FitSettings, Paths};
pub use report::{FitReport, LikelihoodChange, SiteReport};

/// Why a program could not be fitted at all.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    #[error("the program does not build ({outcome}): {diagnostics}")]
    DoesNotBuild {
        outcome: Outcome,
        diagnostics: String,
    },
    #[error("the program failed while running: {0}")]
    Failed(RunFailure),
    #[error("the program does not enumerate on the data ({0}), so its probabilities cannot be fitted exactly")]
    NotEnumerable(String),
    #[error("the data do not fit the domain: {0}")]
    BadData(String),
    #[error("{0}")]
    Service(String),
}

/// A program to fit: its kind and source, the samples of the data, how to fit and the most
/// choice paths a condition may have.
pub struct FitInput {
    pub kind: ModelKind,
    pub source: String,
    pub samples: Vec<Sample>,
    pub settings: FitSettings,
    pub paths: usize,
}

/// A fit's result: the report and the fitted source (the program's own when nothing changed),
/// and how long its stages took (not part of the report, which the data alone decide).
#[derive(Clone, Debug, PartialEq)]
pub struct Fitted {
    pub report: FitReport,
    pub source: String,
    pub timings: FitTimings,
}

/// The wall time of a fit's stages.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FitTimings {
    /// Building the fitting build (a cache hit after the first time).
    pub build: Duration,
    /// Enumerating the paths of every distinct condition in the sandbox.
    pub enumeration: Duration,
    /// EM, the identification checks and the write-back.
    pub em: Duration,
}

async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, FitError> {
    let span = tracing::Span::current();
    tokio::task::spawn_blocking(move || span.in_scope(f))
        .await
        .map_err(|e| FitError::Service(format!("the fitting task failed: {e}")))
}

/// Fits `input`'s program in `api`'s domain, building it (and its fitting build) with
/// `programs`.
pub async fn fit(
    programs: &ProgramBuilder,
    api: &DomainApi,
    input: FitInput,
) -> Result<Fitted, FitError> {
    let kind = input.kind;
    let build = |source: String| async move {
        let built = programs
            .build(api, &source, &[kind])
            .await
            .map_err(|e| FitError::Service(e.to_string()))?;
        Ok::<_, FitError>(built.program)
    };
    build(input.source.clone())
        .await?
        .map_err(|f| FitError::DoesNotBuild {
            outcome: f.kind(),
            diagnostics: f.diagnostics(),
        })?;
    let text = input.source.clone();
    let sites = blocking(move || find_sites(&text))
        .await?
        .map_err(FitError::Service)?;
    let unfitted = |reason: String, sites: &Sites| Fitted {
        report: FitReport::unfitted(kind, reason, sites.unfittable.clone(), input.settings),
        source: input.source.clone(),
        timings: FitTimings::default(),
    };
    if sites.sites.is_empty() {
        let reason = "no draw of the program has its probabilities written in the source".into();
        return Ok(unfitted(reason, &sites));
    }
    let started = Instant::now();
    let tagged = match build(sites.tagged(&input.source)).await? {
        Ok(program) => program,
        Err(failure) => {
            let reason = format!(
                "the program's fitting build failed ({}); a `bernoulli` or `categorical` of its \
                 own, not the Rng's?",
                failure.outcome()
            );
            return Ok(unfitted(reason, &sites));
        }
    };
    let built = started.elapsed();
    let mut out = blocking(move || {
        let started = Instant::now();
        let (paths, mismatched) = match enumerate(&tagged, &input, &sites) {
            Err(failure) => return Err(FitError::Failed(failure)),
            Ok(Err(reason)) => return Err(FitError::NotEnumerable(reason)),
            Ok(Ok(found)) => found,
        };
        let enumerated = started.elapsed();
        let started = Instant::now();
        let mut out = fitted(&input, &sites, &paths, &mismatched);
        out.timings.enumeration = enumerated;
        out.timings.em = started.elapsed();
        Ok(out)
    })
    .await??;
    out.timings.build = built;
    Ok(out)
}

/// Every path of every distinct condition of the samples, and the sites whose weights at run
/// time were not their literals.
#[allow(clippy::type_complexity)]
fn enumerate(
    program: &Program,
    input: &FitInput,
    sites: &Sites,
) -> Result<Result<(HashMap<Vec<u8>, Paths>, BTreeSet<u32>), String>, RunFailure> {
    let weights: BTreeMap<u32, Vec<f64>> = sites
        .sites
        .iter()
        .map(|s| (s.number, s.weights.clone()))
        .collect();
    let mut instance = program.instantiate(0)?;
    let mut all: HashMap<Vec<u8>, Paths> = HashMap::new();
    let mut mismatched = BTreeSet::new();
    for sample in &input.samples {
        if all.contains_key(&sample.condition) {
            continue;
        }
        let mut runner = ConditionRunner {
            instance: &mut instance,
            op: input.kind.op(),
            condition: &sample.condition,
            max_alternatives: input.paths,
        };
        match em::enumerate_paths(&mut runner, input.paths, &weights)? {
            Ok(paths) => {
                mismatched.extend(paths.mismatched.iter().copied());
                all.insert(sample.condition.clone(), paths);
            }
            Err(reason) => return Ok(Err(reason)),
        }
    }
    Ok(Ok((all, mismatched)))
}

/// The fit of the enumerated paths, reported, and the source with the fitted numbers.
fn fitted(
    input: &FitInput,
    sites: &Sites,
    paths: &HashMap<Vec<u8>, Paths>,
    mismatched: &BTreeSet<u32>,
) -> Fitted {
    let active_sites: Vec<_> = sites
        .sites
        .iter()
        .filter(|s| !mismatched.contains(&s.number))
        .collect();
    let active: BTreeMap<u32, usize> = active_sites
        .iter()
        .enumerate()
        .map(|(i, s)| (s.number, i))
        .collect();
    let data = em::observations(&input.samples, paths, &active);
    let params: Vec<em::Site> = active_sites
        .iter()
        .map(|s| em::Site {
            weights: s.weights.clone(),
        })
        .collect();
    let outcome = em::fit(&params, &data, &input.settings);
    let shown = |site: &crate::guest::source::fit::DrawSite, values: &[f64]| match site.method {
        crate::guest::source::fit::DrawMethod::Bernoulli => vec![values[1]],
        crate::guest::source::fit::DrawMethod::Categorical => values.to_vec(),
    };
    let mut written = Vec::new();
    let reports = sites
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
            let (values, identified, note) = match active.get(&site.number) {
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
    let count = |split: Split| input.samples.iter().filter(|s| s.split == split).count();
    let report = FitReport {
        kind: input.kind,
        fitted: !written.is_empty(),
        reason: written
            .is_empty()
            .then(|| "the data leave every site's numbers as they were".to_string()),
        sites: reports,
        unfittable: sites.unfittable.clone(),
        iterations: outcome.iterations,
        converged: outcome.converged,
        train_samples: count(Split::Train),
        test_samples: count(Split::Test),
        uncovered_train: outcome.uncovered_train,
        uncovered_test: outcome.uncovered_test,
        train_log_likelihood: Some(LikelihoodChange {
            before: outcome.before.train,
            after: outcome.after.train,
        }),
        test_log_likelihood: Some(LikelihoodChange {
            before: outcome.before.test,
            after: outcome.after.test,
        }),
        settings: input.settings,
        from_program: None,
    };
    Fitted {
        source: sites.written(&input.source, &written, input.settings.decimals()),
        report,
        timings: FitTimings::default(),
    }
}
