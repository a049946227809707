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
use super::error::{ApiError, ApiJson, ErrorBody};
use super::AppState;
use crate::app::evaluate::read_submitted;
use crate::app::sessions::run_blocking;
use crate::domain::picture::Picture;
use crate::domain::registry::PublishError;
use crate::domain::{DemoSpec, Domain, DomainSpec};
use crate::guest::compile::CompileError;
use crate::guest::modelset::ModelSetError;
use crate::guest::source::reply::Change;
use crate::logic::plan::PlannerChoice;
use crate::logic::schema::ModelKindSchema;
use crate::logic::settings::{Overrides, PlannerSettings};
use crate::store::domains::DomainFiles;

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

/// The most bytes of `domain.toml` a registration takes (`api.rs` and `oracle.rs` have the
/// sandbox's source limit).
const MAX_TOML_BYTES: usize = 64 << 10;
/// The most domains one user may register.
const MAX_DOMAINS_PER_USER: usize = 100;
/// A settings error of `domain.toml` names the field `domain_toml`.
fn toml_error(message: String) -> ApiError {
    ApiError::invalid("domain_toml", message)
}

/// Builds the staged domain's codec program (proving `api.rs` compiles against the SDK), its
/// oracle and its demonstrator, where it has them.
async fn check_builds(
    state: &AppState,
    domain: &Domain,
    oracle: bool,
    expert: Option<&str>,
) -> Result<(), ApiError> {
    match state.programs.codec(&domain.api).await {
        Ok(_) => {}
        Err(CompileError::DomainApi(message)) => {
            return Err(ApiError::invalid(
                "api",
                format!("api.rs does not build: {message}"),
            ))
        }
        Err(e) => return Err(ApiError::internal(e)),
    }
    if oracle {
        match crate::domain::oracle::program(&state.programs, domain).await {
            Ok(_) => {}
            Err(ModelSetError::Build(message)) => return Err(ApiError::invalid("oracle", message)),
            Err(e) => return Err(ApiError::internal(e)),
        }
    }
    if let Some(source) = expert {
        let built = state
            .programs
            .build_expert(&domain.api, source)
            .await
            .map_err(ApiError::internal)?;
        if let Err(f) = built.program {
            return Err(ApiError::invalid(
                "expert",
                format!(
                    "expert.rs does not build ({}): {}",
                    f.outcome(),
                    f.diagnostics()
                ),
            ));
        }
    }
    Ok(())
}

/// Keeps a checked, staged registration: its row first (the row's key holds the name against
/// another server registering it too), then its folder here; a folder that cannot be moved
/// into place takes its row back.
async fn publish(
    state: &AppState,
    user_id: &str,
    name: &str,
    staged: &std::path::Path,
    files: &[(&str, Option<&String>)],
) -> Result<(), ApiError> {
    let kept: DomainFiles = files
        .iter()
        .filter_map(|(file, text)| text.map(|t| (file.to_string(), t.clone())))
        .collect();
    if !state.domains.registered(user_id, name, &kept).await? {
        return Err(ApiError::conflict(format!(
            "a domain named `{name}` already exists"
        )));
    }
    let published = state.registry.publish(user_id, name, staged);
    if let Err(e) = published {
        let _ = state.store.forget_domain(user_id, name).await;
        return Err(match e {
            PublishError::Exists(_) => ApiError::conflict(e.to_string()),
            PublishError::Io(e) => ApiError::internal(e),
        });
    }
    Ok(())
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
    let user = &caller.0;
    if request.domain_toml.len() > MAX_TOML_BYTES {
        return Err(ApiError::invalid(
            "domain_toml",
            format!("domain.toml is longer than {MAX_TOML_BYTES} bytes"),
        ));
    }
    let spec: DomainSpec = toml::from_str(&request.domain_toml)
        .map_err(|e| ApiError::invalid("domain_toml", format!("not a valid domain.toml: {e}")))?;
    spec.check().map_err(toml_error)?;
    let name = spec.name.clone();
    if state.registry.taken(&user.id, &name) {
        return Err(ApiError::conflict(format!(
            "a domain named `{name}` already exists"
        )));
    }
    if state.registry.names(&user.id).1.len() >= MAX_DOMAINS_PER_USER {
        return Err(ApiError::too_many(
            "domain_limit",
            format!("you have {MAX_DOMAINS_PER_USER} domains, the most one user may register"),
        ));
    }

    // The oracle is untrusted source like any program: read as a reply is, before it is kept.
    let (oracle, oracle_reading) = match &request.oracle {
        None => (None, Vec::new()),
        Some(text) => {
            let (api, text) = (request.api.clone(), text.clone());
            let (source, changes) =
                run_blocking(move || read_submitted(&api, &text, &ModelKind::ALL))
                    .await?
                    .map_err(|problem| {
                        ApiError::invalid("oracle", format!("oracle.rs: {problem}"))
                    })?;
            (Some(source), changes)
        }
    };

    // Stage the folder, check that it builds, then move it into place in one rename.
    let staged = state.registry.staging_dir();
    let files = [
        ("domain.toml", Some(&request.domain_toml)),
        ("api.rs", Some(&request.api)),
        ("oracle.rs", oracle.as_ref()),
        ("expert.rs", request.expert.as_ref()),
    ];
    let outcome = async {
        tokio::fs::create_dir_all(&staged)
            .await
            .map_err(ApiError::internal)?;
        for (file, text) in files {
            if let Some(text) = text {
                tokio::fs::write(staged.join(file), text)
                    .await
                    .map_err(ApiError::internal)?;
            }
        }
        let domain = Domain::load(&staged).map_err(ApiError::internal)?;
        crate::guest::compile::fair::as_user(
            &user.id,
            check_builds(
                &state,
                &domain,
                request.oracle.is_some(),
                request.expert.as_deref(),
            ),
        )
        .await?;
        Ok(())
    }
    .await;
    let outcome = match outcome {
        Ok(()) => publish(&state, &user.id, &name, &staged, &files).await,
        Err(e) => Err(e),
    };
    if outcome.is_err() {
        let _ = tokio::fs::remove_dir_all(&staged).await;
    }
    outcome?;
    let domain = state.registry.find(&user.id, &name)?;
    Ok((
        StatusCode::CREATED,
        Json(DomainView {
            oracle_reading,
            ..DomainView::of(&domain, false, true)
        }),
    ))
}

/// Delete a domain of your own, unless an open session or an unfinished learning run uses it
/// (409). Datasets, programs and model sets of it stay; they answer `unknown_domain` where they
/// need the domain until a domain of that name is registered again. Built-in domains cannot be
/// deleted (403).
#[utoipa::path(delete, operation_id = "delete_domain", path = "/v1/domains/{name}", tag = "domains", params(("name" = String, Path)),
    responses((status = 204, description = "Deleted"), (status = 403, description = "Not allowed", body = ErrorBody),
              (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 409, description = "Conflicts with the resource's state", body = ErrorBody)))]
pub async fn delete(
    State(state): State<AppState>,
    caller: Caller,
    Path(name): Path<String>,
) -> Result<StatusCode, ApiError> {
    let user = &caller.0;
    if state.registry.is_builtin(&name) {
        return Err(ApiError::forbidden(format!(
            "`{name}` is a built-in domain; only your own can be deleted"
        )));
    }
    // Answers 404 for a domain the caller does not have.
    state.registry.find(&user.id, &name)?;
    let uses = state.store.domain_live_uses(&user.id, &name).await?;
    if !uses.is_empty() {
        return Err(ApiError::conflict(format!(
            "the domain `{name}` is still used by {}",
            uses.join(", ")
        )));
    }
    let withdrawn = state
        .registry
        .withdraw(&user.id, &name)
        .map_err(ApiError::internal)?
        .ok_or_else(|| {
            ApiError::from(crate::domain::DomainError::Unknown {
                name: name.clone(),
                known: String::new(),
            })
        })?;
    let _ = tokio::fs::remove_dir_all(withdrawn).await;
    state.domains.deleted(&user.id, &name).await?;
    Ok(StatusCode::NO_CONTENT)
}
