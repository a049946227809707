//! `/v1/sessions`: planning sessions (create, list, show, plan, step, belief, a past step's
//! belief, close).

use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use axum::Json;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

use super::auth::Caller;
use super::error::{ApiError, ApiJson, ErrorBody};
use super::AppState;
use crate::app::sessions::{
    BeliefSummary, CreateSession, PlanAnswer, SessionView, StepAnswer, StepInput,
};

/// Create a session: a domain, a model set (`"oracle"`), optionally a simulated world.
#[utoipa::path(post, operation_id = "create_session", path = "/v1/sessions", tag = "sessions", request_body = CreateSession,
    responses((status = 201, description = "The session, with `id` and its initial belief", body = SessionView),
              (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody), (status = 429, description = "A rate or a cap exceeded", body = ErrorBody)))]
pub async fn create(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<CreateSession>,
) -> Result<(StatusCode, Json<SessionView>), ApiError> {
    let user = &caller.0;
    let domain = state.registry.find(&user.id, &request.domain)?;
    // Only sessions that can still take a step count: an ended one (done, or at its step
    // limit) stays readable until deleted but frees its slot.
    let cap = Some(state.limits.caps.sessions);
    let view = state
        .sessions
        .create(&user.id, domain, request, cap)
        .await?;
    Ok((StatusCode::CREATED, Json(view)))
}

/// `GET /v1/sessions`.
#[derive(Serialize, Deserialize, ToSchema)]
pub struct SessionList {
    /// Newest first, without `belief` and `history`.
    pub sessions: Vec<SessionView>,
}

/// The caller's open sessions, newest first.
#[utoipa::path(get, operation_id = "list_sessions", path = "/v1/sessions", tag = "sessions", responses((status = 200, description = "The caller's open sessions", body = SessionList)))]
pub async fn list(
    State(state): State<AppState>,
    caller: Caller,
) -> Result<Json<SessionList>, ApiError> {
    let sessions = state.sessions.list(&caller.0.id).await?;
    Ok(Json(SessionList { sessions }))
}

/// A session with its belief and history.
#[utoipa::path(get, operation_id = "show_session", path = "/v1/sessions/{id}", tag = "sessions", params(("id" = String, Path)),
    responses((status = 200, description = "The session with `belief` and `history`", body = SessionView), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn show(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<SessionView>, ApiError> {
    Ok(Json(state.sessions.show(&caller.0.id, &id).await?))
}

/// The planner's next action (nothing is stored).
#[utoipa::path(post, operation_id = "plan_session", path = "/v1/sessions/{id}/plan", tag = "sessions", params(("id" = String, Path)),
    responses((status = 200, description = "The next action", body = PlanAnswer), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 409, description = "Conflicts with the resource's state", body = ErrorBody)))]
pub async fn plan(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<PlanAnswer>, ApiError> {
    Ok(Json(state.sessions.plan(&caller.0.id, &id).await?))
}

/// Take a step: the action, and the observation when the session has no world.
#[utoipa::path(post, operation_id = "step_session", path = "/v1/sessions/{id}/step", tag = "sessions", params(("id" = String, Path)), request_body = StepInput,
    responses((status = 200, description = "What the step did", body = StepAnswer), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 409, description = "Conflicts with the resource's state", body = ErrorBody), (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody)))]
pub async fn step(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiJson(input): ApiJson<StepInput>,
) -> Result<Json<StepAnswer>, ApiError> {
    Ok(Json(state.sessions.step(&caller.0.id, &id, input).await?))
}

#[derive(Deserialize, IntoParams)]
pub struct BeliefQuery {
    /// How many of the most likely states to list (default 10, at most 1000).
    top: Option<usize>,
}

/// The belief: entropy, effective sample size, the most likely states, and a text picture.
#[utoipa::path(get, operation_id = "session_belief", path = "/v1/sessions/{id}/belief", tag = "sessions", params(("id" = String, Path), BeliefQuery),
    responses((status = 200, description = "The belief", body = BeliefSummary), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn belief(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    Query(query): Query<BeliefQuery>,
) -> Result<Json<BeliefSummary>, ApiError> {
    let top = query.top.unwrap_or(10).min(1000);
    Ok(Json(state.sessions.belief(&caller.0.id, &id, top).await?))
}

/// The belief step `step` left (the belief after it, as stored with the step), in the same shape
/// as the current belief. A step that ended the episode left the belief as it was.
#[utoipa::path(get, operation_id = "session_step_belief", path = "/v1/sessions/{id}/steps/{step}/belief", tag = "sessions",
    params(("id" = String, Path), ("step" = u64, Path, description = "The step's number (0 for the first)"), BeliefQuery),
    responses((status = 200, description = "The belief after the step", body = BeliefSummary),
              (status = 404, description = "No such session (or not yours): `not_found`; no such step: `step_not_found`; a step stored before beliefs were kept: `belief_not_kept`", body = ErrorBody)))]
pub async fn step_belief(
    State(state): State<AppState>,
    caller: Caller,
    Path((id, step)): Path<(String, u64)>,
    Query(query): Query<BeliefQuery>,
) -> Result<Json<BeliefSummary>, ApiError> {
    let top = query.top.unwrap_or(10).min(1000);
    Ok(Json(
        state
            .sessions
            .step_belief(&caller.0.id, &id, step, top)
            .await?,
    ))
}

/// Close a session (it answers 404 afterwards).
#[utoipa::path(delete, operation_id = "close_session", path = "/v1/sessions/{id}", tag = "sessions", params(("id" = String, Path)),
    responses((status = 204, description = "Closed"), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn close(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<StatusCode, ApiError> {
    state.sessions.close(&caller.0.id, &id).await?;
    Ok(StatusCode::NO_CONTENT)
}
