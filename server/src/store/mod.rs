//! The SQLite store (sqlx): one database file in the data folder, opened in WAL mode with foreign
//! keys on, migrated at open from `migrations/`.
//!
//! Each submodule owns the queries of one group of tables and returns typed [`StoreError`]s;
//! nothing above this layer writes SQL. Writes that must land together (a session's belief and
//! its new step, a node and its exchange) go in one transaction, so a crash leaves either both
//! or neither.

pub mod datasets;
pub mod experiments;
pub mod jobs;
pub mod learning;
pub mod programs;
pub mod sessions;
pub mod users;

use std::path::Path;
use std::str::FromStr;
use std::time::Duration;

use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::SqlitePool;

/// Why the store failed.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("database: {0}")]
    Database(#[from] sqlx::Error),
    #[error("migrations: {0}")]
    Migrate(#[from] sqlx::migrate::MigrateError),
    #[error("stored data is corrupt: {0}")]
    Corrupt(String),
    #[error("{0}")]
    Conflict(String),
    /// A per-user limit checked inside the write's own transaction (the message says which).
    #[error("{0}")]
    LimitReached(String),
}

/// The database: a pool of connections to one SQLite file.
#[derive(Clone, Debug)]
pub struct Store {
    pub pool: SqlitePool,
    /// Held by the hot write paths (session steps) for their transaction: SQLite takes one
    /// writer at a time, and a writer that finds the database busy sleeps in SQLite's backoff
    /// (up to 100 ms a try), so queueing writers here, in order, keeps tail latency down.
    writer: std::sync::Arc<tokio::sync::Mutex<()>>,
}

/// SQLite's clock as the stored timestamps spell it.
pub(crate) const NOW: &str = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

/// The database file inside a data folder.
pub const DATABASE_FILE: &str = "pomdp-coder.sqlite";

/// A JSON column of a stored row, read back: an error naming the row and the column when it does
/// not parse as `T` (never a silent default).
pub fn json_column<T: serde::de::DeserializeOwned>(
    table: &str,
    id: &str,
    column: &str,
    text: &str,
) -> Result<T, StoreError> {
    serde_json::from_str(text).map_err(|e| {
        StoreError::Corrupt(format!(
            "{table} row {id}: `{column}` does not read back: {e}"
        ))
    })
}

impl Store {
    /// Opens (creating if missing) `data_dir/pomdp-coder.sqlite` and applies the migrations.
    pub async fn open(data_dir: &Path) -> Result<Store, StoreError> {
        std::fs::create_dir_all(data_dir)
            .map_err(|e| StoreError::Corrupt(format!("{}: {e}", data_dir.display())))?;
        Store::open_file(&data_dir.join(DATABASE_FILE)).await
    }

    /// Opens (creating if missing) the database at `path` and applies the migrations.
    pub async fn open_file(path: &Path) -> Result<Store, StoreError> {
        let options = SqliteConnectOptions::from_str("sqlite:")?
            .filename(path)
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            // With WAL, NORMAL keeps the database consistent across a crash; a power cut may
            // lose the last transactions, a killed process loses nothing committed.
            .synchronous(SqliteSynchronous::Normal)
            .foreign_keys(true)
            .busy_timeout(Duration::from_secs(10));
        let pool = SqlitePoolOptions::new()
            .max_connections(8)
            .connect_with(options)
            .await?;
        sqlx::migrate!("../migrations").run(&pool).await?;
        Ok(Store {
            pool,
            writer: Default::default(),
        })
    }
}

impl Store {
    /// Waits for this process's turn to write (see `writer`).
    pub async fn write_turn(&self) -> tokio::sync::MutexGuard<'_, ()> {
        self.writer.lock().await
    }

    /// What of `user_id`'s is live on `domain` (open sessions, queued or running learning runs),
    /// for refusing to delete a domain in use.
    pub async fn domain_live_uses(
        &self,
        user_id: &str,
        domain: &str,
    ) -> Result<Vec<String>, StoreError> {
        let mut uses = Vec::new();
        for (what, query) in [
            (
                "open sessions",
                "SELECT COUNT(*) FROM sessions WHERE user_id = ? AND domain = ? AND closed_at IS NULL",
            ),
            (
                "unfinished learning runs",
                "SELECT COUNT(*) FROM learning_runs WHERE user_id = ? AND domain = ? \
                 AND state IN ('queued', 'running')",
            ),
        ] {
            let (n,): (i64,) = sqlx::query_as(query)
                .bind(user_id)
                .bind(domain)
                .fetch_one(&self.pool)
                .await?;
            if n > 0 {
                uses.push(format!("{n} {what}"));
            }
        }
        Ok(uses)
    }
}

/// A fresh resource id.
pub fn new_id() -> String {
    uuid::Uuid::new_v4().to_string()
}
