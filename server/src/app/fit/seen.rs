//! Fitting a candidate's probabilities to episodes seen without their states (a learning run
//! on an observation-only dataset): the candidate (the four functions of a joint tree, or one
//! kind's function among the kinds given) is built as a model set with its draws naming their
//! sites, each episode's lattice of beliefs is enumerated in the sandbox, and Baum–Welch
//! (`logic::fit::hidden`) fits the sites of the candidate's own source to the training half's
//! evidence; the given kinds' numbers are not touched.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::sync::Arc;
use std::time::Instant;

use guest_sdk::ModelKind;

use super::report::{self, FitReport};
use super::{blocking, FitError, FitTimings, Fitted};
use crate::guest::builder::{Outcome, ProgramBuilder};
use crate::guest::sandbox::{ConditionRunner, GuestInstance, Program, RunFailure};
use crate::guest::setup::DomainApi;
use crate::guest::source::fit::{find_sites, Sites};
use crate::logic::coverage::Split;
use crate::logic::evidence::SeenStep;
use crate::logic::fit::{self as em, FitSettings, Hidden, PathModels, Paths, Term, Unfit};

/// A candidate to fit on episodes seen without their states.
pub struct SeenInput {
    /// The candidate's source: the four functions, or `kind`'s function.
    pub source: String,
    /// The kind the candidate is, when it is one (the others then come from `given`).
    pub kind: Option<ModelKind>,
    /// The other kinds' sources, for a candidate of one kind.
    pub given: Vec<(ModelKind, String)>,
    pub episodes: Arc<Vec<Vec<SeenStep>>>,
    pub settings: FitSettings,
    /// The most choice paths a condition may have, and states a belief may hold.
    pub paths: usize,
    pub max_states: usize,
}

impl SeenInput {
    /// The model set `candidate` (the source, or its fitting build) makes.
    fn model_set(&self, candidate: &str) -> Result<String, String> {
        let Some(kind) = self.kind else {
            return Ok(candidate.to_string());
        };
        let parts: Vec<(ModelKind, &str)> = ModelKind::ALL
            .iter()
            .map(|&k| {
                let given = self.given.iter().find(|(g, _)| *g == k);
                (
                    k,
                    if k == kind {
                        candidate
                    } else {
                        given.map_or("", |g| g.1.as_str())
                    },
                )
            })
            .collect();
        crate::guest::modelset::combine(&parts)
    }
}

/// A fitting build's paths at each (kind, condition), enumerated once, with the draws of the
/// sites being fitted counted.
struct SeenPaths {
    instance: GuestInstance,
    weights: BTreeMap<u32, Vec<f64>>,
    active: BTreeMap<u32, usize>,
    raw: HashMap<(ModelKind, Vec<u8>), Option<Paths>>,
    mismatched: BTreeSet<u32>,
    paths: usize,
}

impl PathModels for SeenPaths {
    type Error = RunFailure;

    fn paths(
        &mut self,
        kind: ModelKind,
        condition: &[u8],
    ) -> Result<Option<Vec<(Vec<u8>, Term)>>, RunFailure> {
        let key = (kind, condition.to_vec());
        if !self.raw.contains_key(&key) {
            let mut runner = ConditionRunner {
                instance: &mut self.instance,
                op: kind.op(),
                condition,
                max_alternatives: self.paths,
            };
            let found = em::enumerate_paths(&mut runner, self.paths, &self.weights)?.ok();
            self.raw.insert(key.clone(), found);
        }
        Ok(self.raw[&key].as_ref().map(|p| {
            self.mismatched.extend(p.mismatched.iter().copied());
            p.paths
                .iter()
                .map(|path| (path.outcome.clone(), em::term(path, &self.active)))
                .collect()
        }))
    }
}

/// Fits `input`'s candidate on its episodes, building with `programs`.
pub async fn fit_seen(
    programs: &ProgramBuilder,
    api: &DomainApi,
    input: SeenInput,
) -> Result<Fitted, FitError> {
    let build = |source: Result<String, String>| async move {
        let source = source.map_err(|message| FitError::DoesNotBuild {
            outcome: Outcome::Rejected,
            diagnostics: message,
        })?;
        let built = programs
            .build(api, &source, &ModelKind::ALL)
            .await
            .map_err(|e| FitError::Service(e.to_string()))?;
        Ok::<_, FitError>(built.program)
    };
    build(input.model_set(&input.source))
        .await?
        .map_err(|f| FitError::DoesNotBuild {
            outcome: f.outcome(),
            diagnostics: f.diagnostics(),
        })?;
    let text = input.source.clone();
    let sites = blocking(programs, move || find_sites(&text))
        .await?
        .map_err(FitError::Service)?;
    let unfitted = |reason: &str, sites: &Sites| Fitted {
        report: FitReport::unfitted(
            input.kind,
            reason.to_string(),
            sites.unfittable.clone(),
            input.settings,
        ),
        source: input.source.clone(),
        timings: FitTimings::default(),
    };
    if sites.sites.is_empty() {
        return Ok(unfitted(
            "no draw of the program has its probabilities written in the source",
            &sites,
        ));
    }
    let started = Instant::now();
    let tagged = match build(input.model_set(&sites.tagged(&input.source))).await? {
        Ok(program) => program,
        Err(_) => return Ok(unfitted("the program's fitting build failed", &sites)),
    };
    let built = started.elapsed();
    let mut out = blocking(programs, move || fit_blocking(&tagged, &input, &sites)).await??;
    out.timings.build = built;
    Ok(out)
}

fn fit_blocking(tagged: &Program, input: &SeenInput, sites: &Sites) -> Result<Fitted, FitError> {
    let started = Instant::now();
    let refused = |e: Unfit<RunFailure>| match e {
        Unfit::Model(f) => FitError::Failed(f),
        Unfit::Refused(reason) => FitError::NotEnumerable(reason),
    };
    let (mut active, mut params) = report::active(sites, &BTreeSet::new());
    let mut models = SeenPaths {
        instance: tagged.instantiate(0).map_err(FitError::Failed)?,
        weights: sites
            .sites
            .iter()
            .map(|s| (s.number, s.weights.clone()))
            .collect(),
        active: active.clone(),
        raw: HashMap::new(),
        mismatched: BTreeSet::new(),
        paths: input.paths,
    };
    let mut data = Hidden::of(&mut models, &input.episodes, input.max_states).map_err(refused)?;
    if !models.mismatched.is_empty() {
        // Sites whose weights at run time were not their literals are fixed factors: the
        // lattices again, from the paths already enumerated.
        (active, params) = report::active(sites, &models.mismatched);
        models.active = active.clone();
        data = Hidden::of(&mut models, &input.episodes, input.max_states).map_err(refused)?;
    }
    let enumerated = started.elapsed();
    let started = Instant::now();
    let outcome = em::fit_hidden(&params, &data, &input.settings);
    let n = input.episodes.len();
    let count = |half: Split| (0..n).filter(|&e| Split::of_episode(e, n) == half).count();
    let mut out = report::assemble(report::Fit {
        kind: input.kind,
        source: &input.source,
        settings: input.settings,
        sites,
        active: &active,
        outcome: &outcome,
        halves: (count(Split::Train), count(Split::Test)),
    });
    out.timings.enumeration = enumerated;
    out.timings.em = started.elapsed();
    Ok(out)
}
