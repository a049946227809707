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
//! such, its source unchanged. This file fits data with states (each sample's condition known);
//! `seen` fits episodes seen without them, by Baum–Welch over their exact beliefs.

pub mod program;
pub mod report;
pub mod seen;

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

/// Runs `f` on the sandbox pool (`guest::pool`) for the current task's user: fitting runs
/// guests, in the user's fair share, and stops when whoever asked for it goes away.
async fn blocking<T: Send + 'static>(
    programs: &ProgramBuilder,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, FitError> {
    programs
        .pool
        .run(None, f)
        .await
        .map_err(|e| FitError::Service(format!("the fitting task stopped: {e}")))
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
            outcome: f.outcome(),
            diagnostics: f.diagnostics(),
        })?;
    let text = input.source.clone();
    let sites = blocking(programs, move || find_sites(&text))
        .await?
        .map_err(FitError::Service)?;
    let unfitted = |reason: String, sites: &Sites| Fitted {
        report: FitReport::unfitted(Some(kind), reason, sites.unfittable.clone(), input.settings),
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
    let mut out = blocking(programs, move || {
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
    let (active, params) = report::active(sites, mismatched);
    let data = em::observations(&input.samples, paths, &active);
    let outcome = em::fit(&params, &data, &input.settings);
    let count = |split: Split| input.samples.iter().filter(|s| s.split == split).count();
    report::assemble(report::Fit {
        kind: Some(input.kind),
        source: &input.source,
        settings: input.settings,
        sites,
        active: &active,
        outcome: &outcome,
        halves: (count(Split::Train), count(Split::Test)),
    })
}
