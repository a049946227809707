//! A domain's ground truth as a program: its `oracle.rs` built with all four kinds, the world
//! experiments and simulated sessions step and the baseline every method is normalized by.

use std::sync::Arc;

use crate::domain::Domain;
use crate::guest::builder::ProgramBuilder;
use crate::guest::modelset::{self, ModelSetError};
use crate::guest::sandbox::Program;

/// The domain's oracle built with all four kinds.
pub async fn program(
    programs: &ProgramBuilder,
    domain: &Domain,
) -> Result<Arc<Program>, ModelSetError> {
    let source = domain
        .oracle_source()
        .map_err(|e| ModelSetError::Unreadable(e.to_string()))?
        .ok_or_else(|| {
            ModelSetError::Unusable(format!(
                "the domain `{}` has no oracle (its folder holds no oracle.rs)",
                domain.name()
            ))
        })?;
    modelset::build(programs, &domain.api, &source, "the oracle").await
}
