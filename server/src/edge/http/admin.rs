//! `/v1/admin`: what only admins may do (list users, revoke a user's tokens). Users and their
//! first tokens are made on the server's own command line (`pomdp-coder admin create-user`).

use axum::extract::{Path, State};
use axum::Json;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::auth::Caller;
use super::error::{ApiError, ErrorBody};
use super::AppState;

/// A user, as admins see it (never a token or its hash).
#[derive(Serialize, Deserialize, ToSchema)]
pub struct UserView {
    pub id: String,
    pub name: String,
    pub is_admin: bool,
    pub created_at: String,
}

/// `GET /v1/admin/users`.
#[derive(Serialize, Deserialize, ToSchema)]
pub struct UserList {
    pub users: Vec<UserView>,
}

/// `POST /v1/admin/users/{name}/revoke`.
#[derive(Serialize, Deserialize, ToSchema)]
pub struct Revoked {
    /// How many tokens were revoked.
    pub revoked: u64,
}

/// Every user (admins only).
#[utoipa::path(get, operation_id = "list_users", path = "/v1/admin/users", tag = "admin",
    responses((status = 200, description = "Every user", body = UserList), (status = 403, description = "Not allowed", body = ErrorBody)))]
pub async fn users(
    State(state): State<AppState>,
    caller: Caller,
) -> Result<Json<UserList>, ApiError> {
    caller.require_admin()?;
    let users = state
        .store
        .users()
        .await?
        .into_iter()
        .map(|u| UserView {
            id: u.id,
            name: u.name,
            is_admin: u.is_admin,
            created_at: u.created_at,
        })
        .collect();
    Ok(Json(UserList { users }))
}

/// Revoke every token of a user (admins only).
#[utoipa::path(post, operation_id = "revoke_user", path = "/v1/admin/users/{name}/revoke", tag = "admin", params(("name" = String, Path)),
    responses((status = 200, description = "The tokens revoked", body = Revoked), (status = 403, description = "Not allowed", body = ErrorBody), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn revoke(
    State(state): State<AppState>,
    caller: Caller,
    Path(name): Path<String>,
) -> Result<Json<Revoked>, ApiError> {
    caller.require_admin()?;
    let revoked = state
        .store
        .revoke_tokens(&name)
        .await?
        .ok_or_else(|| ApiError::not_found("user", &name))?;
    state.known_tokens.forget();
    Ok(Json(Revoked { revoked }))
}
