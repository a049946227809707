//! Planner settings: the one type they are written in ([`PlannerSettings`]: a domain's `[planner]`
//! and `[planner_paper]` tables, a session's `planner`, the command line's `--planner-settings`),
//! the one resolution of a domain's table with what an edge asks ([`resolve`]) into what an
//! episode plans and filters with ([`EpisodeSettings`], which a session stores), and the one set
//! of bounds every edge gets, with the offending field named ([`SettingError`]).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::logic::plan::{
    BeliefSearchSettings, FilterSettings, LookaheadSettings, PlannerChoice, PlannerKind,
    PomcpSettings,
};

/// Belief particles when a domain's planner table does not say.
pub const DEFAULT_PARTICLES: usize = 1000;
/// Rejuvenation attempts per episode when a domain's planner table does not say.
pub const DEFAULT_REJUVENATIONS: usize = 100_000;

/// Upper bounds on what one episode may ask for (a shared server's protection).
pub const MAX_PARTICLES: usize = 100_000;
pub const MAX_EXPANSIONS: usize = 100_000;
pub const MAX_ROLLOUTS: usize = 100;
pub const MAX_REJUVENATIONS: usize = 10_000_000;
pub const MAX_STEPS: usize = 10_000;
/// Most POMCP simulations per call, and the deepest any planner looks.
pub const MAX_SIMULATIONS: usize = 1_000_000;
pub const MAX_DEPTH: usize = 1_000;
/// Deepest lookahead and most MDP states it may value.
pub const MAX_LOOKAHEAD_DEPTH: usize = 100;
pub const MAX_MDP_STATES: usize = 1_000_000;
/// The largest weight (λ, α, action cost, risk, exploration).
pub const MAX_WEIGHT: f64 = 1e6;

/// Where a session's planner settings start from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum PlannerPreset {
    /// The domain's `[planner]` table (the default).
    Domain,
    /// The paper's appendix table (`[planner_paper]`).
    Paper,
}

/// Planner settings as written, every one optional: a domain's `[planner]` table (the table too
/// may be left out: the default planner, `lookahead`, at its defaults), a session's `planner`,
/// the command line's `--planner-settings`. An edge's settings override the domain's.
///
/// `kind` left out means the belief search when the settings set one of the belief search's
/// own weights (`lambda`, `alpha`, `action_cost`, `risk`), as every built-in domain's table does
/// (they were written before there was a choice), and the default planner otherwise. When an
/// edge names another planner than the domain's, only the belief's settings (`particles`,
/// `rejuvenation_attempts`) are kept from the domain's table. A setting that does not belong to
/// the planner chosen is ignored.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PlannerSettings {
    /// An edge's only: the domain's table to start from, `domain` (default) or `paper`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<PlannerPreset>,
    /// `belief_search` (the paper's planner), `pomcp` or `lookahead` (the default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<PlannerKind>,
    /// Belief particles (default 1000); the belief search also expands up to this many states.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub particles: Option<usize>,
    /// Rejuvenation attempts for a whole episode (default 100 000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rejuvenation_attempts: Option<usize>,
    /// The belief search and the lookahead: belief nodes expanded per call.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expansions: Option<usize>,
    /// The belief search and the lookahead: samples per stochastic model query.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rollouts: Option<usize>,
    /// The belief search and the lookahead: the most states one expansion takes (default: the
    /// belief search the belief's particles, the lookahead 64).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expansion_particles: Option<usize>,
    /// The belief search: λ, α, the action cost, and μ, the weight of its risk premium (ours,
    /// not the paper's; 0 is the paper's planner).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lambda: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action_cost: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub risk: Option<f64>,
    /// POMCP: simulations per call (default 1000), UCB1's exploration constant (default 1),
    /// steps simulated (default: the episode's max steps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulations: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exploration: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<usize>,
    /// The lookahead: its deepest search (default 12), the most states of the fully observable
    /// MDP it values for its leaves (default 2000), and the belief search's expansions when it
    /// sees no reward (default 1000; 0 never asks it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_depth: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mdp_states: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fallback_expansions: Option<usize>,
}

impl PlannerSettings {
    /// The planner these settings name (see the type's notes for settings without `kind`).
    pub fn kind(&self) -> PlannerKind {
        self.kind.unwrap_or(
            if [self.lambda, self.alpha, self.action_cost, self.risk]
                .iter()
                .any(Option::is_some)
            {
                PlannerKind::BeliefSearch
            } else {
                PlannerKind::Lookahead
            },
        )
    }

    /// The first setting made here that `kind`'s planner does not have (an edge that asks for
    /// one has mistaken the planner; a domain's table may hold several planners' settings).
    pub fn foreign_to(&self, kind: PlannerKind) -> Option<&'static str> {
        let belief_search = [
            ("lambda", self.lambda.is_some()),
            ("alpha", self.alpha.is_some()),
            ("action_cost", self.action_cost.is_some()),
            ("risk", self.risk.is_some()),
        ];
        let searches = [
            ("expansions", self.expansions.is_some()),
            ("rollouts", self.rollouts.is_some()),
            ("expansion_particles", self.expansion_particles.is_some()),
        ];
        let pomcp = [
            ("simulations", self.simulations.is_some()),
            ("exploration", self.exploration.is_some()),
            ("depth", self.depth.is_some()),
        ];
        let lookahead = [
            ("max_depth", self.max_depth.is_some()),
            ("mdp_states", self.mdp_states.is_some()),
            ("fallback_expansions", self.fallback_expansions.is_some()),
        ];
        let foreign: Vec<&[(&'static str, bool)]> = match kind {
            PlannerKind::BeliefSearch => vec![&pomcp, &lookahead],
            PlannerKind::Pomcp => vec![&belief_search, &searches, &lookahead],
            PlannerKind::Lookahead => vec![&belief_search, &pomcp],
        };
        foreign
            .into_iter()
            .flatten()
            .find(|(_, set)| *set)
            .map(|(name, _)| *name)
    }

    /// Belief particles.
    pub fn particles(&self) -> usize {
        self.particles.unwrap_or(DEFAULT_PARTICLES)
    }

    /// Rejuvenation attempts for a whole episode.
    pub fn rejuvenation_attempts(&self) -> usize {
        self.rejuvenation_attempts.unwrap_or(DEFAULT_REJUVENATIONS)
    }

    /// These settings with those `over` sets in place of their own. When `over` names a planner
    /// other than these settings', only the belief's settings (particles, rejuvenations) are
    /// kept from these: the rest belongs to the other planner.
    pub fn overridden(&self, over: &PlannerSettings) -> PlannerSettings {
        let base = match over.kind {
            Some(kind) if kind != self.kind() => PlannerSettings {
                kind: Some(kind),
                particles: self.particles,
                rejuvenation_attempts: self.rejuvenation_attempts,
                ..PlannerSettings::default()
            },
            _ => PlannerSettings {
                kind: Some(self.kind()),
                ..self.clone()
            },
        };
        PlannerSettings {
            preset: None,
            kind: base.kind,
            particles: over.particles.or(base.particles),
            rejuvenation_attempts: over.rejuvenation_attempts.or(base.rejuvenation_attempts),
            expansions: over.expansions.or(base.expansions),
            rollouts: over.rollouts.or(base.rollouts),
            expansion_particles: over.expansion_particles.or(base.expansion_particles),
            lambda: over.lambda.or(base.lambda),
            alpha: over.alpha.or(base.alpha),
            action_cost: over.action_cost.or(base.action_cost),
            risk: over.risk.or(base.risk),
            simulations: over.simulations.or(base.simulations),
            exploration: over.exploration.or(base.exploration),
            depth: over.depth.or(base.depth),
            max_depth: over.max_depth.or(base.max_depth),
            mdp_states: over.mdp_states.or(base.mdp_states),
            fallback_expansions: over.fallback_expansions.or(base.fallback_expansions),
        }
    }

    /// The planner these settings name, each unset setting at the planner's default;
    /// `discount` and `horizon` are the episode's, `belief_particles` the belief's (the belief
    /// search expands up to that many states unless `expansion_particles` says otherwise).
    pub fn choice(&self, discount: f64, horizon: usize, belief_particles: usize) -> PlannerChoice {
        match self.kind() {
            PlannerKind::BeliefSearch => {
                let d = BeliefSearchSettings::default();
                PlannerChoice::BeliefSearch(BeliefSearchSettings {
                    expansions: self.expansions.unwrap_or(d.expansions),
                    rollouts: self.rollouts.unwrap_or(d.rollouts),
                    lambda: self.lambda.unwrap_or(d.lambda),
                    alpha: self.alpha.unwrap_or(d.alpha),
                    action_cost: self.action_cost.unwrap_or(d.action_cost),
                    particles: self.expansion_particles.unwrap_or(belief_particles),
                    risk: self.risk.unwrap_or(d.risk),
                })
            }
            PlannerKind::Pomcp => {
                let d = PomcpSettings::default();
                PlannerChoice::Pomcp(PomcpSettings {
                    simulations: self.simulations.unwrap_or(d.simulations),
                    exploration: self.exploration.unwrap_or(d.exploration),
                    depth: self.depth.unwrap_or(horizon),
                    discount,
                    ..d
                })
            }
            PlannerKind::Lookahead => {
                let d = LookaheadSettings::default();
                PlannerChoice::Lookahead(LookaheadSettings {
                    expansions: self.expansions.unwrap_or(d.expansions),
                    max_depth: self.max_depth.unwrap_or(d.max_depth),
                    horizon,
                    discount,
                    mdp_states: self.mdp_states.unwrap_or(d.mdp_states),
                    rollouts: self.rollouts.unwrap_or(d.rollouts),
                    particles: self.expansion_particles.unwrap_or(d.particles),
                    fallback_expansions: self.fallback_expansions.unwrap_or(d.fallback_expansions),
                })
            }
        }
    }
}

/// What one episode plans and filters with, resolved from a domain's table and what an edge
/// asked, within bounds: a session stores it as its settings; the command line's episodes, the
/// experiments' and the benchmarks' run with it.
// Its schema keeps the name the sessions' settings have always had in the document.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(as = SessionSpec)]
pub struct EpisodeSettings {
    /// `{"kind": "belief_search", expansions, rollouts, lambda, alpha, action_cost, particles,
    /// risk}`, `{"kind": "pomcp", simulations, exploration, depth, discount, rollout}` or
    /// `{"kind": "lookahead", expansions, max_depth, horizon, discount, mdp_states, rollouts,
    /// particles, fallback_expansions}`.
    pub planner: PlannerChoice,
    /// Belief particles.
    pub particles: usize,
    /// Rejuvenation attempts for the whole episode (each update gets what is left).
    pub rejuvenations: usize,
    /// Steps before the episode is cut off.
    pub max_steps: usize,
    /// γ, for the discounted return.
    pub discount: f64,
}

impl EpisodeSettings {
    /// The particle filter's settings (`max_rejuvenations` is the whole episode's budget).
    pub fn filter(&self) -> FilterSettings {
        FilterSettings {
            particles: self.particles,
            max_rejuvenations: self.rejuvenations,
        }
    }
}

/// A setting out of bounds or out of place, named as the edge names it (`particles`,
/// `planner.expansions`, `planner_paper.lambda`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct SettingError {
    pub field: String,
    pub message: String,
}

impl SettingError {
    fn new(field: impl Into<String>, message: impl Into<String>) -> SettingError {
        SettingError {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// What a domain's `domain.toml` says of planning.
#[derive(Clone, Copy, Debug)]
pub struct DomainPlanning<'a> {
    pub name: &'a str,
    /// `[planner]` (none: the default planner at its defaults).
    pub planner: Option<&'a PlannerSettings>,
    /// `[planner_paper]`, the paper's appendix settings.
    pub paper: Option<&'a PlannerSettings>,
    pub discount: f64,
    pub max_steps: usize,
}

/// What an edge asks on top of the domain's settings (everything optional).
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// A session's `planner`, the command line's `--planner` and `--planner-settings`.
    pub planner: PlannerSettings,
    /// Belief particles (a session's `particles`, `--particles`).
    pub particles: Option<usize>,
    /// Rejuvenation attempts for the episode (a session's `rejuvenations`).
    pub rejuvenations: Option<usize>,
    /// Steps before the episode ends (a session's `max_steps`).
    pub max_steps: Option<usize>,
    /// The planner's budget per call (`--expansions`, an experiment's `expansions`): the belief
    /// search's and the lookahead's expansions, POMCP's simulations.
    pub budget: Option<usize>,
}

/// The one resolution: the domain's table (or its paper preset), overridden by what the edge
/// asks, each setting at its default where nobody set it, checked against the bounds.
pub fn resolve(domain: &DomainPlanning, over: &Overrides) -> Result<EpisodeSettings, SettingError> {
    let asked = &over.planner;
    let preset = match asked.preset {
        None | Some(PlannerPreset::Domain) => domain.planner.cloned().unwrap_or_default(),
        Some(PlannerPreset::Paper) => domain.paper.cloned().ok_or_else(|| {
            SettingError::new(
                "planner.preset",
                format!("the domain `{}` has no paper preset", domain.name),
            )
        })?,
    };
    for (top, inner, top_name, inner_name) in [
        (
            over.particles,
            asked.particles,
            "particles",
            "planner.particles",
        ),
        (
            over.rejuvenations,
            asked.rejuvenation_attempts,
            "rejuvenations",
            "planner.rejuvenation_attempts",
        ),
    ] {
        if top.is_some() && inner.is_some() {
            return Err(SettingError::new(
                inner_name,
                format!("give the belief's setting once: `{top_name}` or `{inner_name}`"),
            ));
        }
    }
    let table = preset.overridden(asked);
    if let Some(name) = asked.foreign_to(table.kind()) {
        return Err(SettingError::new(
            format!("planner.{name}"),
            format!(
                "`{name}` is not a setting of the {} planner",
                table.choice(domain.discount, 1, 1).name()
            ),
        ));
    }
    let particles = bounded(
        "particles",
        over.particles.unwrap_or(table.particles()),
        MAX_PARTICLES,
    )?;
    let rejuvenations = over.rejuvenations.unwrap_or(table.rejuvenation_attempts());
    if rejuvenations > MAX_REJUVENATIONS {
        let field = if over.rejuvenations.is_some() {
            "rejuvenations"
        } else {
            "planner.rejuvenation_attempts"
        };
        return Err(SettingError::new(
            field,
            format!("`{field}` must be at most {MAX_REJUVENATIONS}, not {rejuvenations}"),
        ));
    }
    let max_steps = bounded(
        "max_steps",
        over.max_steps.unwrap_or(domain.max_steps),
        MAX_STEPS,
    )?;
    let mut planner = table.choice(domain.discount, max_steps.min(MAX_DEPTH), particles);
    if let Some(budget) = over.budget {
        match &mut planner {
            PlannerChoice::BeliefSearch(p) => p.expansions = budget,
            PlannerChoice::Pomcp(p) => p.simulations = budget,
            PlannerChoice::Lookahead(p) => p.expansions = budget,
        }
    }
    check_choice(&planner, "planner")?;
    Ok(EpisodeSettings {
        planner,
        particles,
        rejuvenations,
        max_steps,
        discount: domain.discount,
    })
}

/// A domain's table (`name` is `planner` or `planner_paper`) resolved as an episode with no
/// overrides would resolve it, checked against the same bounds; the fields named `name.…`.
pub fn check_table(
    table: &PlannerSettings,
    name: &str,
    discount: f64,
    max_steps: usize,
) -> Result<(), SettingError> {
    if table.preset.is_some() {
        return Err(SettingError::new(
            format!("{name}.preset"),
            format!("`{name}.preset` belongs to a session or a command, not to a domain's table"),
        ));
    }
    let particles = bounded(
        &format!("{name}.particles"),
        table.particles(),
        MAX_PARTICLES,
    )?;
    if table.rejuvenation_attempts() > MAX_REJUVENATIONS {
        return Err(SettingError::new(
            format!("{name}.rejuvenation_attempts"),
            format!(
                "`{name}.rejuvenation_attempts` must be at most {MAX_REJUVENATIONS}, not {}",
                table.rejuvenation_attempts()
            ),
        ));
    }
    check_choice(
        &table.choice(discount, max_steps.min(MAX_DEPTH), particles),
        name,
    )
}

/// `value` in 1..=`max`, or an error naming `field`.
pub fn bounded(field: &str, value: usize, max: usize) -> Result<usize, SettingError> {
    if value == 0 || value > max {
        return Err(SettingError::new(
            field,
            format!("`{field}` must be between 1 and {max}, not {value}"),
        ));
    }
    Ok(value)
}

/// `value` a finite number in 0..=`max`, or an error naming `field`.
pub fn weight(field: &str, value: f64, max: f64) -> Result<f64, SettingError> {
    if !value.is_finite() || !(0.0..=max).contains(&value) {
        return Err(SettingError::new(
            field,
            format!("`{field}` must be a number between 0 and {max}, not {value}"),
        ));
    }
    Ok(value)
}

/// Each of `choice`'s settings within its bounds, the offending one named `prefix.<field>`.
fn check_choice(choice: &PlannerChoice, prefix: &str) -> Result<(), SettingError> {
    let name = |field: &str| format!("{prefix}.{field}");
    match choice {
        PlannerChoice::BeliefSearch(p) => {
            bounded(&name("expansions"), p.expansions, MAX_EXPANSIONS)?;
            bounded(&name("rollouts"), p.rollouts, MAX_ROLLOUTS)?;
            bounded(&name("particles"), p.particles, MAX_PARTICLES)?;
            weight(&name("lambda"), p.lambda, MAX_WEIGHT)?;
            weight(&name("alpha"), p.alpha, MAX_WEIGHT)?;
            weight(&name("action_cost"), p.action_cost, MAX_WEIGHT)?;
            weight(&name("risk"), p.risk, MAX_WEIGHT)?;
        }
        PlannerChoice::Pomcp(p) => {
            bounded(&name("simulations"), p.simulations, MAX_SIMULATIONS)?;
            weight(&name("exploration"), p.exploration, MAX_WEIGHT)?;
            bounded(&name("depth"), p.depth, MAX_DEPTH)?;
        }
        PlannerChoice::Lookahead(p) => {
            bounded(&name("expansions"), p.expansions, MAX_EXPANSIONS)?;
            bounded(&name("max_depth"), p.max_depth, MAX_LOOKAHEAD_DEPTH)?;
            bounded(&name("mdp_states"), p.mdp_states, MAX_MDP_STATES)?;
            bounded(&name("rollouts"), p.rollouts, MAX_ROLLOUTS)?;
            bounded(&name("expansion_particles"), p.particles, MAX_PARTICLES)?;
            if p.fallback_expansions > MAX_EXPANSIONS {
                let field = name("fallback_expansions");
                return Err(SettingError::new(
                    field.clone(),
                    format!(
                        "`{field}` must be at most {MAX_EXPANSIONS}, not {}",
                        p.fallback_expansions
                    ),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> PlannerSettings {
        toml::from_str(text).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    fn domain<'a>(planner: Option<&'a PlannerSettings>) -> DomainPlanning<'a> {
        DomainPlanning {
            name: "d",
            planner,
            paper: None,
            discount: 0.9,
            max_steps: 30,
        }
    }

    fn asking(planner: serde_json::Value) -> Overrides {
        Overrides {
            planner: serde_json::from_value(planner).unwrap(),
            ..Overrides::default()
        }
    }

    #[test]
    fn a_table_without_kind_is_the_belief_search_when_it_sets_the_belief_searchs_weights() {
        let builtin = table("particles = 10\nexpansions = 1000\nrollouts = 1\nlambda = 1.0\nalpha = 1.0\naction_cost = 0.01\nrisk = 3.0");
        assert_eq!(builtin.kind(), PlannerKind::BeliefSearch);
        assert_eq!(
            builtin.choice(0.98, 100, 10),
            PlannerChoice::BeliefSearch(BeliefSearchSettings {
                expansions: 1000,
                rollouts: 1,
                lambda: 1.0,
                alpha: 1.0,
                action_cost: 0.01,
                particles: 10,
                risk: 3.0,
            })
        );
        // Settings that only size the belief, or none at all, are the default planner.
        for t in [table("particles = 500"), PlannerSettings::default()] {
            assert_eq!(t.kind(), PlannerKind::Lookahead);
            let PlannerChoice::Lookahead(p) = t.choice(0.9, 40, t.particles()) else {
                panic!("the default planner");
            };
            assert_eq!((p.horizon, p.discount), (40, 0.9));
            assert_eq!(p.expansions, LookaheadSettings::default().expansions);
        }
        assert_eq!(table("particles = 500").particles(), 500);
        assert_eq!(PlannerSettings::default().particles(), DEFAULT_PARTICLES);
        assert_eq!(
            table("kind = \"pomcp\"\nsimulations = 50").choice(0.95, 30, 1000),
            PlannerChoice::Pomcp(PomcpSettings {
                simulations: 50,
                depth: 30,
                discount: 0.95,
                ..PomcpSettings::default()
            })
        );
    }

    #[test]
    fn a_typo_or_an_unknown_planner_is_refused() {
        assert!(toml::from_str::<PlannerSettings>("expansion = 5").is_err());
        let e = toml::from_str::<PlannerSettings>("kind = \"dfs\"").unwrap_err();
        assert!(e.to_string().contains("lookahead"), "{e}");
    }

    #[test]
    fn overrides_keep_the_domains_settings_only_for_the_domains_planner() {
        let domain = table("particles = 3000\nexpansions = 50\nrollouts = 10\nlambda = 0.01\nalpha = 0.0\naction_cost = 0.01");
        let same = domain.overridden(&PlannerSettings {
            lambda: Some(0.5),
            ..PlannerSettings::default()
        });
        assert_eq!(same.kind(), PlannerKind::BeliefSearch);
        assert_eq!((same.expansions, same.lambda), (Some(50), Some(0.5)));
        let other = domain.overridden(&PlannerSettings {
            kind: Some(PlannerKind::Lookahead),
            ..PlannerSettings::default()
        });
        assert_eq!(other.kind(), PlannerKind::Lookahead);
        // The belief's particles stay; the belief search's 50 expansions are not the lookahead's.
        assert_eq!((other.particles, other.expansions), (Some(3000), None));
    }

    #[test]
    fn a_domain_without_a_planner_table_gets_the_default_planner_and_overrides_apply() {
        let spec = resolve(&domain(None), &Overrides::default()).unwrap();
        assert_eq!(spec.particles, DEFAULT_PARTICLES);
        assert_eq!(
            spec.planner,
            PlannerChoice::Lookahead(LookaheadSettings {
                horizon: 30,
                discount: 0.9,
                ..LookaheadSettings::default()
            })
        );
        let spec = resolve(
            &domain(None),
            &asking(
                serde_json::json!({"expansions": 300, "expansion_particles": 8, "max_depth": 4}),
            ),
        )
        .unwrap();
        let PlannerChoice::Lookahead(p) = spec.planner else {
            panic!("{spec:?}");
        };
        assert_eq!((p.expansions, p.particles, p.max_depth), (300, 8, 4));
        // POMCP looks as far as the episode goes.
        let spec = resolve(&domain(None), &asking(serde_json::json!({"kind": "pomcp"}))).unwrap();
        assert!(matches!(spec.planner, PlannerChoice::Pomcp(p) if p.depth == 30));
    }

    #[test]
    fn the_belief_particles_size_the_belief_search_and_a_budget_is_each_planners_own() {
        let paper = table("particles = 10\nexpansions = 1000\nlambda = 1.0");
        let over = Overrides {
            particles: Some(200),
            budget: Some(77),
            ..Overrides::default()
        };
        let spec = resolve(&domain(Some(&paper)), &over).unwrap();
        assert_eq!(spec.filter().particles, 200);
        assert!(
            matches!(spec.planner, PlannerChoice::BeliefSearch(p) if p.particles == 200 && p.expansions == 77)
        );
        let pomcp = Overrides {
            planner: PlannerSettings {
                kind: Some(PlannerKind::Pomcp),
                ..PlannerSettings::default()
            },
            budget: Some(77),
            ..Overrides::default()
        };
        let spec = resolve(&domain(Some(&paper)), &pomcp).unwrap();
        assert!(matches!(spec.planner, PlannerChoice::Pomcp(p) if p.simulations == 77));
    }

    #[test]
    fn a_bad_planner_setting_is_named_and_the_depth_is_capped() {
        let lookahead = table("kind = \"lookahead\"");
        for (planner, field) in [
            (serde_json::json!({"max_depth": 0}), "planner.max_depth"),
            (serde_json::json!({"mdp_states": 0}), "planner.mdp_states"),
            (
                serde_json::json!({"kind": "belief_search", "lambda": -1.0}),
                "planner.lambda",
            ),
            (serde_json::json!({"preset": "paper"}), "planner.preset"),
            (
                serde_json::json!({"kind": "pomcp", "depth": MAX_DEPTH + 1}),
                "planner.depth",
            ),
        ] {
            match resolve(&domain(Some(&lookahead)), &asking(planner.clone())) {
                Err(e) => assert_eq!(e.field, field, "{planner}"),
                other => panic!("{planner}: {other:?}"),
            }
        }
        // A setting of another planner than the one chosen is a mistake the edge hears of.
        let e = resolve(
            &domain(Some(&table("lambda = 1.0"))),
            &asking(serde_json::json!({"simulations": 5})),
        )
        .unwrap_err();
        assert_eq!(e.field, "planner.simulations");
        assert!(
            e.message
                .contains("not a setting of the belief-search planner"),
            "{e}"
        );
        let both = Overrides {
            planner: table("particles = 5"),
            particles: Some(6),
            ..Overrides::default()
        };
        assert_eq!(
            resolve(&domain(None), &both).unwrap_err().field,
            "planner.particles"
        );
        // A long episode plans POMCP at most MAX_DEPTH deep.
        let long = Overrides {
            planner: table("kind = \"pomcp\""),
            max_steps: Some(MAX_STEPS),
            ..Overrides::default()
        };
        let spec = resolve(&domain(None), &long).unwrap();
        assert!(matches!(spec.planner, PlannerChoice::Pomcp(p) if p.depth == MAX_DEPTH));
    }

    #[test]
    fn a_tables_errors_name_the_table() {
        let bad = table("expansions = 0\nlambda = 1.0");
        let e = check_table(&bad, "planner_paper", 0.9, 30).unwrap_err();
        assert_eq!(e.field, "planner_paper.expansions");
        assert!(e.message.contains("`planner_paper.expansions`"), "{e}");
        let preset = table("preset = \"paper\"");
        assert_eq!(
            check_table(&preset, "planner", 0.9, 30).unwrap_err().field,
            "planner.preset"
        );
    }
}
