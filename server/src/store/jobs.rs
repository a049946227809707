//! The job tables, learning runs and experiments: one state type ([`RunState`], a typed column
//! in both) and the queries their one lifecycle needs, written once for both tables: the
//! capped insert's count, the state change (a cancel wins over a late state), the owner's
//! cancel, and the jobs a stopped process left unfinished.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{on_db, text_column, Store, StoreError, WritePool};

/// The state of a job (a learning run, one kind's loop in it, an experiment).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum RunState {
    /// Stored, not started yet.
    Queued,
    Running,
    Succeeded,
    /// Stopped by a failure (the `error` says which); `--resume` (or a restart) tries again.
    Failed,
    /// Cancelled by its owner.
    Cancelled,
    /// Stopped before a request its token budget could not hold, everything done kept; a
    /// resume with a larger budget goes on.
    BudgetExhausted,
}

impl RunState {
    pub const ALL: [RunState; 6] = [
        RunState::Queued,
        RunState::Running,
        RunState::Succeeded,
        RunState::Failed,
        RunState::Cancelled,
        RunState::BudgetExhausted,
    ];

    /// The state as stored and as the API spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            RunState::Queued => "queued",
            RunState::Running => "running",
            RunState::Succeeded => "succeeded",
            RunState::Failed => "failed",
            RunState::Cancelled => "cancelled",
            RunState::BudgetExhausted => "budget_exhausted",
        }
    }

    /// Parses a stored state.
    pub fn parse(text: &str) -> Option<RunState> {
        RunState::ALL.into_iter().find(|s| s.as_str() == text)
    }

    /// Whether the job will not change any more by itself.
    pub fn is_terminal(self) -> bool {
        matches!(
            self,
            RunState::Succeeded
                | RunState::Failed
                | RunState::Cancelled
                | RunState::BudgetExhausted
        )
    }

    /// Whether a driver has nothing left to do (a failed job is tried again).
    pub fn is_settled(self) -> bool {
        matches!(self, RunState::Succeeded | RunState::Cancelled)
    }
}

impl std::fmt::Display for RunState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

text_column!(RunState, |text| RunState::parse(text).ok_or_else(|| {
    format!(
        "`{text}` is not a state (queued, running, succeeded, failed, cancelled, budget_exhausted)"
    )
}));

impl<'q, DB: sqlx::Database> sqlx::Encode<'q, DB> for RunState
where
    &'q str: sqlx::Encode<'q, DB>,
{
    fn encode_by_ref(
        &self,
        buf: &mut DB::ArgumentBuffer<'q>,
    ) -> Result<sqlx::encode::IsNull, sqlx::error::BoxDynError> {
        <&'q str as sqlx::Encode<'q, DB>>::encode(self.as_str(), buf)
    }
}

/// A table of jobs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Jobs {
    LearningRuns,
    Experiments,
}

impl Jobs {
    /// The table the jobs are rows of.
    pub fn table(self) -> &'static str {
        match self {
            Jobs::LearningRuns => "learning_runs",
            Jobs::Experiments => "experiments",
        }
    }

    /// What one job of the table is called in messages.
    pub fn noun(self) -> &'static str {
        match self {
            Jobs::LearningRuns => "run",
            Jobs::Experiments => "experiment",
        }
    }

    /// What one job of the table is called, plural, in messages.
    fn plural(self) -> &'static str {
        match self {
            Jobs::LearningRuns => "learning runs",
            Jobs::Experiments => "experiments",
        }
    }

    /// The column holding a job's settings (a run's `settings`, an experiment's `spec`).
    fn settings_column(self) -> &'static str {
        match self {
            Jobs::LearningRuns => "settings",
            Jobs::Experiments => "spec",
        }
    }
}

/// The count a per-user cap on `jobs` is checked against: the jobs of the user bound as `$1`
/// that are queued or running. Counted inside the insert's own write transaction
/// ([`super::WritePool::begin_write`]), so that concurrent creates are counted one after another
/// and never pass the cap together.
pub(crate) fn active_jobs(jobs: Jobs) -> String {
    format!(
        "SELECT COUNT(*) FROM {} WHERE user_id = $1 AND state IN ('queued', 'running')",
        jobs.table()
    )
}

/// Refuses ([`StoreError::LimitReached`]) when `active` jobs of `jobs` ([`active_jobs`]) have
/// reached `cap`.
pub(crate) fn check_cap(jobs: Jobs, active: i64, cap: Option<usize>) -> Result<(), StoreError> {
    let Some(cap) = cap else { return Ok(()) };
    if active as usize >= cap {
        return Err(StoreError::LimitReached(format!(
            "{active} of your {} are queued or running, the limit per user is {cap}; wait for one to end or cancel it",
            jobs.plural()
        )));
    }
    Ok(())
}

impl Store {
    /// [`check_cap`] outside any insert: a create's early refusal before it does costly work
    /// (the insert checks again, and that check is the one that holds under concurrency).
    pub async fn check_job_cap(
        &self,
        jobs: Jobs,
        user_id: &str,
        cap: Option<usize>,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            let (active,): (i64,) = sqlx::query_as(&active_jobs(jobs))
                .bind(user_id)
                .fetch_one(pool)
                .await?;
            check_cap(jobs, active, cap)
        })
    }

    /// Sets job `id`'s state and error, unless it was cancelled meanwhile (a cancel wins).
    pub async fn set_job_state(
        &self,
        jobs: Jobs,
        id: &str,
        state: RunState,
        error: Option<&str>,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            let now = sql.now;
            sqlx::query(&format!(
                "UPDATE {} SET state = $1, error = $2, updated_at = {now} \
                 WHERE id = $3 AND state != 'cancelled'",
                jobs.table()
            ))
            .bind(state)
            .bind(error)
            .bind(id)
            .execute(pool)
            .await?;
            Ok(())
        })
    }

    /// Queues job `id` of `user_id` again with new `settings`, if it stopped at its token
    /// budget or failed; counted against `cap` in the same `BEGIN IMMEDIATE` transaction. False
    /// when the job is in no such state.
    pub async fn requeue_job(
        &self,
        jobs: Jobs,
        user_id: &str,
        id: &str,
        settings: &str,
        cap: Option<usize>,
    ) -> Result<bool, StoreError> {
        on_db!(self, |pool, sql| {
            let now = sql.now;
            let mut tx = pool.begin_write().await?;
            let (active,): (i64,) = sqlx::query_as(&active_jobs(jobs))
                .bind(user_id)
                .fetch_one(&mut *tx)
                .await?;
            check_cap(jobs, active, cap)?;
            let done = sqlx::query(&format!(
                "UPDATE {} SET state = 'queued', error = NULL, {} = $1, updated_at = {now} \
                 WHERE id = $2 AND user_id = $3 AND state IN ('budget_exhausted', 'failed')",
                jobs.table(),
                jobs.settings_column()
            ))
            .bind(settings)
            .bind(id)
            .bind(user_id)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            Ok(done.rows_affected() > 0)
        })
    }

    /// Marks job `id` of `user_id` cancelled unless it already finished; false when there is
    /// no such job or it had finished.
    pub async fn cancel_job(
        &self,
        jobs: Jobs,
        user_id: &str,
        id: &str,
    ) -> Result<bool, StoreError> {
        on_db!(self, |pool, sql| {
            let now = sql.now;
            let done = sqlx::query(&format!(
                "UPDATE {} SET state = 'cancelled', error = 'cancelled by its owner', \
                 updated_at = {now} WHERE id = $1 AND user_id = $2 AND state IN ('queued', 'running')",
                jobs.table()
            ))
            .bind(id)
            .bind(user_id)
            .execute(pool)
            .await?;
            Ok(done.rows_affected() > 0)
        })
    }

    /// The ids of the jobs left queued or running (by a process that stopped), oldest first.
    pub async fn unfinished_jobs(&self, jobs: Jobs) -> Result<Vec<String>, StoreError> {
        on_db!(self, |pool, sql| {
            let rows: Vec<(String,)> = sqlx::query_as(&format!(
                "SELECT id FROM {} WHERE state IN ('queued', 'running') ORDER BY created_at, id",
                jobs.table()
            ))
            .fetch_all(pool)
            .await?;
            Ok(rows.into_iter().map(|(id,)| id).collect())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_state_reads_back_as_it_is_written() {
        for state in RunState::ALL {
            assert_eq!(RunState::parse(state.as_str()), Some(state));
            assert_eq!(
                serde_json::to_value(state).unwrap(),
                serde_json::Value::from(state.as_str())
            );
        }
        assert_eq!(RunState::parse("done"), None);
    }

    #[tokio::test]
    async fn a_corrupt_state_is_an_error_not_a_default() {
        let (stores, _dir) = crate::store::test_stores().await;
        for store in stores {
            on_db!(store, |pool, sql| {
                let (state,): (RunState,) = sqlx::query_as("SELECT 'running'")
                    .fetch_one(pool)
                    .await
                    .unwrap();
                assert_eq!(state, RunState::Running);
                let e = sqlx::query_as::<_, (RunState,)>("SELECT 'runnning'")
                    .fetch_one(pool)
                    .await
                    .unwrap_err();
                assert!(e.to_string().contains("`runnning` is not a state"), "{e}");
            })
        }
    }
}
