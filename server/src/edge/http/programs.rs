//! `/v1/programs`: submit model source for one kind of a domain and get its validation and
//! compile outcome and its coverage of a dataset (the caller's, or the domain's demonstrations);
//! show it; ask for its outcome distribution under one condition; the exact evidence of a model
//! set over episodes seen without their states (`POST /v1/programs/evidence`, nothing stored).
//!
//! A program that is rejected, does not compile or fails while running is a *result* (stored,
//! answered 201 with its `outcome` and `diagnostics`); a request that cannot be a program of that
//! kind at all (unknown domain or dataset, a kind the domain does not learn, source that does not
//! define the kind's function) is refused with a 4xx and stores nothing.

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::Json;
use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use super::auth::Caller;
use super::error::{ApiError, ApiJson, ApiQuery, DeleteQuery, ErrorBody};
use super::AppState;
use crate::app::deletes::{self, Deleted};
use crate::app::evaluate::{read_submitted, unreadable, CoverageAnswer, DistributionAnswer};
use crate::app::evidence::{EvidenceAnswer, EvidenceQuestion, Sent};
use crate::domain::dataset::{self, Episode};
use crate::domain::observed::ObservedStep;
use crate::domain::Domain;
use crate::guest::builder::Outcome;
use crate::guest::fair::as_user;
use crate::guest::outcomes::Effort;
use crate::guest::source::reply::Change;
use crate::logic::evidence::EvidenceSettings;
use crate::logic::schema::ModelKindSchema;
use crate::store::deletes::ResourceKind;
use crate::store::programs::{NewProgram, ProgramRow};
use crate::store::{json_column, StoreError};

/// `POST /v1/programs`.
#[derive(Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SubmitProgram {
    pub domain: String,
    #[schema(value_type = ModelKindSchema)]
    pub kind: ModelKind,
    /// Rust source defining the kind's function (and any helpers).
    pub source: String,
    /// A dataset of the caller's for this domain (default: the domain's demonstrations).
    #[serde(default)]
    pub dataset: Option<String>,
    /// The seed of sampled coverage (default 0).
    #[serde(default)]
    pub seed: Option<u64>,
}

/// `POST /v1/programs/evidence`.
#[derive(Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct EvidenceRequest {
    pub domain: String,
    /// Source defining the four model functions (default: the domain's oracle).
    #[serde(default)]
    pub source: Option<String>,
    /// Sources of single kinds, in place of `source`'s: `{"observation": "fn observation_func…"}`.
    #[serde(default)]
    #[schema(value_type = Object)]
    pub kinds: std::collections::BTreeMap<ModelKind, String>,
    /// The episodes seen: lists of steps `{action, observation, reward, done}` in the domain's
    /// JSON (a step's `state` and `next_state`, if there, are not read).
    #[schema(value_type = Vec<Vec<Object>>)]
    pub episodes: Vec<Vec<ObservedStep>>,
    /// The most states a belief keeps (default 100000); past it the figures are lower bounds.
    #[serde(default)]
    pub beam: Option<usize>,
    /// The probability an unexplained step counts, in (0, 1) (default: none, −∞).
    #[serde(default)]
    pub floor: Option<f64>,
    /// Particles of the estimate made where a kind does not enumerate (default 1000, at most
    /// 100000).
    #[serde(default)]
    pub particles: Option<usize>,
}

/// `POST /v1/programs/{id}/distribution`.
#[derive(Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DistributionRequest {
    /// `{}` for initial; `{state, action}`, `{next_state, action}` or `{state, action, next_state}`.
    #[schema(value_type = Object)]
    pub condition: Value,
    /// Samples when the program cannot be enumerated (default: the domain's, at most 100000).
    #[serde(default)]
    pub samples: Option<u32>,
    #[serde(default)]
    pub seed: Option<u64>,
}

fn check_kind(domain: &Domain, kind: ModelKind, source: &str) -> Result<(), ApiError> {
    if !domain.spec.kinds.contains(&kind) {
        return Err(ApiError::invalid(
            "kind",
            format!(
                "the domain `{}` learns {:?}, not {kind}",
                domain.name(),
                domain.spec.kinds
            ),
        ));
    }
    if source.trim().is_empty() {
        return Err(ApiError::invalid("source", "the source is empty"));
    }
    Ok(())
}

/// The submitted source read as a reply is (fenced or not; restated API items dropped, an
/// `impl` on an API type rewritten): the source to build and what reading changed. Source that
/// is no program of `kinds` (no code, another function only) is refused, naming request field
/// `field`.
async fn read_source(
    state: &AppState,
    user_id: &str,
    domain: &Domain,
    kinds: &[ModelKind],
    source: &str,
    field: &'static str,
) -> Result<(String, Vec<Change>), ApiError> {
    let (api, text, owned) = (
        domain.api.source.clone(),
        source.to_string(),
        kinds.to_vec(),
    );
    state
        .sandboxed(user_id, move || read_submitted(&api, &text, &owned))
        .await?
        .map_err(|problem| ApiError::invalid(field, unreadable(kinds, &problem)))
}

/// A dataset's episodes (the caller's, of `domain`), or the domain's demonstrations.
pub(super) async fn dataset_episodes(
    state: &AppState,
    user_id: &str,
    domain: &Domain,
    id: Option<&str>,
) -> Result<Vec<Episode>, ApiError> {
    match id {
        Some(id) => {
            let row = state
                .store
                .dataset(user_id, id)
                .await?
                .ok_or_else(|| ApiError::not_found("dataset", id))?;
            if row.domain != domain.name() {
                return Err(ApiError::invalid(
                    "dataset",
                    format!(
                        "the dataset is of `{}`, not `{}`",
                        row.domain,
                        domain.name()
                    ),
                ));
            }
            let episodes = state.store.episodes(id).await?;
            if episodes.is_empty() {
                return Err(ApiError::invalid(
                    "dataset",
                    "the dataset has no episodes yet",
                ));
            }
            Ok(episodes)
        }
        None => {
            let text = tokio::fs::read_to_string(domain.demos_path())
                .await
                .map_err(|_| {
                    ApiError::invalid(
                        "dataset",
                        format!(
                            "the domain `{}` has no demonstrations; name a dataset",
                            domain.name()
                        ),
                    )
                })?;
            dataset::parse_jsonl(&text).map_err(ApiError::internal)
        }
    }
}

/// A submitted program: its build outcome and its coverage report. The list leaves out
/// `source` (show the program for it).
#[derive(Serialize, Deserialize, ToSchema)]
pub struct ProgramView {
    pub id: String,
    pub domain: String,
    #[schema(value_type = ModelKindSchema)]
    pub kind: ModelKind,
    /// The dataset it was scored on (null: the domain's demonstrations).
    pub dataset_id: Option<String>,
    pub outcome: Outcome,
    pub report: CoverageAnswer,
    pub created_at: String,
    /// The source (not in the list).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

/// `GET /v1/programs`.
#[derive(Serialize, Deserialize, ToSchema)]
pub struct ProgramList {
    /// Newest first, without their source.
    pub programs: Vec<ProgramView>,
}

impl ProgramView {
    pub(super) fn of(row: &ProgramRow, with_source: bool) -> Result<ProgramView, StoreError> {
        let corrupt = |column: &str, what: &str| {
            StoreError::Corrupt(format!("programs row {}: `{column}` {what}", row.id))
        };
        Ok(ProgramView {
            id: row.id.clone(),
            domain: row.domain.clone(),
            kind: ModelKind::parse(&row.kind).ok_or_else(|| corrupt("kind", "is no model kind"))?,
            dataset_id: row.dataset_id.clone(),
            outcome: row.outcome,
            report: json_column("programs", &row.id, "report", &row.report)?,
            created_at: row.created_at.clone(),
            source: with_source.then(|| row.source.clone()),
        })
    }
}

/// Submit source for one model kind: validated, compiled, sandboxed and scored.
#[utoipa::path(post, operation_id = "submit_program", path = "/v1/programs", tag = "programs", request_body = SubmitProgram,
    responses((status = 201, description = "The program with its `outcome` and coverage `report`", body = ProgramView),
              (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody)))]
pub async fn submit(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<SubmitProgram>,
) -> Result<(StatusCode, Json<ProgramView>), ApiError> {
    let user = &caller.0;
    let domain = state.registry.find(&user.id, &request.domain)?;
    let kind = request.kind;
    check_kind(&domain, kind, &request.source)?;
    let (source, reading) = read_source(
        &state,
        &user.id,
        &domain,
        &[kind],
        &request.source,
        "source",
    )
    .await?;
    let episodes = dataset_episodes(&state, &user.id, &domain, request.dataset.as_deref()).await?;
    // Compiled in the caller's fair share of the compile slots.
    let (codec, built) = as_user(&user.id, async {
        let codec = state.programs.codec(&domain.api).await?;
        let built = state.programs.build(&domain.api, &source, &[kind]).await?;
        Ok::<_, crate::guest::compile::CompileError>((codec, built))
    })
    .await
    .map_err(ApiError::internal)?;
    let effort = Effort {
        paths: state.config.limits.enumeration_paths,
        samples: domain.samples_for(kind) as u32,
        seed: request.seed.unwrap_or(0),
    };
    let report = state
        .sandboxed(&user.id, move || -> Result<CoverageAnswer, String> {
            let mut codec = codec.instantiate(effort.seed).map_err(|e| e.to_string())?;
            let lines: Vec<usize> = (1..=episodes.len()).collect();
            let wire = dataset::encode(&mut codec, &episodes, &lines).map_err(|e| e.to_string())?;
            Ok(CoverageAnswer::of_build(
                &built.program,
                kind,
                &wire,
                &episodes,
                &mut codec,
                effort,
            ))
        })
        .await?
        .map_err(ApiError::internal)?;
    let report = CoverageAnswer { reading, ..report };
    let outcome = report.outcome;
    let row = state
        .store
        .insert_program(NewProgram {
            user_id: &user.id,
            domain: domain.name(),
            kind: kind.name(),
            source: &source,
            dataset_id: request.dataset.as_deref(),
            outcome,
            report: &serde_json::to_value(&report).map_err(ApiError::internal)?,
        })
        .await?;
    Ok((StatusCode::CREATED, Json(ProgramView::of(&row, false)?)))
}

/// The caller's programs, newest first (without their source).
#[utoipa::path(get, operation_id = "list_programs", path = "/v1/programs", tag = "programs", responses((status = 200, description = "The caller's programs", body = ProgramList)))]
pub async fn list(
    State(state): State<AppState>,
    caller: Caller,
) -> Result<Json<ProgramList>, ApiError> {
    let rows = state.store.programs(&caller.0.id).await?;
    let programs = rows
        .iter()
        .map(|r| ProgramView::of(r, false))
        .collect::<Result<_, _>>()?;
    Ok(Json(ProgramList { programs }))
}

/// A program with its source and report.
#[utoipa::path(get, operation_id = "show_program", path = "/v1/programs/{id}", tag = "programs", params(("id" = String, Path)),
    responses((status = 200, description = "The program, with its source", body = ProgramView), (status = 404, description = "Not found (or not yours)", body = ErrorBody)))]
pub async fn show(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<ProgramView>, ApiError> {
    let row = state
        .store
        .program(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("program", &id))?;
    Ok(Json(ProgramView::of(&row, true)?))
}

/// The program's outcome distribution for one condition: exact by enumeration, else sampled.
#[utoipa::path(post, operation_id = "program_distribution", path = "/v1/programs/{id}/distribution", tag = "programs", params(("id" = String, Path)),
    request_body = DistributionRequest,
    responses((status = 200, description = "The distribution, exact or sampled", body = DistributionAnswer), (status = 404, description = "Not found (or not yours)", body = ErrorBody), (status = 409, description = "Conflicts with the resource's state", body = ErrorBody), (status = 422, description = "A well-formed request that cannot apply", body = ErrorBody)))]
pub async fn distribution(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiJson(request): ApiJson<DistributionRequest>,
) -> Result<Json<DistributionAnswer>, ApiError> {
    let row = state
        .store
        .program(&caller.0.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("program", &id))?;
    if row.outcome != Outcome::Ok {
        return Err(ApiError::conflict(format!(
            "the program did not run ({}); it has no distribution",
            row.outcome
        )));
    }
    let samples = request.samples.unwrap_or(0);
    if samples > 100_000 {
        return Err(ApiError::invalid("samples", "at most 100000"));
    }
    let domain = state.registry.find(&caller.0.id, &row.domain)?;
    let kind = ProgramView::of(&row, false)?.kind;
    let (codec, built) = as_user(&caller.0.id, async {
        let codec = state.programs.codec(&domain.api).await?;
        let built = state
            .programs
            .build(&domain.api, &row.source, &[kind])
            .await?;
        Ok::<_, crate::guest::compile::CompileError>((codec, built))
    })
    .await
    .map_err(ApiError::internal)?;
    let program = built.program.map_err(|f| {
        ApiError::conflict(format!("the program no longer builds ({})", f.outcome()))
    })?;
    let effort = Effort {
        paths: state.config.limits.enumeration_paths,
        samples: if samples == 0 {
            domain.samples_for(kind) as u32
        } else {
            samples
        },
        seed: request.seed.unwrap_or(0),
    };
    let condition = request.condition;
    let answer = state
        .sandboxed(
            &caller.0.id,
            move || -> Result<Result<DistributionAnswer, String>, String> {
                let mut codec = codec.instantiate(effort.seed).map_err(|e| e.to_string())?;
                let wire = match dataset::condition_wire(&mut codec, kind, &condition) {
                    Ok(wire) => wire,
                    Err(message) => return Ok(Err(message)),
                };
                Ok(Ok(DistributionAnswer::of_program(
                    &program, kind, &wire, &mut codec, effort,
                )))
            },
        )
        .await?
        .map_err(ApiError::internal)?
        .map_err(|m| ApiError::invalid("condition", m))?;
    Ok(Json(answer))
}

/// The exact evidence of a model set over episodes seen without their states: each episode's
/// log p(observations, rewards, done | actions), each step's predictive probability, the first
/// step the models cannot explain. The sources are read, validated, compiled and run in the
/// sandbox as every program is; nothing is stored.
#[utoipa::path(post, operation_id = "program_evidence", path = "/v1/programs/evidence", tag = "programs", request_body = EvidenceRequest,
    responses((status = 200, description = "The evidence, per episode and per step", body = EvidenceAnswer),
              (status = 400, description = "A malformed request", body = ErrorBody),
              (status = 404, description = "No such domain (or not yours)", body = ErrorBody),
              (status = 422, description = "A well-formed request that cannot apply (a value the domain does not have, a model set that does not build or cannot be enumerated)", body = ErrorBody)))]
pub async fn evidence(
    State(state): State<AppState>,
    caller: Caller,
    ApiJson(request): ApiJson<EvidenceRequest>,
) -> Result<Json<EvidenceAnswer>, ApiError> {
    let user = &caller.0;
    let domain = state.registry.find(&user.id, &request.domain)?;
    let settings = EvidenceSettings::checked(request.beam, request.floor, request.particles)
        .map_err(|(setting, message)| {
            ApiError::invalid(setting, format!("the {setting} {message}"))
        })?;
    let sent = |text: String, label: &str| Sent {
        text,
        label: label.to_string(),
    };
    let question = EvidenceQuestion {
        source: request.source.map(|text| sent(text, "source")),
        kinds: (request.kinds.into_iter())
            .map(|(kind, text)| (kind, sent(text, "kinds")))
            .collect(),
        lines: (0..request.episodes.len()).collect(),
        episodes: request.episodes,
        settings,
    };
    let budget = Some(state.limits.request_budget);
    let asked =
        crate::app::evidence::ask(&state.programs, &domain, &user.id, question, budget).await?;
    Ok(Json(asked.answer))
}

/// Delete a program: refused (409 `referenced`, naming them) while model sets assembled from it refer to it,
/// unless `?cascade=true`, which deletes exactly those too (and what refers to them); refused
/// (409 `in_use`) while any of it is live.
#[utoipa::path(delete, operation_id = "delete_program", path = "/v1/programs/{id}", tag = "programs", params(("id" = String, Path), DeleteQuery),
    responses((status = 200, description = "Deleted, with the dependents deleted with it", body = Deleted), (status = 404, description = "Not found (or not yours)", body = ErrorBody),
              (status = 409, description = "Other stored work refers to it, or some of it is live: nothing was deleted", body = ErrorBody)))]
pub async fn delete(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiQuery(query): ApiQuery<DeleteQuery>,
) -> Result<Json<Deleted>, ApiError> {
    let kind = ResourceKind::Program;
    Ok(Json(
        deletes::delete(&state.store, &caller.0.id, kind, &id, query.cascade).await?,
    ))
}
