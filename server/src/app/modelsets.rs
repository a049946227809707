//! A stored model set as one program: its per-kind sources, a kind it lacks taken from the
//! domain's oracle, combined and built (`guest::modelset`), for sessions, experiments and
//! `episode --models`.

use std::sync::Arc;

use guest_sdk::ModelKind;
use serde_json::Value;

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
    let stored: Value = serde_json::from_str(&set.programs)
        .map_err(|e| ModelSetError::Build(format!("stored model set {}: {e}", set.id)))?;
    let oracle = tokio::fs::read_to_string(domain.oracle_path()).await.ok();
    let mut sources = Vec::new();
    for kind in ModelKind::ALL {
        match (stored[kind.name()]["source"].as_str(), &oracle) {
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
