//! Domains: a folder with `domain.toml`, `api.rs`, and optionally `oracle.rs`, `expert.rs` and
//! `demos.jsonl` (contract 2).
//!
//! This module reads a domain folder into a [`Domain`]: its descriptions, actions, discount, and
//! per-domain hyperparameters, checked against one set of rules (the name rule of
//! [`valid_name`], the bounds of [`DomainSpec::check`]) wherever the folder comes from. It does
//! no compiling (`compile` builds the domain library) and no lookup by name (`registry` finds
//! domains).

pub mod crash;
pub mod dataset;
pub mod demos;
pub mod observed;
pub mod oracle;
pub mod picture;
pub mod registry;
pub mod render;
pub mod world;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};

use self::picture::Picture;

use crate::guest::setup::DomainApi;
use crate::logic::settings::{
    self, DomainPlanning, EpisodeSettings, Overrides, PlannerSettings, SettingError, MAX_STEPS,
};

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
    pub planner: Option<PlannerSettings>,
    /// The paper's appendix settings, selectable per session (`preset: paper`).
    #[serde(default)]
    pub planner_paper: Option<PlannerSettings>,
    /// How demonstrations are recorded (`[demos]`, optional).
    #[serde(default)]
    pub demos: DemoSpec,
    /// How states and observations are drawn (`[picture]`, optional: without it they are
    /// drawn by their JSON's shape).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub picture: Option<Picture>,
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
        let message = |e: SettingError| e.message;
        settings::bounded("max_steps", self.max_steps, MAX_STEPS).map_err(message)?;
        for samples in self.samples_per_condition.values() {
            settings::bounded("samples_per_condition", *samples, MAX_SAMPLES_PER_CONDITION)
                .map_err(message)?;
        }
        for (name, table) in [
            ("planner", &self.planner),
            ("planner_paper", &self.planner_paper),
        ] {
            if let Some(table) = table {
                settings::check_table(table, name, self.discount, self.max_steps)
                    .map_err(message)?;
            }
        }
        settings::weight("demos.epsilon", self.demos.epsilon, 1.0).map_err(message)?;
        if let Some(picture) = &self.picture {
            picture.check()?;
        }
        Ok(())
    }

    /// What this `domain.toml` says of planning, for [`settings::resolve`].
    pub fn planning(&self) -> DomainPlanning<'_> {
        DomainPlanning {
            name: &self.name,
            planner: self.planner.as_ref(),
            paper: self.planner_paper.as_ref(),
            discount: self.discount,
            max_steps: self.max_steps,
        }
    }
}

/// A domain found on disk.
#[derive(Clone, Debug)]
pub struct Domain {
    pub spec: DomainSpec,
    pub dir: PathBuf,
    /// `api.rs`: the types, shown to the LLM verbatim and compiled into every program.
    pub api: DomainApi,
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
        let source = read(&dir.join("api.rs"))?;
        Ok(Domain {
            spec,
            dir: dir.to_path_buf(),
            api: DomainApi { source },
        })
    }

    pub fn name(&self) -> &str {
        &self.spec.name
    }

    pub fn oracle_path(&self) -> PathBuf {
        self.dir.join("oracle.rs")
    }

    /// The source of `oracle.rs`; `None` when the folder has none (an error when it is there
    /// but cannot be read: that is not "no oracle").
    pub fn oracle_source(&self) -> Result<Option<String>, DomainError> {
        let path = self.oracle_path();
        match std::fs::read_to_string(&path) {
            Ok(text) => Ok(Some(text)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(source) => Err(DomainError::Io { path, source }),
        }
    }

    pub fn demos_path(&self) -> PathBuf {
        self.dir.join("demos.jsonl")
    }

    /// `expert.rs`: the domain's own demonstrator, where it ships one.
    pub fn expert_path(&self) -> PathBuf {
        self.dir.join("expert.rs")
    }

    /// What an episode of this domain plans and filters with: the domain's settings with what
    /// an edge asks in place of them, within the bounds.
    pub fn episode_settings(&self, over: &Overrides) -> Result<EpisodeSettings, SettingError> {
        settings::resolve(&self.spec.planning(), over)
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
