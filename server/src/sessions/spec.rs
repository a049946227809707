//! What a session is asked to be ([`CreateSession`], the request) and what it then is
//! ([`SessionSpec`], stored as the session's settings): the planner and its parameters, the
//! particle count, the rejuvenation budget and the step limit, each checked against bounds with
//! the offending field named.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::SessionError;
use crate::domain::Domain;
use crate::plan::{PlannerChoice, PlannerSettings, PomcpSettings};

/// Upper bounds on what one session may ask for (a shared server's protection).
pub const MAX_PARTICLES: usize = 100_000;
pub const MAX_EXPANSIONS: usize = 100_000;
pub const MAX_ROLLOUTS: usize = 100;
pub const MAX_REJUVENATIONS: usize = 10_000_000;
pub const MAX_STEPS: usize = 10_000;

/// `POST /v1/sessions`.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CreateSession {
    /// A built-in domain or one of the caller's own.
    pub domain: String,
    /// The model set: `"oracle"` (the domain's ground truth) or the id of a model set.
    #[serde(default = "oracle")]
    pub models: String,
    /// A simulated world (the oracle run from `seed`) that answers each step.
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
    #[serde(default)]
    pub planner: Option<PlannerRequest>,
}

fn oracle() -> String {
    "oracle".to_string()
}

/// The simulated world of a session.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct WorldRequest {
    pub seed: u64,
}

/// Which planner a session plans with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum PlannerKind {
    /// The paper's best-first belief-space planner (the default).
    BeliefSearch,
    /// POMCP.
    Pomcp,
}

/// Where a session's planner settings start from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum PlannerPreset {
    /// The domain's `[planner]` table (the default).
    Domain,
    /// The paper's appendix table (`[planner_paper]`).
    Paper,
}

/// Planner overrides; absent fields keep the preset's values.
#[derive(Clone, Debug, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PlannerRequest {
    /// The planner (default `belief_search`).
    #[serde(default)]
    pub kind: Option<PlannerKind>,
    /// Belief search: weight of the premium on actions that may end the episode unrewarded
    /// (0 is the paper's planner; default the domain's `risk`, 0 unless its `domain.toml` sets
    /// it).
    pub risk: Option<f64>,
    /// POMCP: simulations per call (default 1000).
    pub simulations: Option<usize>,
    /// POMCP: UCB1's exploration constant (default 1).
    pub exploration: Option<f64>,
    /// POMCP: steps simulated from the root (default 50).
    pub depth: Option<usize>,
    /// The settings to start from (default `domain`).
    #[serde(default)]
    pub preset: Option<PlannerPreset>,
    pub expansions: Option<usize>,
    pub rollouts: Option<usize>,
    pub lambda: Option<f64>,
    pub alpha: Option<f64>,
    pub action_cost: Option<f64>,
    /// States drawn per expansion (default: the belief's particle count).
    pub particles: Option<usize>,
}

/// A session's resolved settings, stored with it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SessionSpec {
    /// `{"kind": "belief_search", expansions, rollouts, lambda, alpha, action_cost, particles,
    /// risk}` or `{"kind": "pomcp", simulations, exploration, depth, discount, rollout}`.
    pub planner: PlannerChoice,
    pub particles: usize,
    pub rejuvenations: usize,
    pub max_steps: usize,
    pub discount: f64,
}

/// Most POMCP simulations and depth one call may ask for.
pub const MAX_SIMULATIONS: usize = 1_000_000;
pub const MAX_DEPTH: usize = 1_000;

pub(crate) fn bounded(
    field: &'static str,
    value: usize,
    max: usize,
) -> Result<usize, SessionError> {
    if value == 0 || value > max {
        return Err(SessionError::Invalid(
            field,
            format!("`{field}` must be between 1 and {max}, not {value}"),
        ));
    }
    Ok(value)
}

pub(crate) fn weight(field: &'static str, value: f64) -> Result<f64, SessionError> {
    if !value.is_finite() || !(0.0..=1e6).contains(&value) {
        return Err(SessionError::Invalid(
            field,
            format!("`{field}` must be a number between 0 and 1e6, not {value}"),
        ));
    }
    Ok(value)
}

impl SessionSpec {
    /// The domain's defaults with the request's overrides, checked.
    pub fn resolve(domain: &Domain, request: &CreateSession) -> Result<SessionSpec, SessionError> {
        let over = request.planner.clone().unwrap_or_default();
        let preset = match over.preset {
            None | Some(PlannerPreset::Domain) => &domain.spec.planner,
            Some(PlannerPreset::Paper) => domain.spec.planner_paper.as_ref().ok_or_else(|| {
                SessionError::Invalid(
                    "planner.preset",
                    format!("the domain `{}` has no paper preset", domain.name()),
                )
            })?,
        };
        let particles = bounded(
            "particles",
            request.particles.unwrap_or(preset.particles),
            MAX_PARTICLES,
        )?;
        let planner = match over.kind {
            None | Some(PlannerKind::BeliefSearch) => {
                PlannerChoice::BeliefSearch(PlannerSettings {
                    expansions: bounded(
                        "planner.expansions",
                        over.expansions.unwrap_or(preset.expansions),
                        MAX_EXPANSIONS,
                    )?,
                    rollouts: bounded(
                        "planner.rollouts",
                        over.rollouts.unwrap_or(preset.rollouts),
                        MAX_ROLLOUTS,
                    )?,
                    lambda: weight("planner.lambda", over.lambda.unwrap_or(preset.lambda))?,
                    alpha: weight("planner.alpha", over.alpha.unwrap_or(preset.alpha))?,
                    action_cost: weight(
                        "planner.action_cost",
                        over.action_cost.unwrap_or(preset.action_cost),
                    )?,
                    particles: bounded(
                        "planner.particles",
                        over.particles.unwrap_or(particles),
                        MAX_PARTICLES,
                    )?,
                    risk: weight("planner.risk", over.risk.unwrap_or(preset.risk))?,
                })
            }
            Some(PlannerKind::Pomcp) => {
                let defaults = PomcpSettings::default();
                PlannerChoice::Pomcp(PomcpSettings {
                    simulations: bounded(
                        "planner.simulations",
                        over.simulations.unwrap_or(defaults.simulations),
                        MAX_SIMULATIONS,
                    )?,
                    exploration: weight(
                        "planner.exploration",
                        over.exploration.unwrap_or(defaults.exploration),
                    )?,
                    depth: bounded(
                        "planner.depth",
                        over.depth.unwrap_or(defaults.depth),
                        MAX_DEPTH,
                    )?,
                    discount: domain.spec.discount,
                    ..defaults
                })
            }
        };
        Ok(SessionSpec {
            planner,
            particles,
            rejuvenations: match request.rejuvenations {
                Some(r) if r > MAX_REJUVENATIONS => {
                    return Err(SessionError::Invalid(
                        "rejuvenations",
                        format!("`rejuvenations` must be at most {MAX_REJUVENATIONS}, not {r}"),
                    ))
                }
                Some(r) => r,
                None => preset.rejuvenation_attempts.min(MAX_REJUVENATIONS),
            },
            max_steps: bounded(
                "max_steps",
                request.max_steps.unwrap_or(domain.spec.max_steps),
                MAX_STEPS,
            )?,
            discount: domain.spec.discount,
        })
    }
}
