//! Users and their bearer tokens. A token is 32 random bytes shown once as hex with a `pc_`
//! prefix; only its SHA-256 is stored, so a leaked database leaks no usable token.

use rand::RngCore;
use serde::Serialize;
use sha2::{Digest, Sha256};

use super::{new_id, on_db, Store, StoreError, WritePool};

/// The user owning what command-line runs store (and the single user of `serve --local`).
pub const LOCAL_USER: &str = "local";

/// A user, as the service sees the caller.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, sqlx::FromRow)]
pub struct User {
    pub id: String,
    pub name: String,
    pub is_admin: bool,
    pub created_at: String,
}

/// The hex SHA-256 under which a token is stored.
pub fn token_hash(token: &str) -> String {
    hex::encode(Sha256::digest(token.as_bytes()))
}

fn new_token() -> String {
    let mut bytes = [0u8; 32];
    rand::rng().fill_bytes(&mut bytes);
    format!("pc_{}", hex::encode(bytes))
}

impl Store {
    /// Creates a user and its first token; returns both (the token is not stored).
    pub async fn create_user(
        &self,
        name: &str,
        is_admin: bool,
    ) -> Result<(User, String), StoreError> {
        on_db!(self, |pool, sql| {
            let id = new_id();
            let token = new_token();
            let mut tx = pool.begin_atomic().await?;
            let inserted =
                sqlx::query("INSERT INTO users (id, name, is_admin) VALUES ($1, $2, $3)")
                    .bind(&id)
                    .bind(name)
                    .bind(is_admin)
                    .execute(&mut *tx)
                    .await;
            if let Err(sqlx::Error::Database(e)) = &inserted {
                if e.is_unique_violation() {
                    return Err(StoreError::Conflict(format!(
                        "a user named `{name}` exists"
                    )));
                }
            }
            inserted?;
            sqlx::query("INSERT INTO tokens (hash, user_id) VALUES ($1, $2)")
                .bind(token_hash(&token))
                .bind(&id)
                .execute(&mut *tx)
                .await?;
            tx.commit().await?;
            let user = self
                .user(&id)
                .await?
                .ok_or_else(|| StoreError::Corrupt("user vanished".into()))?;
            Ok((user, token))
        })
    }

    /// The user named `name`, created (without a token) if missing: the owner of what the
    /// command line stores outside the service (`LOCAL_USER`).
    pub async fn ensure_user(&self, name: &str) -> Result<User, StoreError> {
        on_db!(self, |pool, sql| {
            sqlx::query(
                "INSERT INTO users (id, name) VALUES ($1, $2) ON CONFLICT(name) DO NOTHING",
            )
            .bind(new_id())
            .bind(name)
            .execute(pool)
            .await?;
            self.user_by_name(name)
                .await?
                .ok_or_else(|| StoreError::Corrupt("user vanished".into()))
        })
    }

    /// A new token for an existing user (by name).
    pub async fn issue_token(&self, name: &str) -> Result<Option<String>, StoreError> {
        on_db!(self, |pool, sql| {
            let Some(user) = self.user_by_name(name).await? else {
                return Ok(None);
            };
            let token = new_token();
            sqlx::query("INSERT INTO tokens (hash, user_id) VALUES ($1, $2)")
                .bind(token_hash(&token))
                .bind(&user.id)
                .execute(pool)
                .await?;
            Ok(Some(token))
        })
    }

    /// The user holding this (unrevoked) token.
    pub async fn authenticate(&self, token: &str) -> Result<Option<User>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, User>(
                "SELECT u.id, u.name, u.is_admin, u.created_at FROM tokens t JOIN users u ON u.id = t.user_id \
                 WHERE t.hash = $1 AND t.revoked_at IS NULL",
            )
            .bind(token_hash(token))
            .fetch_optional(pool)
            .await?)
        })
    }

    pub async fn user(&self, id: &str) -> Result<Option<User>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, User>(
                "SELECT id, name, is_admin, created_at FROM users WHERE id = $1",
            )
            .bind(id)
            .fetch_optional(pool)
            .await?)
        })
    }

    pub async fn user_by_name(&self, name: &str) -> Result<Option<User>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, User>(
                "SELECT id, name, is_admin, created_at FROM users WHERE name = $1",
            )
            .bind(name)
            .fetch_optional(pool)
            .await?)
        })
    }

    /// Every user, oldest first.
    pub async fn users(&self) -> Result<Vec<User>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, User>(
                "SELECT id, name, is_admin, created_at FROM users ORDER BY created_at, name",
            )
            .fetch_all(pool)
            .await?)
        })
    }

    /// Revokes every token of the user named `name`; returns how many were live.
    pub async fn revoke_tokens(&self, name: &str) -> Result<Option<u64>, StoreError> {
        on_db!(self, |pool, sql| {
            let Some(user) = self.user_by_name(name).await? else {
                return Ok(None);
            };
            let done = sqlx::query(&format!(
                "UPDATE tokens SET revoked_at = {} WHERE user_id = $1 AND revoked_at IS NULL",
                sql.now
            ))
            .bind(&user.id)
            .execute(pool)
            .await?;
            Ok(Some(done.rows_affected()))
        })
    }
}
