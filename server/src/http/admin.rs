//! `/v1/admin`: what only admins may do (list users, revoke a user's tokens). Users and their
//! first tokens are made on the server's own command line (`pomdp-coder admin create-user`).

use axum::extract::{Path, State};
use axum::Json;
use serde_json::{json, Value};

use super::auth::Caller;
use super::error::{ApiError, ErrorBody};
use super::AppState;

/// Every user (admins only).
#[utoipa::path(get, path = "/v1/admin/users", tag = "admin",
    responses((status = 200, description = "`{users: [...]}`"), (status = 403, body = ErrorBody)))]
pub async fn users(State(state): State<AppState>, caller: Caller) -> Result<Json<Value>, ApiError> {
    caller.require_admin()?;
    Ok(Json(json!({ "users": state.store.users().await? })))
}

/// Revoke every token of a user (admins only).
#[utoipa::path(post, path = "/v1/admin/users/{name}/revoke", tag = "admin", params(("name" = String, Path)),
    responses((status = 200, description = "`{revoked: n}`"), (status = 403, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn revoke(
    State(state): State<AppState>,
    caller: Caller,
    Path(name): Path<String>,
) -> Result<Json<Value>, ApiError> {
    caller.require_admin()?;
    let revoked = state
        .store
        .revoke_tokens(&name)
        .await?
        .ok_or_else(|| ApiError::not_found("user", &name))?;
    Ok(Json(json!({ "revoked": revoked })))
}
