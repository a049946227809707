//! `/v1/domains`: the built-in domains and the caller's own.

use axum::extract::{Path, State};
use axum::Json;
use serde_json::{json, Value};

use super::auth::Caller;
use super::error::{ApiError, ErrorBody};
use super::AppState;
use crate::domain::Domain;

fn summary(domain: &Domain, builtin: bool) -> Value {
    let s = &domain.spec;
    json!({
        "name": s.name,
        "builtin": builtin,
        "description": s.description,
        "goal": s.goal,
        "actions": s.actions,
        "kinds": s.kinds,
        "discount": s.discount,
        "max_steps": s.max_steps,
        "planner": s.planner,
    })
}

/// The domains the caller can use.
#[utoipa::path(get, path = "/v1/domains", tag = "domains", responses((status = 200, description = "`{domains: [...]}`")))]
pub async fn list(State(state): State<AppState>, caller: Caller) -> Result<Json<Value>, ApiError> {
    let (builtin, own) = state.registry.names(&caller.0.id);
    let mut domains = Vec::new();
    for (names, is_builtin) in [(builtin, true), (own, false)] {
        for name in names {
            let domain = state.registry.find(&caller.0.id, &name)?;
            domains.push(summary(&domain, is_builtin));
        }
    }
    Ok(Json(json!({ "domains": domains })))
}

/// One domain: descriptions, `api.rs`, hyperparameters.
#[utoipa::path(get, path = "/v1/domains/{name}", tag = "domains", params(("name" = String, Path)),
    responses((status = 200, description = "The domain"), (status = 404, body = ErrorBody)))]
pub async fn show(
    State(state): State<AppState>,
    caller: Caller,
    Path(name): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let domain = state.registry.find(&caller.0.id, &name)?;
    let mut view = summary(&domain, state.registry.is_builtin(&name));
    view["api"] = json!(domain.api_source);
    view["planner_paper"] = json!(domain.spec.planner_paper);
    view["samples_per_condition"] = json!(domain.spec.samples_per_condition);
    Ok(Json(view))
}
