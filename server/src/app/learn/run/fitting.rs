//! A run with `fit`: every candidate that compiles has its probabilities fitted to the kind's
//! data (`app::fit`, the training half) before it is scored, so the node keeps the fitted
//! source and the fit's record, and its refinement prompt shows the fitted values beside the
//! LLM's. Coverage does not change by fitting; the held-out likelihood, the tie-break, does.
//! A candidate that does not enumerate keeps its numbers, the reason recorded. Only a kind's
//! tree on a dataset with states is fitted (a run from episodes without states refuses `fit`).

use super::*;
use crate::app::fit::{self, FitError, FitInput, FitReport};
use crate::logic::fit::FitSettings;

/// `source` fitted, with the fit's record, when the run fits and the candidate builds; else
/// `source` as it is (a candidate that does not build is scored, and reported, as usual).
pub(super) async fn fit_candidate(
    ctx: &KindCtx,
    source: &str,
) -> Result<(String, Option<FitReport>), Stop> {
    let (true, Target::Kind(kind), Data::Kind(data), None) =
        (ctx.settings.fit, ctx.target, &*ctx.data, &ctx.given)
    else {
        return Ok((source.to_string(), None));
    };
    let settings = FitSettings::default();
    let input = FitInput {
        kind,
        source: source.to_string(),
        samples: data.samples.clone(),
        settings,
        paths: ctx
            .learner
            .inner
            .programs
            .sandbox
            .limits()
            .enumeration_paths,
    };
    match fit::fit(&ctx.learner.inner.programs, &ctx.domain.api, input).await {
        Ok(fitted) => Ok((fitted.source, Some(fitted.report))),
        Err(FitError::DoesNotBuild { .. } | FitError::Failed(_)) => Ok((source.to_string(), None)),
        Err(e @ FitError::NotEnumerable(_)) => Ok((
            source.to_string(),
            Some(FitReport::unfitted(
                kind,
                e.to_string(),
                Vec::new(),
                settings,
            )),
        )),
        Err(FitError::BadData(m) | FitError::Service(m)) => {
            Err(Stop::Service(LearnError::Service(m)))
        }
    }
}
