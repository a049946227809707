//! Experiments, their finished episodes, the datasets and learning runs they made, and their
//! direct-LLM exchanges (migration 0005).
//!
//! Queries that answer a person take the `user_id` (another user's experiment is `None`).
//! Writes are keyed so that a resumed experiment never stores a thing twice: an episode is
//! inserted once (a second insert of the same key is an error, never a silent overwrite), an
//! answered exchange is never replaced, and a dataset or run is recorded once per role.

use serde::Serialize;

use super::jobs::{active_jobs, check_cap, Jobs, RunState};
use super::work::{self, Fence};
use super::{new_id, on_db, Store, StoreError, WritePool};

/// An experiment's row.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct ExperimentRow {
    pub id: String,
    pub user_id: String,
    /// JSON: see `experiments::ExperimentSpec`.
    pub spec: String,
    pub proposer: String,
    pub proposer_label: String,
    pub command: String,
    pub state: RunState,
    pub error: Option<String>,
    pub wall_ms: i64,
    pub created_at: String,
    pub updated_at: String,
}

/// One finished episode of a cell.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct EpisodeRow {
    pub experiment_id: String,
    pub domain: String,
    pub method: String,
    pub seed: i64,
    pub episode: i64,
    pub world_seed: i64,
    pub total_return: f64,
    pub discounted_return: f64,
    pub steps: i64,
    pub success: bool,
    pub random_actions: i64,
    pub models: String,
    pub model_set_id: Option<String>,
    pub llm_calls: i64,
    pub tokens: i64,
    pub failure: Option<String>,
    /// JSON.
    pub initial_state: String,
    /// JSON steps, where later learning reads them.
    pub trajectory: Option<String>,
    pub wall_ms: i64,
    /// Of the wall time, in planner calls.
    pub planner_ms: i64,
    pub created_at: String,
}

/// A learning run an experiment made, under its role.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct ExperimentRunRow {
    pub experiment_id: String,
    pub domain: String,
    pub seed: i64,
    pub role: String,
    pub after: i64,
    pub run_id: String,
    /// Wall time spent learning it (and building its model set), over every drive.
    pub wall_ms: i64,
}

/// One kind's table of the tabular baseline an experiment counted for a domain.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct ExperimentTableRow {
    pub experiment_id: String,
    pub domain: String,
    pub kind: String,
    pub digest: String,
    pub conditions: i64,
    pub entries: i64,
    pub samples: i64,
    pub bytes: i64,
    pub train_coverage: Option<f64>,
    pub test_coverage: Option<f64>,
    /// Counting the domain's four tables (the same in each of its rows).
    pub wall_ms: i64,
}

/// A direct-LLM exchange.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct ActionExchangeRow {
    pub experiment_id: String,
    pub domain: String,
    pub method: String,
    pub seed: i64,
    pub episode: i64,
    pub step: i64,
    pub attempt: i64,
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
}

/// What a new experiment stores.
#[derive(Clone, Debug)]
pub struct NewExperiment<'a> {
    pub user_id: &'a str,
    pub spec: &'a str,
    pub proposer: &'a str,
    pub proposer_label: &'a str,
    pub command: &'a str,
    /// Refuse the experiment ([`StoreError::LimitReached`]) when the user already has this
    /// many queued or running; `None`: no limit.
    pub max_active: Option<usize>,
}

impl Store {
    /// Stores a queued experiment; returns it. The count of the user's active experiments and
    /// the insert share one `BEGIN IMMEDIATE` transaction, so concurrent creates never pass
    /// the cap together.
    pub async fn create_experiment(
        &self,
        e: NewExperiment<'_>,
    ) -> Result<ExperimentRow, StoreError> {
        on_db!(self, |pool, sql| {
            let id = new_id();
            let mut tx = pool.begin_write().await?;
            let (active,): (i64,) = sqlx::query_as(&active_jobs(Jobs::Experiments))
                .bind(e.user_id)
                .fetch_one(&mut *tx)
                .await?;
            check_cap(Jobs::Experiments, active, e.max_active)?;
            sqlx::query(
                "INSERT INTO experiments (id, user_id, spec, proposer, proposer_label, command) \
                 VALUES ($1, $2, $3, $4, $5, $6)",
            )
            .bind(&id)
            .bind(e.user_id)
            .bind(e.spec)
            .bind(e.proposer)
            .bind(e.proposer_label)
            .bind(e.command)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            self.experiment_any(&id)
                .await?
                .ok_or_else(|| StoreError::Corrupt("experiment vanished".into()))
        })
    }

    /// The experiment `id` of `user_id`.
    pub async fn experiment(
        &self,
        user_id: &str,
        id: &str,
    ) -> Result<Option<ExperimentRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ExperimentRow>(
                "SELECT * FROM experiments WHERE id = $1 AND user_id = $2",
            )
            .bind(id)
            .bind(user_id)
            .fetch_optional(pool)
            .await?)
        })
    }

    /// The experiment `id` whoever owns it (for the driver, given ids it created).
    pub async fn experiment_any(&self, id: &str) -> Result<Option<ExperimentRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(
                sqlx::query_as::<_, ExperimentRow>("SELECT * FROM experiments WHERE id = $1")
                    .bind(id)
                    .fetch_optional(pool)
                    .await?,
            )
        })
    }

    /// The experiments of `user_id`, newest first.
    pub async fn experiments(&self, user_id: &str) -> Result<Vec<ExperimentRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ExperimentRow>(
                "SELECT * FROM experiments WHERE user_id = $1 ORDER BY created_at DESC, id",
            )
            .bind(user_id)
            .fetch_all(pool)
            .await?)
        })
    }

    /// Adds a drive's wall time to the experiment's.
    pub async fn add_experiment_wall(&self, id: &str, ms: i64) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query("UPDATE experiments SET wall_ms = wall_ms + $1 WHERE id = $2")
                .bind(ms)
                .bind(id)
                .execute(pool)
                .await?;
            Ok(())
        })
    }

    /// Stores one finished episode: one insert per key, and storing one twice is a conflict.
    /// With a `fence` (a claimed attempt's), refused as superseded unless that attempt still
    /// holds its work item.
    pub async fn insert_experiment_episode(
        &self,
        e: &EpisodeRow,
        fence: Option<&Fence>,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            let now = sql.now;
            // A fenced write checks its attempt in the claims' write transaction, so no claim
            // comes between the check and the insert.
            let mut tx = match fence {
                Some(_) => pool.begin_write().await?,
                None => pool.begin_atomic().await?,
            };
            if let Some(fence) = fence {
                let (holds,): (i64,) = sqlx::query_as(work::HOLDS)
                    .bind(&fence.item)
                    .bind(fence.attempt)
                    .bind(&fence.worker)
                    .fetch_one(&mut *tx)
                    .await?;
                if holds == 0 {
                    sqlx::query(work::REFUSED)
                        .bind(&fence.item)
                        .execute(&mut *tx)
                        .await?;
                    tx.commit().await?;
                    return Err(work::superseded(fence));
                }
            }
            let done = sqlx::query(
                "INSERT INTO experiment_episodes (experiment_id, domain, method, seed, episode, \
                 world_seed, total_return, discounted_return, steps, success, random_actions, models, \
                 model_set_id, llm_calls, tokens, failure, initial_state, trajectory, wall_ms, \
                 planner_ms) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17, $18, $19, $20) \
                 ON CONFLICT DO NOTHING",
            )
            .bind(&e.experiment_id)
            .bind(&e.domain)
            .bind(&e.method)
            .bind(e.seed)
            .bind(e.episode)
            .bind(e.world_seed)
            .bind(e.total_return)
            .bind(e.discounted_return)
            .bind(e.steps)
            .bind(e.success)
            .bind(e.random_actions)
            .bind(&e.models)
            .bind(&e.model_set_id)
            .bind(e.llm_calls)
            .bind(e.tokens)
            .bind(&e.failure)
            .bind(&e.initial_state)
            .bind(&e.trajectory)
            .bind(e.wall_ms)
            .bind(e.planner_ms)
            .execute(&mut *tx)
            .await?;
            if done.rows_affected() == 0 {
                return Err(StoreError::Conflict(format!(
                    "episode {} of {} / {} / seed {} is already stored",
                    e.episode, e.domain, e.method, e.seed
                )));
            }
            sqlx::query(&format!(
                "UPDATE experiments SET updated_at = {now} WHERE id = $1"
            ))
            .bind(&e.experiment_id)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            Ok(())
        })
    }

    /// The finished episodes of experiment `id`, in (domain, method, seed, episode) order;
    /// trajectories are left out unless `with_trajectories`.
    pub async fn experiment_episodes(
        &self,
        id: &str,
        with_trajectories: bool,
    ) -> Result<Vec<EpisodeRow>, StoreError> {
        on_db!(self, |pool, sql| {
            let trajectory = if with_trajectories {
                "trajectory"
            } else {
                "NULL AS trajectory"
            };
            Ok(sqlx::query_as::<_, EpisodeRow>(&format!(
                "SELECT experiment_id, domain, method, seed, episode, world_seed, total_return, \
                 discounted_return, steps, success, random_actions, models, model_set_id, llm_calls, \
                 tokens, failure, initial_state, {trajectory}, wall_ms, planner_ms, created_at \
                 FROM experiment_episodes WHERE experiment_id = $1 \
                 ORDER BY domain, method, seed, episode"
            ))
            .bind(id)
            .fetch_all(pool)
            .await?)
        })
    }

    /// The finished episodes of one cell, in order, with their trajectories.
    pub async fn cell_episodes(
        &self,
        id: &str,
        domain: &str,
        method: &str,
        seed: i64,
    ) -> Result<Vec<EpisodeRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, EpisodeRow>(
                "SELECT * FROM experiment_episodes WHERE experiment_id = $1 AND domain = $2 \
                 AND method = $3 AND seed = $4 ORDER BY episode",
            )
            .bind(id)
            .bind(domain)
            .bind(method)
            .bind(seed)
            .fetch_all(pool)
            .await?)
        })
    }

    /// The dataset recorded for (domain, seed, role) of experiment `id`.
    pub async fn experiment_dataset(
        &self,
        id: &str,
        domain: &str,
        seed: i64,
        role: &str,
    ) -> Result<Option<String>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, (String,)>(
                "SELECT dataset_id FROM experiment_datasets WHERE experiment_id = $1 AND domain = $2 \
                 AND seed = $3 AND role = $4",
            )
            .bind(id)
            .bind(domain)
            .bind(seed)
            .bind(role)
            .fetch_optional(pool)
            .await?
            .map(|(d,)| d))
        })
    }

    /// Records the dataset of (domain, seed, role); a second record of the key keeps the first.
    pub async fn record_experiment_dataset(
        &self,
        id: &str,
        domain: &str,
        seed: i64,
        role: &str,
        dataset_id: &str,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query(
                "INSERT INTO experiment_datasets (experiment_id, domain, seed, role, dataset_id) \
                 VALUES ($1, $2, $3, $4, $5) ON CONFLICT DO NOTHING",
            )
            .bind(id)
            .bind(domain)
            .bind(seed)
            .bind(role)
            .bind(dataset_id)
            .execute(pool)
            .await?;
            Ok(())
        })
    }

    /// The learning runs experiment `id` made, by (domain, seed, role, after).
    pub async fn experiment_runs(&self, id: &str) -> Result<Vec<ExperimentRunRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ExperimentRunRow>(
                "SELECT * FROM experiment_runs WHERE experiment_id = $1 \
                 ORDER BY domain, seed, role, after",
            )
            .bind(id)
            .fetch_all(pool)
            .await?)
        })
    }

    /// The run recorded under (domain, seed, role, after).
    pub async fn experiment_run(
        &self,
        id: &str,
        domain: &str,
        seed: i64,
        role: &str,
        after: i64,
    ) -> Result<Option<String>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, (String,)>(
                "SELECT run_id FROM experiment_runs WHERE experiment_id = $1 AND domain = $2 \
                 AND seed = $3 AND role = $4 AND after = $5",
            )
            .bind(id)
            .bind(domain)
            .bind(seed)
            .bind(role)
            .bind(after)
            .fetch_optional(pool)
            .await?
            .map(|(r,)| r))
        })
    }

    /// Records a run under (domain, seed, role, after); a second record keeps the first.
    pub async fn record_experiment_run(&self, r: &ExperimentRunRow) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query(
                "INSERT INTO experiment_runs (experiment_id, domain, seed, role, after, run_id) \
                 VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT DO NOTHING",
            )
            .bind(&r.experiment_id)
            .bind(&r.domain)
            .bind(r.seed)
            .bind(&r.role)
            .bind(r.after)
            .bind(&r.run_id)
            .execute(pool)
            .await?;
            Ok(())
        })
    }

    /// Records the tabular tables counted for a domain (kept as first recorded: the counts of
    /// the same demonstrations are the same).
    pub async fn record_experiment_tables(
        &self,
        rows: &[ExperimentTableRow],
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            let mut tx = pool.begin_atomic().await?;
            for r in rows {
                sqlx::query(
                    "INSERT INTO experiment_tables (experiment_id, domain, kind, digest, conditions, \
                     entries, samples, bytes, train_coverage, test_coverage, wall_ms) \
                     VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11) ON CONFLICT DO NOTHING",
                )
                .bind(&r.experiment_id)
                .bind(&r.domain)
                .bind(&r.kind)
                .bind(&r.digest)
                .bind(r.conditions)
                .bind(r.entries)
                .bind(r.samples)
                .bind(r.bytes)
                .bind(r.train_coverage)
                .bind(r.test_coverage)
                .bind(r.wall_ms)
                .execute(&mut *tx)
                .await?;
            }
            tx.commit().await?;
            Ok(())
        })
    }

    /// The tabular tables an experiment counted, by domain and kind.
    pub async fn experiment_tables(&self, id: &str) -> Result<Vec<ExperimentTableRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ExperimentTableRow>(
                "SELECT * FROM experiment_tables WHERE experiment_id = $1 ORDER BY domain, kind",
            )
            .bind(id)
            .fetch_all(pool)
            .await?)
        })
    }

    /// Adds `ms` to the learning time of the run recorded under (domain, seed, role, after).
    pub async fn add_experiment_run_wall(
        &self,
        id: &str,
        domain: &str,
        seed: i64,
        role: &str,
        after: i64,
        ms: i64,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query(
                "UPDATE experiment_runs SET wall_ms = wall_ms + $1 WHERE experiment_id = $2 \
                 AND domain = $3 AND seed = $4 AND role = $5 AND after = $6",
            )
            .bind(ms)
            .bind(id)
            .bind(domain)
            .bind(seed)
            .bind(role)
            .bind(after)
            .execute(pool)
            .await?;
            Ok(())
        })
    }

    /// Whether any experiment recorded learning run `run_id` (a run made by an experiment that
    /// stopped before recording it is found again by its contents; this keeps it from being
    /// taken for another's).
    pub async fn run_recorded(&self, run_id: &str) -> Result<bool, StoreError> {
        on_db!(self, |pool, sql| {
            let (n,): (i64,) =
                sqlx::query_as("SELECT COUNT(*) FROM experiment_runs WHERE run_id = $1")
                    .bind(run_id)
                    .fetch_one(pool)
                    .await?;
            Ok(n > 0)
        })
    }

    /// Stores a direct-LLM exchange. An answered exchange is never replaced; a failed one is
    /// replaced by the next try of the same key.
    pub async fn put_action_exchange(&self, e: &ActionExchangeRow) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query(
                "INSERT INTO experiment_exchanges (experiment_id, domain, method, seed, episode, step, \
                 attempt, prompt, response, error, proposer, model, prompt_tokens, completion_tokens, \
                 latency_ms) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15) \
                 ON CONFLICT (experiment_id, domain, method, seed, episode, step, attempt) DO UPDATE SET \
                 prompt = excluded.prompt, response = excluded.response, error = excluded.error, \
                 proposer = excluded.proposer, model = excluded.model, \
                 prompt_tokens = excluded.prompt_tokens, completion_tokens = excluded.completion_tokens, \
                 latency_ms = excluded.latency_ms, created_at = excluded.created_at \
                 WHERE experiment_exchanges.response IS NULL",
            )
            .bind(&e.experiment_id)
            .bind(&e.domain)
            .bind(&e.method)
            .bind(e.seed)
            .bind(e.episode)
            .bind(e.step)
            .bind(e.attempt)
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

    /// The direct-LLM exchanges of one episode, by (step, attempt).
    pub async fn action_exchanges(
        &self,
        id: &str,
        domain: &str,
        method: &str,
        seed: i64,
        episode: i64,
    ) -> Result<Vec<ActionExchangeRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ActionExchangeRow>(
                "SELECT * FROM experiment_exchanges WHERE experiment_id = $1 AND domain = $2 \
                 AND method = $3 AND seed = $4 AND episode = $5 ORDER BY step, attempt",
            )
            .bind(id)
            .bind(domain)
            .bind(method)
            .bind(seed)
            .bind(episode)
            .fetch_all(pool)
            .await?)
        })
    }

    /// Every direct-LLM exchange of experiment `id`, in key order.
    pub async fn all_action_exchanges(
        &self,
        id: &str,
    ) -> Result<Vec<ActionExchangeRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ActionExchangeRow>(
                "SELECT * FROM experiment_exchanges WHERE experiment_id = $1 \
                 ORDER BY domain, method, seed, episode, step, attempt",
            )
            .bind(id)
            .fetch_all(pool)
            .await?)
        })
    }
}
