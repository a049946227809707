//! `POST /v1/programs/{id}/fit`: a stored program's probabilities fitted to a dataset by exact
//! maximum likelihood (`app::fit`), the fitted source stored as a new program whose report
//! carries the fit's record (`report.fit`: each site's old and new value, the likelihoods
//! before and after). A program that did not build or run answers 409; one that does not
//! enumerate on the data, or data without states, 422.

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::Json;
use serde::Deserialize;
use utoipa::ToSchema;

use super::auth::Caller;
use super::error::{ApiError, ApiJson, ErrorBody};
use super::programs::{dataset_episodes, ProgramView};
use super::AppState;
use crate::app::fit::program::fit_on_episodes;
use crate::app::fit::FitError;
use crate::guest::builder::Outcome;
use crate::guest::fair::as_user;
use crate::guest::outcomes::Effort;
use crate::logic::fit::FitSettings;
use crate::store::programs::NewProgram;

/// `POST /v1/programs/{id}/fit`.
#[derive(Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FitRequest {
    /// A dataset of the caller's for the program's domain, with states (default: the one the
    /// program was scored on, else the domain's demonstrations).
    #[serde(default)]
    pub dataset: Option<String>,
    /// A fitted probability stays inside [ε, 1 − ε] (default 0.001, in [1e-9, 0.1]).
    #[serde(default)]
    pub epsilon: Option<f64>,
    /// EM stops when no probability moves by more than this (default 1e-7).
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// EM's most iterations (default 1000).
    #[serde(default)]
    pub max_iterations: Option<usize>,
}

/// Fit a program's probabilities to a dataset and store the fitted program.
#[utoipa::path(post, operation_id = "fit_program", path = "/v1/programs/{id}/fit", tag = "programs", params(("id" = String, Path)),
    request_body = FitRequest,
    responses((status = 201, description = "The fitted program, its fit in `report.fit`", body = ProgramView),
              (status = 404, description = "Not found (or not yours)", body = ErrorBody),
              (status = 409, description = "The program did not build or run", body = ErrorBody),
              (status = 422, description = "A setting out of bounds, data without states, or a program that does not enumerate on the data", body = ErrorBody)))]
pub async fn fit_program(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    ApiJson(request): ApiJson<FitRequest>,
) -> Result<(StatusCode, Json<ProgramView>), ApiError> {
    let user = &caller.0;
    let defaults = FitSettings::default();
    let settings = FitSettings {
        epsilon: request.epsilon.unwrap_or(defaults.epsilon),
        tolerance: request.tolerance.unwrap_or(defaults.tolerance),
        max_iterations: request.max_iterations.unwrap_or(defaults.max_iterations),
    }
    .checked()
    .map_err(|(field, message)| ApiError::invalid(field, format!("the {field} {message}")))?;
    let row = state
        .store
        .program(&user.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("program", &id))?;
    if row.outcome != Outcome::Ok {
        return Err(ApiError::conflict(format!(
            "the program did not build or run ({}); there is nothing to fit",
            row.outcome
        )));
    }
    let kind = ProgramView::of(&row, false)?.kind;
    let domain = state.registry.find(&user.id, &row.domain)?;
    let dataset = request.dataset.or(row.dataset_id.clone());
    if let Some(name) = &dataset {
        let found = state.store.dataset(&user.id, name).await?;
        if found.is_some_and(|d| d.observation_only) {
            return Err(ApiError::invalid(
                "dataset",
                "the dataset has no states; fitting needs the states recorded (observation-only \
                 data are not fitted yet)",
            ));
        }
    }
    let episodes = dataset_episodes(&state, &user.id, &domain, dataset.as_deref()).await?;
    let effort = Effort {
        paths: state.config.limits.enumeration_paths,
        samples: domain.samples_for(kind) as u32,
        seed: 0,
    };
    let fitting = as_user(
        &user.id,
        fit_on_episodes(
            &state.programs,
            &domain,
            kind,
            row.source.clone(),
            episodes,
            settings,
            effort,
        ),
    );
    // The request's budget: dropped at its end, the fit's sandbox work stops.
    let budget = state.limits.request_budget;
    let answer = tokio::time::timeout(budget, fitting)
        .await
        .map_err(|_| ApiError::from(crate::guest::pool::Interrupted::OverBudget(budget)))?
        .map_err(|e| match e {
            FitError::DoesNotBuild { .. } | FitError::Failed(_) => {
                ApiError::conflict(e.to_string())
            }
            FitError::NotEnumerable(_) => ApiError::new(
                StatusCode::UNPROCESSABLE_ENTITY,
                "not_enumerable",
                e.to_string(),
            ),
            FitError::BadData(m) => ApiError::invalid("dataset", m),
            FitError::Service(m) => ApiError::internal(m),
        })?;
    let mut report = answer.coverage;
    if let Some(fit) = report.fit.as_mut() {
        fit.from_program = Some(row.id.clone());
    }
    let stored = state
        .store
        .insert_program(NewProgram {
            user_id: &user.id,
            domain: domain.name(),
            kind: kind.name(),
            source: &answer.fitted.source,
            dataset_id: dataset.as_deref(),
            outcome: report.outcome,
            report: &serde_json::to_value(&report).map_err(ApiError::internal)?,
        })
        .await?;
    Ok((StatusCode::CREATED, Json(ProgramView::of(&stored, true)?)))
}
