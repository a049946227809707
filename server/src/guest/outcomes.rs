//! A loaded program's outcome distribution for one encoded condition: exact, by enumerating its
//! choice paths within a bound, else sampled (`logic::coverage` does the arithmetic; this runs
//! the guest through it).

use guest_sdk::ModelKind;

use crate::guest::sandbox::{ConditionRunner, GuestInstance, RunFailure};
use crate::logic::coverage::{self, Distribution};

/// How hard to look at each condition.
#[derive(Clone, Copy, Debug)]
pub struct Effort {
    /// Most choice paths enumerated per condition before falling back to sampling.
    pub paths: usize,
    /// Samples drawn per condition when sampling.
    pub samples: u32,
    pub seed: u64,
}

/// The outcome distribution of `program` (kind `kind`) for one encoded condition.
pub fn distribution(
    instance: &mut GuestInstance,
    kind: ModelKind,
    condition: &[u8],
    effort: Effort,
) -> Result<Distribution, RunFailure> {
    let mut runner = ConditionRunner {
        instance,
        op: kind.op(),
        condition,
        max_alternatives: effort.paths,
    };
    coverage::outcome_distribution(&mut runner, effort.paths, effort.samples)
}
