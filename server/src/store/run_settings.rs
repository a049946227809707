//! What the store keeps of a learning run's configuration, typed: who proposes its programs
//! ([`ProposerSpec`]) and its settings ([`RunSettings`], the `settings` column of
//! `learning_runs`, read back into this type with the row, a value that does not read being an
//! error naming the row). The learning use case (`app::learn`) checks and fills them.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::guest::modelset::Models;

/// Who proposes the programs of a run, as a request names it.
/// JSON: `"openai"`, `"tabular"`, `{"scripted": "<script text>"}`, `{"replay": "<run id>"}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum ProposerSpec {
    Openai,
    Tabular,
    /// The script's text (see `llm::Script::parse`), stored with the run.
    Scripted(String),
    /// The id of a finished run of the same user to reproduce.
    Replay(String),
}

impl ProposerSpec {
    pub fn name(&self) -> &'static str {
        match self {
            ProposerSpec::Openai => "openai",
            ProposerSpec::Tabular => "tabular",
            ProposerSpec::Scripted(_) => "scripted",
            ProposerSpec::Replay(_) => "replay",
        }
    }
}

/// A run's settings as stored (`learning_runs.settings`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct RunSettings {
    pub budget: usize,
    pub smoothing: f64,
    pub seed: u64,
    pub proposer: ProposerSpec,
    /// Whether nodes are refined after the first working one (not for the tabular baseline,
    /// nor for a replay of it).
    #[serde(default = "refines_by_default")]
    pub refines: bool,
    /// The run whose trees this one starts from.
    #[serde(default)]
    pub continue_from: Option<String>,
    /// How replies are read; only `bench replies` sets the baseline (and it is left out of
    /// what is stored when it is the current reading).
    #[serde(
        default,
        skip_serializing_if = "crate::guest::source::reply::Reader::is_current"
    )]
    pub reading: crate::guest::source::reply::Reader,
    /// The run learns from an observation-only dataset: one joint tree (`all`) whose
    /// candidates hold the four functions, scored by their evidence.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub joint: bool,
    /// The evidence floor of a run on an observation-only dataset (see `RunRequest::floor`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor: Option<f64>,
    /// Where the kinds a run on an observation-only dataset does not learn come from (see
    /// `RunRequest::given`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<String>)]
    pub given: Option<Models>,
    /// Candidates of a kind in flight at once (see `RunRequest::parallel`).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub parallel: usize,
    /// The run's token budget (see `RunRequest::max_tokens`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_tokens: Option<i64>,
    /// Candidates are fitted before they are scored (see `RunRequest::fit`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub fit: bool,
}

fn one() -> usize {
    1
}

fn is_one(n: &usize) -> bool {
    *n == 1
}

impl RunSettings {
    /// The run scores candidates by evidence, its dataset being observation-only.
    pub fn from_episodes_seen(&self) -> bool {
        self.joint || self.given.is_some()
    }
}

fn refines_by_default() -> bool {
    true
}
