//! Programs submitted through the API, with their build outcome and coverage report.

use serde_json::Value;

use super::{new_id, on_db, Store, StoreError};
use crate::guest::builder::Outcome;

/// A stored program.
#[derive(Clone, Debug, PartialEq, sqlx::FromRow)]
pub struct ProgramRow {
    pub id: String,
    pub user_id: String,
    pub domain: String,
    pub kind: String,
    pub source: String,
    pub dataset_id: Option<String>,
    pub outcome: Outcome,
    /// JSON.
    pub report: String,
    pub created_at: String,
}

/// What a new program row holds.
pub struct NewProgram<'a> {
    pub user_id: &'a str,
    pub domain: &'a str,
    pub kind: &'a str,
    pub source: &'a str,
    pub dataset_id: Option<&'a str>,
    pub outcome: Outcome,
    pub report: &'a Value,
}

const COLUMNS: &str = "id, user_id, domain, kind, source, dataset_id, outcome, report, created_at";

impl Store {
    pub async fn insert_program(&self, p: NewProgram<'_>) -> Result<ProgramRow, StoreError> {
        on_db!(self, |pool, sql| {
            let id = new_id();
            sqlx::query(
                "INSERT INTO programs (id, user_id, domain, kind, source, dataset_id, outcome, report) \
                 VALUES ($1, $2, $3, $4, $5, $6, $7, $8)",
            )
            .bind(&id)
            .bind(p.user_id)
            .bind(p.domain)
            .bind(p.kind)
            .bind(p.source)
            .bind(p.dataset_id)
            .bind(p.outcome.name())
            .bind(p.report.to_string())
            .execute(pool)
            .await?;
            self.program(p.user_id, &id)
                .await?
                .ok_or_else(|| StoreError::Corrupt("program vanished".into()))
        })
    }

    /// Program `id` if it belongs to `user_id`.
    pub async fn program(&self, user_id: &str, id: &str) -> Result<Option<ProgramRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ProgramRow>(&format!(
                "SELECT {COLUMNS} FROM programs WHERE id = $1 AND user_id = $2"
            ))
            .bind(id)
            .bind(user_id)
            .fetch_optional(pool)
            .await?)
        })
    }

    /// The programs of `user_id`, newest first.
    pub async fn programs(&self, user_id: &str) -> Result<Vec<ProgramRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, ProgramRow>(&format!(
                "SELECT {COLUMNS} FROM programs WHERE user_id = $1 ORDER BY created_at DESC, id"
            ))
            .bind(user_id)
            .fetch_all(pool)
            .await?)
        })
    }
}
