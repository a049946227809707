//! Domains: a folder with `domain.toml`, `api.rs`, and optionally `oracle.rs`, `expert.rs` and
//! `demos.jsonl` (contract 2).
//!
//! This module reads a domain folder into a [`Domain`]: its descriptions, actions, discount, and
//! per-domain hyperparameters, checked against one set of rules (the name rule of
//! [`valid_name`], the bounds of [`DomainSpec::check`]) wherever the folder comes from. It does
//! no compiling (`compile` builds the domain library) and no lookup by name (`registry` finds
//! domains).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};

use crate::plan::{self, PlannerChoice, PlannerKind};

/// Why a domain could not be found or read.
#[derive(Debug, thiserror::Error)]
pub enum DomainError {
    #[error("unknown domain `{name}` (known: {known})")]
    Unknown { name: String, known: String },
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path} is not a valid domain.toml: {message}")]
    BadToml { path: PathBuf, message: String },
    #[error("the domain folder {path} is named `{name}`, which is a built-in domain's name: give it another `name` in its domain.toml")]
    ShadowsBuiltin { path: PathBuf, name: String },
}

/// Whether `name` may name a domain: 1 to 64 lowercase letters, digits, `-` or `_`, not
/// starting with `-` or `_` (it becomes a folder name). The one rule for every domain.
pub fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-' || c == '_')
        && !name.starts_with(['-', '_'])
}

/// The name rule, as a sentence.
pub const NAME_RULE: &str =
    "1 to 64 lowercase letters, digits, `-` or `_`, not starting with `-` or `_`";

/// `[planner]` (and `[planner_paper]`) in `domain.toml`: the planner a domain plans with by
/// default, its settings, and the belief's. Every field may be left out, and so may the table:
/// a domain without one plans with the default planner (`lookahead`) and default settings.
///
/// `kind` left out means the belief search when the table sets one of the belief search's own
/// weights (`lambda`, `alpha`, `action_cost`, `risk`), as every built-in domain's table does
/// (they were written before there was a choice), and the default planner otherwise. A setting
/// that does not belong to the planner chosen is ignored.
// Its schema in the OpenAPI document keeps the name it has always had there, `PlannerSettings`.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = PlannerSettings)]
pub struct PlannerTable {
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
    /// POMCP: simulations per call, UCB1's exploration constant, steps simulated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulations: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exploration: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<usize>,
    /// The lookahead: its deepest search, the most states of the fully observable MDP it
    /// values for its leaves, and the belief search's expansions when it sees no reward (0:
    /// never asks it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_depth: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mdp_states: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fallback_expansions: Option<usize>,
}

/// Belief particles when a domain's planner table does not say.
pub const DEFAULT_PARTICLES: usize = 1000;
/// Rejuvenation attempts per episode when a domain's planner table does not say.
pub const DEFAULT_REJUVENATIONS: usize = 100_000;

impl PlannerTable {
    /// The planner this table names (see the type's notes for a table without `kind`).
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

    /// Belief particles.
    pub fn particles(&self) -> usize {
        self.particles.unwrap_or(DEFAULT_PARTICLES)
    }

    /// Rejuvenation attempts for a whole episode.
    pub fn rejuvenation_attempts(&self) -> usize {
        self.rejuvenation_attempts.unwrap_or(DEFAULT_REJUVENATIONS)
    }

    /// This table with the settings `over` sets in place of its own. When `over` names a planner
    /// other than this table's, only the belief's settings (particles, rejuvenations) are kept
    /// from this table: the rest belongs to the other planner.
    pub fn overridden(&self, over: &PlannerTable) -> PlannerTable {
        let base = match over.kind {
            Some(kind) if kind != self.kind() => PlannerTable {
                kind: Some(kind),
                particles: self.particles,
                rejuvenation_attempts: self.rejuvenation_attempts,
                ..PlannerTable::default()
            },
            _ => PlannerTable {
                kind: Some(self.kind()),
                ..self.clone()
            },
        };
        PlannerTable {
            kind: base.kind,
            particles: over.particles.or(base.particles),
            rejuvenation_attempts: over.rejuvenation_attempts.or(base.rejuvenation_attempts),
            expansions: over.expansions.or(base.expansions),
            rollouts: over.rollouts.or(base.rollouts),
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

    /// The planner this table names with its settings, each unset one at the planner's default;
    /// `discount` and `max_steps` are the domain's, `belief_particles` the belief's (the belief
    /// search expands up to that many states).
    pub fn choice(
        &self,
        discount: f64,
        max_steps: usize,
        belief_particles: usize,
    ) -> PlannerChoice {
        match self.kind() {
            PlannerKind::BeliefSearch => {
                let d = plan::BeliefSearchSettings::default();
                PlannerChoice::BeliefSearch(plan::BeliefSearchSettings {
                    expansions: self.expansions.unwrap_or(d.expansions),
                    rollouts: self.rollouts.unwrap_or(d.rollouts),
                    lambda: self.lambda.unwrap_or(d.lambda),
                    alpha: self.alpha.unwrap_or(d.alpha),
                    action_cost: self.action_cost.unwrap_or(d.action_cost),
                    particles: belief_particles,
                    risk: self.risk.unwrap_or(d.risk),
                })
            }
            PlannerKind::Pomcp => {
                let d = plan::PomcpSettings::default();
                PlannerChoice::Pomcp(plan::PomcpSettings {
                    simulations: self.simulations.unwrap_or(d.simulations),
                    exploration: self.exploration.unwrap_or(d.exploration),
                    depth: self.depth.unwrap_or(max_steps),
                    discount,
                    ..d
                })
            }
            PlannerKind::Lookahead => {
                let d = plan::LookaheadSettings::default();
                PlannerChoice::Lookahead(plan::LookaheadSettings {
                    expansions: self.expansions.unwrap_or(d.expansions),
                    max_depth: self.max_depth.unwrap_or(d.max_depth),
                    horizon: max_steps,
                    discount,
                    mdp_states: self.mdp_states.unwrap_or(d.mdp_states),
                    rollouts: self.rollouts.unwrap_or(d.rollouts),
                    fallback_expansions: self.fallback_expansions.unwrap_or(d.fallback_expansions),
                    ..d
                })
            }
        }
    }
}

/// `domain.toml`, as written.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DomainSpec {
    pub name: String,
    /// The environment description the prompts show.
    pub description: String,
    /// The goal description the prompts show.
    pub goal: String,
    /// The actions in their JSON form, in action-number order.
    pub actions: Vec<serde_json::Value>,
    pub discount: f64,
    pub max_steps: usize,
    /// The model kinds learned for this domain.
    pub kinds: Vec<ModelKind>,
    /// Samples drawn per condition when coverage is estimated by sampling.
    pub samples_per_condition: BTreeMap<ModelKind, usize>,
    /// The planner a session or an episode uses unless told otherwise (none: the default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<PlannerTable>,
    /// The paper's appendix settings, selectable per session (`preset: paper`).
    #[serde(default)]
    pub planner_paper: Option<PlannerTable>,
    /// How demonstrations are recorded (`[demos]`, optional).
    #[serde(default)]
    pub demos: DemoSpec,
}

/// `[demos]` in `domain.toml`: how `pomdp-coder demos` records this domain by default.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DemoSpec {
    /// The share of steps on which the demonstrator takes a uniformly random action instead of
    /// its own, so that the data shows mistakes and their consequences (default 0.1).
    #[serde(default = "default_epsilon")]
    pub epsilon: f64,
}

impl Default for DemoSpec {
    fn default() -> DemoSpec {
        DemoSpec {
            epsilon: default_epsilon(),
        }
    }
}

fn default_epsilon() -> f64 {
    0.1
}

/// The most samples per condition a domain may ask for.
const MAX_SAMPLES_PER_CONDITION: usize = 1_000_000;
/// The most actions a domain may list.
const MAX_ACTIONS: usize = 1024;

impl DomainSpec {
    /// Checks the settings against the rules every domain follows (a session must accept the
    /// settings it would start from); the message names the offending field.
    pub fn check(&self) -> Result<(), String> {
        use crate::sessions::spec::MAX_STEPS;
        if !valid_name(&self.name) {
            return Err(format!("`name` must be {NAME_RULE}, not `{}`", self.name));
        }
        if self.actions.is_empty() || self.actions.len() > MAX_ACTIONS {
            return Err(format!("`actions` must list 1 to {MAX_ACTIONS} actions"));
        }
        if !(self.discount > 0.0 && self.discount <= 1.0) {
            return Err(format!(
                "`discount` must be in (0, 1], not {}",
                self.discount
            ));
        }
        if self.kinds.is_empty() {
            return Err("`kinds` must name at least one model kind".into());
        }
        let bounded = |field: &str, value: usize, max: usize| {
            if value == 0 || value > max {
                Err(format!(
                    "`{field}` must be between 1 and {max}, not {value}"
                ))
            } else {
                Ok(())
            }
        };
        let weight = |field: &str, value: f64, max: f64| {
            if !value.is_finite() || !(0.0..=max).contains(&value) {
                Err(format!(
                    "`{field}` must be a number between 0 and {max}, not {value}"
                ))
            } else {
                Ok(())
            }
        };
        bounded("max_steps", self.max_steps, MAX_STEPS)?;
        for samples in self.samples_per_condition.values() {
            bounded("samples_per_condition", *samples, MAX_SAMPLES_PER_CONDITION)?;
        }
        let tables = self.planner.iter().map(|p| ("planner", p));
        for (table, planner) in
            tables.chain(self.planner_paper.iter().map(|p| ("planner_paper", p)))
        {
            crate::sessions::spec::check_planner_table(planner, self.discount, self.max_steps)
                .map_err(|e| match e {
                    crate::sessions::SessionError::Invalid(_, message) => {
                        message.replace("`planner.", &format!("`{table}."))
                    }
                    other => other.to_string(),
                })?;
        }
        weight("demos.epsilon", self.demos.epsilon, 1.0)?;
        Ok(())
    }

    /// The domain's `[planner]` table, empty when it has none.
    pub fn planner_table(&self) -> PlannerTable {
        self.planner.clone().unwrap_or_default()
    }
}

/// A domain found on disk.
#[derive(Clone, Debug)]
pub struct Domain {
    pub spec: DomainSpec,
    pub dir: PathBuf,
    /// The source of `api.rs`, as shown to the LLM.
    pub api_source: String,
}

impl Domain {
    /// Reads a domain folder and checks its `domain.toml` (the name rule and the bounds of
    /// [`DomainSpec::check`]). It does not look the name up: see `registry`.
    pub fn load(dir: &Path) -> Result<Domain, DomainError> {
        let toml_path = dir.join("domain.toml");
        let text = read(&toml_path)?;
        let bad = |message: String| DomainError::BadToml {
            path: toml_path.clone(),
            message,
        };
        let spec: DomainSpec = toml::from_str(&text).map_err(|e| bad(e.to_string()))?;
        spec.check().map_err(bad)?;
        let api_source = read(&dir.join("api.rs"))?;
        Ok(Domain {
            spec,
            dir: dir.to_path_buf(),
            api_source,
        })
    }

    pub fn name(&self) -> &str {
        &self.spec.name
    }

    pub fn oracle_path(&self) -> PathBuf {
        self.dir.join("oracle.rs")
    }

    pub fn demos_path(&self) -> PathBuf {
        self.dir.join("demos.jsonl")
    }

    /// `expert.rs`: the domain's own demonstrator, where it ships one.
    pub fn expert_path(&self) -> PathBuf {
        self.dir.join("expert.rs")
    }

    /// Samples per condition for `kind` when sampling (25 when the domain does not say).
    pub fn samples_for(&self, kind: ModelKind) -> usize {
        self.spec
            .samples_per_condition
            .get(&kind)
            .copied()
            .unwrap_or(25)
    }
}

/// The names of the domain folders under `domains_dir`, sorted.
pub fn list(domains_dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(domains_dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().join("domain.toml").is_file())
        .filter_map(|e| e.file_name().into_string().ok())
        .collect();
    names.sort();
    names
}

fn read(path: &Path) -> Result<String, DomainError> {
    std::fs::read_to_string(path).map_err(|source| DomainError::Io {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> PlannerTable {
        toml::from_str(text).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    #[test]
    fn a_table_without_kind_is_the_belief_search_when_it_sets_the_belief_searchs_weights() {
        let builtin = table("particles = 10\nexpansions = 1000\nrollouts = 1\nlambda = 1.0\nalpha = 1.0\naction_cost = 0.01\nrisk = 3.0");
        assert_eq!(builtin.kind(), PlannerKind::BeliefSearch);
        assert_eq!(
            builtin.choice(0.98, 100, 10),
            PlannerChoice::BeliefSearch(plan::BeliefSearchSettings {
                expansions: 1000,
                rollouts: 1,
                lambda: 1.0,
                alpha: 1.0,
                action_cost: 0.01,
                particles: 10,
                risk: 3.0,
            })
        );
        // A table that only sizes the belief, or none at all, is the default planner.
        for t in [table("particles = 500"), PlannerTable::default()] {
            assert_eq!(t.kind(), PlannerKind::Lookahead);
            let PlannerChoice::Lookahead(p) = t.choice(0.9, 40, t.particles()) else {
                panic!("the default planner");
            };
            assert_eq!((p.horizon, p.discount), (40, 0.9));
            assert_eq!(p.expansions, plan::LookaheadSettings::default().expansions);
        }
        assert_eq!(table("particles = 500").particles(), 500);
        assert_eq!(PlannerTable::default().particles(), DEFAULT_PARTICLES);
        assert_eq!(
            table("kind = \"pomcp\"\nsimulations = 50").choice(0.95, 30, 1000),
            PlannerChoice::Pomcp(plan::PomcpSettings {
                simulations: 50,
                depth: 30,
                discount: 0.95,
                ..plan::PomcpSettings::default()
            })
        );
    }

    #[test]
    fn a_typo_or_an_unknown_planner_is_refused() {
        assert!(toml::from_str::<PlannerTable>("expansion = 5").is_err());
        let e = toml::from_str::<PlannerTable>("kind = \"dfs\"").unwrap_err();
        assert!(e.to_string().contains("lookahead"), "{e}");
    }

    #[test]
    fn overrides_keep_the_domains_settings_only_for_the_domains_planner() {
        let domain = table("particles = 3000\nexpansions = 50\nrollouts = 10\nlambda = 0.01\nalpha = 0.0\naction_cost = 0.01");
        let same = domain.overridden(&PlannerTable {
            lambda: Some(0.5),
            ..PlannerTable::default()
        });
        assert_eq!(same.kind(), PlannerKind::BeliefSearch);
        assert_eq!((same.expansions, same.lambda), (Some(50), Some(0.5)));
        let other = domain.overridden(&PlannerTable {
            kind: Some(PlannerKind::Lookahead),
            ..PlannerTable::default()
        });
        assert_eq!(other.kind(), PlannerKind::Lookahead);
        // The belief's particles stay; the belief search's 50 expansions are not the lookahead's.
        assert_eq!((other.particles, other.expansions), (Some(3000), None));
    }

    #[test]
    fn a_domain_toml_may_leave_out_the_planner_table() {
        let text = r#"
name = "corridor"
description = "d"
goal = "g"
actions = ["LEFT", "RIGHT"]
discount = 0.95
max_steps = 40
kinds = ["initial", "transition", "observation", "reward"]
[samples_per_condition]
initial = 10
"#;
        let spec: DomainSpec = toml::from_str(text).expect("no [planner] table is fine");
        assert_eq!(spec.planner, None);
        spec.check().expect("within bounds");
        let bad: DomainSpec =
            toml::from_str(&format!("{text}[planner]\nexpansions = 0\n")).unwrap();
        let message = bad.check().unwrap_err();
        assert!(message.contains("`planner.expansions`"), "{message}");
    }
}
