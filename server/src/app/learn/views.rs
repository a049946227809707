//! Learning runs as the API and the command line show them: typed views of the stored rows
//! (runs, nodes, exchanges, model sets), each JSON column read back into its type, an error
//! naming the row when it does not read (never a silent default).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::prompts::Counterexample;
use crate::guest::builder::Outcome;
use crate::guest::source::reply::Change;
use crate::llm::Message;
use crate::logic::tree::Purpose;
use crate::store::learning::{ExchangeRow, ModelSetRow, NodeRow};
use crate::store::{json_column, StoreError};

pub use crate::store::jobs::RunState;

/// A node of a run's candidate tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct NodeView {
    /// The model kind whose tree it is in.
    pub kind: String,
    /// Its number in the kind's tree (0 is the first root).
    pub sequence: i64,
    /// The node it refines (null for a fresh proposal).
    pub parent: Option<i64>,
    /// The program (null when the reply had none).
    pub source: Option<String>,
    /// The LLM's explanation around its code.
    pub explanation: String,
    pub outcome: Outcome,
    /// The failure's diagnostics (empty when `ok`).
    pub diagnostics: String,
    pub coverage: Option<f64>,
    pub train_coverage: Option<f64>,
    pub test_coverage: Option<f64>,
    /// The log-likelihood of the covered test samples, when exact.
    pub test_log_likelihood: Option<f64>,
    /// Every condition was enumerated exactly.
    pub exact: bool,
    /// Its Beta(α, β) for Thompson sampling.
    pub alpha: f64,
    pub beta: f64,
    /// The training conditions it fails on, as its refinement prompt shows them.
    pub counterexamples: Vec<Counterexample>,
    /// Exchanges it took (asks, re-asks, fixes).
    pub attempts: i64,
    /// Copied from the run this one continues, re-scored on this run's data.
    pub carried: bool,
    pub created_at: String,
    /// What reading the reply that gave its source changed (dropped restatements, rewritten
    /// impls, ...).
    pub reading: Vec<Change>,
    /// In a run with `fit`: the fit that set its source's numbers (each draw site's old and new
    /// value, the log-likelihoods before and after); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<crate::app::fit::FitReport>,
}

impl NodeView {
    pub fn of(row: &NodeRow) -> Result<NodeView, StoreError> {
        let id = format!("{} {} {}", row.run_id, row.kind, row.sequence);
        Ok(NodeView {
            kind: row.kind.clone(),
            sequence: row.sequence,
            parent: row.parent,
            source: row.source.clone(),
            explanation: row.explanation.clone(),
            outcome: row.outcome,
            diagnostics: row.diagnostics.clone(),
            coverage: row.coverage,
            train_coverage: row.train_coverage,
            test_coverage: row.test_coverage,
            test_log_likelihood: row.test_log_likelihood,
            exact: row.exact,
            alpha: row.alpha,
            beta: row.beta,
            counterexamples: json_column(
                "learning_nodes",
                &id,
                "counterexamples",
                &row.counterexamples,
            )?,
            attempts: row.attempts,
            carried: row.carried,
            created_at: row.created_at.clone(),
            reading: row.reading.0.clone(),
            fit: row
                .fit
                .as_ref()
                .map(|text| json_column("learning_nodes", &id, "fit", text))
                .transpose()?,
        })
    }
}

/// One exchange with the proposer: the prompt sent and the reply (or failure).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ExchangeView {
    pub kind: String,
    /// The node it is for.
    pub sequence: i64,
    /// Its number among the node's exchanges.
    pub attempt: i64,
    pub purpose: Purpose,
    /// The chat messages sent.
    pub prompt: Vec<Message>,
    /// The reply (null when the proposer failed).
    pub response: Option<String>,
    /// Why the proposer failed.
    pub error: Option<String>,
    pub proposer: String,
    pub model: String,
    pub prompt_tokens: Option<i64>,
    pub completion_tokens: Option<i64>,
    pub latency_ms: i64,
    pub created_at: String,
    /// What reading the reply changed (empty until it is read, and for failures).
    pub reading: Vec<Change>,
}

impl ExchangeView {
    pub fn of(row: &ExchangeRow) -> Result<ExchangeView, StoreError> {
        let id = format!(
            "{} {} {} {}",
            row.run_id, row.kind, row.sequence, row.attempt
        );
        Ok(ExchangeView {
            kind: row.kind.clone(),
            sequence: row.sequence,
            attempt: row.attempt,
            purpose: row.purpose,
            prompt: json_column("learning_exchanges", &id, "prompt", &row.prompt)?,
            response: row.response.clone(),
            error: row.error.clone(),
            proposer: row.proposer.clone(),
            model: row.model.clone(),
            prompt_tokens: row.prompt_tokens,
            completion_tokens: row.completion_tokens,
            latency_ms: row.latency_ms,
            created_at: row.created_at.clone(),
            reading: row.reading.0.clone(),
        })
    }
}

pub use crate::store::learning::ModelSetProgram;

/// A model set: a program per kind (a kind it lacks is the domain's oracle's when a session
/// plans with it). The list leaves out the programs' `source`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ModelSetView {
    pub id: String,
    pub domain: String,
    /// The run that learned it (null when assembled from programs).
    pub run_id: Option<String>,
    /// Kind → its program.
    pub programs: BTreeMap<String, ModelSetProgram>,
    pub created_at: String,
}

impl ModelSetView {
    pub fn of(row: &ModelSetRow, with_sources: bool) -> Result<ModelSetView, StoreError> {
        let mut programs = row.programs.0.clone();
        if !with_sources {
            for program in programs.values_mut() {
                program.source = None;
            }
        }
        Ok(ModelSetView {
            id: row.id.clone(),
            domain: row.domain.clone(),
            run_id: row.run_id.clone(),
            programs,
            created_at: row.created_at.clone(),
        })
    }
}

/// `GET /v1/learning-runs/{id}/nodes`.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct NodeList {
    /// By kind, then sequence.
    pub nodes: Vec<NodeView>,
}

/// `GET /v1/learning-runs/{id}/exchanges`.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct ExchangeList {
    /// By kind, node and attempt.
    pub exchanges: Vec<ExchangeView>,
}

/// `GET /v1/model-sets`.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct ModelSetList {
    /// Newest first, without the programs' sources.
    pub model_sets: Vec<ModelSetView>,
}
