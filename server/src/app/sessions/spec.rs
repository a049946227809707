//! What a session is asked to be ([`CreateSession`], the request): a domain, a model set, a
//! world, and planner settings that `logic::settings` resolves against the domain's into the
//! session's [`EpisodeSettings`] (stored as its settings), with the offending field named.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::SessionError;
use crate::domain::Domain;
use crate::guest::modelset::Models;
use crate::logic::settings::{EpisodeSettings, Overrides, PlannerSettings};

/// `POST /v1/sessions`.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CreateSession {
    /// A built-in domain or one of the caller's own.
    pub domain: String,
    /// The model set: `"oracle"` (the domain's ground truth) or the id of a model set.
    #[serde(default)]
    #[schema(value_type = String, default = "oracle")]
    pub models: Models,
    /// A simulated world that answers each step: a model set (the oracle by default) run from
    /// `seed`.
    #[serde(default)]
    pub world: Option<WorldRequest>,
    /// The seed of the filter and the planner (random when absent).
    #[serde(default)]
    pub seed: Option<u32>,
    /// Belief particles (default: the domain's).
    #[serde(default)]
    pub particles: Option<usize>,
    /// Rejuvenation attempts for the whole session (default: the domain's).
    #[serde(default)]
    pub rejuvenations: Option<usize>,
    /// Steps before the session ends (default: the domain's max steps).
    #[serde(default)]
    pub max_steps: Option<usize>,
    /// Planner settings in place of the domain's (`preset: paper` starts from the paper's
    /// appendix settings); absent ones keep the domain's.
    #[serde(default)]
    pub planner: Option<PlannerSettings>,
}

/// The simulated world of a session: a model set run forward from a seed, step k drawn from
/// (seed, k), so the same seed and actions give the same episode.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct WorldRequest {
    pub seed: u64,
    /// The model set the world runs: `"oracle"` (the domain's ground truth, the default) or the
    /// id of one of your model sets (a learned simulator).
    #[serde(default)]
    #[schema(value_type = String, default = "oracle")]
    pub models: Models,
}

impl WorldRequest {
    /// The model set as stored with the session: None for the oracle.
    pub fn stored_models(&self) -> Option<String> {
        self.models.set_id().map(str::to_string)
    }
}

impl CreateSession {
    /// The domain's settings with this request's in place of them, checked.
    pub fn settings(&self, domain: &Domain) -> Result<EpisodeSettings, SessionError> {
        Ok(domain.episode_settings(&Overrides {
            planner: self.planner.clone().unwrap_or_default(),
            particles: self.particles,
            rejuvenations: self.rejuvenations,
            max_steps: self.max_steps,
            budget: None,
        })?)
    }
}
