//! `/v1/learning-runs` and `/v1/model-sets`: learning runs (start, status with progress, the
//! tree's nodes and every LLM exchange, cancel, server-sent progress events) and the model sets
//! they produce or that are assembled from submitted programs.
//!
//! A run is a job off the request path: starting one stores it (`queued`) and answers 201, a task
//! drives it, and a restarted server resumes every unfinished run (`Learner::resumable_runs`).

use std::convert::Infallible;

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::sse::{Event, Sse};
use axum::Json;
use futures_util::stream::Stream;
use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use utoipa::ToSchema;

use super::auth::Caller;
use super::error::{ApiError, ApiJson, ApiQuery, DeleteQuery, ErrorBody};
use super::events::job_events;
use super::AppState;
use crate::app::deletes::{self, Deleted};
use crate::app::evaluate::CoverageAnswer;
use crate::app::learn::views::{
    ExchangeList, ModelSetList, ModelSetProgram, ModelSetView, NodeList,
};
use crate::app::learn::{LearnError, LearnEvent, Learner, RunRequest, RunState, RunSummary};
use crate::guest::builder::Outcome;
use crate::store::deletes::ResourceKind;
use crate::store::StoreError;

impl From<LearnError> for ApiError {
    fn from(e: LearnError) -> ApiError {
        match e {
            LearnError::NotFound(m) => ApiError::new(StatusCode::NOT_FOUND, "not_found", m),
            LearnError::BadRequest(m) => {
                ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid_request", m)
            }
            LearnError::Invalid(field, message) => ApiError::invalid(field, message),
            LearnError::Domain(d) => d.into(),
            // As the same `record` of `POST /v1/datasets` answers.
            LearnError::Demo(d) => d.into(),
            LearnError::Busy(m) => ApiError::conflict(m),
            LearnError::Store(StoreError::LimitReached(m)) => {
                ApiError::too_many("too_many_runs", m)
            }
            LearnError::Store(s) => s.into(),
            LearnError::Service(m) => ApiError::internal(m),
        }
    }
}

/// Starts run `id`: on a shared database it is queued for whichever process works (this one
/// unless `--no-work`, or a worker; `again` for a resume), else driven here by [`spawn_drive`].
pub fn start(state: &AppState, id: String, again: bool) {
    if state.store.postgres_url().is_none() {
        return spawn_drive(state.learner.clone(), id);
    }
    let experiments = state.experiments.clone();
    tokio::spawn(async move {
        if let Err(e) = experiments.queue_run(&id, again).await {
            tracing::error!(run_id = %id, error = %e, "the learning run was not queued");
        }
    });
}

/// Drives run `id` to its end in a task of its own (progress goes to the event channel).
pub fn spawn_drive(learner: Learner, id: String) {
    tokio::spawn(async move {
        if let Err(e) = learner.drive(&id).await {
            tracing::warn!(run_id = %id, error = %e, "learning run stopped");
        }
    });
}

/// Start a learning run: `{"dataset_id", "kinds", "proposer": "openai" | "tabular" | {"scripted": TEXT} | {"replay": RUN}, "budget", "smoothing", "seed", "continue_from"}`; on an observation-only dataset also `"floor"` and `"given"` (without `given`, the four kinds are learned jointly, in one tree named `all`).
#[utoipa::path(post, operation_id = "create_learning_run", path = "/v1/learning-runs", tag = "learning", request_body = RunRequest,
    responses((status = 201, description = "The run (state `queued`)", body = RunSummary), (status = 404, description = "Not found (or not yours)", body = ErrorBody),
              (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody), (status = 429, description = "A rate or a cap exceeded", body = ErrorBody)))]
pub async fn create(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<RunRequest>,
) -> Result<(StatusCode, Json<RunSummary>), ApiError> {
    let user = &caller.0;
    let cap = Some(state.limits.caps.runs);
    let run = state
        .learner
        .create_run_within(&user.id, request, cap)
        .await?;
    start(&state, run.id.clone(), false);
    let summary = state
        .learner
        .status(&user.id, &run.id)
        .await?
        .ok_or_else(|| ApiError::internal("the new run vanished"))?;
    Ok((StatusCode::CREATED, Json(summary)))
}

/// `GET /v1/learning-runs`.
#[derive(Serialize, Deserialize, ToSchema)]
pub struct RunList {
    /// Newest first.
    pub runs: Vec<RunSummary>,
}

/// The caller's learning runs, newest first.
#[utoipa::path(get, operation_id = "list_learning_runs", path = "/v1/learning-runs", tag = "learning", responses((status = 200, description = "The caller's runs", body = RunList)))]
pub async fn list(
    State(state): State<AppState>,
    caller: Caller,
) -> Result<Json<RunList>, ApiError> {
    Ok(Json(RunList {
        runs: state.learner.runs(&caller.0.id).await?,
    }))
}

/// A run's status and progress per kind.
#[utoipa::path(get, operation_id = "show_learning_run", path = "/v1/learning-runs/{id}", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "The run", body = RunSummary), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn show(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<RunSummary>, ApiError> {
    let summary = state
        .learner
        .status(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    Ok(Json(summary))
}

/// The run's tree: every node with its source, outcome, coverages, Beta parameters and what
/// reading its reply changed (`reading`: `[{action, item, line, reason}]`).
#[utoipa::path(get, operation_id = "learning_run_nodes", path = "/v1/learning-runs/{id}/nodes", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "The run's nodes", body = NodeList), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn nodes(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<NodeList>, ApiError> {
    let nodes = state
        .learner
        .nodes(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    Ok(Json(NodeList { nodes }))
}

/// Every LLM exchange of the run: prompt, response, model, tokens, latency, and what reading the
/// response changed (`reading`: `[{action, item, line, reason}]`).
#[utoipa::path(get, operation_id = "learning_run_exchanges", path = "/v1/learning-runs/{id}/exchanges", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "The run's exchanges", body = ExchangeList), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn exchanges(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<ExchangeList>, ApiError> {
    let exchanges = state
        .learner
        .exchanges(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    Ok(Json(ExchangeList { exchanges }))
}

/// `POST /v1/learning-runs/{id}/resume`.
#[derive(Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ResumeRun {
    /// The run's new token budget (it must exceed what the run has spent); the run's own when
    /// absent.
    #[serde(default)]
    pub max_tokens: Option<i64>,
}

/// Resume a run that stopped at its token budget (state `budget_exhausted`) or by a failure,
/// optionally with a larger budget: it goes on from where it stopped, every answered exchange
/// reused, never asked again.
#[utoipa::path(post, operation_id = "resume_learning_run", path = "/v1/learning-runs/{id}/resume", tag = "learning", params(("id" = String, Path)), request_body = ResumeRun,
    responses((status = 202, description = "The run (state `queued`)", body = RunSummary), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 409, description = "Conflicts with the resource's state", body = ErrorBody),
              (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody), (status = 429, description = "A rate or a cap exceeded", body = ErrorBody)))]
pub async fn resume(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiJson(request): ApiJson<ResumeRun>,
) -> Result<(StatusCode, Json<RunSummary>), ApiError> {
    let user = &caller.0;
    let cap = Some(state.limits.caps.runs);
    state
        .learner
        .resume_with(&user.id, &id, request.max_tokens, cap)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    start(&state, id.clone(), true);
    let summary = state
        .learner
        .status(&user.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    Ok((StatusCode::ACCEPTED, Json(summary)))
}

/// Cancel a run (a finished run stays as it is: 409).
#[utoipa::path(post, operation_id = "cancel_learning_run", path = "/v1/learning-runs/{id}/cancel", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "The run", body = RunSummary), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 409, description = "Conflicts with the resource's state", body = ErrorBody)))]
pub async fn cancel(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<RunSummary>, ApiError> {
    match state.learner.cancel(&caller.0.id, &id).await? {
        None => Err(ApiError::not_found("learning run", &id)),
        Some(false) => Err(ApiError::conflict("the run has already finished")),
        Some(true) => state
            .learner
            .status(&caller.0.id, &id)
            .await?
            .map(Json)
            .ok_or_else(|| ApiError::not_found("learning run", &id)),
    }
}

fn terminal(state: &RunState) -> bool {
    state.is_terminal()
}

/// Progress as server-sent events: first the run's summary (`status`), then each exchange, node,
/// kind and run event as it happens; the stream ends when the run does.
#[utoipa::path(get, operation_id = "learning_run_events", path = "/v1/learning-runs/{id}/events", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "Server-sent events: `status` (the run), then `exchange`, `node`, `kind` and `run` events", content_type = "text/event-stream", body = String), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn events(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Sse<impl Stream<Item = Result<Event, Infallible>>>, ApiError> {
    let slot = state.streams.open(&caller.0.id)?;
    // Subscribe before reading the status, so no event falls between the two.
    let receiver = state.learner.subscribe();
    let summary = state
        .learner
        .status(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    let done = summary.state.is_terminal();
    Ok(job_events(
        slot,
        &summary,
        done,
        receiver,
        "run",
        move |event| {
            let (run_id, name, ends) = match event {
                LearnEvent::Run { run_id, state, .. } => (run_id, "run", terminal(state)),
                LearnEvent::Exchange { run_id, .. } => (run_id, "exchange", false),
                LearnEvent::Node { run_id, .. } => (run_id, "node", false),
                LearnEvent::Kind { run_id, .. } => (run_id, "kind", false),
            };
            (*run_id == id).then_some((name, ends))
        },
    ))
}

/// `POST /v1/model-sets`: a model set from submitted programs, one per kind (a kind left out is
/// the domain's oracle's when a session uses the set).
#[derive(Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AssembleModelSet {
    pub domain: String,
    /// Kind → the id of one of the caller's programs of that kind (outcome `ok`).
    pub programs: BTreeMap<String, String>,
}

/// Assemble a model set from programs.
#[utoipa::path(post, operation_id = "assemble_model_set", path = "/v1/model-sets", tag = "learning", request_body = AssembleModelSet,
    responses((status = 201, description = "The model set", body = ModelSetView), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody)))]
pub async fn assemble(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<AssembleModelSet>,
) -> Result<(StatusCode, Json<ModelSetView>), ApiError> {
    let user = &caller.0;
    let domain = state.registry.find(&user.id, &request.domain)?;
    if request.programs.is_empty() {
        return Err(ApiError::invalid("programs", "name at least one program"));
    }
    let mut programs = BTreeMap::new();
    for (kind_name, id) in &request.programs {
        let field = format!("programs.{kind_name}");
        let kind = ModelKind::parse(kind_name).ok_or_else(|| {
            ApiError::invalid(&field, format!("`{kind_name}` is not a model kind"))
        })?;
        let row = state
            .store
            .program(&user.id, id)
            .await?
            .ok_or_else(|| ApiError::not_found("program", id))?;
        if row.domain != domain.name() || row.kind != kind.name() {
            return Err(ApiError::invalid(
                &field,
                format!(
                    "program `{id}` is a {} program of `{}`",
                    row.kind, row.domain
                ),
            ));
        }
        if row.outcome != Outcome::Ok {
            return Err(ApiError::invalid(
                &field,
                format!("program `{id}` did not run ({})", row.outcome),
            ));
        }
        let report: CoverageAnswer =
            crate::store::json_column("programs", &row.id, "report", &row.report)?;
        programs.insert(
            kind.name().to_string(),
            ModelSetProgram {
                sequence: None,
                program_id: Some(id.clone()),
                source: Some(row.source),
                outcome: Some(row.outcome),
                coverage: report.coverage,
                train_coverage: report.train_coverage,
                test_coverage: report.test_coverage,
            },
        );
    }
    let programs = crate::store::learning::ModelSetPrograms(programs);
    let row = state
        .store
        .insert_model_set(&user.id, domain.name(), &programs)
        .await?;
    Ok((StatusCode::CREATED, Json(ModelSetView::of(&row, false)?)))
}

/// The caller's model sets.
#[utoipa::path(get, operation_id = "list_model_sets", path = "/v1/model-sets", tag = "learning", responses((status = 200, description = "The caller's model sets", body = ModelSetList)))]
pub async fn model_sets(
    State(state): State<AppState>,
    caller: Caller,
) -> Result<Json<ModelSetList>, ApiError> {
    let rows = state.store.model_sets(&caller.0.id).await?;
    Ok(Json(ModelSetList {
        model_sets: rows
            .iter()
            .map(|r| ModelSetView::of(r, false))
            .collect::<Result<_, _>>()?,
    }))
}

/// A model set, with its programs' sources.
#[utoipa::path(get, operation_id = "show_model_set", path = "/v1/model-sets/{id}", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "The model set, with its programs' sources", body = ModelSetView), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn model_set(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<ModelSetView>, ApiError> {
    let row = state
        .store
        .model_set(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("model set", &id))?;
    Ok(Json(ModelSetView::of(&row, true)?))
}

/// Delete a learning run (its tree and every LLM exchange with it): refused (409 `referenced`, naming them) while its model set, the experiments that made it or runs that continue or replay it refer to it,
/// unless `?cascade=true`, which deletes exactly those too (and what refers to them); refused
/// (409 `in_use`) while any of it is live.
#[utoipa::path(delete, operation_id = "delete_learning_run", path = "/v1/learning-runs/{id}", tag = "learning", params(("id" = String, Path), DeleteQuery),
    responses((status = 200, description = "Deleted, with the dependents deleted with it", body = Deleted), (status = 404, description = "Not found (or not yours)", body = ErrorBody),
              (status = 409, description = "Other stored work refers to it, or some of it is live: nothing was deleted", body = ErrorBody)))]
pub async fn delete_run(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiQuery(query): ApiQuery<DeleteQuery>,
) -> Result<Json<Deleted>, ApiError> {
    let kind = ResourceKind::LearningRun;
    Ok(Json(
        deletes::delete(&state.store, &caller.0.id, kind, &id, query.cascade).await?,
    ))
}

/// Delete a model set: refused (409 `referenced`, naming them) while sessions that plan with it, experiments whose episodes planned with it or runs that take kinds from it refer to it,
/// unless `?cascade=true`, which deletes exactly those too (and what refers to them); refused
/// (409 `in_use`) while any of it is live.
#[utoipa::path(delete, operation_id = "delete_model_set", path = "/v1/model-sets/{id}", tag = "learning", params(("id" = String, Path), DeleteQuery),
    responses((status = 200, description = "Deleted, with the dependents deleted with it", body = Deleted), (status = 404, description = "Not found (or not yours)", body = ErrorBody),
              (status = 409, description = "Other stored work refers to it, or some of it is live: nothing was deleted", body = ErrorBody)))]
pub async fn delete_model_set(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiQuery(query): ApiQuery<DeleteQuery>,
) -> Result<Json<Deleted>, ApiError> {
    let kind = ResourceKind::ModelSet;
    Ok(Json(
        deletes::delete(&state.store, &caller.0.id, kind, &id, query.cascade).await?,
    ))
}
