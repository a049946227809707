//! `/v1/datasets`: datasets of episodes for a domain (the demos format), checked against the
//! domain's own types before anything is stored. A dataset is full (every step with its states)
//! or observation-only (what the agent saw: `{action, observation, reward, done}`), and every
//! episode added to it is read as its kind says.

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::Json;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::auth::Caller;
use super::error::{ApiError, ApiJson, ApiQuery, DeleteQuery, ErrorBody};
use super::AppState;
use crate::app::deletes::{self, Deleted};
use crate::domain::dataset::{self, DataError, Step};
use crate::domain::demos::{self, DemoError, Policy, Recording};
use crate::domain::observed::{self, ObservedStep};
use crate::domain::Domain;
use crate::guest::fair::as_user;
use crate::logic::coverage::Split;
use crate::store::datasets::DatasetRow;
use crate::store::deletes::ResourceKind;

/// `POST /v1/datasets`.
#[derive(Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CreateDataset {
    pub domain: String,
    #[serde(default)]
    pub name: Option<String>,
    /// Episodes, each a list of steps `{state, action, observation, reward, done, next_state}`;
    /// in an observation-only dataset `{action, observation, reward, done}`.
    #[serde(default)]
    #[schema(value_type = Vec<Vec<DatasetStep>>)]
    pub episodes: Vec<Vec<serde_json::Value>>,
    /// The dataset holds what an agent saw, without states (default: false, or what `record`
    /// says). Its episodes are scored by their evidence and learned from jointly.
    #[serde(default)]
    pub observation_only: Option<bool>,
    /// Start from the domain's ten demonstrations (their states left out in an
    /// observation-only dataset).
    #[serde(default)]
    pub demos: bool,
    /// Record demonstrations in the domain's simulated world (after the demos, before the
    /// uploaded episodes).
    #[serde(default)]
    pub record: Option<RecordRequest>,
}

/// Demonstrations recorded in the domain's simulated world (its oracle run as the world).
#[derive(Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RecordRequest {
    /// Who demonstrates: `expert` (the domain's `expert.rs`, the default where it ships one),
    /// `planner` (the domain's planner acting on the true state, the default otherwise) or
    /// `random`.
    #[serde(default)]
    pub policy: Option<Policy>,
    /// Episodes to record (default 10, at most 1000).
    #[serde(default)]
    pub episodes: Option<usize>,
    /// The seed of the worlds and of the demonstrator (default 0).
    #[serde(default)]
    pub seed: Option<u64>,
    /// The share of steps on which a random action replaces the demonstrator's (default: the
    /// domain's `[demos] epsilon`, else 0.1).
    #[serde(default)]
    pub epsilon: Option<f64>,
    /// Record only what the agent saw: the dataset is observation-only.
    #[serde(default)]
    pub observation_only: Option<bool>,
}

/// A step of a dataset: a full one, or what the agent saw (an observation-only dataset's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(untagged)]
pub enum DatasetStep {
    Full(Step),
    Observed(ObservedStep),
}

/// Episodes of one dataset's kind, checked.
enum Checked {
    Full(Vec<Vec<Step>>),
    Observed(Vec<Vec<ObservedStep>>),
}

impl From<DemoError> for ApiError {
    fn from(e: DemoError) -> ApiError {
        match e {
            DemoError::Invalid(field, message) => {
                ApiError::invalid(&format!("record.{field}"), message)
            }
            DemoError::Unusable(message) => ApiError::invalid("record.policy", message),
            DemoError::Failed(..) => ApiError::new(
                StatusCode::UNPROCESSABLE_ENTITY,
                "model_failed",
                e.to_string(),
            ),
            DemoError::Service(message) => ApiError::internal(message),
            DemoError::Interrupted(i) => i.into(),
        }
    }
}

/// `POST /v1/datasets/{id}/episodes`.
#[derive(Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AddEpisodes {
    /// Steps of the dataset's kind: full, or without states in an observation-only dataset.
    #[schema(value_type = Vec<Vec<DatasetStep>>)]
    pub episodes: Vec<Vec<serde_json::Value>>,
}

/// Most episodes one request may carry.
const MAX_EPISODES_PER_REQUEST: usize = 10_000;

/// Reads `episodes` as steps of type `T`, a step that does not fit named by its path.
fn steps_of<T: serde::de::DeserializeOwned>(
    episodes: Vec<Vec<serde_json::Value>>,
    shape: &str,
) -> Result<Vec<Vec<T>>, ApiError> {
    episodes
        .into_iter()
        .enumerate()
        .map(|(i, episode)| {
            episode
                .into_iter()
                .enumerate()
                .map(|(j, step)| {
                    serde_json::from_value(step).map_err(|e| {
                        let path = format!("episodes[{i}][{j}]");
                        ApiError {
                            field: Some(path.clone()),
                            ..ApiError::new(
                                StatusCode::UNPROCESSABLE_ENTITY,
                                "invalid_body",
                                format!("{path}: not a step {shape}: {e}"),
                            )
                        }
                    })
                })
                .collect()
        })
        .collect()
}

/// Checks every value of `episodes` against `domain`'s types (in the domain's codec program),
/// read as full steps or, when `observation_only`, as what the agent saw.
async fn check(
    state: &AppState,
    user_id: &str,
    domain: &Domain,
    episodes: Vec<Vec<serde_json::Value>>,
    observation_only: bool,
) -> Result<Checked, ApiError> {
    if episodes.len() > MAX_EPISODES_PER_REQUEST {
        return Err(ApiError::invalid(
            "episodes",
            format!("at most {MAX_EPISODES_PER_REQUEST} episodes per request"),
        ));
    }
    if let Some(i) = episodes.iter().position(|e| e.is_empty()) {
        return Err(ApiError::invalid(
            &format!("episodes[{i}]"),
            "an episode needs at least one step",
        ));
    }
    let episodes = if observation_only {
        let seen: Vec<Vec<ObservedStep>> = steps_of(
            episodes,
            "of an observation-only dataset {action, observation, reward, done}",
        )?;
        // A full step sent to an observation-only dataset is kept as what its agent saw.
        let seen = seen
            .into_iter()
            .map(|e| e.into_iter().map(ObservedStep::without_states).collect())
            .collect();
        Checked::Observed(seen)
    } else {
        Checked::Full(steps_of(
            episodes,
            "{state, action, observation, reward, done, next_state} (a dataset without states is made with `observation_only`)",
        )?)
    };
    let codec = state
        .programs
        .codec(&domain.api)
        .await
        .map_err(ApiError::internal)?;
    let result = state
        .sandboxed(user_id, move || {
            let mut instance = codec.instantiate(0)?;
            let checked = match &episodes {
                Checked::Full(e) => {
                    let lines: Vec<usize> = (0..e.len()).collect();
                    dataset::encode(&mut instance, e, &lines).map(|_| ())
                }
                Checked::Observed(e) => {
                    let lines: Vec<usize> = (0..e.len()).collect();
                    observed::encode(&mut instance, e, &lines).map(|_| ())
                }
            };
            Ok::<_, crate::guest::sandbox::RunFailure>((episodes, checked))
        })
        .await?
        .map_err(ApiError::internal)?;
    let (episodes, checked) = result;
    match checked {
        Ok(()) => Ok(episodes),
        Err(DataError::Field {
            line,
            step,
            field,
            message,
        }) => {
            let path = format!("episodes[{line}][{step}].{field}");
            Err(ApiError::invalid(&path, format!("{path}: {message}")))
        }
        Err(DataError::Sandbox(f)) => Err(ApiError::internal(f)),
        Err(other) => Err(ApiError::invalid("episodes", other.to_string())),
    }
}

/// A dataset: its counts and the paper's train/test split.
#[derive(Serialize, Deserialize, ToSchema)]
pub struct DatasetView {
    pub id: String,
    pub domain: String,
    pub name: String,
    pub created_at: String,
    pub episodes: usize,
    pub steps: usize,
    /// Its steps carry no states: it is scored by evidence and learned from jointly.
    pub observation_only: bool,
    pub split: SplitView,
}

/// How a dataset's episodes are split (the paper's rule).
#[derive(Serialize, Deserialize, ToSchema)]
pub struct SplitView {
    pub test_episodes: usize,
    pub train_episodes: usize,
    /// The rule, in words.
    pub rule: String,
}

/// `GET /v1/datasets`.
#[derive(Serialize, Deserialize, ToSchema)]
pub struct DatasetList {
    pub datasets: Vec<DatasetView>,
}

impl DatasetView {
    fn of(row: &DatasetRow) -> DatasetView {
        let n = row.episodes.max(0) as usize;
        let test = (0..n)
            .filter(|&i| Split::of_episode(i, n) == Split::Test)
            .count();
        DatasetView {
            id: row.id.clone(),
            domain: row.domain.clone(),
            name: row.name.clone(),
            created_at: row.created_at.clone(),
            episodes: n,
            steps: row.steps.max(0) as usize,
            observation_only: row.observation_only,
            split: SplitView {
                test_episodes: test,
                train_episodes: n - test,
                rule: "the first half of the episodes is the test split".into(),
            },
        }
    }
}

/// Create a dataset for a domain (optionally from its demonstrations, and with episodes).
#[utoipa::path(post, operation_id = "create_dataset", path = "/v1/datasets", tag = "datasets", request_body = CreateDataset,
    responses((status = 201, description = "The dataset", body = DatasetView), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody)))]
pub async fn create(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<CreateDataset>,
) -> Result<(StatusCode, Json<DatasetView>), ApiError> {
    let domain = state.registry.find(&caller.0.id, &request.domain)?;
    let name = request
        .name
        .clone()
        .unwrap_or_else(|| format!("{} dataset", domain.name()));
    if name.len() > 200 {
        return Err(ApiError::invalid("name", "at most 200 bytes"));
    }
    let recorded_only = request.record.as_ref().and_then(|r| r.observation_only);
    let observation_only = match (request.observation_only, recorded_only) {
        (Some(a), Some(b)) if a != b => {
            return Err(ApiError::invalid(
                "record.observation_only",
                "differs from the dataset's `observation_only`",
            ))
        }
        (a, b) => a.or(b).unwrap_or(false),
    };
    let mut episodes = Vec::new();
    if request.demos {
        let text = tokio::fs::read_to_string(domain.demos_path())
            .await
            .map_err(|_| {
                ApiError::invalid(
                    "demos",
                    format!("the domain `{}` has no demonstrations", domain.name()),
                )
            })?;
        episodes = dataset::parse_jsonl(&text).map_err(ApiError::internal)?;
    }
    if let Some(record) = &request.record {
        let recording = Recording::resolve(
            &domain,
            record.policy,
            record.epsilon,
            record.episodes.unwrap_or(demos::EPISODES),
            record.seed.unwrap_or(0),
        )?;
        let budget = Some(state.limits.request_budget);
        let recorded = demos::record(&state.programs, domain.clone(), recording, budget);
        episodes.extend(as_user(&caller.0.id, recorded).await?);
    }
    let uploaded = check(
        &state,
        &caller.0.id,
        &domain,
        request.episodes,
        observation_only,
    )
    .await?;
    let source = match (request.demos, &request.record) {
        (_, Some(_)) => "record",
        (true, None) => "demos",
        (false, None) => "upload",
    };
    let (user, store) = (&caller.0.id, &state.store);
    let row = match uploaded {
        Checked::Full(more) => {
            episodes.extend(more);
            store
                .create_dataset(user, domain.name(), &name, &episodes, source)
                .await?
        }
        Checked::Observed(more) => {
            let mut seen = ObservedStep::episodes(&episodes);
            seen.extend(more);
            store
                .create_observed_dataset(user, domain.name(), &name, &seen, source)
                .await?
        }
    };
    Ok((StatusCode::CREATED, Json(DatasetView::of(&row))))
}

/// The caller's datasets.
#[utoipa::path(get, operation_id = "list_datasets", path = "/v1/datasets", tag = "datasets", responses((status = 200, description = "The caller's datasets", body = DatasetList)))]
pub async fn list(
    State(state): State<AppState>,
    caller: Caller,
) -> Result<Json<DatasetList>, ApiError> {
    let rows = state.store.datasets(&caller.0.id).await?;
    Ok(Json(DatasetList {
        datasets: rows.iter().map(DatasetView::of).collect(),
    }))
}

/// A dataset: counts and split.
#[utoipa::path(get, operation_id = "show_dataset", path = "/v1/datasets/{id}", tag = "datasets", params(("id" = String, Path)),
    responses((status = 200, description = "The dataset", body = DatasetView), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn show(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<DatasetView>, ApiError> {
    let row = state
        .store
        .dataset(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("dataset", &id))?;
    Ok(Json(DatasetView::of(&row)))
}

/// Append episodes (all or none).
#[utoipa::path(post, operation_id = "add_episodes", path = "/v1/datasets/{id}/episodes", tag = "datasets", params(("id" = String, Path)), request_body = AddEpisodes,
    responses((status = 200, description = "The dataset", body = DatasetView), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody)))]
pub async fn add_episodes(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiJson(request): ApiJson<AddEpisodes>,
) -> Result<Json<DatasetView>, ApiError> {
    let row = state
        .store
        .dataset(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("dataset", &id))?;
    let domain = state.registry.find(&caller.0.id, &row.domain)?;
    match check(
        &state,
        &caller.0.id,
        &domain,
        request.episodes,
        row.observation_only,
    )
    .await?
    {
        Checked::Full(e) => state.store.add_episodes(&id, &e, "upload").await?,
        Checked::Observed(e) => state.store.add_episodes(&id, &e, "upload").await?,
    };
    let row = state
        .store
        .dataset(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("dataset", &id))?;
    Ok(Json(DatasetView::of(&row)))
}

/// Delete a dataset and its episodes: refused (409 `referenced`, naming them) while learning
/// runs, experiments or programs refer to it, unless `?cascade=true`, which deletes exactly
/// those too (and what refers to them); refused (409 `in_use`) while any of it is live.
#[utoipa::path(delete, operation_id = "delete_dataset", path = "/v1/datasets/{id}", tag = "datasets", params(("id" = String, Path), DeleteQuery),
    responses((status = 200, description = "Deleted, with the dependents deleted with it", body = Deleted), (status = 404, description = "Not found (or not yours)", body = ErrorBody),
              (status = 409, description = "Other stored work refers to it, or some of it is live: nothing was deleted", body = ErrorBody)))]
pub async fn delete(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiQuery(query): ApiQuery<DeleteQuery>,
) -> Result<Json<Deleted>, ApiError> {
    let kind = ResourceKind::Dataset;
    Ok(Json(
        deletes::delete(&state.store, &caller.0.id, kind, &id, query.cascade).await?,
    ))
}

/// One episode of a dataset, step by step, each step with the text pictures of its values.
#[derive(Serialize, ToSchema)]
pub struct EpisodeView {
    /// Its position in the dataset (0 for the first).
    pub index: usize,
    /// Episodes in the dataset.
    pub episodes: usize,
    pub steps: Vec<StepView>,
}

/// A step of an episode with its pictures (drawn as the domain's `[picture]` says, else by the
/// shape of the values' JSON).
#[derive(Serialize, ToSchema)]
pub struct StepView {
    pub step: DatasetStep,
    /// The state before the action, as a text picture (none in an observation-only dataset).
    pub state_picture: Option<String>,
    /// The observation, as a text picture.
    pub observation_picture: String,
}

/// Episode `index` of a dataset, for reading it step by step (the console's dataset page).
#[utoipa::path(get, operation_id = "show_episode", path = "/v1/datasets/{id}/episodes/{index}", tag = "datasets", params(("id" = String, Path), ("index" = usize, Path)),
    responses((status = 200, description = "The episode", body = EpisodeView), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn episode(
    State(state): State<AppState>,
    caller: Caller,
    Path((id, index)): Path<(String, usize)>,
) -> Result<Json<EpisodeView>, ApiError> {
    let dataset = state
        .store
        .dataset(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("dataset", &id))?;
    // Drawn as the domain describes it; by the values' shape once the domain is gone.
    let domain = state.registry.find(&caller.0.id, &dataset.domain).ok();
    let picture = domain.as_ref().and_then(|d| d.spec.picture.as_ref());
    let mut episodes: Vec<Vec<DatasetStep>> = if dataset.observation_only {
        let seen = state.store.observed_episodes(&id).await?;
        seen.into_iter()
            .map(|e| e.into_iter().map(DatasetStep::Observed).collect())
            .collect()
    } else {
        let full = state.store.episodes(&id).await?;
        full.into_iter()
            .map(|e| e.into_iter().map(DatasetStep::Full).collect())
            .collect()
    };
    let count = episodes.len();
    if index >= count {
        return Err(ApiError::not_found("episode", &format!("{id}/{index}")));
    }
    let steps = episodes
        .swap_remove(index)
        .into_iter()
        .map(|step| {
            let (state, observation) = match &step {
                DatasetStep::Full(s) => (Some(&s.state), &s.observation),
                DatasetStep::Observed(s) => (None, &s.observation),
            };
            StepView {
                state_picture: state.map(|s| crate::domain::render::state(s, picture)),
                observation_picture: crate::domain::render::observation(observation, picture),
                step,
            }
        })
        .collect();
    Ok(Json(EpisodeView {
        index,
        episodes: count,
        steps,
    }))
}
