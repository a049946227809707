//! `/v1/domains`: the built-in domains and the caller's own, and registering one's own (kept
//! under `DATA/domains/<user id>/<name>/` once its sources validate and build).

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::Json;
use std::collections::BTreeMap;

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use super::auth::Caller;
use super::error::{ApiError, ApiJson, ApiQuery, DeleteQuery, ErrorBody};
use super::AppState;
use crate::app::deletes::Deleted;
use crate::app::domains::{Registration, RegistrationError};
use crate::domain::picture::Picture;
use crate::domain::{DemoSpec, Domain};
use crate::guest::source::reply::Change;
use crate::logic::plan::PlannerChoice;
use crate::logic::schema::ModelKindSchema;
use crate::logic::settings::{Overrides, PlannerSettings};

/// A domain as the API shows it. The list leaves out `api`, `planner_paper` and
/// `samples_per_condition` (show the domain for them).
#[derive(Serialize, Deserialize, ToSchema)]
pub struct DomainView {
    pub name: String,
    /// One of the project's own domains (else the caller's).
    pub builtin: bool,
    /// The environment description the prompts show.
    pub description: String,
    /// The goal description the prompts show.
    pub goal: String,
    /// The actions in their JSON form, in action-number order.
    #[schema(value_type = Vec<Value>)]
    pub actions: Vec<Value>,
    /// The model kinds learned.
    #[schema(value_type = Vec<ModelKindSchema>)]
    pub kinds: Vec<ModelKind>,
    pub discount: f64,
    pub max_steps: usize,
    /// The domain's `[planner]` table, as written (null when it has none).
    pub planner: Option<PlannerSettings>,
    /// The planner sessions and episodes use unless told otherwise, with every setting
    /// resolved (the default planner when the domain names none).
    pub default_planner: PlannerChoice,
    /// Whether it has an `oracle.rs` (a simulated world, the oracle model set).
    pub has_oracle: bool,
    /// Whether it has its own demonstrator (`expert.rs`).
    pub has_expert: bool,
    /// How demonstrations are recorded.
    pub demos: DemoSpec,
    /// How its states and observations are drawn, the domain's `[picture]` table (null when it
    /// has none: they are drawn by their JSON's shape).
    pub picture: Option<Picture>,
    /// `api.rs`, as the LLM sees it (not in the list).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub api: Option<String>,
    /// `oracle.rs`, the ground truth's four functions (not in the list; absent without one):
    /// what a client scores its own episodes against by kind (`POST /v1/programs`), as
    /// `pomdp-coder-gym`'s checker does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oracle: Option<String>,
    /// The paper's appendix settings, selectable per session (not in the list).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner_paper: Option<PlannerSettings>,
    /// Samples drawn per condition when coverage is sampled, by kind (not in the list).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples_per_condition: Option<BTreeMap<String, usize>>,
    /// What reading the registered `oracle.rs` changed (as for an LLM's reply: restated API
    /// items dropped, an `impl` on an API type rewritten); only in the registration's answer,
    /// absent when nothing changed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub oracle_reading: Vec<Change>,
}

/// `GET /v1/domains`.
#[derive(Serialize, Deserialize, ToSchema)]
pub struct DomainList {
    /// The built-in domains, then the caller's own.
    pub domains: Vec<DomainView>,
}

impl DomainView {
    fn of(domain: &Domain, builtin: bool, details: bool) -> DomainView {
        let s = &domain.spec;
        DomainView {
            name: s.name.clone(),
            builtin,
            description: s.description.clone(),
            goal: s.goal.clone(),
            actions: s.actions.clone(),
            kinds: s.kinds.clone(),
            discount: s.discount,
            max_steps: s.max_steps,
            planner: s.planner.clone(),
            // A domain's tables were checked to resolve when its folder was read.
            default_planner: domain
                .episode_settings(&Overrides::default())
                .expect("a loaded domain's settings resolve")
                .planner,
            has_oracle: domain.oracle_path().is_file(),
            has_expert: domain.expert_path().is_file(),
            demos: s.demos.clone(),
            picture: s.picture.clone(),
            api: details.then(|| domain.api.source.clone()),
            oracle: if details {
                domain.oracle_source().ok().flatten()
            } else {
                None
            },
            planner_paper: if details {
                s.planner_paper.clone()
            } else {
                None
            },
            samples_per_condition: details.then(|| {
                s.samples_per_condition
                    .iter()
                    .map(|(k, n)| (k.name().to_string(), *n))
                    .collect()
            }),
            oracle_reading: Vec::new(),
        }
    }
}

/// The domains the caller can use.
#[utoipa::path(get, operation_id = "list_domains", path = "/v1/domains", tag = "domains", responses((status = 200, description = "The domains", body = DomainList)))]
pub async fn list(
    State(state): State<AppState>,
    caller: Caller,
) -> Result<Json<DomainList>, ApiError> {
    let (builtin, own) = state.registry.names(&caller.0.id);
    let mut domains = Vec::new();
    for (names, is_builtin) in [(builtin, true), (own, false)] {
        for name in names {
            let domain = state.registry.find(&caller.0.id, &name)?;
            domains.push(DomainView::of(&domain, is_builtin, false));
        }
    }
    Ok(Json(DomainList { domains }))
}

/// One domain: descriptions, `api.rs`, hyperparameters.
#[utoipa::path(get, operation_id = "show_domain", path = "/v1/domains/{name}", tag = "domains", params(("name" = String, Path)),
    responses((status = 200, description = "The domain, with `api.rs`", body = DomainView), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn show(
    State(state): State<AppState>,
    caller: Caller,
    Path(name): Path<String>,
) -> Result<Json<DomainView>, ApiError> {
    let domain = state.registry.find(&caller.0.id, &name)?;
    Ok(Json(DomainView::of(
        &domain,
        state.registry.is_builtin(&name),
        true,
    )))
}

/// `POST /v1/domains`: a domain of the caller's own, in the built-in domains' folder layout.
#[derive(Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RegisterDomain {
    /// The text of `domain.toml`; its `name` names the domain.
    pub domain_toml: String,
    /// `api.rs`: the `State`, `Action` and `Observation` types and `empty_state()`.
    pub api: String,
    /// `oracle.rs` (optional): a program defining all four model functions, the ground truth
    /// that simulated worlds and the `oracle` model set run.
    #[serde(default)]
    pub oracle: Option<String>,
    /// `expert.rs` (optional): the domain's own demonstrator,
    /// `fn expert_func(state: &State, step: usize, rng: &mut Rng) -> Action`; without it,
    /// demonstrations are recorded by the domain's planner acting on the true state.
    #[serde(default)]
    pub expert: Option<String>,
}

impl From<RegistrationError> for ApiError {
    fn from(e: RegistrationError) -> ApiError {
        match e {
            RegistrationError::Invalid(field, message) => ApiError::invalid(field, message),
            e @ RegistrationError::Exists(_) => ApiError::conflict(e.to_string()),
            RegistrationError::NotFound(name) => {
                ApiError::from(crate::domain::DomainError::Unknown {
                    name,
                    known: String::new(),
                })
            }
            e @ RegistrationError::BuiltIn(_) => ApiError::forbidden(e.to_string()),
            RegistrationError::Limit(message) => ApiError::too_many("domain_limit", message),
            RegistrationError::Delete(e) => e.into(),
            RegistrationError::Interrupted(i) => i.into(),
            RegistrationError::Service(cause) => ApiError::internal(cause),
        }
    }
}

/// Register a domain of your own: `domain.toml`, `api.rs` and optionally `oracle.rs`, as the
/// built-in domains have them. Both sources are untrusted code: they are validated and compiled
/// like any model program before the domain is kept. Visible to you only.
#[utoipa::path(post, operation_id = "register_domain", path = "/v1/domains", tag = "domains", request_body = RegisterDomain,
    responses((status = 201, description = "The domain", body = DomainView), (status = 409, description = "Conflicts with the resource's state", body = ErrorBody),
              (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody), (status = 429, description = "A rate or a cap exceeded", body = ErrorBody)))]
pub async fn register(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<RegisterDomain>,
) -> Result<(StatusCode, Json<DomainView>), ApiError> {
    let registration = Registration {
        domain_toml: request.domain_toml,
        api: request.api,
        oracle: request.oracle,
        expert: request.expert,
    };
    let cap = Some(state.limits.caps.domains);
    let budget = Some(state.limits.request_budget);
    let registered = state
        .domains
        .register(&caller.0.id, registration, cap, budget)
        .await?;
    Ok((
        StatusCode::CREATED,
        Json(DomainView {
            oracle_reading: registered.oracle_reading,
            ..DomainView::of(&registered.domain, false, true)
        }),
    ))
}

/// Delete a domain of your own: refused (409 `referenced`, naming them) while datasets,
/// learning runs, model sets, programs, sessions or experiments of it are stored, unless
/// `?cascade=true`, which deletes exactly those too; refused (409 `in_use`) while any of it is
/// live (an open session, a queued or running job). Built-in domains cannot be deleted (403).
#[utoipa::path(delete, operation_id = "delete_domain", path = "/v1/domains/{name}", tag = "domains", params(("name" = String, Path), DeleteQuery),
    responses((status = 200, description = "Deleted, with the dependents deleted with it", body = Deleted), (status = 403, description = "Not allowed", body = ErrorBody),
              (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 409, description = "Stored work of it stands in the way, or some of it is live: nothing was deleted", body = ErrorBody)))]
pub async fn delete(
    State(state): State<AppState>,
    caller: Caller,
    Path(name): Path<String>,
    ApiQuery(query): ApiQuery<DeleteQuery>,
) -> Result<Json<Deleted>, ApiError> {
    let dependents = state
        .domains
        .delete(&caller.0.id, &name, query.cascade)
        .await?;
    Ok(Json(Deleted {
        id: name,
        dependents,
    }))
}
