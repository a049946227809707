//! Fitting a program's probabilities by exact maximum likelihood: the LLM writes the structure,
//! the data set the numbers.
//!
//! A *draw site* is a place in the program's source whose numbers a draw takes as its
//! probabilities (a `bernoulli`'s literal, a `categorical`'s literal table; `guest::source::fit`
//! finds them and builds the program so that each of its choice points names its site). For a
//! program that enumerates, every recorded (condition, outcome) is produced by a known set of
//! paths ([`paths`]), each a product of fixed probabilities and site probabilities, so the
//! likelihood of the data is an exact polynomial in the sites' parameters, and EM ([`em`])
//! climbs it in closed form: the posterior over each outcome's paths, then each site's
//! expected counts normalized. Fitting uses the training half; the log-likelihood is reported
//! on both halves before and after. Where the states are not recorded, EM runs over each
//! episode's exact lattice of beliefs instead (Baum–Welch, [`hidden`]). A site no training outcome depends on (never on a path of
//! one, or on paths whose outcome it does not change) is *unidentified* and keeps its value; a
//! fitted probability stays inside [ε, 1 − ε], so no outcome that was possible becomes
//! impossible, and an alternative the program gives weight zero stays impossible.
//!
//! Pure: no IO; the program is behind `coverage::Runner`.

mod em;
pub mod hidden;
pub mod paths;

use std::collections::{BTreeMap, HashMap};

use serde::{Deserialize, Serialize};

use crate::logic::coverage::{Sample, Split};
pub use hidden::{Hidden, KindPaths, PathModels, Unfit};
pub use paths::{enumerate_paths, Path, Paths};

/// How a fit runs. Bounds: ε in [1e-9, 0.1], tolerance in (0, 0.01], 1 to 100000 iterations.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FitSettings {
    /// A fitted probability stays inside [ε, 1 − ε] (default 0.001).
    #[serde(default = "default_epsilon")]
    pub epsilon: f64,
    /// EM stops when no probability moves by more than this in an iteration (default 1e-7).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// EM stops after this many iterations at most (default 1000).
    #[serde(default = "default_iterations")]
    pub max_iterations: usize,
}

fn default_epsilon() -> f64 {
    1e-3
}

fn default_tolerance() -> f64 {
    1e-7
}

fn default_iterations() -> usize {
    1000
}

impl Default for FitSettings {
    fn default() -> Self {
        FitSettings {
            epsilon: default_epsilon(),
            tolerance: default_tolerance(),
            max_iterations: default_iterations(),
        }
    }
}

impl FitSettings {
    /// The settings, or the one out of its bounds with why.
    pub fn checked(self) -> Result<FitSettings, (&'static str, String)> {
        if !(1e-9..=0.1).contains(&self.epsilon) {
            return Err((
                "epsilon",
                format!("must be in [1e-9, 0.1], not {}", self.epsilon),
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance <= 0.01) {
            return Err((
                "tolerance",
                format!("must be in (0, 0.01], not {}", self.tolerance),
            ));
        }
        if !(1..=100_000).contains(&self.max_iterations) {
            return Err((
                "max_iterations",
                format!("must be 1 to 100000, not {}", self.max_iterations),
            ));
        }
        Ok(self)
    }

    /// Decimal places a fitted probability is written with: 4, or enough to write ε.
    pub fn decimals(&self) -> u32 {
        (-self.epsilon.log10()).ceil().max(3.0) as u32 + 1
    }
}

/// A draw site's parameters: the weights its literals give (a `bernoulli(p)`'s `[1 − p, p]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Site {
    pub weights: Vec<f64>,
}

/// A path's terms: its fixed factor and how many times it takes each (site, alternative).
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    pub fixed: f64,
    pub draws: Vec<(usize, usize, u32)>,
}

/// One recorded (condition, outcome): how many times each half holds it, and the paths of its
/// condition that produce its outcome (none: the program does not cover it).
#[derive(Clone, Debug, PartialEq)]
pub struct Observed {
    pub train: usize,
    pub test: usize,
    pub paths: Vec<Term>,
}

/// The log-likelihood of each half's covered samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Likelihoods {
    pub train: f64,
    pub test: f64,
}

/// One site after fitting.
#[derive(Clone, Debug, PartialEq)]
pub struct SiteFit {
    /// Its probabilities as written (the site's own where it is not identified).
    pub values: Vec<f64>,
    /// A training outcome's path goes through it.
    pub met: bool,
    /// A training outcome's probability depends on it.
    pub identified: bool,
}

/// What a fit found.
#[derive(Clone, Debug, PartialEq)]
pub struct FitOutcome {
    pub sites: Vec<SiteFit>,
    pub iterations: usize,
    pub converged: bool,
    pub before: Likelihoods,
    pub after: Likelihoods,
    /// Samples (episodes, without states) of each half no path produces (left out of the
    /// likelihoods; fitting never changes which).
    pub uncovered_train: usize,
    pub uncovered_test: usize,
}

/// Fits `sites` to `data` (the training half; the test half only measured).
pub fn fit(sites: &[Site], data: &[Observed], settings: &FitSettings) -> FitOutcome {
    fit_evidence(sites, &em::Samples(data), settings)
}

/// Fits `sites` to episodes seen without their states: Baum–Welch over their lattices
/// ([`Hidden::of`], from the fitting build's paths), the first half of the episodes held out. An episode
/// the program cannot produce is left out and counted as uncovered.
pub fn fit_hidden(sites: &[Site], data: &Hidden, settings: &FitSettings) -> FitOutcome {
    fit_evidence(sites, data, settings)
}

/// Fits `sites` to any data EM can weigh (the samples' or the episodes' without states).
fn fit_evidence(sites: &[Site], data: &dyn em::Evidence, settings: &FitSettings) -> FitOutcome {
    let start: Vec<Vec<f64>> = sites.iter().map(em::normalized).collect();
    let before = em::likelihoods(data, &start);
    let end = em::em(sites, data, settings);
    let fitted = em::fitted_sites(sites, data, &end, settings);
    let written: Vec<Vec<f64>> = fitted
        .iter()
        .map(|f| {
            em::normalized(&Site {
                weights: f.values.clone(),
            })
        })
        .collect();
    let after = em::likelihoods(data, &written);
    let unexplained = |lp: &f64| *lp == f64::NEG_INFINITY;
    let halves = data.halves();
    let lps = data.log_probabilities(&start);
    let count = |half: fn(&(f64, f64)) -> f64| {
        halves
            .iter()
            .zip(&lps)
            .filter(|(_, lp)| unexplained(lp))
            .map(|(h, _)| half(h) as usize)
            .sum()
    };
    FitOutcome {
        sites: fitted,
        iterations: end.iterations,
        converged: end.converged,
        before,
        after,
        uncovered_train: count(|h| h.0),
        uncovered_test: count(|h| h.1),
    }
}

/// The observations of `samples`, from each condition's `paths`: the sites numbered by
/// `active` (a source site's number to its place in the fit) are kept as terms, every other
/// tagged draw folds into the fixed factor. Equal (condition, outcome) pairs are one
/// observation, counted per half.
pub fn observations(
    samples: &[Sample],
    paths: &HashMap<Vec<u8>, Paths>,
    active: &BTreeMap<u32, usize>,
) -> Vec<Observed> {
    let mut index: HashMap<(&[u8], &[u8]), usize> = HashMap::new();
    let mut out: Vec<Observed> = Vec::new();
    for sample in samples {
        let key = (sample.condition.as_slice(), sample.outcome.as_slice());
        let at = *index.entry(key).or_insert_with(|| {
            let terms = paths
                .get(&sample.condition)
                .map(|p| terms_of(&p.paths, &sample.outcome, active))
                .unwrap_or_default();
            out.push(Observed {
                train: 0,
                test: 0,
                paths: terms,
            });
            out.len() - 1
        });
        match sample.split {
            Split::Train => out[at].train += 1,
            Split::Test => out[at].test += 1,
        }
    }
    out
}

fn terms_of(paths: &[Path], outcome: &[u8], active: &BTreeMap<u32, usize>) -> Vec<Term> {
    paths
        .iter()
        .filter(|p| p.outcome == outcome)
        .map(|p| term(p, active))
        .filter(|t| t.fixed > 0.0)
        .collect()
}

/// A path as EM weighs it: the draws of the `active` sites (a source site's number to its place
/// in the fit) counted, every other draw folded into the fixed factor.
pub fn term(path: &Path, active: &BTreeMap<u32, usize>) -> Term {
    let mut fixed = path.fixed;
    let mut counts: BTreeMap<(usize, usize), u32> = BTreeMap::new();
    for &(site, index, probability) in &path.draws {
        match active.get(&site) {
            Some(&s) => *counts.entry((s, index as usize)).or_insert(0) += 1,
            None => fixed *= probability,
        }
    }
    Term {
        fixed,
        draws: counts.into_iter().map(|((s, i), n)| (s, i, n)).collect(),
    }
}

#[cfg(test)]
mod tests;
