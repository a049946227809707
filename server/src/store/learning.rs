//! Learning runs, their kinds, candidate nodes, LLM exchanges and model sets (migration 0002).
//!
//! Every query that answers a person takes the `user_id` and answers `None` for another user's
//! run. Writes are idempotent by their keys: a node is `(run, kind, sequence)` and an exchange
//! `(run, kind, sequence, attempt)`, so a resumed run never duplicates either; a node and its
//! parent's Beta update land in one transaction. What reading a reply changed (migration 0004)
//! is stored on its exchange and on the node its source became, as [`ReadingChanges`]; the fit
//! that made a node's numbers (migration 0013), in a run with `fit`, on the node.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::jobs::{active_jobs, check_cap, Jobs, RunState};
use super::run_settings::RunSettings;
use super::{json_column, new_id, on_db, text_column, Store, StoreError, WritePool};
use crate::guest::builder::Outcome;
use crate::guest::source::reply::Change;
use crate::logic::tree::{Purpose, Target};

/// What reading a reply changed, stored as a JSON array of [`Change`]s and served as one. A
/// stored value that does not read back is an error naming the column, never a default.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct ReadingChanges(pub Vec<Change>);

impl ReadingChanges {
    fn to_json(&self) -> String {
        serde_json::to_string(&self.0).expect("changes serialize")
    }
}

text_column!(ReadingChanges, |text| serde_json::from_str(text)
    .map(ReadingChanges));

text_column!(Purpose, |text| Purpose::try_from(text.to_string()));
text_column!(Outcome, |text| Outcome::parse(text)
    .ok_or_else(|| format!("`{text}` is not an outcome")));

/// One kind's program in a model set, as stored.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ModelSetProgram {
    /// The learned node it came from (a run's set).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sequence: Option<i64>,
    /// The submitted program it came from (an assembled set).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub program_id: Option<String>,
    /// The source (not in the list).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// What became of the learned node (`ok` for every node a run puts in its set).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outcome: Option<Outcome>,
    pub coverage: Option<f64>,
    pub train_coverage: Option<f64>,
    pub test_coverage: Option<f64>,
}

/// A model set's programs by kind name, stored as one JSON object and read back into this type
/// (a value that does not read is an error naming the column, never a default).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ModelSetPrograms(pub BTreeMap<String, ModelSetProgram>);

impl ModelSetPrograms {
    /// The source of `kind`'s program, if the set has one.
    pub fn source(&self, kind: guest_sdk::ModelKind) -> Option<&str> {
        self.0.get(kind.name()).and_then(|p| p.source.as_deref())
    }

    fn to_json(&self) -> String {
        serde_json::to_string(&self.0).expect("programs serialize")
    }
}

text_column!(ModelSetPrograms, |text| serde_json::from_str(text)
    .map(ModelSetPrograms));

/// A run's row, its JSON columns read back into their types.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunRow {
    pub id: String,
    pub user_id: String,
    pub dataset_id: String,
    pub episodes: i64,
    pub domain: String,
    /// Its trees: one a kind, or the joint tree `all` (a JSON array of names in the column).
    pub kinds: Vec<Target>,
    pub proposer: String,
    pub proposer_label: String,
    pub settings: RunSettings,
    pub state: RunState,
    pub error: Option<String>,
    pub model_set_id: Option<String>,
    pub created_at: String,
    pub updated_at: String,
}

impl RunRow {
    /// The kinds the run learns (the joint tree's four for `all`).
    pub fn model_kinds(&self) -> Vec<guest_sdk::ModelKind> {
        self.kinds.iter().flat_map(|t| t.kinds()).copied().collect()
    }
}

/// A run's row as the table holds it, its JSON columns still text.
#[derive(sqlx::FromRow)]
struct StoredRun {
    id: String,
    user_id: String,
    dataset_id: String,
    episodes: i64,
    domain: String,
    kinds: String,
    proposer: String,
    proposer_label: String,
    settings: String,
    state: RunState,
    error: Option<String>,
    model_set_id: Option<String>,
    created_at: String,
    updated_at: String,
}

impl TryFrom<StoredRun> for RunRow {
    type Error = StoreError;

    /// The row with its JSON columns read back: an error naming the row and the column when
    /// one does not.
    fn try_from(r: StoredRun) -> Result<RunRow, StoreError> {
        Ok(RunRow {
            kinds: json_column("learning_runs", &r.id, "kinds", &r.kinds)?,
            settings: json_column("learning_runs", &r.id, "settings", &r.settings)?,
            id: r.id,
            user_id: r.user_id,
            dataset_id: r.dataset_id,
            episodes: r.episodes,
            domain: r.domain,
            proposer: r.proposer,
            proposer_label: r.proposer_label,
            state: r.state,
            error: r.error,
            model_set_id: r.model_set_id,
            created_at: r.created_at,
            updated_at: r.updated_at,
        })
    }
}

/// One kind's loop state.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct KindRow {
    pub run_id: String,
    pub kind: String,
    pub state: RunState,
    pub best_sequence: Option<i64>,
    pub error: Option<String>,
}

/// A stored node.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct NodeRow {
    pub run_id: String,
    pub kind: String,
    pub sequence: i64,
    pub parent: Option<i64>,
    pub source: Option<String>,
    pub explanation: String,
    pub outcome: Outcome,
    pub diagnostics: String,
    pub coverage: Option<f64>,
    pub train_coverage: Option<f64>,
    pub test_coverage: Option<f64>,
    pub test_log_likelihood: Option<f64>,
    pub exact: bool,
    pub alpha: f64,
    pub beta: f64,
    /// JSON array of counterexamples.
    pub counterexamples: String,
    pub attempts: i64,
    /// Copied from the run this one continues (and re-scored on this run's data).
    pub carried: bool,
    pub created_at: String,
    /// What reading the reply that gave its source changed.
    pub reading: ReadingChanges,
    /// The fit that made its source's numbers, as JSON (`app::fit::FitReport`; migration
    /// 0013), in a run with `fit`.
    pub fit: Option<String>,
}

/// A stored exchange.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct ExchangeRow {
    pub run_id: String,
    pub kind: String,
    pub sequence: i64,
    pub attempt: i64,
    pub purpose: Purpose,
    /// JSON array of messages.
    pub prompt: String,
    pub response: Option<String>,
    pub error: Option<String>,
    pub proposer: String,
    pub model: String,
    pub prompt_tokens: Option<i64>,
    pub completion_tokens: Option<i64>,
    pub latency_ms: i64,
    pub created_at: String,
    /// What reading the reply changed (empty until it is read, and for failures).
    pub reading: ReadingChanges,
}

/// A model set's row.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct ModelSetRow {
    pub id: String,
    pub user_id: String,
    /// The run that learned it; None when assembled from submitted programs.
    pub run_id: Option<String>,
    pub domain: String,
    /// Kind → its program (a JSON object in the column).
    pub programs: ModelSetPrograms,
    pub created_at: String,
}

/// What a new run stores.
#[derive(Clone, Debug)]
pub struct NewRun<'a> {
    pub user_id: &'a str,
    pub dataset_id: &'a str,
    pub episodes: i64,
    pub domain: &'a str,
    pub kinds: &'a [Target],
    pub proposer: &'a str,
    pub proposer_label: &'a str,
    pub settings: &'a RunSettings,
    /// Refuse the run ([`StoreError::LimitReached`]) when the user already has this many runs
    /// queued or running; `None`: no limit.
    pub max_active: Option<usize>,
}

impl Store {
    /// Stores a queued run with one queued row per kind; returns it.
    ///
    /// The count of the user's active runs and the insert share one transaction that takes the
    /// database's write lock at its start (`BEGIN IMMEDIATE`), so concurrent creates, from this
    /// process or another on the same file, are counted one after another and never pass the
    /// limit together.
    pub async fn create_run(&self, run: NewRun<'_>) -> Result<RunRow, StoreError> {
        on_db!(self, |pool, sql| {
            let id = new_id();
            let kinds = serde_json::to_string(run.kinds).expect("targets serialize");
            let settings = serde_json::to_string(run.settings).expect("settings serialize");
            let mut tx = pool.begin_write().await?;
            let (active,): (i64,) = sqlx::query_as(&active_jobs(Jobs::LearningRuns))
                .bind(run.user_id)
                .fetch_one(&mut *tx)
                .await?;
            check_cap(Jobs::LearningRuns, active, run.max_active)?;
            sqlx::query(
                "INSERT INTO learning_runs (id, user_id, dataset_id, episodes, domain, kinds, proposer, \
                 proposer_label, settings) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9)",
            )
            .bind(&id)
            .bind(run.user_id)
            .bind(run.dataset_id)
            .bind(run.episodes)
            .bind(run.domain)
            .bind(&kinds)
            .bind(run.proposer)
            .bind(run.proposer_label)
            .bind(&settings)
            .execute(&mut *tx)
            .await?;
            for kind in run.kinds {
                sqlx::query("INSERT INTO learning_kinds (run_id, kind) VALUES ($1, $2)")
                    .bind(&id)
                    .bind(kind.name())
                    .execute(&mut *tx)
                    .await?;
            }
            tx.commit().await?;
            self.run_any(&id)
                .await?
                .ok_or_else(|| StoreError::Corrupt("run vanished".into()))
        })
    }

    /// The run `id` of `user_id`.
    pub async fn run(&self, user_id: &str, id: &str) -> Result<Option<RunRow>, StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query_as::<_, StoredRun>(
                "SELECT * FROM learning_runs WHERE id = $1 AND user_id = $2",
            )
            .bind(id)
            .bind(user_id)
            .fetch_optional(pool)
            .await?
            .map(RunRow::try_from)
            .transpose()
        })
    }

    /// The run `id` whoever owns it (for the runner, which is given run ids it created).
    pub async fn run_any(&self, id: &str) -> Result<Option<RunRow>, StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query_as::<_, StoredRun>("SELECT * FROM learning_runs WHERE id = $1")
                .bind(id)
                .fetch_optional(pool)
                .await?
                .map(RunRow::try_from)
                .transpose()
        })
    }

    /// The runs of `user_id`, newest first.
    pub async fn runs(&self, user_id: &str) -> Result<Vec<RunRow>, StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query_as::<_, StoredRun>(
                "SELECT * FROM learning_runs WHERE user_id = $1 ORDER BY created_at DESC, id",
            )
            .bind(user_id)
            .fetch_all(pool)
            .await?
            .into_iter()
            .map(RunRow::try_from)
            .collect()
        })
    }

    /// The kinds of run `id`.
    pub async fn run_kinds(&self, id: &str) -> Result<Vec<KindRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, KindRow>(
                "SELECT * FROM learning_kinds WHERE run_id = $1 ORDER BY kind",
            )
            .bind(id)
            .fetch_all(pool)
            .await?)
        })
    }

    pub async fn set_kind_state(
        &self,
        run_id: &str,
        kind: &str,
        state: RunState,
        best_sequence: Option<i64>,
        error: Option<&str>,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query(
                "UPDATE learning_kinds SET state = $1, best_sequence = $2, error = $3 \
                 WHERE run_id = $4 AND kind = $5",
            )
            .bind(state)
            .bind(best_sequence)
            .bind(error)
            .bind(run_id)
            .bind(kind)
            .execute(pool)
            .await?;
            Ok(())
        })
    }

    /// Inserts `node` and, in the same transaction, sets its parent's Beta to `parent_beta`.
    /// A node already stored under its key is left as it is (and the parent is not touched):
    /// inserting twice is inserting once.
    pub async fn insert_node(
        &self,
        node: &NodeRow,
        parent_beta: Option<(f64, f64)>,
    ) -> Result<bool, StoreError> {
        on_db!(self, |pool, sql| {
            let now = sql.now;
            let mut tx = pool.begin_atomic().await?;
            let done = sqlx::query(
                "INSERT INTO learning_nodes (run_id, kind, sequence, parent, source, explanation, \
                 outcome, diagnostics, coverage, train_coverage, test_coverage, test_log_likelihood, \
                 exact, alpha, beta, counterexamples, attempts, carried, reading, fit) \
                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17, $18, $19, $20) \
                 ON CONFLICT (run_id, kind, sequence) DO NOTHING",
            )
            .bind(&node.run_id)
            .bind(&node.kind)
            .bind(node.sequence)
            .bind(node.parent)
            .bind(&node.source)
            .bind(&node.explanation)
            .bind(node.outcome.name())
            .bind(&node.diagnostics)
            .bind(node.coverage)
            .bind(node.train_coverage)
            .bind(node.test_coverage)
            .bind(node.test_log_likelihood)
            .bind(node.exact)
            .bind(node.alpha)
            .bind(node.beta)
            .bind(&node.counterexamples)
            .bind(node.attempts)
            .bind(node.carried)
            .bind(node.reading.to_json())
            .bind(&node.fit)
            .execute(&mut *tx)
            .await?;
            let inserted = done.rows_affected() > 0;
            if let (true, Some(parent), Some((alpha, beta))) = (inserted, node.parent, parent_beta)
            {
                sqlx::query(
                    "UPDATE learning_nodes SET alpha = $1, beta = $2 \
                     WHERE run_id = $3 AND kind = $4 AND sequence = $5",
                )
                .bind(alpha)
                .bind(beta)
                .bind(&node.run_id)
                .bind(&node.kind)
                .bind(parent)
                .execute(&mut *tx)
                .await?;
            }
            sqlx::query(&format!(
                "UPDATE learning_runs SET updated_at = {now} WHERE id = $1"
            ))
            .bind(&node.run_id)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            Ok(inserted)
        })
    }

    /// The nodes of run `run_id` (all kinds, or one), in (kind, sequence) order.
    pub async fn nodes(
        &self,
        run_id: &str,
        kind: Option<&str>,
    ) -> Result<Vec<NodeRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, NodeRow>(
                "SELECT * FROM learning_nodes WHERE run_id = $1 AND ($2 IS NULL OR kind = $3) \
                 ORDER BY kind, sequence",
            )
            .bind(run_id)
            .bind(kind)
            .bind(kind)
            .fetch_all(pool)
            .await?)
        })
    }

    /// Stores an exchange. An answered exchange is never replaced; a failed one is replaced by
    /// the next try of the same key.
    pub async fn put_exchange(&self, e: &ExchangeRow) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query(
                "INSERT INTO learning_exchanges (run_id, kind, sequence, attempt, purpose, prompt, \
                 response, error, proposer, model, prompt_tokens, completion_tokens, latency_ms) \
                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13) \
                 ON CONFLICT (run_id, kind, sequence, attempt) DO UPDATE SET \
                 purpose = excluded.purpose, prompt = excluded.prompt, response = excluded.response, \
                 error = excluded.error, proposer = excluded.proposer, model = excluded.model, \
                 prompt_tokens = excluded.prompt_tokens, completion_tokens = excluded.completion_tokens, \
                 latency_ms = excluded.latency_ms, created_at = excluded.created_at \
                 WHERE learning_exchanges.response IS NULL",
            )
            .bind(&e.run_id)
            .bind(&e.kind)
            .bind(e.sequence)
            .bind(e.attempt)
            .bind(e.purpose.name())
            .bind(&e.prompt)
            .bind(&e.response)
            .bind(&e.error)
            .bind(&e.proposer)
            .bind(&e.model)
            .bind(e.prompt_tokens)
            .bind(e.completion_tokens)
            .bind(e.latency_ms)
            .execute(pool)
            .await?;
            Ok(())
        })
    }

    /// Records what reading exchange (run, kind, sequence, attempt)'s reply changed (the same
    /// reply always reads the same, so a resumed run writes the same value again).
    pub async fn set_exchange_reading(
        &self,
        (run_id, kind, sequence, attempt): (&str, &str, i64, i64),
        reading: &ReadingChanges,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query(
                "UPDATE learning_exchanges SET reading = $1 \
                 WHERE run_id = $2 AND kind = $3 AND sequence = $4 AND attempt = $5",
            )
            .bind(reading.to_json())
            .bind(run_id)
            .bind(kind)
            .bind(sequence)
            .bind(attempt)
            .execute(pool)
            .await?;
            Ok(())
        })
    }

    /// The exchanges of run `run_id` (all kinds, or one), in key order.
    pub async fn exchanges(
        &self,
        run_id: &str,
        kind: Option<&str>,
    ) -> Result<Vec<ExchangeRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ExchangeRow>(
                "SELECT * FROM learning_exchanges WHERE run_id = $1 AND ($2 IS NULL OR kind = $3) \
                 ORDER BY kind, sequence, attempt",
            )
            .bind(run_id)
            .bind(kind)
            .bind(kind)
            .fetch_all(pool)
            .await?)
        })
    }

    /// Stores the model set of a finished run (once: a second call returns the first one) and
    /// marks the run succeeded, in one transaction.
    pub async fn finish_run(
        &self,
        run: &RunRow,
        programs: &ModelSetPrograms,
    ) -> Result<ModelSetRow, StoreError> {
        on_db!(self, |pool, sql| {
            let now = sql.now;
            let mut tx = pool.begin_atomic().await?;
            sqlx::query(
                "INSERT INTO model_sets (id, user_id, run_id, domain, programs) VALUES ($1, $2, $3, $4, $5) \
                 ON CONFLICT (run_id) DO NOTHING",
            )
            .bind(new_id())
            .bind(&run.user_id)
            .bind(&run.id)
            .bind(&run.domain)
            .bind(programs.to_json())
            .execute(&mut *tx)
            .await?;
            let set: ModelSetRow = sqlx::query_as("SELECT * FROM model_sets WHERE run_id = $1")
                .bind(&run.id)
                .fetch_one(&mut *tx)
                .await?;
            sqlx::query(&format!(
                "UPDATE learning_runs SET state = 'succeeded', error = NULL, model_set_id = $1, \
                 updated_at = {now} WHERE id = $2"
            ))
            .bind(&set.id)
            .bind(&run.id)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            Ok(set)
        })
    }

    /// The model set `id` of `user_id`.
    pub async fn model_set(
        &self,
        user_id: &str,
        id: &str,
    ) -> Result<Option<ModelSetRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ModelSetRow>(
                "SELECT * FROM model_sets WHERE id = $1 AND user_id = $2",
            )
            .bind(id)
            .bind(user_id)
            .fetch_optional(pool)
            .await?)
        })
    }

    /// The model sets of `user_id`, newest first.
    pub async fn model_sets(&self, user_id: &str) -> Result<Vec<ModelSetRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ModelSetRow>(
                "SELECT * FROM model_sets WHERE user_id = $1 ORDER BY created_at DESC, id",
            )
            .bind(user_id)
            .fetch_all(pool)
            .await?)
        })
    }

    /// A model set assembled from submitted programs (no run).
    pub async fn insert_model_set(
        &self,
        user_id: &str,
        domain: &str,
        programs: &ModelSetPrograms,
    ) -> Result<ModelSetRow, StoreError> {
        on_db!(self, |pool, sql| {
            let id = new_id();
            sqlx::query(
                "INSERT INTO model_sets (id, user_id, domain, programs) VALUES ($1, $2, $3, $4)",
            )
            .bind(&id)
            .bind(user_id)
            .bind(domain)
            .bind(programs.to_json())
            .execute(pool)
            .await?;
            self.model_set(user_id, &id)
                .await?
                .ok_or_else(|| StoreError::Corrupt("model set vanished".into()))
        })
    }
}
