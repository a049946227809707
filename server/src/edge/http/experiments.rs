//! `/v1/experiments`: the paper's experiments as jobs (start, list, status with progress per
//! cell, server-sent progress, results as JSON, the summary CSV, the figure, the report, cancel),
//! a thin door onto `experiments::Experiments`.
//!
//! An experiment runs off the request path like a learning run: starting one stores it
//! (`queued`) and answers 201, a task drives it, and a restarted server resumes every unfinished
//! experiment. Each user has at most `max_experiments_per_user` going at once; another user's
//! experiment answers 404.

use std::convert::Infallible;

use axum::extract::{Path, State};
use axum::http::{header, StatusCode};
use axum::response::sse::{Event, Sse};
use axum::response::{IntoResponse, Response};
use axum::Json;
use futures_util::stream::Stream;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::auth::Caller;
use super::error::{ApiError, ApiJson, ApiQuery, DeleteQuery, ErrorBody};
use super::events::job_events;
use super::AppState;
use crate::app::deletes::{self, Deleted};
use crate::app::experiments::outputs::Outputs;
use crate::app::experiments::results::ResultsDocument;
use crate::app::experiments::{
    ExperimentError, ExperimentEvent, ExperimentRequest, ExperimentStatus, Experiments,
};
use crate::store::deletes::ResourceKind;
use crate::store::StoreError;

impl From<ExperimentError> for ApiError {
    fn from(e: ExperimentError) -> ApiError {
        match e {
            ExperimentError::NotFound(m) => ApiError::new(StatusCode::NOT_FOUND, "not_found", m),
            ExperimentError::BadRequest { field, message } => ApiError::invalid(field, message),
            ExperimentError::Busy(m) | ExperimentError::Conflict(m) => ApiError::conflict(m),
            ExperimentError::Store(StoreError::LimitReached(m)) => {
                ApiError::too_many("too_many_experiments", m)
            }
            ExperimentError::Store(s) => s.into(),
            ExperimentError::Service(m) => ApiError::internal(m),
        }
    }
}

/// The caller's experiments, newest first (without their cells).
#[derive(Serialize, Deserialize, ToSchema)]
pub struct ExperimentList {
    pub experiments: Vec<ExperimentStatus>,
}

/// Drives experiment `id` to its end in a task of its own (progress goes to the event channel).
pub fn spawn_drive(experiments: Experiments, id: String) {
    tokio::spawn(async move {
        if let Err(e) = experiments.drive(&id, None).await {
            tracing::warn!(experiment_id = %id, error = %e, "experiment stopped");
        }
    });
}

/// Start an experiment: `{"domains", "methods", "seeds", "episodes", "proposer": "openai" |
/// {"scripted": TEXT} | {"replay": EXPERIMENT}, "particles", "expansions", "budget", "smoothing",
/// "jobs"}`.
#[utoipa::path(post, operation_id = "create_experiment", path = "/v1/experiments", tag = "experiments", request_body = ExperimentRequest,
    responses((status = 201, body = ExperimentStatus, description = "The experiment (state `queued`)"),
              (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody), (status = 429, description = "A rate or a cap exceeded", body = ErrorBody)))]
pub async fn create(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<ExperimentRequest>,
) -> Result<(StatusCode, Json<ExperimentStatus>), ApiError> {
    let user = &caller.0;
    let row = state
        .experiments
        .create(
            &user.id,
            request,
            Default::default(),
            "POST /v1/experiments",
            Some(state.limits.caps.experiments),
        )
        .await?;
    spawn_drive(state.experiments.clone(), row.id.clone());
    let status = state
        .experiments
        .status(&user.id, &row.id)
        .await?
        .ok_or_else(|| ApiError::not_found("experiment", &row.id))?;
    Ok((StatusCode::CREATED, Json(status)))
}

/// The caller's experiments, newest first.
#[utoipa::path(get, operation_id = "list_experiments", path = "/v1/experiments", tag = "experiments",
    responses((status = 200, description = "The caller's experiments", body = ExperimentList)))]
pub async fn list(
    State(state): State<AppState>,
    caller: Caller,
) -> Result<Json<ExperimentList>, ApiError> {
    Ok(Json(ExperimentList {
        experiments: state.experiments.list(&caller.0.id).await?,
    }))
}

/// An experiment's state and progress per cell.
#[utoipa::path(get, operation_id = "show_experiment", path = "/v1/experiments/{id}", tag = "experiments", params(("id" = String, Path)),
    responses((status = 200, description = "The experiment with its progress per cell", body = ExperimentStatus), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn show(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<ExperimentStatus>, ApiError> {
    state
        .experiments
        .status(&caller.0.id, &id)
        .await?
        .map(Json)
        .ok_or_else(|| ApiError::not_found("experiment", &id))
}

/// Every finished episode with its normalized return, the summary per (domain, method), the
/// normalizers and the appendix tables (what `results.json` holds).
#[utoipa::path(get, operation_id = "experiment_results", path = "/v1/experiments/{id}/results", tag = "experiments", params(("id" = String, Path)),
    responses((status = 200, description = "Every episode, the summary and the tables", body = ResultsDocument), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn results(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<ResultsDocument>, ApiError> {
    state
        .experiments
        .results(&caller.0.id, &id)
        .await?
        .map(Json)
        .ok_or_else(|| ApiError::not_found("experiment", &id))
}

async fn outputs(state: &AppState, caller: &Caller, id: &str) -> Result<Outputs, ApiError> {
    state
        .experiments
        .outputs(&caller.0.id, id)
        .await?
        .ok_or_else(|| ApiError::not_found("experiment", id))
}

fn text(content_type: &'static str, body: String) -> Response {
    ([(header::CONTENT_TYPE, content_type)], body).into_response()
}

/// `summary.csv`: per (domain, method) the mean normalized return, its standard error, the
/// success rate and the episodes.
#[utoipa::path(get, operation_id = "experiment_summary_csv", path = "/v1/experiments/{id}/summary.csv", tag = "experiments", params(("id" = String, Path)),
    responses((status = 200, description = "The summary per domain and method", body = String, content_type = "text/csv"), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn summary_csv(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let o = outputs(&state, &caller, &id).await?;
    Ok(text("text/csv; charset=utf-8", o.summary_csv))
}

/// `figure.svg`: the paper's results figure.
#[utoipa::path(get, operation_id = "experiment_figure", path = "/v1/experiments/{id}/figure.svg", tag = "experiments", params(("id" = String, Path)),
    responses((status = 200, description = "The results figure", body = String, content_type = "image/svg+xml"), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn figure_svg(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let o = outputs(&state, &caller, &id).await?;
    Ok(text("image/svg+xml", o.figure_svg))
}

/// `report.md`: the figure and tables with the command, the settings, the proposer, the version
/// and the wall time.
#[utoipa::path(get, operation_id = "experiment_report", path = "/v1/experiments/{id}/report.md", tag = "experiments", params(("id" = String, Path)),
    responses((status = 200, description = "The report: the figure, the tables, the settings", body = String, content_type = "text/markdown"), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn report_md(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let o = outputs(&state, &caller, &id).await?;
    Ok(text("text/markdown; charset=utf-8", o.report_md))
}

/// `POST /v1/experiments/{id}/resume`.
#[derive(Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ResumeExperiment {
    /// The experiment's new token budget (it must exceed what the experiment has spent); its
    /// own when absent.
    #[serde(default)]
    pub max_tokens: Option<i64>,
}

/// Resume an experiment that stopped at its token budget (state `budget_exhausted`) or by a
/// failure, optionally with a larger budget: every stored episode and answered exchange is
/// kept, and its learning runs go on where they stopped.
#[utoipa::path(post, operation_id = "resume_experiment", path = "/v1/experiments/{id}/resume", tag = "experiments", params(("id" = String, Path)), request_body = ResumeExperiment,
    responses((status = 202, description = "The experiment (state `queued`)", body = ExperimentStatus), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 409, description = "Conflicts with the resource's state", body = ErrorBody),
              (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody), (status = 429, description = "A rate or a cap exceeded", body = ErrorBody)))]
pub async fn resume(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiJson(request): ApiJson<ResumeExperiment>,
) -> Result<(StatusCode, Json<ExperimentStatus>), ApiError> {
    let user = &caller.0;
    let cap = Some(state.limits.caps.experiments);
    state
        .experiments
        .resume_with(&user.id, &id, request.max_tokens, cap)
        .await?
        .ok_or_else(|| ApiError::not_found("experiment", &id))?;
    spawn_drive(state.experiments.clone(), id.clone());
    let status = state
        .experiments
        .status(&user.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("experiment", &id))?;
    Ok((StatusCode::ACCEPTED, Json(status)))
}

/// Cancel an experiment and its unfinished learning runs (a finished one stays as it is: 409).
#[utoipa::path(post, operation_id = "cancel_experiment", path = "/v1/experiments/{id}/cancel", tag = "experiments", params(("id" = String, Path)),
    responses((status = 200, description = "The experiment, cancelled", body = ExperimentStatus), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 409, description = "It has already ended", body = ErrorBody)))]
pub async fn cancel(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<ExperimentStatus>, ApiError> {
    match state.experiments.cancel(&caller.0.id, &id).await? {
        None => Err(ApiError::not_found("experiment", &id)),
        Some(false) => Err(ApiError::conflict("the experiment has already finished")),
        Some(true) => state
            .experiments
            .status(&caller.0.id, &id)
            .await?
            .map(Json)
            .ok_or_else(|| ApiError::not_found("experiment", &id)),
    }
}

/// Progress as server-sent events: first the experiment's status (`status`), then each `cell`,
/// `learning`, `episode` and `state` event as it happens; the stream ends when the experiment
/// does.
#[utoipa::path(get, operation_id = "experiment_events", path = "/v1/experiments/{id}/events", tag = "experiments", params(("id" = String, Path)),
    responses((status = 200, description = "Server-sent events: `status` (the experiment), then `state`, `cell`, `learning` and `episode` events", content_type = "text/event-stream", body = String), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn events(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Sse<impl Stream<Item = Result<Event, Infallible>>>, ApiError> {
    let slot = state.streams.open(&caller.0.id)?;
    // Subscribe before reading the status, so no event falls between the two.
    let receiver = state.experiments.subscribe();
    let status = state
        .experiments
        .status(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("experiment", &id))?;
    let done = status.state.is_terminal();
    Ok(job_events(
        slot,
        &status,
        done,
        receiver,
        "experiment",
        move |event| {
            (event.experiment_id() == id).then(|| {
                let ends =
                    matches!(event, ExperimentEvent::State { state, .. } if state.is_terminal());
                (event.name(), ends)
            })
        },
    ))
}

/// Delete an experiment: its episodes, direct-LLM exchanges and outputs (the datasets and
/// learning runs it made stay yours; delete them on their own). Nothing refers to an
/// experiment; refused (409 `in_use`) while it is queued or running (cancel it first).
#[utoipa::path(delete, operation_id = "delete_experiment", path = "/v1/experiments/{id}", tag = "experiments", params(("id" = String, Path), DeleteQuery),
    responses((status = 200, description = "Deleted, with the dependents deleted with it", body = Deleted), (status = 404, description = "Not found (or not yours)", body = ErrorBody),
              (status = 409, description = "Other stored work refers to it, or some of it is live: nothing was deleted", body = ErrorBody)))]
pub async fn delete(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiQuery(query): ApiQuery<DeleteQuery>,
) -> Result<Json<Deleted>, ApiError> {
    let kind = ResourceKind::Experiment;
    Ok(Json(
        deletes::delete(&state.store, &caller.0.id, kind, &id, query.cascade).await?,
    ))
}
