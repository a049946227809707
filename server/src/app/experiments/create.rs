//! Creating an experiment: the request checked field by field (sizes, bounds, the grid of
//! domains and methods, the proposer the methods need), a replay's settings taken from the
//! experiment it replays, and the resolved spec stored as a `queued` row (counted against the
//! user's cap in the insert's own transaction).

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::spec::{self, DomainMethods, ExperimentRequest, ExperimentSpec, Method, ProposerChoice};
use super::{default_jobs, parse_spec, ExperimentError, Experiments, UNIFORM_PRIOR_FILE};
use crate::llm::{Script, SCRIPTED_LABEL};
use crate::logic::tree;
use crate::store::experiments::{ExperimentRow, NewExperiment};
use crate::store::jobs::RunState;

/// The experiment a replay replays, with its spec.
type Original = Option<(ExperimentRow, ExperimentSpec)>;

impl Experiments {
    /// Checks and stores a new experiment of `user_id`, state `queued`; nothing runs yet. With
    /// `cap`, refused ([`crate::store::StoreError::LimitReached`]) when the user has that many
    /// queued or running, counted where the row is inserted. `domain_dirs` are domains read from
    /// folders (the command line's `--domain-dir`), by name; `command` is what started it, for
    /// the report.
    pub async fn create(
        &self,
        user_id: &str,
        request: ExperimentRequest,
        domain_dirs: BTreeMap<String, PathBuf>,
        command: &str,
        cap: Option<usize>,
    ) -> Result<ExperimentRow, ExperimentError> {
        let mut request = request;
        let mut domain_dirs = domain_dirs;
        let original = self
            .replayed(user_id, &mut request, &mut domain_dirs)
            .await?;
        let (seeds, episodes) = sizes(&mut request, &original)?;
        let grid = self.grid(user_id, &request, &domain_dirs, &original)?;
        replay_fits(&original, seeds, episodes)?;
        let (proposer, label) = self.proposer(&request, &grid, &original)?;
        let spec = ExperimentSpec {
            grid,
            domain_dirs,
            seeds,
            episodes,
            proposer: proposer.clone(),
            particles: request.particles,
            expansions: request.expansions,
            budget: request.budget,
            smoothing: request.smoothing,
            jobs: request.jobs.unwrap_or_else(default_jobs),
            parallel: request.parallel,
            max_tokens: request.max_tokens,
            demos: request.demos,
            version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: git_commit(&self.inner.project_dir),
        };
        let spec_json = serde_json::to_string(&spec).expect("a spec serializes");
        Ok(self
            .inner
            .store
            .create_experiment(NewExperiment {
                user_id,
                spec: &spec_json,
                proposer: proposer.as_ref().map_or("none", ProposerChoice::name),
                proposer_label: &label,
                command,
                max_active: cap,
            })
            .await?)
    }

    /// For a replay (`proposer: replay:ID`), the replayed experiment and its spec, whose
    /// settings the request takes (asking for others is an error).
    async fn replayed(
        &self,
        user_id: &str,
        request: &mut ExperimentRequest,
        domain_dirs: &mut BTreeMap<String, PathBuf>,
    ) -> Result<Original, ExperimentError> {
        let store = &self.inner.store;
        Ok(match &request.proposer {
            Some(ProposerChoice::Replay(id)) => {
                let original = store.experiment(user_id, id).await?.ok_or_else(|| {
                    ExperimentError::NotFound(format!("no experiment {id} to replay"))
                })?;
                if original.state != RunState::Succeeded {
                    return Err(ExperimentError::bad(
                        "proposer",
                        format!(
                            "experiment {id} is {}; only a finished experiment can be replayed",
                            original.state
                        ),
                    ));
                }
                let spec = parse_spec(&original)?;
                inherit(&mut request.particles, spec.particles, "particles")?;
                inherit(&mut request.expansions, spec.expansions, "expansions")?;
                inherit(&mut request.budget, spec.budget, "budget")?;
                inherit(&mut request.smoothing, spec.smoothing, "smoothing")?;
                inherit(&mut request.parallel, spec.parallel, "parallel")?;
                inherit(&mut request.demos, spec.demos, "demos")?;
                for (name, dir) in &spec.domain_dirs {
                    domain_dirs
                        .entry(name.clone())
                        .or_insert_with(|| dir.clone());
                }
                Some((original, spec))
            }
            _ => None,
        })
    }

    /// The grid: per domain named, the methods it runs, each domain found (a folder of the
    /// command line's, built in, or the user's own) with the oracle and files its methods need.
    fn grid(
        &self,
        user_id: &str,
        request: &ExperimentRequest,
        domain_dirs: &BTreeMap<String, PathBuf>,
        original: &Original,
    ) -> Result<Vec<DomainMethods>, ExperimentError> {
        let mut grid = Vec::new();
        for name in &request.domains {
            if grid.iter().any(|d: &DomainMethods| &d.domain == name) {
                return Err(ExperimentError::bad(
                    "domains",
                    format!("the domain `{name}` is named twice"),
                ));
            }
            let domain = self
                .resolve_domain(user_id, name, domain_dirs)
                .map_err(|e| ExperimentError::bad("domains", e.to_string()))?;
            if !domain.oracle_path().is_file() {
                return Err(ExperimentError::bad(
                    "domains",
                    format!(
                        "the domain `{name}` has no oracle.rs: an experiment needs its simulated world and its oracle to normalize by"
                    ),
                ));
            }
            let uniform = domain.dir.join(UNIFORM_PRIOR_FILE).is_file();
            let before = original
                .as_ref()
                .and_then(|(_, spec)| spec.grid.iter().find(|d| &d.domain == name));
            let methods = match (&request.methods, before) {
                (Some(names), _) => spec::expand_methods(names, uniform)
                    .map_err(|m| ExperimentError::bad("methods", m))?,
                (None, Some(before)) => before.methods.clone(),
                (None, None) => spec::expand_methods(&["all".to_string()], uniform)
                    .map_err(|m| ExperimentError::bad("methods", m))?,
            };
            if methods.contains(&Method::UniformPrior) && !uniform {
                return Err(ExperimentError::bad(
                    "methods",
                    format!(
                        "the domain `{name}` has no {UNIFORM_PRIOR_FILE} (the hand-made initial model `uniform-prior` plans with), so it cannot run uniform-prior"
                    ),
                ));
            }
            if original.is_some() {
                let missing: Vec<&str> = methods
                    .iter()
                    .filter(|m| !before.is_some_and(|d| d.methods.contains(m)))
                    .map(|m| m.name())
                    .collect();
                if !missing.is_empty() {
                    return Err(ExperimentError::bad(
                        "methods",
                        format!(
                            "the replayed experiment did not run {} on `{name}`",
                            missing.join(", ")
                        ),
                    ));
                }
            }
            grid.push(DomainMethods {
                domain: name.clone(),
                methods,
            });
        }
        Ok(grid)
    }

    /// Who answers the methods that ask (none when no method does), and its label.
    fn proposer(
        &self,
        request: &ExperimentRequest,
        grid: &[DomainMethods],
        original: &Original,
    ) -> Result<(Option<ProposerChoice>, String), ExperimentError> {
        let asks: Vec<&str> = Method::ALL
            .into_iter()
            .filter(|m| m.needs_proposer() && grid.iter().any(|d| d.methods.contains(m)))
            .map(Method::name)
            .collect();
        let proposer = if asks.is_empty() {
            None
        } else {
            request.proposer.clone()
        };
        let label = match &proposer {
            None if !asks.is_empty() => {
                return Err(ExperimentError::bad(
                    "proposer",
                    format!(
                        "{} need a proposer: openai, replay:EXPERIMENT or scripted:FILE",
                        asks.join(", ")
                    ),
                ))
            }
            None => "none (no method asks a proposer)".to_string(),
            Some(ProposerChoice::Openai) => match &self.inner.llm {
                Some(client) => format!("LLM ({})", client.model()),
                None => {
                    return Err(ExperimentError::bad(
                        "proposer",
                        "no LLM is configured: set LLM_BASE_URL and LLM_MODEL (and LLM_API_KEY if the endpoint needs one)",
                    ))
                }
            },
            Some(ProposerChoice::Scripted(text)) => {
                let (learning, actions) = spec::split_script(text);
                let learns = asks.iter().any(|m| *m != Method::DirectLlm.name());
                if learns {
                    Script::parse(&learning).map_err(|e| {
                        ExperimentError::bad("proposer", format!("the script does not parse: {e}"))
                    })?;
                }
                if asks.contains(&Method::DirectLlm.name()) && actions.is_empty() {
                    return Err(ExperimentError::bad(
                        "proposer",
                        "the script has no `=== action` replies for direct-llm",
                    ));
                }
                SCRIPTED_LABEL.to_string()
            }
            Some(ProposerChoice::Replay(id)) => {
                let (original, _) = original.as_ref().expect("a replay has its original");
                format!("replay of experiment {id}: {}", original.proposer_label)
            }
        };

        Ok((proposer, label))
    }
}

/// The seeds and episodes asked (a replay's by default), and every bound of the request.
fn sizes(
    request: &mut ExperimentRequest,
    original: &Original,
) -> Result<(usize, usize), ExperimentError> {
    if let Some((_, spec)) = &original {
        if request.domains.is_empty() {
            request.domains = spec.domains();
        }
    }
    let seeds = request
        .seeds
        .or(original.as_ref().map(|(_, s)| s.seeds))
        .unwrap_or(spec::DEFAULT_SEEDS);
    let episodes = request
        .episodes
        .or(original.as_ref().map(|(_, s)| s.episodes))
        .unwrap_or(spec::DEFAULT_EPISODES);
    if request.domains.is_empty() {
        return Err(ExperimentError::bad("domains", "name at least one domain"));
    }
    if request.domains.len() > spec::MAX_DOMAINS {
        return Err(ExperimentError::bad(
            "domains",
            format!("at most {} domains", spec::MAX_DOMAINS),
        ));
    }
    if !(1..=spec::MAX_SEEDS).contains(&seeds) {
        return Err(ExperimentError::bad(
            "seeds",
            format!("seeds must be 1 to {}, not {seeds}", spec::MAX_SEEDS),
        ));
    }
    if !(1..=spec::MAX_EPISODES).contains(&episodes) {
        return Err(ExperimentError::bad(
            "episodes",
            format!(
                "episodes must be 1 to {}, not {episodes}",
                spec::MAX_EPISODES
            ),
        ));
    }
    for (field, value) in [
        ("particles", request.particles),
        ("expansions", request.expansions),
        ("jobs", request.jobs),
    ] {
        if value == Some(0) {
            return Err(ExperimentError::bad(
                field,
                format!("{field} must be at least 1"),
            ));
        }
    }
    if request.jobs.is_some_and(|j| j > spec::MAX_JOBS) {
        return Err(ExperimentError::bad(
            "jobs",
            format!("at most {} cells at once", spec::MAX_JOBS),
        ));
    }
    if request
        .demos
        .is_some_and(|n| n == 0 || n > crate::domain::demos::MAX_EPISODES)
    {
        return Err(ExperimentError::bad(
            "demos",
            format!(
                "record 1 to {} demonstrations",
                crate::domain::demos::MAX_EPISODES
            ),
        ));
    }
    crate::app::learn::budget::check_bounds(request.parallel, request.max_tokens)
        .map_err(|(field, message)| ExperimentError::bad(field, message))?;
    if request.budget.is_some_and(|b| b > tree::MAX_BUDGET) {
        return Err(ExperimentError::bad(
            "budget",
            format!("at most {} refinements per kind", tree::MAX_BUDGET),
        ));
    }
    if request
        .smoothing
        .is_some_and(|c| !(c.is_finite() && c > 0.0 && c <= tree::MAX_SMOOTHING))
    {
        return Err(ExperimentError::bad(
            "smoothing",
            format!("a positive number up to {}", tree::MAX_SMOOTHING),
        ));
    }

    Ok((seeds, episodes))
}

/// A replay runs at most the seeds and episodes of the experiment it replays.
fn replay_fits(original: &Original, seeds: usize, episodes: usize) -> Result<(), ExperimentError> {
    if let Some((original, spec)) = &original {
        if seeds > spec.seeds || episodes > spec.episodes {
            return Err(ExperimentError::bad(
                "seeds",
                format!(
                    "experiment {} ran {} seeds × {} episodes; a replay can run at most as many",
                    original.id, spec.seeds, spec.episodes
                ),
            ));
        }
    }

    Ok(())
}

/// A value the replay takes from the replayed experiment: the request's must be absent or equal.
fn inherit<T: PartialEq + std::fmt::Debug + Copy>(
    asked: &mut Option<T>,
    original: Option<T>,
    field: &'static str,
) -> Result<(), ExperimentError> {
    match (*asked, original) {
        (None, o) => {
            *asked = o;
            Ok(())
        }
        (Some(a), o) if Some(a) == o => Ok(()),
        (Some(a), o) => Err(ExperimentError::bad(
            field,
            format!(
                "a replay keeps the replayed experiment's {field} ({}), not {a:?}",
                o.map_or_else(|| "the domain's".to_string(), |v| format!("{v:?}"))
            ),
        )),
    }
}

/// The git commit of the checkout at `dir` (`-dirty` when it has changes), or `unknown`.
fn git_commit(dir: &std::path::Path) -> String {
    let run = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(dir)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match run(&["rev-parse", "HEAD"]) {
        Some(commit) if !commit.is_empty() => {
            let dirty = run(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty {
                format!("{commit}-dirty")
            } else {
                commit
            }
        }
        _ => "unknown".into(),
    }
}
