//! `/v1/learning-runs` and `/v1/model-sets`: learning runs (start, status with progress, the
//! tree's nodes and every LLM exchange, cancel, server-sent progress events) and the model sets
//! they produce or that are assembled from submitted programs.
//!
//! A run is a job off the request path: starting one stores it (`queued`) and answers 201, a task
//! drives it, and a restarted server resumes every unfinished run (`Learner::resumable_runs`).

use std::convert::Infallible;

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::Json;
use futures_util::stream::{self, Stream, StreamExt};
use guest_sdk::ModelKind;
use serde::Deserialize;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use utoipa::ToSchema;

use super::auth::Caller;
use super::error::{ApiError, ApiJson, ErrorBody};
use super::AppState;
use crate::learn::{LearnError, LearnEvent, Learner, RunRequest};
use crate::store::learning::ModelSetRow;
use crate::store::StoreError;

impl From<LearnError> for ApiError {
    fn from(e: LearnError) -> ApiError {
        match e {
            LearnError::NotFound(m) => ApiError::new(StatusCode::NOT_FOUND, "not_found", m),
            LearnError::BadRequest(m) => {
                ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid_request", m)
            }
            LearnError::Busy(m) => ApiError::conflict(m),
            LearnError::Store(StoreError::LimitReached(m)) => {
                ApiError::too_many("too_many_runs", m)
            }
            LearnError::Store(s) => s.into(),
            LearnError::Service(m) => ApiError::internal(m),
        }
    }
}

/// Drives run `id` to its end in a task of its own (progress goes to the event channel).
pub fn spawn_drive(learner: Learner, id: String) {
    tokio::spawn(async move {
        if let Err(e) = learner.drive(&id).await {
            tracing::warn!(run_id = %id, error = %e, "learning run stopped");
        }
    });
}

/// Start a learning run: `{"dataset_id", "kinds", "proposer": "openai" | "tabular" | {"scripted": TEXT} | {"replay": RUN}, "budget", "smoothing", "seed", "continue_from"}`.
#[utoipa::path(post, path = "/v1/learning-runs", tag = "learning",
    responses((status = 201, description = "The run's summary (state `queued`)"), (status = 404, body = ErrorBody),
              (status = 422, body = ErrorBody), (status = 429, body = ErrorBody)))]
pub async fn create(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<RunRequest>,
) -> Result<(StatusCode, Json<Value>), ApiError> {
    let user = &caller.0;
    if let Some(budget) = request.budget {
        if budget > 1000 {
            return Err(ApiError::invalid(
                "budget",
                format!("at most 1000 refinements per kind, not {budget}"),
            ));
        }
    }
    if let Some(c) = request.smoothing {
        if !c.is_finite() || c <= 0.0 || c > 1e6 {
            return Err(ApiError::invalid(
                "smoothing",
                "a positive number up to 1e6",
            ));
        }
    }
    let limit = Some(state.limits.max_runs_per_user);
    let run = state
        .learner
        .create_run_within(&user.id, request, limit)
        .await?;
    spawn_drive(state.learner.clone(), run.id.clone());
    let summary = state.learner.status(&user.id, &run.id).await?;
    Ok((StatusCode::CREATED, Json(json!(summary))))
}

/// The caller's learning runs, newest first.
#[utoipa::path(get, path = "/v1/learning-runs", tag = "learning", responses((status = 200, description = "`{runs: [...]}`")))]
pub async fn list(State(state): State<AppState>, caller: Caller) -> Result<Json<Value>, ApiError> {
    Ok(Json(
        json!({ "runs": state.learner.runs(&caller.0.id).await? }),
    ))
}

/// A run's status and progress per kind.
#[utoipa::path(get, path = "/v1/learning-runs/{id}", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "The run's summary"), (status = 404, body = ErrorBody)))]
pub async fn show(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let summary = state
        .learner
        .status(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    Ok(Json(json!(summary)))
}

/// The run's tree: every node with its source, outcome, coverages and Beta parameters.
#[utoipa::path(get, path = "/v1/learning-runs/{id}/nodes", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "`{nodes: [...]}`"), (status = 404, body = ErrorBody)))]
pub async fn nodes(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let nodes = state
        .learner
        .nodes(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    Ok(Json(json!({ "nodes": nodes })))
}

/// Every LLM exchange of the run: prompt, response, model, tokens, latency.
#[utoipa::path(get, path = "/v1/learning-runs/{id}/exchanges", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "`{exchanges: [...]}`"), (status = 404, body = ErrorBody)))]
pub async fn exchanges(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let exchanges = state
        .learner
        .exchanges(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    Ok(Json(json!({ "exchanges": exchanges })))
}

/// Cancel a run (a finished run stays as it is: 409).
#[utoipa::path(post, path = "/v1/learning-runs/{id}/cancel", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "The run's summary"), (status = 404, body = ErrorBody), (status = 409, body = ErrorBody)))]
pub async fn cancel(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    match state.learner.cancel(&caller.0.id, &id).await? {
        None => Err(ApiError::not_found("learning run", &id)),
        Some(false) => Err(ApiError::conflict("the run has already finished")),
        Some(true) => {
            let summary = state.learner.status(&caller.0.id, &id).await?;
            Ok(Json(json!(summary)))
        }
    }
}

fn terminal(state: &str) -> bool {
    matches!(state, "succeeded" | "failed" | "cancelled")
}

/// Progress as server-sent events: first the run's summary (`status`), then each exchange, node,
/// kind and run event as it happens; the stream ends when the run does.
#[utoipa::path(get, path = "/v1/learning-runs/{id}/events", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "text/event-stream"), (status = 404, body = ErrorBody)))]
pub async fn events(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Sse<impl Stream<Item = Result<Event, Infallible>>>, ApiError> {
    // Subscribe before reading the status, so no event falls between the two.
    let receiver = state.learner.subscribe();
    let summary = state
        .learner
        .status(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("learning run", &id))?;
    let done = terminal(&summary.state);
    let first = Event::default()
        .event("status")
        .json_data(&summary)
        .expect("a summary serializes");
    let events = stream::unfold(
        (receiver, id, done),
        |(mut receiver, id, done)| async move {
            if done {
                return None;
            }
            loop {
                match receiver.recv().await {
                    Ok(event) => {
                        let (run_id, name, ends) = match &event {
                            LearnEvent::Run { run_id, state, .. } => {
                                (run_id.clone(), "run", terminal(state))
                            }
                            LearnEvent::Exchange { run_id, .. } => {
                                (run_id.clone(), "exchange", false)
                            }
                            LearnEvent::Node { run_id, .. } => (run_id.clone(), "node", false),
                            LearnEvent::Kind { run_id, .. } => (run_id.clone(), "kind", false),
                        };
                        if run_id != id {
                            continue;
                        }
                        let sse = Event::default()
                            .event(name)
                            .json_data(&event)
                            .expect("an event serializes");
                        return Some((Ok(sse), (receiver, id, ends)));
                    }
                    Err(tokio::sync::broadcast::error::RecvError::Lagged(n)) => {
                        let sse = Event::default().event("lagged").data(format!(
                            "{n} events were dropped; GET the run for its state"
                        ));
                        return Some((Ok(sse), (receiver, id, false)));
                    }
                    Err(tokio::sync::broadcast::error::RecvError::Closed) => return None,
                }
            }
        },
    );
    let all = stream::once(async move { Ok(first) }).chain(events);
    Ok(Sse::new(all).keep_alive(KeepAlive::default()))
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

fn model_set_view(row: &ModelSetRow) -> Value {
    let mut programs: Value = serde_json::from_str(&row.programs).unwrap_or(Value::Null);
    if let Some(map) = programs.as_object_mut() {
        for entry in map.values_mut() {
            if let Some(e) = entry.as_object_mut() {
                e.remove("source");
            }
        }
    }
    json!({
        "id": row.id,
        "domain": row.domain,
        "run_id": row.run_id,
        "programs": programs,
        "created_at": row.created_at,
    })
}

/// Assemble a model set from programs.
#[utoipa::path(post, path = "/v1/model-sets", tag = "learning", request_body = AssembleModelSet,
    responses((status = 201, description = "The model set"), (status = 404, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn assemble(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<AssembleModelSet>,
) -> Result<(StatusCode, Json<Value>), ApiError> {
    let user = &caller.0;
    let domain = state.registry.find(&user.id, &request.domain)?;
    if request.programs.is_empty() {
        return Err(ApiError::invalid("programs", "name at least one program"));
    }
    let mut programs = serde_json::Map::new();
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
        if row.outcome != "ok" {
            return Err(ApiError::invalid(
                &field,
                format!("program `{id}` did not run ({})", row.outcome),
            ));
        }
        let report: Value = serde_json::from_str(&row.report).unwrap_or(Value::Null);
        programs.insert(
            kind.name().to_string(),
            json!({
                "program_id": id,
                "source": row.source,
                "coverage": report["coverage"],
                "train_coverage": report["train_coverage"],
                "test_coverage": report["test_coverage"],
            }),
        );
    }
    let row = state
        .store
        .insert_model_set(&user.id, domain.name(), &Value::Object(programs))
        .await?;
    Ok((StatusCode::CREATED, Json(model_set_view(&row))))
}

/// The caller's model sets.
#[utoipa::path(get, path = "/v1/model-sets", tag = "learning", responses((status = 200, description = "`{model_sets: [...]}`")))]
pub async fn model_sets(
    State(state): State<AppState>,
    caller: Caller,
) -> Result<Json<Value>, ApiError> {
    let rows = state.store.model_sets(&caller.0.id).await?;
    Ok(Json(
        json!({ "model_sets": rows.iter().map(model_set_view).collect::<Vec<_>>() }),
    ))
}

/// A model set, with its programs' sources.
#[utoipa::path(get, path = "/v1/model-sets/{id}", tag = "learning", params(("id" = String, Path)),
    responses((status = 200, description = "The model set"), (status = 404, body = ErrorBody)))]
pub async fn model_set(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let row = state
        .store
        .model_set(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("model set", &id))?;
    let mut view = model_set_view(&row);
    view["programs"] = serde_json::from_str(&row.programs).unwrap_or(Value::Null);
    Ok(Json(view))
}
