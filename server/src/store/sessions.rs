//! Planning sessions and their steps. A step is one transaction: the session row (belief, world
//! state, counters) and the new step record land together or not at all, and a step position
//! already stored is refused, so a retried write can never duplicate a step. The step row keeps
//! the belief the step left (the session row's at that moment), so a past belief can be read
//! back.

use serde_json::Value;

use super::{json_column, on_db, Dialect, Store, StoreError, WritePool};
use crate::guest::modelset::Models;
use crate::logic::settings::EpisodeSettings;

super::text_column!(Models, |text| Ok::<_, String>(Models::from(
    text.to_string()
)));

/// A session's row, its settings read back into their type.
#[derive(Clone, Debug, PartialEq)]
pub struct SessionRow {
    pub id: String,
    pub user_id: String,
    pub domain: String,
    pub models: Models,
    /// The resolved settings (JSON in the column).
    pub settings: EpisodeSettings,
    pub seed: i64,
    pub world_seed: Option<i64>,
    pub world_state: Option<Vec<u8>>,
    /// The model set the world runs: None for the domain's oracle, else a model set's id.
    pub world_models: Option<String>,
    pub belief: Vec<u8>,
    pub steps: i64,
    pub done: bool,
    pub rejuvenations_left: i64,
    pub closed_at: Option<String>,
    pub created_at: String,
    pub updated_at: String,
}

/// A session's row as the table holds it, its settings still JSON text.
#[derive(sqlx::FromRow)]
struct StoredSession {
    id: String,
    user_id: String,
    domain: String,
    models: Models,
    settings: String,
    seed: i64,
    world_seed: Option<i64>,
    world_state: Option<Vec<u8>>,
    world_models: Option<String>,
    belief: Vec<u8>,
    steps: i64,
    done: bool,
    rejuvenations_left: i64,
    closed_at: Option<String>,
    created_at: String,
    updated_at: String,
}

impl TryFrom<StoredSession> for SessionRow {
    type Error = StoreError;

    /// The row with its settings read back: an error naming the row when they do not.
    fn try_from(r: StoredSession) -> Result<SessionRow, StoreError> {
        Ok(SessionRow {
            settings: json_column("sessions", &r.id, "settings", &r.settings)?,
            id: r.id,
            user_id: r.user_id,
            domain: r.domain,
            models: r.models,
            seed: r.seed,
            world_seed: r.world_seed,
            world_state: r.world_state,
            world_models: r.world_models,
            belief: r.belief,
            steps: r.steps,
            done: r.done,
            rejuvenations_left: r.rejuvenations_left,
            closed_at: r.closed_at,
            created_at: r.created_at,
            updated_at: r.updated_at,
        })
    }
}

const COLUMNS: &str =
    "id, user_id, domain, models, settings, seed, world_seed, world_state, world_models, \
     belief, steps, done, rejuvenations_left, closed_at, created_at, updated_at";

impl Store {
    /// Stores a new session; returns it as stored (with its timestamps).
    ///
    /// With `cap`, refused ([`StoreError::LimitReached`]) when `row`'s user already has that
    /// many sessions not ended (open, not done, short of their step limit), counted in the
    /// insert's own `BEGIN IMMEDIATE` transaction so that concurrent creates never pass it.
    pub async fn insert_session(
        &self,
        row: &SessionRow,
        cap: Option<usize>,
    ) -> Result<SessionRow, StoreError> {
        on_db!(self, |pool, sql| {
            let turn = self.write_turn().await;
            let mut tx = pool.begin_write().await?;
            if let Some(cap) = cap {
                let (open,): (i64,) = sqlx::query_as(&open_sessions_query(sql))
                    .bind(&row.user_id)
                    .fetch_one(&mut *tx)
                    .await?;
                check_session_cap(open, cap)?;
            }
            sqlx::query(
                "INSERT INTO sessions (id, user_id, domain, models, settings, seed, world_seed, world_state, \
                 world_models, belief, steps, done, rejuvenations_left) \
                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13)",
            )
            .bind(&row.id)
            .bind(&row.user_id)
            .bind(&row.domain)
            .bind(row.models.name())
            .bind(serde_json::to_string(&row.settings).expect("settings serialize"))
            .bind(row.seed)
            .bind(row.world_seed)
            .bind(&row.world_state)
            .bind(&row.world_models)
            .bind(&row.belief)
            .bind(row.steps)
            .bind(row.done)
            .bind(row.rejuvenations_left)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            drop(turn);
            self.session(&row.user_id, &row.id)
                .await?
                .ok_or_else(|| StoreError::Corrupt("session vanished".into()))
        })
    }

    /// Session `id` if it belongs to `user_id` (closed ones included).
    pub async fn session(&self, user_id: &str, id: &str) -> Result<Option<SessionRow>, StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query_as::<_, StoredSession>(&format!(
                "SELECT {COLUMNS} FROM sessions WHERE id = $1 AND user_id = $2"
            ))
            .bind(id)
            .bind(user_id)
            .fetch_optional(pool)
            .await?
            .map(SessionRow::try_from)
            .transpose()
        })
    }

    /// The open sessions of `user_id`, newest first.
    pub async fn sessions(&self, user_id: &str) -> Result<Vec<SessionRow>, StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query_as::<_, StoredSession>(&format!(
                "SELECT {COLUMNS} FROM sessions WHERE user_id = $1 AND closed_at IS NULL ORDER BY created_at DESC, id"
            ))
            .bind(user_id)
            .fetch_all(pool)
            .await?
            .into_iter()
            .map(SessionRow::try_from)
            .collect()
        })
    }

    /// How many open sessions `user_id` has.
    /// How many of `user_id`'s open sessions can still take a step: neither done nor at their
    /// step limit (the resolved `max_steps` of their settings). Ended ones stay readable until
    /// closed but do not count toward the open-session cap.
    /// Refused ([`StoreError::LimitReached`]) when `user_id` has `cap` sessions not ended: the
    /// check a create makes before it builds anything ([`Store::insert_session`] makes it again
    /// where the row is inserted).
    pub async fn check_session_cap(&self, user_id: &str, cap: usize) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            let (open,): (i64,) = sqlx::query_as(&open_sessions_query(sql))
                .bind(user_id)
                .fetch_one(pool)
                .await?;
            check_session_cap(open, cap)
        })
    }

    pub async fn open_sessions(&self, user_id: &str) -> Result<i64, StoreError> {
        on_db!(self, |pool, sql| {
            let (n,): (i64,) = sqlx::query_as(
                "SELECT COUNT(*) FROM sessions WHERE user_id = $1 AND closed_at IS NULL",
            )
            .bind(user_id)
            .fetch_one(pool)
            .await?;
            Ok(n)
        })
    }

    /// Stores step `position` of a session with the session's new row, in one transaction; the
    /// step keeps the row's belief (the belief after the step).
    pub async fn record_session_step(
        &self,
        row: &SessionRow,
        position: i64,
        record: &Value,
    ) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            let _turn = self.write_turn().await;
            let mut tx = pool.begin_atomic().await?;
            let updated = sqlx::query(&format!(
                "UPDATE sessions SET belief = $1, world_state = $2, steps = $3, done = $4, rejuvenations_left = $5, \
                 updated_at = {} WHERE id = $6 AND steps = $7 AND closed_at IS NULL",
                sql.now
            ))
            .bind(&row.belief)
            .bind(&row.world_state)
            .bind(row.steps)
            .bind(row.done)
            .bind(row.rejuvenations_left)
            .bind(&row.id)
            .bind(position)
            .execute(&mut *tx)
            .await?;
            if updated.rows_affected() != 1 {
                return Err(StoreError::Conflict(format!(
                    "session {} is not at step {position} (closed, or changed elsewhere)",
                    row.id
                )));
            }
            sqlx::query(
                "INSERT INTO session_steps (session_id, position, record, belief) VALUES ($1, $2, $3, $4)",
            )
            .bind(&row.id)
            .bind(position)
            .bind(record.to_string())
            .bind(&row.belief)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            Ok(())
        })
    }

    /// The steps of session `id`, in order.
    pub async fn session_steps(&self, id: &str) -> Result<Vec<(i64, Value)>, StoreError> {
        on_db!(self, |pool, sql| {
            let rows: Vec<(i64, String)> = sqlx::query_as(
                "SELECT position, record FROM session_steps WHERE session_id = $1 ORDER BY position",
            )
            .bind(id)
            .fetch_all(pool)
            .await?;
            rows.into_iter()
                .map(|(p, r)| {
                    serde_json::from_str(&r)
                        .map(|v| (p, v))
                        .map_err(|e| StoreError::Corrupt(format!("step {p} of session {id}: {e}")))
                })
                .collect()
        })
    }

    /// The belief stored with step `position` of session `id`: None when there is no such step,
    /// `Some(None)` when the step was stored before beliefs were kept with steps.
    pub async fn session_step_belief(
        &self,
        id: &str,
        position: i64,
    ) -> Result<Option<Option<Vec<u8>>>, StoreError> {
        on_db!(self, |pool, sql| {
            let row: Option<(Option<Vec<u8>>,)> = sqlx::query_as(
                "SELECT belief FROM session_steps WHERE session_id = $1 AND position = $2",
            )
            .bind(id)
            .bind(position)
            .fetch_optional(pool)
            .await?;
            Ok(row.map(|(belief,)| belief))
        })
    }

    /// Closes session `id` of `user_id`; false when there is no such open session.
    pub async fn close_session(&self, user_id: &str, id: &str) -> Result<bool, StoreError> {
        on_db!(self, |pool, sql| {
            let _turn = self.write_turn().await;
            let done = sqlx::query(&format!(
                "UPDATE sessions SET closed_at = {} \
                 WHERE id = $1 AND user_id = $2 AND closed_at IS NULL",
                sql.now
            ))
            .bind(id)
            .bind(user_id)
            .execute(pool)
            .await?;
            Ok(done.rows_affected() > 0)
        })
    }
}

/// The count the per-user session cap is checked against: the sessions of the user bound as
/// `$1` that can still take a step (open, not done, short of their step limit).
fn open_sessions_query(sql: &Dialect) -> String {
    format!(
        "SELECT COUNT(*) FROM sessions WHERE user_id = $1 AND closed_at IS NULL AND NOT done \
         AND steps < CAST(settings{} ->> 'max_steps' AS BIGINT)",
        sql.json
    )
}

/// Refused when `open` sessions ([`open_sessions_query`]) have reached `cap`.
fn check_session_cap(open: i64, cap: usize) -> Result<(), StoreError> {
    if open as usize >= cap {
        return Err(StoreError::LimitReached(format!(
            "{open} of your sessions are open (not ended), the limit per user is {cap}; \
             delete one (DELETE /v1/sessions/ID) or play it to its end to free a slot"
        )));
    }
    Ok(())
}
