//! A run with `fit`: every candidate that compiles has its probabilities fitted to the kind's
//! data (`app::fit`, the training half) before it is scored, so the node keeps the fitted
//! source and the fit's record, and its refinement prompt shows the fitted values beside the
//! LLM's. Coverage does not change by fitting; the held-out likelihood, the tie-break, does.
//! A candidate that does not enumerate keeps its numbers, the reason recorded. On episodes seen
//! without their states the candidate (a joint tree's four functions, or a kind's among the
//! kinds given) is fitted to their evidence (`app::fit::seen`), so the reward changes too.

use super::{Arc, Data, KindCtx, LearnError, Stop, Target};
use crate::app::fit::seen::{fit_seen, SeenInput};
use crate::app::fit::{self, FitError, FitInput, FitReport};
use crate::logic::fit::FitSettings;

/// `source` fitted, with the fit's record, when the run fits and the candidate builds; else
/// `source` as it is (a candidate that does not build is scored, and reported, as usual).
pub(super) async fn fit_candidate(
    ctx: &KindCtx,
    source: &str,
) -> Result<(String, Option<FitReport>), Stop> {
    if !ctx.shared.settings.fit {
        return Ok((source.to_string(), None));
    }
    let settings = FitSettings::default();
    let programs = &ctx.shared.learner.inner.programs;
    let paths = programs.sandbox.limits().enumeration_paths;
    let kind = match ctx.target {
        Target::Kind(kind) => Some(kind),
        Target::All => None,
    };
    let fitted = match (&*ctx.data, kind) {
        (Data::Kind(data), Some(kind)) if ctx.shared.given.is_none() => {
            let input = FitInput {
                kind,
                source: source.to_string(),
                samples: data.samples.clone(),
                settings,
                paths,
            };
            fit::fit(programs, &ctx.shared.domain.api, input).await
        }
        (Data::Seen(data), _) => {
            let input = SeenInput {
                source: source.to_string(),
                kind,
                given: ctx
                    .shared
                    .given
                    .as_ref()
                    .map(|g| {
                        g.iter()
                            .filter(|(k, _)| Some(*k) != kind)
                            .cloned()
                            .collect()
                    })
                    .unwrap_or_default(),
                episodes: Arc::new(data.steps.clone()),
                settings,
                paths,
                max_states: data.settings.beam,
            };
            fit_seen(programs, &ctx.shared.domain.api, input).await
        }
        _ => return Ok((source.to_string(), None)),
    };
    match fitted {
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
