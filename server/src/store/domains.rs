//! The domains users register, as rows: each one's files (`domain.toml`, `api.rs`, and the
//! optional `oracle.rs` and `expert.rs`) by name, so that a server or worker on a shared database
//! that lacks a user's domain folder writes it from here. The key is (user, name): two servers
//! registering one name at once cannot both succeed.

use std::collections::BTreeMap;

use super::{json_column, on_db, Store, StoreError, WritePool};

/// A registered domain's files, by file name.
pub type DomainFiles = BTreeMap<String, String>;

impl Store {
    /// Keeps `user_id`'s domain `name` with its `files`; false when the user has one of that
    /// name already (registered through another server meanwhile). With `cap`, refused
    /// ([`StoreError::LimitReached`]) when the user has that many domains, counted in the
    /// insert's own transaction.
    pub async fn save_domain(
        &self,
        user_id: &str,
        name: &str,
        files: &DomainFiles,
        cap: Option<usize>,
    ) -> Result<bool, StoreError> {
        let text = serde_json::to_string(files).expect("files serialize");
        on_db!(self, |pool, sql| {
            let mut tx = pool.begin_write().await?;
            if let Some(cap) = cap {
                let (n,): (i64,) =
                    sqlx::query_as("SELECT COUNT(*) FROM user_domains WHERE user_id = $1")
                        .bind(user_id)
                        .fetch_one(&mut *tx)
                        .await?;
                if n as usize >= cap {
                    return Err(StoreError::LimitReached(format!(
                        "you have {n} domains, the most one user may register"
                    )));
                }
            }
            let done = sqlx::query(
                "INSERT INTO user_domains (user_id, name, files) VALUES ($1, $2, $3) \
                 ON CONFLICT (user_id, name) DO NOTHING",
            )
            .bind(user_id)
            .bind(name)
            .bind(&text)
            .execute(&mut *tx)
            .await?;
            tx.commit().await?;
            Ok(done.rows_affected() > 0)
        })
    }

    /// Forgets `user_id`'s domain `name`.
    pub async fn forget_domain(&self, user_id: &str, name: &str) -> Result<(), StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query("DELETE FROM user_domains WHERE user_id = $1 AND name = $2")
                .bind(user_id)
                .bind(name)
                .execute(pool)
                .await?;
            Ok(())
        })
    }

    /// The files of `user_id`'s domain `name`, if it is registered.
    pub async fn domain_files(
        &self,
        user_id: &str,
        name: &str,
    ) -> Result<Option<DomainFiles>, StoreError> {
        on_db!(self, |pool, sql| {
            let row: Option<(String,)> =
                sqlx::query_as("SELECT files FROM user_domains WHERE user_id = $1 AND name = $2")
                    .bind(user_id)
                    .bind(name)
                    .fetch_optional(pool)
                    .await?;
            row.map(|(text,)| json_column("user_domains", name, "files", &text))
                .transpose()
        })
    }

    /// Every registered domain: (user, name, files).
    pub async fn registered_domains(
        &self,
    ) -> Result<Vec<(String, String, DomainFiles)>, StoreError> {
        on_db!(self, |pool, sql| {
            let rows: Vec<(String, String, String)> = sqlx::query_as(
                "SELECT user_id, name, files FROM user_domains ORDER BY user_id, name",
            )
            .fetch_all(pool)
            .await?;
            rows.into_iter()
                .map(|(user, name, text)| {
                    let files = json_column("user_domains", &name, "files", &text)?;
                    Ok((user, name, files))
                })
                .collect()
        })
    }
}
