//! The store (sqlx): SQLite in the data folder by default (WAL mode, foreign keys on), or a
//! PostgreSQL database named by URL for a lab that runs several processes; migrated at open from
//! `migrations/` (SQLite) or `migrations/postgres/`.
//!
//! Each submodule owns the queries of one group of tables and returns typed [`StoreError`]s;
//! nothing above this layer writes SQL. A query is written once, in the SQL both backends read
//! (`$1` placeholders, `ON CONFLICT`, `CAST`), and run on whichever pool the store holds through
//! [`on_db!`]; what differs (the clock, a JSON cast) comes from the backend's [`Dialect`].
//! Writes that must land together (a session's belief and its new step, a node and its
//! exchange) go in one transaction, so a crash leaves either both or neither; a transaction
//! that counts before it writes (a per-user cap) takes the database's write lock first
//! ([`WritePool::begin_write`]).

pub mod datasets;
pub mod deletes;
pub mod domains;
pub mod experiments;
pub mod jobs;
pub mod learning;
pub mod programs;
pub mod run_settings;
pub mod sessions;
pub mod users;
pub mod work;

use std::path::Path;
use std::str::FromStr;
use std::time::Duration;

use sqlx::postgres::{PgConnectOptions, PgPoolOptions};
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{PgPool, SqlitePool};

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
    /// The database named cannot be used as it is (unreachable, not PostgreSQL, migrated by a
    /// newer pomdp-coder); the message says what to do.
    #[error("{0}")]
    Unusable(String),
    /// A write of a claimed attempt of work (`work`) that a later attempt has superseded: its
    /// lease ran out and the work was claimed again.
    #[error("{0}")]
    Superseded(String),
}

/// `url` without its password, for messages and logs.
pub fn redacted(url: &str) -> String {
    match reqwest::Url::parse(url) {
        Ok(mut parsed) => {
            if parsed.password().is_some() {
                let _ = parsed.set_password(None);
            }
            parsed.to_string()
        }
        Err(_) => "(a URL that does not parse)".to_string(),
    }
}

/// The migrations' error, made clear where it means the database is newer than this binary.
fn migrated(e: sqlx::migrate::MigrateError, known: usize) -> StoreError {
    match e {
        sqlx::migrate::MigrateError::VersionMissing(version) => StoreError::Unusable(format!(
            "the database has migration {version}, which this pomdp-coder does not know (it knows \
             1 to {known}): a newer pomdp-coder migrated it; run that version, or a newer one"
        )),
        e => StoreError::Migrate(e),
    }
}

/// The database: a pool of connections to one SQLite file or one PostgreSQL database.
#[derive(Clone, Debug)]
pub struct Store {
    db: Db,
    /// Held by the hot write paths (session steps) for their transaction: SQLite takes one
    /// writer at a time, and a writer that finds the database busy sleeps in SQLite's backoff
    /// (up to 100 ms a try), so queueing writers here, in order, keeps tail latency down.
    writer: std::sync::Arc<tokio::sync::Mutex<()>>,
    /// The PostgreSQL URL it was opened from (a worker's heartbeat opens its own connection).
    url: Option<String>,
}

/// The pool a store holds, by backend.
#[derive(Clone, Debug)]
pub enum Db {
    Sqlite(SqlitePool),
    Postgres(PgPool),
}

/// What a backend spells differently in the SQL both otherwise share.
pub struct Dialect {
    /// The database's clock as the stored timestamps spell it (`2026-12-20T07:30:00.123Z`).
    pub now: &'static str,
    /// Appended to a JSON text column before a JSON function or operator reads it (PostgreSQL
    /// stores JSON here as text, so it casts; SQLite reads text as JSON).
    pub json: &'static str,
    /// The database's clock `seconds` from now, spelled as `now` is (a lease's end).
    pub later: fn(seconds: u64) -> String,
}

pub const SQLITE: Dialect = Dialect {
    now: "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')",
    json: "",
    later: |seconds| format!("strftime('%Y-%m-%dT%H:%M:%fZ', 'now', '+{seconds} seconds')"),
};

pub const POSTGRES: Dialect = Dialect {
    now: "to_char(clock_timestamp() AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS.MS\"Z\"')",
    json: "::json",
    later: |seconds| {
        format!(
            "to_char((clock_timestamp() + interval '{seconds} seconds') AT TIME ZONE 'UTC', \
             'YYYY-MM-DD\"T\"HH24:MI:SS.MS\"Z\"')"
        )
    },
};

/// Runs `body` on the store's pool, `pool` bound to the backend's pool and `sql` to its
/// [`Dialect`]: the body is written once and compiled for each backend, so every query is
/// checked against both pools' types.
macro_rules! on_db {
    ($store:expr, |$pool:ident, $sql:ident| $body:expr) => {
        match $store.db() {
            $crate::store::Db::Sqlite($pool) => {
                #[allow(unused_variables)]
                let $sql = &$crate::store::SQLITE;
                $body
            }
            $crate::store::Db::Postgres($pool) => {
                #[allow(unused_variables)]
                let $sql = &$crate::store::POSTGRES;
                $body
            }
        }
    };
}
pub(crate) use on_db;

/// Makes `$type` a text column on every backend: stored as the text its `Display` or
/// `as_str` gives (for encoding types), read back through `$parse` (text to `Result<$type, E>`),
/// whose error names what did not read.
macro_rules! text_column {
    ($type:ty, |$text:ident| $parse:expr) => {
        impl<DB: sqlx::Database> sqlx::Type<DB> for $type
        where
            str: sqlx::Type<DB>,
        {
            fn type_info() -> DB::TypeInfo {
                <str as sqlx::Type<DB>>::type_info()
            }
            fn compatible(ty: &DB::TypeInfo) -> bool {
                <str as sqlx::Type<DB>>::compatible(ty)
            }
        }

        impl<'r, DB: sqlx::Database> sqlx::Decode<'r, DB> for $type
        where
            &'r str: sqlx::Decode<'r, DB>,
        {
            fn decode(value: DB::ValueRef<'r>) -> Result<Self, sqlx::error::BoxDynError> {
                let $text = <&'r str as sqlx::Decode<'r, DB>>::decode(value)?;
                Ok($parse?)
            }
        }
    };
}
pub(crate) use text_column;

/// A pool whose write transactions hold the database's write lock from their first statement,
/// so a transaction that counts rows before it inserts (a per-user cap, the next position)
/// counts what no concurrent writer can change: SQLite's `BEGIN IMMEDIATE`; on PostgreSQL a
/// transaction-scoped advisory lock, held until commit or rollback, which every such
/// transaction of every process takes.
pub trait WritePool {
    type Database: sqlx::Database;
    fn begin_write(
        &self,
    ) -> impl std::future::Future<
        Output = Result<sqlx::Transaction<'static, Self::Database>, sqlx::Error>,
    > + Send;

    /// A transaction whose writes land together but count nothing first (each is guarded by
    /// its keys or its `WHERE`): on SQLite still `BEGIN IMMEDIATE` (a deferred transaction that
    /// reads first cannot become a writer once another has written), on PostgreSQL a plain
    /// `BEGIN`, which row locks make safe, so that such writes of different rows (session
    /// steps, nodes) go on at once.
    fn begin_atomic(
        &self,
    ) -> impl std::future::Future<
        Output = Result<sqlx::Transaction<'static, Self::Database>, sqlx::Error>,
    > + Send;
}

impl WritePool for SqlitePool {
    type Database = sqlx::Sqlite;
    async fn begin_write(&self) -> Result<sqlx::Transaction<'static, sqlx::Sqlite>, sqlx::Error> {
        self.begin_with("BEGIN IMMEDIATE").await
    }
    async fn begin_atomic(&self) -> Result<sqlx::Transaction<'static, sqlx::Sqlite>, sqlx::Error> {
        self.begin_with("BEGIN IMMEDIATE").await
    }
}

/// The advisory lock's key on PostgreSQL: any constant every process agrees on.
const POSTGRES_WRITE_LOCK: i64 = 0x706f_6d64_7063;

impl WritePool for PgPool {
    type Database = sqlx::Postgres;
    async fn begin_write(&self) -> Result<sqlx::Transaction<'static, sqlx::Postgres>, sqlx::Error> {
        let mut tx = self.begin().await?;
        sqlx::query("SELECT pg_advisory_xact_lock($1)")
            .bind(POSTGRES_WRITE_LOCK)
            .execute(&mut *tx)
            .await?;
        Ok(tx)
    }
    async fn begin_atomic(
        &self,
    ) -> Result<sqlx::Transaction<'static, sqlx::Postgres>, sqlx::Error> {
        self.begin().await
    }
}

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
        let migrator = sqlx::migrate!("../migrations");
        migrator
            .run(&pool)
            .await
            .map_err(|e| migrated(e, migrator.migrations.len()))?;
        Ok(Store::with(Db::Sqlite(pool), None))
    }

    /// Connects to the PostgreSQL database at `url` (`postgres://user:password@host/db`) and
    /// applies its migrations (sqlx takes an advisory lock for them, so processes starting
    /// together migrate one after another).
    pub async fn open_postgres(url: &str) -> Result<Store, StoreError> {
        let pool = connect_postgres(url, 8).await?;
        let migrator = sqlx::migrate!("../migrations/postgres");
        migrator
            .run(&pool)
            .await
            .map_err(|e| migrated(e, migrator.migrations.len()))?;
        Ok(Store::with(Db::Postgres(pool), Some(url)))
    }

    /// Connects to the PostgreSQL database at `url` with up to `connections`, migrating
    /// nothing: a worker leaves the schema to the servers, and refuses a database that is not
    /// at exactly this binary's migration, saying which way it differs.
    pub async fn open_postgres_migrated(url: &str, connections: u32) -> Result<Store, StoreError> {
        let pool = connect_postgres(url, connections).await?;
        let known = sqlx::migrate!("../migrations/postgres").migrations.len() as i64;
        let applied: Result<(Option<i64>,), sqlx::Error> =
            sqlx::query_as("SELECT MAX(version) FROM _sqlx_migrations WHERE success")
                .fetch_one(&pool)
                .await;
        let applied = match applied {
            Ok((version,)) => version.unwrap_or(0),
            // No migrations table: nothing was ever migrated there.
            Err(sqlx::Error::Database(e)) if e.code().as_deref() == Some("42P01") => 0,
            Err(e) => return Err(e.into()),
        };
        if applied < known {
            return Err(StoreError::Unusable(format!(
                "the database at {} is at migration {applied} and this pomdp-coder needs {known}: \
                 a worker migrates nothing; start this version's `pomdp-coder serve --database …` \
                 once (it migrates), then the workers",
                redacted(url)
            )));
        }
        if applied > known {
            return Err(migrated(
                sqlx::migrate::MigrateError::VersionMissing(applied),
                known as usize,
            ));
        }
        Ok(Store::with(Db::Postgres(pool), Some(url)))
    }

    /// The PostgreSQL URL this store was opened from; `None` on SQLite.
    pub fn postgres_url(&self) -> Option<&str> {
        self.url.as_deref()
    }

    /// Makes an empty database `name` (letters, digits and `_`) on the PostgreSQL server that
    /// `server` (a URL to any database on it) reaches, and returns the URL of the new one: what
    /// the tests and benchmarks start from.
    pub async fn create_postgres_database(server: &str, name: &str) -> Result<String, StoreError> {
        use sqlx::Connection;
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(StoreError::Conflict(format!(
                "`{name}` is not a database name (letters, digits and _)"
            )));
        }
        let options = PgConnectOptions::from_str(server)?;
        let mut connection = sqlx::PgConnection::connect_with(&options).await?;
        sqlx::query(&format!("CREATE DATABASE {name}"))
            .execute(&mut connection)
            .await?;
        connection.close().await?;
        let mut url = reqwest::Url::parse(server)
            .map_err(|e| StoreError::Conflict(format!("{server}: {e}")))?;
        url.set_path(name);
        Ok(url.to_string())
    }

    fn with(db: Db, url: Option<&str>) -> Store {
        Store {
            db,
            writer: Default::default(),
            url: url.map(str::to_string),
        }
    }

    /// The pool, by backend (what [`on_db!`] matches on).
    pub fn db(&self) -> &Db {
        &self.db
    }

    /// Publishes `payload` on `channel` to every process listening (PostgreSQL's `NOTIFY`);
    /// nothing on SQLite, where one process does everything.
    pub async fn notify(&self, channel: &str, payload: &str) -> Result<(), StoreError> {
        if let Db::Postgres(pool) = &self.db {
            sqlx::query("SELECT pg_notify($1, $2)")
                .bind(channel)
                .bind(payload)
                .execute(pool)
                .await?;
        }
        Ok(())
    }

    /// What is published on `channel` from now on (PostgreSQL's `LISTEN`, on a connection of
    /// its own that reconnects when lost; what is published meanwhile is missed). Refused on
    /// SQLite.
    pub async fn listen(
        &self,
        channel: &str,
    ) -> Result<impl futures_util::Stream<Item = String> + Send + 'static, StoreError> {
        use futures_util::StreamExt;
        let Db::Postgres(pool) = &self.db else {
            return Err(StoreError::Unusable(
                "only a shared PostgreSQL database relays events".into(),
            ));
        };
        let mut listener = sqlx::postgres::PgListener::connect_with(pool).await?;
        listener.listen(channel).await?;
        Ok(listener.into_stream().filter_map(|n| async move {
            match n {
                Ok(notification) => Some(notification.payload().to_string()),
                Err(e) => {
                    tracing::warn!(error = %e, "listening for events");
                    None
                }
            }
        }))
    }

    /// One round trip to the database (the health check).
    pub async fn ping(&self) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query("SELECT 1").execute(pool).await?;
            Ok(())
        })
    }
}

impl Store {
    /// Waits for this process's turn to write (see `writer`).
    pub async fn write_turn(&self) -> tokio::sync::MutexGuard<'_, ()> {
        self.writer.lock().await
    }
}

/// A pool of up to `connections` to the PostgreSQL database at `url`, after one connection has
/// answered (a pool retries a refused connection until its timeout, where a wrong address
/// should be said at once); the errors name the address without its password.
async fn connect_postgres(url: &str, connections: u32) -> Result<PgPool, StoreError> {
    let shown = redacted(url);
    if !(url.starts_with("postgres://") || url.starts_with("postgresql://")) {
        return Err(StoreError::Unusable(format!(
            "{shown} is not a PostgreSQL URL: the database is postgres://user:password@host:port/name \
             (or leave it out to keep everything in the data folder's SQLite file)"
        )));
    }
    let options = PgConnectOptions::from_str(url)
        .map_err(|e| StoreError::Unusable(format!("{shown}: {e}")))?;
    let unreachable = |e: sqlx::Error| {
        StoreError::Unusable(format!(
            "cannot reach the PostgreSQL database at {shown}: {e}"
        ))
    };
    use sqlx::Connection;
    sqlx::PgConnection::connect_with(&options)
        .await
        .map_err(unreachable)?
        .close()
        .await
        .map_err(unreachable)?;
    PgPoolOptions::new()
        .max_connections(connections)
        .acquire_timeout(Duration::from_secs(10))
        .connect_with(options)
        .await
        .map_err(unreachable)
}

/// Fresh stores for a test: a SQLite file in a temporary folder (returned, to keep it), and a
/// PostgreSQL database of its own when `POMDP_CODER_TEST_POSTGRES` names a server.
#[cfg(test)]
pub(crate) async fn test_stores() -> (Vec<Store>, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let mut stores = vec![Store::open(dir.path()).await.unwrap()];
    if let Some(server) = std::env::var("POMDP_CODER_TEST_POSTGRES")
        .ok()
        .filter(|s| !s.is_empty())
    {
        let name = format!("unit_{}", uuid::Uuid::new_v4().simple());
        let url = Store::create_postgres_database(&server, &name)
            .await
            .unwrap();
        stores.push(Store::open_postgres(&url).await.unwrap());
    }
    (stores, dir)
}

/// A fresh resource id.
pub fn new_id() -> String {
    uuid::Uuid::new_v4().to_string()
}
