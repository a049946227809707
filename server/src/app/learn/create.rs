//! Creating a run: the request checked step by step (the dataset, its kind, the proposer, the
//! settings' bounds) and stored as `queued`. A replay takes the replayed run's data and
//! settings; a run on an observation-only dataset learns the four kinds jointly (one tree,
//! `all`), so it names no kinds, nor the tabular baseline, which counts states.

use guest_sdk::ModelKind;

use super::{
    parse_kinds, parse_settings, LearnError, Learner, ProposerSpec, RunRequest, RunSettings,
    RunState,
};
use crate::guest::modelset::Models;
use crate::llm::Script;
use crate::logic::tree::{self, Target};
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
        let store = &self.inner.store;
        let (dataset_id, episodes, domain_name, kinds, settings) = match &request.proposer {
            ProposerSpec::Replay(source_id) => {
                let source = store.run(user_id, source_id).await?.ok_or_else(|| {
                    LearnError::NotFound(format!("no learning run {source_id} to replay"))
                })?;
                if source.state != RunState::Succeeded {
                    return Err(LearnError::BadRequest(format!(
                        "run {source_id} is {}; only a finished run can be replayed",
                        source.state
                    )));
                }
                let s = parse_settings(&source)?;
                let kinds: Vec<ModelKind> = parse_kinds(&source)?;
                let settings = RunSettings {
                    proposer: request.proposer.clone(),
                    parallel: request.parallel.unwrap_or(s.parallel),
                    max_tokens: request.max_tokens.or(s.max_tokens),
                    ..s
                };
                (
                    source.dataset_id,
                    source.episodes,
                    source.domain,
                    kinds,
                    settings,
                )
            }
            spec => {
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
                if let Some(c) = &continued {
                    if c.domain != dataset.domain {
                        return Err(LearnError::BadRequest(format!(
                            "run {} learned {}, not {}",
                            c.id, c.domain, dataset.domain
                        )));
                    }
                }
                let seen = dataset.observation_only;
                let given = request.given.clone();
                match &given {
                    Some(_) if !seen => {
                        return Err(LearnError::Invalid(
                            "given",
                            format!("`given` applies to observation-only datasets; dataset {dataset_id} has its states, so every kind is scored alone"),
                        ))
                    }
                    Some(Models::Oracle) if domain.oracle_source()?.is_none() => {
                        return Err(LearnError::Invalid(
                            "given",
                            format!(
                                "the domain `{}` has no oracle to take the other kinds from",
                                domain.name()
                            ),
                        ))
                    }
                    Some(Models::Oracle) => {}
                    Some(Models::Set(id)) => {
                        let set = store.model_set(user_id, id).await?.ok_or_else(|| {
                            LearnError::Invalid("given", format!("no model set {id} of yours (or `oracle`)"))
                        })?;
                        if set.domain != dataset.domain {
                            return Err(LearnError::Invalid(
                                "given",
                                format!("model set {id} is for {}, not {}", set.domain, dataset.domain),
                            ));
                        }
                    }
                    None => {}
                }
                let joint = seen && given.is_none();
                if let Some(c) = &continued {
                    let earlier = parse_settings(c)?;
                    if (earlier.joint, &earlier.given) != (joint, &given) {
                        return Err(LearnError::BadRequest(format!(
                            "run {} learned {}; this one would learn {}",
                            c.id,
                            describe(earlier.joint, &earlier.given),
                            describe(joint, &given)
                        )));
                    }
                }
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
                let floor =
                    crate::logic::evidence::EvidenceSettings::checked(None, request.floor, None)
                        .map_err(|(field, message)| {
                            LearnError::Invalid(field, format!("`{field}` {message}"))
                        })?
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
                        Some(c) => parse_kinds(c)?,
                        None => domain.spec.kinds.clone(),
                    },
                };
                match spec {
                    ProposerSpec::Openai if self.inner.llm.is_none() => {
                        return Err(LearnError::BadRequest(
                            "no LLM is configured: set LLM_BASE_URL and LLM_MODEL (and LLM_API_KEY if the endpoint needs one)".into(),
                        ))
                    }
                    ProposerSpec::Scripted(text) => {
                        Script::parse(text).map_err(|e| {
                            LearnError::BadRequest(format!("the script does not parse: {e}"))
                        })?;
                    }
                    _ => {}
                }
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
                (
                    dataset_id,
                    dataset.episodes,
                    dataset.domain,
                    kinds,
                    settings,
                )
            }
        };
        check_speed(settings.parallel, settings.max_tokens)?;
        let label = match &settings.proposer {
            ProposerSpec::Openai => format!(
                "LLM ({})",
                self.inner.llm.as_ref().map(|c| c.model()).unwrap_or("?")
            ),
            ProposerSpec::Tabular => "tabular (training counts)".into(),
            ProposerSpec::Scripted(_) => crate::llm::SCRIPTED_LABEL.into(),
            ProposerSpec::Replay(id) => format!("replay of run {id}"),
        };
        // One tree a kind, or the joint one.
        let kind_names: Vec<String> = if settings.joint {
            vec![Target::All.name().to_string()]
        } else {
            kinds.iter().map(|k| k.name().to_string()).collect()
        };
        let settings_json = serde_json::to_string(&settings).expect("settings serialize");
        Ok(store
            .create_run(NewRun {
                user_id,
                dataset_id: &dataset_id,
                episodes,
                domain: &domain_name,
                kinds: &kind_names,
                proposer: settings.proposer.name(),
                proposer_label: &label,
                settings: &settings_json,
                max_active,
            })
            .await?)
    }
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
        if !matches!(run.state, RunState::BudgetExhausted | RunState::Failed) {
            return Err(LearnError::Busy(format!(
                "run {run_id} is {}; only a run stopped at its budget or by a failure resumes",
                run.state
            )));
        }
        let mut settings = parse_settings(&run)?;
        if let Some(max) = max_tokens {
            check_speed(settings.parallel, Some(max))?;
            let exchanges = store.exchanges(&run.id, None).await?;
            let spent: i64 = super::budget::answered(&exchanges)
                .map(|((p, c), _)| p + c)
                .sum();
            if max <= spent {
                return Err(LearnError::Invalid(
                    "max_tokens",
                    format!("the run has spent {spent} tokens; a budget to go on must exceed it, not {max}"),
                ));
            }
            settings.max_tokens = Some(max);
        }
        let json = serde_json::to_string(&settings).expect("settings serialize");
        if !store
            .requeue_job(Jobs::LearningRuns, user_id, run_id, &json, max_active)
            .await?
        {
            return Err(LearnError::Busy(format!(
                "run {run_id} changed state meanwhile"
            )));
        }
        Ok(store.run(user_id, run_id).await?)
    }
}

/// The bounds of `parallel` and `max_tokens`, the field named.
pub(super) fn check_speed(parallel: usize, max_tokens: Option<i64>) -> Result<(), LearnError> {
    super::budget::check_bounds(Some(parallel), max_tokens)
        .map_err(|(field, message)| LearnError::Invalid(field, message))
}
