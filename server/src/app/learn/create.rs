//! Creating a run: the request checked step by step (the dataset, its kind, the proposer, the
//! settings' bounds) and stored as `queued`. A replay takes the replayed run's data and
//! settings; a run on an observation-only dataset learns the four kinds jointly (one tree,
//! `all`), so it names no kinds, nor the tabular baseline, which counts states.

use guest_sdk::ModelKind;

use super::{LearnError, Learner, ProposerSpec, RunRequest, RunSettings, RunState};
use crate::app::jobs;
use crate::domain::Domain;
use crate::guest::modelset::Models;
use crate::llm::Script;
use crate::logic::tree::{self, Target};
use crate::store::datasets::DatasetRow;
use crate::store::jobs::Jobs;
use crate::store::learning::{NewRun, RunRow};

impl Learner {
    /// [`Learner::create_run_within`] once any recording is a dataset.
    pub(super) async fn create_run_checked(
        &self,
        user_id: &str,
        request: RunRequest,
        max_active: Option<usize>,
    ) -> Result<RunRow, LearnError> {
        let plan = match &request.proposer {
            ProposerSpec::Replay(source_id) => {
                self.replay_plan(user_id, source_id, &request).await?
            }
            spec => self.new_plan(user_id, spec, &request).await?,
        };
        let settings = &plan.settings;
        check_speed(settings.parallel, settings.max_tokens)?;
        let label = self.proposer_label(&settings.proposer);
        // One tree a kind, or the joint one.
        let trees: Vec<Target> = if settings.joint {
            vec![Target::All]
        } else {
            plan.kinds.iter().copied().map(Target::Kind).collect()
        };
        Ok(self
            .inner
            .store
            .create_run(NewRun {
                user_id,
                dataset_id: &plan.dataset_id,
                episodes: plan.episodes,
                domain: &plan.domain,
                kinds: &trees,
                proposer: settings.proposer.name(),
                proposer_label: &label,
                settings,
                max_active,
            })
            .await?)
    }

    /// A replay's plan: the replayed run's data and settings, with the request's proposer,
    /// parallelism and token budget.
    async fn replay_plan(
        &self,
        user_id: &str,
        source_id: &str,
        request: &RunRequest,
    ) -> Result<Plan, LearnError> {
        let source = self
            .inner
            .store
            .run(user_id, source_id)
            .await?
            .ok_or_else(|| {
                LearnError::NotFound(format!("no learning run {source_id} to replay"))
            })?;
        if source.state != RunState::Succeeded {
            return Err(LearnError::BadRequest(format!(
                "run {source_id} is {}; only a finished run can be replayed",
                source.state
            )));
        }
        let s = source.settings.clone();
        Ok(Plan {
            kinds: source.model_kinds(),
            settings: RunSettings {
                proposer: request.proposer.clone(),
                parallel: request.parallel.unwrap_or(s.parallel),
                max_tokens: request.max_tokens.or(s.max_tokens),
                ..s
            },
            dataset_id: source.dataset_id,
            episodes: source.episodes,
            domain: source.domain,
        })
    }

    /// A new run's plan: its dataset (or the continued run's), what it learns and how, each
    /// part of the request checked against the dataset and the domain.
    async fn new_plan(
        &self,
        user_id: &str,
        spec: &ProposerSpec,
        request: &RunRequest,
    ) -> Result<Plan, LearnError> {
        let store = &self.inner.store;
        let continued = match &request.continue_from {
            Some(id) => Some(store.run(user_id, id).await?.ok_or_else(|| {
                LearnError::NotFound(format!("no learning run {id} to continue"))
            })?),
            None => None,
        };
        let dataset_id = request
            .dataset_id
            .clone()
            .or_else(|| continued.as_ref().map(|r| r.dataset_id.clone()))
            .ok_or_else(|| LearnError::BadRequest("a run needs a `dataset_id`".into()))?;
        let dataset = store
            .dataset(user_id, &dataset_id)
            .await?
            .ok_or_else(|| LearnError::NotFound(format!("no dataset {dataset_id}")))?;
        if dataset.episodes == 0 {
            return Err(LearnError::BadRequest(format!(
                "dataset {dataset_id} has no episodes"
            )));
        }
        let domain = self.domain(user_id, &dataset.domain)?;
        if let Some(c) = continued.as_ref().filter(|c| c.domain != dataset.domain) {
            return Err(LearnError::BadRequest(format!(
                "run {} learned {}, not {}",
                c.id, c.domain, dataset.domain
            )));
        }
        let seen = dataset.observation_only;
        let given = request.given.clone();
        self.check_given(user_id, &dataset, &domain, &given).await?;
        let joint = seen && given.is_none();
        if let Some(c) = &continued {
            let earlier = &c.settings;
            if (earlier.joint, &earlier.given) != (joint, &given) {
                return Err(LearnError::BadRequest(format!(
                    "run {} learned {}; this one would learn {}",
                    c.id,
                    describe(earlier.joint, &earlier.given),
                    describe(joint, &given)
                )));
            }
        }
        check_for_observed(&dataset_id, seen, joint, spec, request)?;
        let floor = crate::logic::evidence::EvidenceSettings::checked(None, request.floor, None)
            .map_err(|(field, message)| LearnError::Invalid(field, format!("`{field}` {message}")))?
            .floor;
        let kinds = match &request.kinds {
            _ if joint => ModelKind::ALL.to_vec(),
            Some(k) if k.is_empty() => {
                return Err(LearnError::BadRequest("`kinds` is empty".into()))
            }
            Some(k) => {
                let mut k = k.clone();
                k.sort();
                k.dedup();
                k
            }
            None => match &continued {
                Some(c) => c.model_kinds(),
                None => domain.spec.kinds.clone(),
            },
        };
        self.check_proposer(spec)?;
        let (budget, smoothing) = tree_settings(request)?;
        let settings = RunSettings {
            budget,
            smoothing,
            seed: request.seed.unwrap_or(0),
            proposer: spec.clone(),
            refines: *spec != ProposerSpec::Tabular,
            continue_from: continued.map(|c| c.id),
            reading: Default::default(),
            joint,
            floor,
            given,
            parallel: request.parallel.unwrap_or(1),
            max_tokens: request.max_tokens,
            fit: request.fit.unwrap_or(false),
        };
        Ok(Plan {
            dataset_id,
            episodes: dataset.episodes,
            domain: dataset.domain,
            kinds,
            settings,
        })
    }

    /// Checks `given`, where the kinds a run does not learn come from: only on an
    /// observation-only dataset, the oracle of a domain that has one, or a model set of the
    /// user's for the dataset's domain.
    async fn check_given(
        &self,
        user_id: &str,
        dataset: &DatasetRow,
        domain: &Domain,
        given: &Option<Models>,
    ) -> Result<(), LearnError> {
        let dataset_id = &dataset.id;
        match given {
            Some(_) if !dataset.observation_only => Err(LearnError::Invalid(
                "given",
                format!("`given` applies to observation-only datasets; dataset {dataset_id} has its states, so every kind is scored alone"),
            )),
            Some(Models::Oracle) if domain.oracle_source()?.is_none() => Err(LearnError::Invalid(
                "given",
                format!(
                    "the domain `{}` has no oracle to take the other kinds from",
                    domain.name()
                ),
            )),
            Some(Models::Set(id)) => {
                let set = self.inner.store.model_set(user_id, id).await?.ok_or_else(|| {
                    LearnError::Invalid("given", format!("no model set {id} of yours (or `oracle`)"))
                })?;
                if set.domain != dataset.domain {
                    return Err(LearnError::Invalid(
                        "given",
                        format!("model set {id} is for {}, not {}", set.domain, dataset.domain),
                    ));
                }
                Ok(())
            }
            Some(Models::Oracle) | None => Ok(()),
        }
    }

    /// Checks that the proposer can run here: an LLM is configured, a script parses.
    fn check_proposer(&self, spec: &ProposerSpec) -> Result<(), LearnError> {
        match spec {
            ProposerSpec::Openai if self.inner.llm.is_none() => Err(LearnError::BadRequest(
                "no LLM is configured: set LLM_BASE_URL and LLM_MODEL (and LLM_API_KEY if the endpoint needs one)".into(),
            )),
            ProposerSpec::Scripted(text) => Script::parse(text)
                .map(|_| ())
                .map_err(|e| LearnError::BadRequest(format!("the script does not parse: {e}"))),
            _ => Ok(()),
        }
    }

    /// The proposer as the run shows it.
    fn proposer_label(&self, proposer: &ProposerSpec) -> String {
        match proposer {
            ProposerSpec::Openai => format!(
                "LLM ({})",
                self.inner.llm.as_ref().map(|c| c.model()).unwrap_or("?")
            ),
            ProposerSpec::Tabular => "tabular (training counts)".into(),
            ProposerSpec::Scripted(_) => crate::llm::SCRIPTED_LABEL.into(),
            ProposerSpec::Replay(id) => format!("replay of run {id}"),
        }
    }
}

/// What a checked request makes: the run's dataset, domain, kinds and settings.
struct Plan {
    dataset_id: String,
    episodes: i64,
    domain: String,
    kinds: Vec<ModelKind>,
    settings: RunSettings,
}

/// Checks what only fits datasets with or without states: the joint tree learns all four
/// kinds, the tabular baseline needs states, `floor` is an evidence setting.
fn check_for_observed(
    dataset_id: &str,
    seen: bool,
    joint: bool,
    spec: &ProposerSpec,
    request: &RunRequest,
) -> Result<(), LearnError> {
    if joint
        && request
            .kinds
            .as_ref()
            .is_some_and(|k| ModelKind::ALL.iter().any(|a| !k.contains(a)))
    {
        return Err(LearnError::Invalid(
            "kinds",
            format!("dataset {dataset_id} is observation-only: without states no kind can be scored alone, so the four kinds are learned jointly (leave `kinds` out, or name `given`, the model set the other kinds are taken from)"),
        ));
    }
    if seen && *spec == ProposerSpec::Tabular {
        return Err(LearnError::BadRequest(format!(
            "dataset {dataset_id} is observation-only: the tabular baseline counts states, which it does not have"
        )));
    }
    if !seen && request.floor.is_some() {
        return Err(LearnError::Invalid(
            "floor",
            "`floor` is an evidence setting: it applies to observation-only datasets only".into(),
        ));
    }
    Ok(())
}

/// The tree's refinement budget and smoothing constant, checked against their bounds.
fn tree_settings(request: &RunRequest) -> Result<(usize, f64), LearnError> {
    let smoothing = request.smoothing.unwrap_or(tree::DEFAULT_SMOOTHING);
    if !(smoothing.is_finite() && smoothing > 0.0 && smoothing <= tree::MAX_SMOOTHING) {
        return Err(LearnError::Invalid(
            "smoothing",
            format!(
                "`smoothing` must be a positive number up to {}, not {smoothing}",
                tree::MAX_SMOOTHING
            ),
        ));
    }
    let budget = request.budget.unwrap_or(tree::DEFAULT_BUDGET);
    if budget > tree::MAX_BUDGET {
        return Err(LearnError::Invalid(
            "budget",
            format!(
                "`budget` must be at most {} refinements per kind, not {budget}",
                tree::MAX_BUDGET
            ),
        ));
    }
    Ok((budget, smoothing))
}

/// What a run learns from, in words, for a refused continuation.
fn describe(joint: bool, given: &Option<Models>) -> String {
    match (joint, given) {
        (true, _) => "the four kinds jointly, from episodes without states".into(),
        (false, Some(g)) => format!("kinds from episodes without states, the others from {g}"),
        (false, None) => "each kind from episodes with their states".into(),
    }
}

impl Learner {
    /// Queues run `run_id` of `user_id` again after it stopped at its token budget (or
    /// failed), with `max_tokens` as its new budget when given (it must then exceed what the
    /// run has spent). `None`: no such run. The caller drives it.
    pub async fn resume_with(
        &self,
        user_id: &str,
        run_id: &str,
        max_tokens: Option<i64>,
        max_active: Option<usize>,
    ) -> Result<Option<RunRow>, LearnError> {
        let store = &self.inner.store;
        let Some(run) = store.run(user_id, run_id).await? else {
            return Ok(None);
        };
        let stopped = jobs::Stopped {
            jobs: Jobs::LearningRuns,
            user_id,
            id: run_id,
            state: run.state,
            settings: run.settings.clone(),
        };
        let spent = async {
            let exchanges = store.exchanges(&run.id, None).await?;
            Ok(super::budget::answered(&exchanges)
                .map(|((p, c), _)| p + c)
                .sum())
        };
        jobs::resume_with(store, stopped, max_tokens, spent, max_active).await?;
        Ok(store.run(user_id, run_id).await?)
    }
}

impl jobs::Budgeted for RunSettings {
    fn set_max_tokens(&mut self, max: i64) -> Result<(), (&'static str, String)> {
        super::budget::check_bounds(Some(self.parallel), Some(max))?;
        self.max_tokens = Some(max);
        Ok(())
    }
}

/// The bounds of `parallel` and `max_tokens`, the field named.
pub(super) fn check_speed(parallel: usize, max_tokens: Option<i64>) -> Result<(), LearnError> {
    super::budget::check_bounds(Some(parallel), max_tokens)
        .map_err(|(field, message)| LearnError::Invalid(field, message))
}
