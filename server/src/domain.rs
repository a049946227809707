//! Domains: a folder with `domain.toml`, `api.rs`, `oracle.rs` and `demos.jsonl` (contract 2).
//!
//! This module reads a domain folder into a [`Domain`]: its descriptions, actions, discount, and
//! per-domain hyperparameters. It does no compiling; `compile` builds the domain library.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};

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
}

/// Planner settings (the paper's appendix; used by planning sessions).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PlannerSettings {
    pub particles: usize,
    pub rejuvenation_attempts: usize,
    pub expansions: usize,
    pub rollouts: usize,
    pub lambda: f64,
    pub alpha: f64,
    pub action_cost: f64,
    /// μ, the weight of the belief search's risk premium (ours, not the paper's; 0, the
    /// default, is the paper's planner).
    #[serde(default)]
    pub risk: f64,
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
    pub planner: PlannerSettings,
    #[serde(default)]
    pub planner_paper: Option<PlannerSettings>,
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
    /// Reads a domain folder.
    pub fn load(dir: &Path) -> Result<Domain, DomainError> {
        let toml_path = dir.join("domain.toml");
        let text = read(&toml_path)?;
        let spec: DomainSpec = toml::from_str(&text).map_err(|e| DomainError::BadToml {
            path: toml_path.clone(),
            message: e.to_string(),
        })?;
        let api_source = read(&dir.join("api.rs"))?;
        Ok(Domain {
            spec,
            dir: dir.to_path_buf(),
            api_source,
        })
    }

    /// Finds a built-in domain by folder name under `domains_dir`.
    pub fn find(domains_dir: &Path, name: &str) -> Result<Domain, DomainError> {
        let valid = !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        let dir = domains_dir.join(name);
        if !valid || !dir.join("domain.toml").is_file() {
            return Err(DomainError::Unknown {
                name: name.to_string(),
                known: list(domains_dir).join(", "),
            });
        }
        Domain::load(&dir)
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
