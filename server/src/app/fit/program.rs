//! Fitting a submitted program on a dataset's episodes, as `pomdp-coder fit` and
//! `POST /v1/programs/{id}/fit` do: the episodes encoded, the program fitted on its kind's
//! samples, the fitted source built and scored like any submission, its coverage answer
//! carrying the fit's record.

use guest_sdk::ModelKind;

use super::{fit, FitError, FitInput, Fitted};
use crate::app::evaluate::CoverageAnswer;
use crate::domain::dataset::{self, Episode};
use crate::domain::Domain;
use crate::guest::builder::ProgramBuilder;
use crate::guest::outcomes::Effort;
use crate::logic::fit::FitSettings;

/// A fit and the fitted program's coverage answer (with the fit in `fit`).
#[derive(Clone, Debug, PartialEq)]
pub struct FitAnswer {
    pub fitted: Fitted,
    pub coverage: CoverageAnswer,
}

/// Fits `source` (a `kind` program of `domain`) on `episodes` (the dataset's JSON; `lines` name
/// them in messages), then builds and scores the fitted source with `effort`.
pub async fn fit_on_episodes(
    programs: &ProgramBuilder,
    domain: &Domain,
    kind: ModelKind,
    source: String,
    episodes: Vec<Episode>,
    settings: FitSettings,
    effort: Effort,
) -> Result<FitAnswer, FitError> {
    let service = |e: &dyn std::fmt::Display| FitError::Service(e.to_string());
    let codec = programs.codec(&domain.api).await.map_err(|e| service(&e))?;
    let (encoder, episodes) = (codec.clone(), std::sync::Arc::new(episodes));
    let all = episodes.clone();
    let wire = programs
        .pool
        .run(None, move || {
            let mut codec = encoder.instantiate(0).map_err(|e| e.to_string())?;
            let lines: Vec<usize> = (1..=all.len()).collect();
            dataset::encode(&mut codec, &all, &lines).map_err(|e| e.to_string())
        })
        .await
        .map_err(|e| service(&e))?
        .map_err(FitError::BadData)?;
    let input = FitInput {
        kind,
        source,
        samples: dataset::samples(kind, &wire),
        settings,
        paths: effort.paths,
    };
    let fitted = fit(programs, &domain.api, input).await?;
    let built = programs
        .build(&domain.api, &fitted.source, &[kind])
        .await
        .map_err(|e| service(&e))?;
    let report = fitted.report.clone();
    let coverage = programs
        .pool
        .run(None, move || {
            let mut codec = codec.instantiate(effort.seed).map_err(|e| e.to_string())?;
            let answer = CoverageAnswer::of_build(
                &built.program,
                kind,
                &wire,
                &episodes,
                &mut codec,
                effort,
            );
            Ok::<_, String>(CoverageAnswer {
                fit: Some(report),
                ..answer
            })
        })
        .await
        .map_err(|e| service(&e))?
        .map_err(FitError::Service)?;
    Ok(FitAnswer { fitted, coverage })
}
