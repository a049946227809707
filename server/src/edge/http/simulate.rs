//! `/v1/simulate`: a model set as a simulator for someone else's code (a Gymnasium
//! environment's `reset` and `step`), stateless: the caller holds the state and sends it back.

use axum::extract::State;
use axum::Json;

use super::auth::Caller;
use super::error::{ApiError, ApiJson, ErrorBody};
use super::AppState;
use crate::app::simulate::{self, SimulateReset, SimulateStep, SimulatedReset, SimulatedStep};

/// Draw the initial state of the world seeded `seed` (as a session's world with that seed
/// starts) and an observation of it; nothing is stored.
#[utoipa::path(post, operation_id = "simulate_reset", path = "/v1/simulate/reset", tag = "simulate", request_body = SimulateReset,
    responses((status = 200, description = "The initial state and an observation of it", body = SimulatedReset),
              (status = 404, description = "No such domain (or not yours)", body = ErrorBody),
              (status = 422, description = "A well-formed request that cannot apply (no such model set, an action the domain does not have, a model that failed)", body = ErrorBody),
              (status = 429, description = "A rate exceeded", body = ErrorBody)))]
pub async fn reset(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<SimulateReset>,
) -> Result<Json<SimulatedReset>, ApiError> {
    let user = &caller.0;
    let domain = state.registry.find(&user.id, &request.domain)?;
    Ok(Json(
        simulate::reset(&state.sessions, &user.id, domain, request).await?,
    ))
}

/// Step `step` of the world seeded `seed` from the given state (what a session's world with
/// that seed draws at that step): the next state, the observation, the reward, done; nothing is
/// stored.
#[utoipa::path(post, operation_id = "simulate_step", path = "/v1/simulate/step", tag = "simulate", request_body = SimulateStep,
    responses((status = 200, description = "What the step drew", body = SimulatedStep),
              (status = 404, description = "No such domain (or not yours)", body = ErrorBody),
              (status = 422, description = "A well-formed request that cannot apply (no such model set, a value that is no state or action of the domain, a model that failed)", body = ErrorBody),
              (status = 429, description = "A rate exceeded", body = ErrorBody)))]
pub async fn step(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<SimulateStep>,
) -> Result<Json<SimulatedStep>, ApiError> {
    let user = &caller.0;
    let domain = state.registry.find(&user.id, &request.domain)?;
    Ok(Json(
        simulate::step(&state.sessions, &user.id, domain, request).await?,
    ))
}
