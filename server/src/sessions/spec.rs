//! What a session is asked to be ([`CreateSession`], the request) and what it then is
//! ([`SessionSpec`], stored as the session's settings): the planner and its parameters, the
//! particle count, the rejuvenation budget and the step limit, each checked against bounds with
//! the offending field named.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::SessionError;
use crate::domain::{Domain, PlannerTable};
use crate::episode::EpisodeSettings;
pub use crate::plan::PlannerKind;
use crate::plan::{FilterSettings, PlannerChoice};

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
    /// The planner: `belief_search` (the paper's best-first belief planner), `pomcp` or
    /// `lookahead` (the default planner); default: the domain's (`lookahead` for a domain whose
    /// `domain.toml` names none).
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
    /// POMCP: steps simulated from the root (default: the session's max steps).
    pub depth: Option<usize>,
    /// Lookahead: its deepest search in steps (default 12).
    pub max_depth: Option<usize>,
    /// Lookahead: most states of the fully observable MDP valued for its leaves (default 2000).
    pub mdp_states: Option<usize>,
    /// Lookahead: the belief search's expansions when it sees no reward (default 1000; 0 never).
    pub fallback_expansions: Option<usize>,
    /// The settings to start from (default `domain`).
    #[serde(default)]
    pub preset: Option<PlannerPreset>,
    /// Belief search and lookahead: belief nodes expanded per call.
    pub expansions: Option<usize>,
    /// Belief search and lookahead: samples per stochastic model query.
    pub rollouts: Option<usize>,
    pub lambda: Option<f64>,
    pub alpha: Option<f64>,
    pub action_cost: Option<f64>,
    /// Belief search and lookahead: most states one expansion takes (default: the belief
    /// search the belief's particle count, the lookahead 64).
    pub particles: Option<usize>,
}

/// A session's resolved settings, stored with it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SessionSpec {
    /// `{"kind": "belief_search", expansions, rollouts, lambda, alpha, action_cost, particles,
    /// risk}`, `{"kind": "pomcp", simulations, exploration, depth, discount, rollout}` or
    /// `{"kind": "lookahead", expansions, max_depth, horizon, discount, mdp_states, rollouts,
    /// particles, fallback_expansions}`.
    pub planner: PlannerChoice,
    pub particles: usize,
    pub rejuvenations: usize,
    pub max_steps: usize,
    pub discount: f64,
}

impl SessionSpec {
    /// The settings the session's episode loop runs with (`rejuvenations` is its budget for the
    /// whole session).
    pub fn episode_settings(&self) -> EpisodeSettings {
        EpisodeSettings {
            planner: self.planner,
            filter: FilterSettings {
                particles: self.particles,
                max_rejuvenations: self.rejuvenations,
            },
            max_steps: self.max_steps,
            discount: self.discount,
        }
    }
}

/// Most POMCP simulations and depth one call may ask for.
pub const MAX_SIMULATIONS: usize = 1_000_000;
pub const MAX_DEPTH: usize = 1_000;
/// Deepest lookahead and most MDP states it may value.
pub const MAX_LOOKAHEAD_DEPTH: usize = 100;
pub const MAX_MDP_STATES: usize = 1_000_000;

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

/// Each of `choice`'s settings within its bounds, the offending one named `planner.<field>`.
pub(crate) fn check_planner(choice: &PlannerChoice) -> Result<(), SessionError> {
    match choice {
        PlannerChoice::BeliefSearch(p) => {
            bounded("planner.expansions", p.expansions, MAX_EXPANSIONS)?;
            bounded("planner.rollouts", p.rollouts, MAX_ROLLOUTS)?;
            bounded("planner.particles", p.particles, MAX_PARTICLES)?;
            weight("planner.lambda", p.lambda)?;
            weight("planner.alpha", p.alpha)?;
            weight("planner.action_cost", p.action_cost)?;
            weight("planner.risk", p.risk)?;
        }
        PlannerChoice::Pomcp(p) => {
            bounded("planner.simulations", p.simulations, MAX_SIMULATIONS)?;
            weight("planner.exploration", p.exploration)?;
            bounded("planner.depth", p.depth, MAX_DEPTH)?;
        }
        PlannerChoice::Lookahead(p) => {
            bounded("planner.expansions", p.expansions, MAX_EXPANSIONS)?;
            bounded("planner.max_depth", p.max_depth, MAX_LOOKAHEAD_DEPTH)?;
            bounded("planner.mdp_states", p.mdp_states, MAX_MDP_STATES)?;
            bounded("planner.rollouts", p.rollouts, MAX_ROLLOUTS)?;
            bounded("planner.particles", p.particles, MAX_PARTICLES)?;
            if p.fallback_expansions > MAX_EXPANSIONS {
                return Err(SessionError::Invalid(
                    "planner.fallback_expansions",
                    format!(
                        "`planner.fallback_expansions` must be at most {MAX_EXPANSIONS}, not {}",
                        p.fallback_expansions
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A domain's planner table (`[planner]` or `[planner_paper]`) resolved as a session would
/// resolve it with no overrides, checked against the same bounds.
pub(crate) fn check_planner_table(
    table: &PlannerTable,
    discount: f64,
    max_steps: usize,
) -> Result<(), SessionError> {
    let particles = bounded("planner.particles", table.particles(), MAX_PARTICLES)?;
    if table.rejuvenation_attempts() > MAX_REJUVENATIONS {
        return Err(SessionError::Invalid(
            "planner.rejuvenation_attempts",
            format!(
                "`planner.rejuvenation_attempts` must be at most {MAX_REJUVENATIONS}, not {}",
                table.rejuvenation_attempts()
            ),
        ));
    }
    check_planner(&table.choice(discount, max_steps.min(MAX_DEPTH), particles))
}

impl PlannerRequest {
    /// The request as overrides of a domain's planner table (its `particles` is per expansion,
    /// not the belief's, so it is applied after resolving).
    fn overrides(&self) -> PlannerTable {
        PlannerTable {
            kind: self.kind,
            expansions: self.expansions,
            rollouts: self.rollouts,
            lambda: self.lambda,
            alpha: self.alpha,
            action_cost: self.action_cost,
            risk: self.risk,
            simulations: self.simulations,
            exploration: self.exploration,
            depth: self.depth,
            max_depth: self.max_depth,
            mdp_states: self.mdp_states,
            fallback_expansions: self.fallback_expansions,
            ..PlannerTable::default()
        }
    }
}

impl SessionSpec {
    /// The domain's defaults with the request's overrides, checked.
    pub fn resolve(domain: &Domain, request: &CreateSession) -> Result<SessionSpec, SessionError> {
        let over = request.planner.clone().unwrap_or_default();
        let preset = match over.preset {
            None | Some(PlannerPreset::Domain) => domain.spec.planner_table(),
            Some(PlannerPreset::Paper) => domain.spec.planner_paper.clone().ok_or_else(|| {
                SessionError::Invalid(
                    "planner.preset",
                    format!("the domain `{}` has no paper preset", domain.name()),
                )
            })?,
        };
        let table = preset.overridden(&over.overrides());
        let particles = bounded(
            "particles",
            request.particles.unwrap_or(table.particles()),
            MAX_PARTICLES,
        )?;
        let max_steps = bounded(
            "max_steps",
            request.max_steps.unwrap_or(domain.spec.max_steps),
            MAX_STEPS,
        )?;
        let mut planner = table.choice(domain.spec.discount, max_steps.min(MAX_DEPTH), particles);
        if let Some(n) = over.particles {
            match &mut planner {
                PlannerChoice::BeliefSearch(p) => p.particles = n,
                PlannerChoice::Lookahead(p) => p.particles = n,
                PlannerChoice::Pomcp(_) => {}
            }
        }
        check_planner(&planner)?;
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
                None => table.rejuvenation_attempts().min(MAX_REJUVENATIONS),
            },
            max_steps,
            discount: domain.spec.discount,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::LookaheadSettings;

    fn domain(planner: &str) -> Domain {
        let text = format!(
            "name = \"d\"\ndescription = \"d\"\ngoal = \"g\"\nactions = [\"A\", \"B\"]\n\
             discount = 0.9\nmax_steps = 30\nkinds = [\"reward\"]\n\
             [samples_per_condition]\nreward = 1\n{planner}"
        );
        Domain {
            spec: toml::from_str(&text).unwrap(),
            dir: std::path::PathBuf::new(),
            api_source: String::new(),
        }
    }

    fn request(planner: serde_json::Value) -> CreateSession {
        serde_json::from_value(serde_json::json!({"domain": "d", "planner": planner})).unwrap()
    }

    #[test]
    fn a_domain_without_a_planner_table_gets_the_default_planner_and_overrides_apply() {
        let d = domain("");
        let spec = SessionSpec::resolve(&d, &request(serde_json::json!({}))).unwrap();
        assert_eq!(spec.particles, crate::domain::DEFAULT_PARTICLES);
        assert_eq!(
            spec.planner,
            PlannerChoice::Lookahead(LookaheadSettings {
                horizon: 30,
                discount: 0.9,
                ..LookaheadSettings::default()
            })
        );
        let spec = SessionSpec::resolve(
            &d,
            &request(serde_json::json!({"expansions": 300, "particles": 8, "max_depth": 4})),
        )
        .unwrap();
        let PlannerChoice::Lookahead(p) = spec.planner else {
            panic!("{spec:?}");
        };
        assert_eq!((p.expansions, p.particles, p.max_depth), (300, 8, 4));
        // POMCP looks as far as the episode goes.
        let spec =
            SessionSpec::resolve(&d, &request(serde_json::json!({"kind": "pomcp"}))).unwrap();
        assert!(matches!(spec.planner, PlannerChoice::Pomcp(p) if p.depth == 30));
    }

    #[test]
    fn a_bad_planner_setting_is_named() {
        let d = domain("[planner]\nkind = \"lookahead\"\n");
        for (planner, field) in [
            (serde_json::json!({"max_depth": 0}), "planner.max_depth"),
            (serde_json::json!({"mdp_states": 0}), "planner.mdp_states"),
            (
                serde_json::json!({"kind": "belief_search", "lambda": -1.0}),
                "planner.lambda",
            ),
        ] {
            match SessionSpec::resolve(&d, &request(planner.clone())) {
                Err(SessionError::Invalid(f, _)) => assert_eq!(f, field, "{planner}"),
                other => panic!("{planner}: {other:?}"),
            }
        }
    }
}
