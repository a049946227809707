//! Work items: an experiment's cells, and learning runs, as work that processes claim from the
//! database, for a lab that runs workers beside its servers over one PostgreSQL database.
//!
//! A claim is a lease on the database's clock (`lease_until`), taken in the write transaction
//! every claim takes ([`super::WritePool::begin_write`]), so two processes never claim one item
//! at once. A heartbeat renews it ([`Store::renew_lease`]). An item whose lease ran out (its
//! worker died or stalled) is claimed again with the next attempt number; after `max_deaths`
//! such attempts it is failed with that reason instead, never tried forever. Every write of an
//! attempt carries its [`Fence`] (item, attempt, worker) and is refused once a later attempt
//! holds the item (`StoreError::Superseded`); the refusals are counted on the item. No
//! transaction lasts longer than one statement's work: a cell runs between them.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::jobs::RunState;
use super::{on_db, Store, StoreError, WritePool};

/// One piece of work to queue: the cells (domain, method, seed) of `methods` played together.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NewItem {
    pub domain: String,
    pub seed: i64,
    /// Comma-separated method names.
    pub methods: String,
}

impl NewItem {
    /// The item's id within experiment `experiment_id`: the same for the same cells, so that
    /// queueing an experiment again finds its items.
    pub fn id(&self, experiment_id: &str) -> String {
        format!(
            "{experiment_id}/{}/{}/{}",
            self.domain, self.seed, self.methods
        )
    }
}

/// A work item as stored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema, sqlx::FromRow)]
pub struct WorkRow {
    pub id: String,
    /// The experiment whose cells it plays, or `None` for a learning run's item.
    pub experiment_id: Option<String>,
    /// The learning run it drives, or `None` for an experiment's cells.
    pub run_id: Option<String>,
    pub position: i64,
    pub domain: String,
    pub seed: i64,
    /// Comma-separated method names: the cells it plays (empty for a learning run).
    pub methods: String,
    pub state: RunState,
    /// Claims so far (0: never claimed).
    pub attempt: i64,
    /// Who holds the lease (or held it last).
    pub worker: Option<String>,
    /// When the lease runs out, on the database's clock.
    pub lease_until: Option<String>,
    /// Heartbeats that renewed a lease.
    pub renewals: i64,
    /// Attempts whose lease ran out: the worker died or stalled.
    pub deaths: i64,
    /// Writes of superseded attempts refused.
    pub refused: i64,
    pub error: Option<String>,
    pub updated_at: String,
}

/// What every write of a claimed attempt carries: refused once another attempt holds the item.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fence {
    pub item: String,
    pub attempt: i64,
    pub worker: String,
}

/// The work of every experiment, summed for `/metrics`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WorkTotals {
    /// Items by state.
    pub by_state: Vec<(String, i64)>,
    /// Items running, by the worker that holds them.
    pub held: Vec<(String, i64)>,
    pub renewals: i64,
    /// Claims after the first (an item claimed again after its lease ran out or it was
    /// queued again).
    pub reclaimed: i64,
    pub deaths: i64,
    pub refused: i64,
}

/// How a claim leases: for how long, and after how many lapsed leases an item fails.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Lease {
    pub seconds: u64,
    pub max_deaths: i64,
}

/// The id of learning run `run_id`'s item.
pub fn run_item(run_id: &str) -> String {
    format!("run/{run_id}")
}

/// Counts the rows (0 or 1) of the item `$1` whose current attempt is `$2`, held by `$3`.
pub(crate) const HOLDS: &str = "SELECT COUNT(*) FROM work_items \
     WHERE id = $1 AND attempt = $2 AND worker = $3 AND state = 'running'";

/// Counts one refused write on item `$1`.
pub(crate) const REFUSED: &str = "UPDATE work_items SET refused = refused + 1 WHERE id = $1";

/// What queuing an item that exists already does: nothing, or with `again` (a resume) queue it
/// again if it ended failed, cancelled or at its budget, its lapsed leases forgotten.
fn on_conflict(now: &str, again: bool) -> String {
    if again {
        format!(
            "DO UPDATE SET state = 'queued', error = NULL, deaths = 0, lease_until = NULL, \
             updated_at = {now} WHERE work_items.state IN ('failed', 'cancelled', 'budget_exhausted')"
        )
    } else {
        "DO NOTHING".to_string()
    }
}

/// The refusal of a superseded attempt's write.
pub(crate) fn superseded(fence: &Fence) -> StoreError {
    StoreError::Superseded(format!(
        "attempt {} of {} by {} was superseded (its lease ran out and the work was claimed again); its write was refused",
        fence.attempt, fence.item, fence.worker
    ))
}

impl Store {
    /// Queues `items` of experiment `experiment_id` (in their order), keeping those already
    /// queued; with `again`, items that ended failed, cancelled or at the budget are queued
    /// again with their lapsed leases forgotten (a resume).
    pub async fn enqueue_work(
        &self,
        experiment_id: &str,
        items: &[NewItem],
        again: bool,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            let conflict = on_conflict(sql.now, again);
            let insert = format!(
                "INSERT INTO work_items (id, experiment_id, position, domain, seed, methods) \
                 VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT (id) {conflict}"
            );
            let mut tx = pool.begin_atomic().await?;
            for (position, item) in items.iter().enumerate() {
                sqlx::query(&insert)
                    .bind(item.id(experiment_id))
                    .bind(experiment_id)
                    .bind(position as i64)
                    .bind(&item.domain)
                    .bind(item.seed)
                    .bind(&item.methods)
                    .execute(&mut *tx)
                    .await?;
            }
            tx.commit().await?;
            Ok(())
        })
    }

    /// Queues learning run `run_id` (on `domain`) as one item, `run/RUN`; with `again`, one that
    /// ended failed, cancelled or at its budget is queued again (a resume).
    pub async fn enqueue_run(
        &self,
        run_id: &str,
        domain: &str,
        again: bool,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            let conflict = on_conflict(sql.now, again);
            sqlx::query(&format!(
                "INSERT INTO work_items (id, run_id, position, domain, seed, methods) \
                 VALUES ($1, $2, 0, $3, 0, '') ON CONFLICT (id) {conflict}"
            ))
            .bind(run_item(run_id))
            .bind(run_id)
            .bind(domain)
            .execute(pool)
            .await?;
            Ok(())
        })
    }

    /// Claims the next item for `worker` (of experiment `only`, or the item `only`, when given): a queued one, or
    /// one whose lease ran out, oldest experiment first; its attempt number goes up by one and
    /// its lease runs `lease.seconds` on the database's clock. Items whose lease ran out for
    /// the `max_deaths`-th time are failed first; their experiments are returned beside the
    /// claim (their end may be due).
    pub async fn claim_work(
        &self,
        worker: &str,
        lease: Lease,
        only: Option<&str>,
    ) -> Result<(Option<WorkRow>, Vec<String>), StoreError> {
        on_db!(self, |pool, sql| {
            let (now, later) = (sql.now, (sql.later)(lease.seconds));
            let mut tx = pool.begin_write().await?;
            let failed: Vec<(Option<String>,)> = sqlx::query_as(&format!(
                "UPDATE work_items SET state = 'failed', deaths = deaths + 1, error = $1, \
                 updated_at = {now} \
                 WHERE state = 'running' AND lease_until < {now} AND deaths + 1 >= $2 \
                 RETURNING experiment_id"
            ))
            .bind(format!(
                "its lease ran out {} times (the worker holding it died or stalled each time); not tried again until the experiment is resumed",
                lease.max_deaths
            ))
            .bind(lease.max_deaths)
            .fetch_all(&mut *tx)
            .await?;
            let claimable =
                format!("(w.state = 'queued' OR (w.state = 'running' AND w.lease_until < {now}))");
            let candidate: Option<(String,)> = sqlx::query_as(&format!(
                "SELECT w.id FROM work_items w \
                 LEFT JOIN experiments e ON e.id = w.experiment_id \
                 LEFT JOIN learning_runs r ON r.id = w.run_id \
                 WHERE COALESCE(e.state, r.state) IN ('queued', 'running') AND {claimable} \
                 AND ($1 = '' OR w.experiment_id = $1 OR w.id = $1) \
                 ORDER BY COALESCE(e.created_at, r.created_at), w.position, w.id LIMIT 1"
            ))
            .bind(only.unwrap_or(""))
            .fetch_optional(&mut *tx)
            .await?;
            let claimed = match candidate {
                Some((id,)) => {
                    sqlx::query_as::<_, WorkRow>(&format!(
                        "UPDATE work_items AS w SET \
                         deaths = deaths + CASE WHEN state = 'running' THEN 1 ELSE 0 END, \
                         state = 'running', attempt = attempt + 1, worker = $1, \
                         lease_until = {later}, error = NULL, updated_at = {now} \
                         WHERE id = $2 AND {claimable} RETURNING *"
                    ))
                    .bind(worker)
                    .bind(&id)
                    .fetch_optional(&mut *tx)
                    .await?
                }
                None => None,
            };
            tx.commit().await?;
            let mut ended: Vec<String> = failed.into_iter().filter_map(|(e,)| e).collect();
            ended.dedup();
            Ok((claimed, ended))
        })
    }

    /// Renews the lease of `fence`'s attempt for `seconds` more; false when that attempt no
    /// longer holds the item (superseded, ended) or its job was cancelled: its worker stops it.
    pub async fn renew_lease(&self, fence: &Fence, seconds: u64) -> Result<bool, StoreError> {
        on_db!(self, |pool, sql| {
            let later = (sql.later)(seconds);
            let done = sqlx::query(&format!(
                "UPDATE work_items SET lease_until = {later}, renewals = renewals + 1 \
                 WHERE id = $1 AND attempt = $2 AND worker = $3 AND state = 'running' \
                 AND (EXISTS (SELECT 1 FROM experiments e WHERE e.id = work_items.experiment_id \
                 AND e.state IN ('queued', 'running')) \
                 OR EXISTS (SELECT 1 FROM learning_runs r WHERE r.id = work_items.run_id \
                 AND r.state IN ('queued', 'running')))"
            ))
            .bind(&fence.item)
            .bind(fence.attempt)
            .bind(&fence.worker)
            .execute(pool)
            .await?;
            Ok(done.rows_affected() > 0)
        })
    }

    /// Ends `fence`'s attempt in `state` (`queued`: given back, no lease lost). False, and
    /// counted as refused, when a later attempt holds the item.
    pub async fn finish_work(
        &self,
        fence: &Fence,
        state: RunState,
        error: Option<&str>,
    ) -> Result<bool, StoreError> {
        on_db!(self, |pool, sql| {
            let now = sql.now;
            let mut tx = pool.begin_write().await?;
            let done = sqlx::query(&format!(
                "UPDATE work_items SET state = $1, error = $2, lease_until = NULL, updated_at = {now} \
                 WHERE id = $3 AND attempt = $4 AND worker = $5 AND state = 'running'"
            ))
            .bind(state)
            .bind(error)
            .bind(&fence.item)
            .bind(fence.attempt)
            .bind(&fence.worker)
            .execute(&mut *tx)
            .await?;
            let accepted = done.rows_affected() > 0;
            if !accepted {
                sqlx::query(REFUSED)
                    .bind(&fence.item)
                    .execute(&mut *tx)
                    .await?;
            }
            tx.commit().await?;
            Ok(accepted)
        })
    }

    /// The item of learning run `run_id`, if it was queued.
    pub async fn run_work(&self, run_id: &str) -> Result<Option<WorkRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(
                sqlx::query_as::<_, WorkRow>("SELECT * FROM work_items WHERE id = $1")
                    .bind(run_item(run_id))
                    .fetch_optional(pool)
                    .await?,
            )
        })
    }

    /// The work items of experiment `experiment_id`, in their order (none: it was driven by
    /// one process, without a queue).
    pub async fn experiment_work(&self, experiment_id: &str) -> Result<Vec<WorkRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, WorkRow>(
                "SELECT * FROM work_items WHERE experiment_id = $1 ORDER BY position",
            )
            .bind(experiment_id)
            .fetch_all(pool)
            .await?)
        })
    }

    /// Ends experiment `experiment_id` once none of its items is queued or running: failed
    /// when one failed (the first one's error quoted), at its budget when one stopped there,
    /// else succeeded. Returns the state it set; `None` when work remains, or the experiment
    /// is no longer running (cancelled, or ended by another process).
    pub async fn finish_experiment_if_done(
        &self,
        experiment_id: &str,
    ) -> Result<Option<(RunState, Option<String>)>, StoreError> {
        on_db!(self, |pool, sql| {
            let now = sql.now;
            // Most calls come while work remains (an item's end, a waiting drive's poll): say so
            // without the write lock, which the answer below then confirms under it.
            let (unfinished,): (i64,) = sqlx::query_as(
                "SELECT COUNT(*) FROM work_items WHERE experiment_id = $1 \
                 AND state IN ('queued', 'running')",
            )
            .bind(experiment_id)
            .fetch_one(pool)
            .await?;
            if unfinished > 0 {
                return Ok(None);
            }
            let mut tx = pool.begin_write().await?;
            let items: Vec<WorkRow> = sqlx::query_as(
                "SELECT * FROM work_items WHERE experiment_id = $1 ORDER BY position",
            )
            .bind(experiment_id)
            .fetch_all(&mut *tx)
            .await?;
            if items.is_empty() || items.iter().any(|i| !i.state.is_terminal()) {
                return Ok(None);
            }
            let failed: Vec<&WorkRow> = items
                .iter()
                .filter(|i| i.state == RunState::Failed)
                .collect();
            let budget = items.iter().find(|i| i.state == RunState::BudgetExhausted);
            let (state, error) = if let Some(first) = failed.first() {
                (
                    RunState::Failed,
                    Some(format!(
                        "{} of {} work items failed (resume to try again); {} / {} / seed {}: {}",
                        failed.len(),
                        items.len(),
                        first.domain,
                        first.methods,
                        first.seed,
                        first.error.as_deref().unwrap_or("no reason recorded")
                    )),
                )
            } else if let Some(b) = budget {
                (RunState::BudgetExhausted, b.error.clone())
            } else {
                (RunState::Succeeded, None)
            };
            let done = sqlx::query(&format!(
                "UPDATE experiments SET state = $1, error = $2, updated_at = {now} \
                 WHERE id = $3 AND state = 'running'"
            ))
            .bind(state)
            .bind(&error)
            .bind(experiment_id)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            Ok((done.rows_affected() > 0).then_some((state, error)))
        })
    }

    /// The work of every experiment, summed (what `/metrics` shows of the workers).
    pub async fn work_totals(&self) -> Result<WorkTotals, StoreError> {
        on_db!(self, |pool, sql| {
            let by_state: Vec<(String, i64)> = sqlx::query_as(
                "SELECT state, COUNT(*) FROM work_items GROUP BY state ORDER BY state",
            )
            .fetch_all(pool)
            .await?;
            let held: Vec<(String, i64)> = sqlx::query_as(
                "SELECT worker, COUNT(*) FROM work_items WHERE state = 'running' \
                 AND worker IS NOT NULL GROUP BY worker ORDER BY worker",
            )
            .fetch_all(pool)
            .await?;
            let (renewals, reclaimed, deaths, refused): (i64, i64, i64, i64) = sqlx::query_as(
                "SELECT CAST(COALESCE(SUM(renewals), 0) AS BIGINT), \
                 CAST(COALESCE(SUM(CASE WHEN attempt > 1 THEN attempt - 1 ELSE 0 END), 0) AS BIGINT), \
                 CAST(COALESCE(SUM(deaths), 0) AS BIGINT), CAST(COALESCE(SUM(refused), 0) AS BIGINT) \
                 FROM work_items",
            )
            .fetch_one(pool)
            .await?;
            Ok(WorkTotals {
                by_state,
                held,
                renewals,
                reclaimed,
                deaths,
                refused,
            })
        })
    }
}
