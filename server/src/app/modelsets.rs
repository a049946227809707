//! A stored model set as one program: its per-kind sources, a kind it lacks taken from the
//! domain's oracle, combined and built (`guest::modelset`), for sessions, experiments and
//! `episode --models`.

use std::sync::Arc;

use guest_sdk::ModelKind;

use crate::domain::Domain;
use crate::guest::builder::ProgramBuilder;
use crate::guest::modelset::{self, combine, ModelSetError};
use crate::guest::sandbox::Program;
use crate::store::learning::ModelSetRow;

/// The program of a stored model set: its per-kind sources, a kind it lacks taken from the
/// domain's oracle, combined into one program exporting all four kinds.
pub async fn program(
    programs: &ProgramBuilder,
    domain: &Domain,
    set: &ModelSetRow,
) -> Result<Arc<Program>, ModelSetError> {
    if set.domain != domain.name() {
        return Err(ModelSetError::Unusable(format!(
            "the model set `{}` is for `{}`, not `{}`",
            set.id,
            set.domain,
            domain.name()
        )));
    }
    let oracle = domain
        .oracle_source()
        .map_err(|e| ModelSetError::Unreadable(e.to_string()))?;
    let mut sources = Vec::new();
    for kind in ModelKind::ALL {
        match (set.programs.source(kind), &oracle) {
            (Some(source), _) => sources.push((kind, source.to_string())),
            (None, Some(o)) => sources.push((kind, o.clone())),
            (None, None) => {
                return Err(ModelSetError::Unusable(format!(
                    "the model set has no {kind} model and the domain no oracle to fill in"
                )))
            }
        }
    }
    let parts: Vec<(ModelKind, &str)> = sources.iter().map(|(k, s)| (*k, s.as_str())).collect();
    let combined = combine(&parts).map_err(ModelSetError::Build)?;
    modelset::build(programs, &domain.api, &combined, "the model set").await
}
