//! Datasets and their episodes. Episodes are stored as the demos format's JSON steps, in order;
//! appending is one transaction, so a dataset never holds half a batch. An observation-only
//! dataset's steps carry no states (`domain::observed`); its episodes are read with
//! [`Store::observed_episodes`], which reads a full dataset's as what its agent saw too.

use serde::Serialize;

use super::{new_id, on_db, Dialect, Store, StoreError, WritePool};
use crate::domain::dataset::{Episode, Step};
use crate::domain::observed::ObservedStep;

/// A dataset's row, with its episode count.
#[derive(Clone, Debug, PartialEq, Serialize, sqlx::FromRow)]
pub struct DatasetRow {
    pub id: String,
    pub user_id: String,
    pub domain: String,
    pub name: String,
    pub created_at: String,
    pub episodes: i64,
    pub steps: i64,
    /// Its steps carry no states.
    pub observation_only: bool,
}

/// A dataset row's columns, with its episodes and steps counted.
fn dataset_columns(sql: &Dialect) -> String {
    format!(
        "d.id, d.user_id, d.domain, d.name, d.created_at, d.observation_only, \
         (SELECT COUNT(*) FROM episodes e WHERE e.dataset_id = d.id) AS episodes, \
         (SELECT CAST(COALESCE(SUM(json_array_length(e.steps{})), 0) AS BIGINT) \
          FROM episodes e WHERE e.dataset_id = d.id) AS steps",
        sql.json
    )
}

impl Store {
    /// A new dataset of `user_id` for `domain` holding `episodes`, in one transaction.
    pub async fn create_dataset(
        &self,
        user_id: &str,
        domain: &str,
        name: &str,
        episodes: &[Episode],
        source: &str,
    ) -> Result<DatasetRow, StoreError> {
        self.create_dataset_of(user_id, domain, name, episodes, false, source)
            .await
    }

    /// A new observation-only dataset (steps without states), in one transaction.
    pub async fn create_observed_dataset(
        &self,
        user_id: &str,
        domain: &str,
        name: &str,
        episodes: &[Vec<ObservedStep>],
        source: &str,
    ) -> Result<DatasetRow, StoreError> {
        self.create_dataset_of(user_id, domain, name, episodes, true, source)
            .await
    }

    async fn create_dataset_of<T: Serialize>(
        &self,
        user_id: &str,
        domain: &str,
        name: &str,
        episodes: &[Vec<T>],
        observation_only: bool,
        source: &str,
    ) -> Result<DatasetRow, StoreError> {
        on_db!(self, |pool, sql| {
            let id = new_id();
            let mut tx = pool.begin_atomic().await?;
            sqlx::query(
                "INSERT INTO datasets (id, user_id, domain, name, observation_only) VALUES ($1, $2, $3, $4, $5)",
            )
            .bind(&id)
            .bind(user_id)
            .bind(domain)
            .bind(name)
            .bind(observation_only)
            .execute(&mut *tx)
            .await?;
            for (i, steps) in episode_texts(episodes)?.into_iter().enumerate() {
                sqlx::query(INSERT_EPISODE)
                    .bind(&id)
                    .bind(i as i64)
                    .bind(steps)
                    .bind(source)
                    .execute(&mut *tx)
                    .await?;
            }
            tx.commit().await?;
            self.dataset(user_id, &id)
                .await?
                .ok_or_else(|| StoreError::Corrupt("dataset vanished".into()))
        })
    }

    /// The dataset `id` if it belongs to `user_id`.
    pub async fn dataset(&self, user_id: &str, id: &str) -> Result<Option<DatasetRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, DatasetRow>(&format!(
                "SELECT {} FROM datasets d WHERE d.id = $1 AND d.user_id = $2",
                dataset_columns(sql)
            ))
            .bind(id)
            .bind(user_id)
            .fetch_optional(pool)
            .await?)
        })
    }

    /// The datasets of `user_id`, newest first.
    pub async fn datasets(&self, user_id: &str) -> Result<Vec<DatasetRow>, StoreError> {
        on_db!(self, |pool, sql| {
            Ok(sqlx::query_as::<_, DatasetRow>(&format!(
                "SELECT {} FROM datasets d WHERE d.user_id = $1 ORDER BY d.created_at DESC, d.id",
                dataset_columns(sql)
            ))
            .bind(user_id)
            .fetch_all(pool)
            .await?)
        })
    }

    /// Appends `episodes` (in order) to dataset `id`, all or nothing; returns the new count.
    /// The caller has checked them against the dataset's kind (full steps, or observed ones).
    pub async fn add_episodes<T: Serialize>(
        &self,
        id: &str,
        episodes: &[Vec<T>],
        source: &str,
    ) -> Result<i64, StoreError> {
        on_db!(self, |pool, sql| {
            let mut tx = pool.begin_write().await?;
            // Write first: a transaction that reads first cannot become a writer once another
            // connection has written meanwhile (SQLite answers "database is locked" at once, without
            // waiting), so the dataset's row is touched before its episodes are counted.
            sqlx::query("UPDATE datasets SET name = name WHERE id = $1")
                .bind(id)
                .execute(&mut *tx)
                .await?;
            let (next,): (i64,) = sqlx::query_as(
                "SELECT COALESCE(MAX(position) + 1, 0) FROM episodes WHERE dataset_id = $1",
            )
            .bind(id)
            .fetch_one(&mut *tx)
            .await?;
            for (i, steps) in episode_texts(episodes)?.into_iter().enumerate() {
                sqlx::query(INSERT_EPISODE)
                    .bind(id)
                    .bind(next + i as i64)
                    .bind(steps)
                    .bind(source)
                    .execute(&mut *tx)
                    .await?;
            }
            tx.commit().await?;
            Ok(next + episodes.len() as i64)
        })
    }

    /// The episodes of dataset `id`, in order (a full dataset's: an observation-only one's
    /// steps do not read as full steps).
    pub async fn episodes(&self, id: &str) -> Result<Vec<Episode>, StoreError> {
        self.episodes_as::<Step>(id).await
    }

    /// The episodes of dataset `id` as their agent saw them (a full dataset's states not read).
    pub async fn observed_episodes(&self, id: &str) -> Result<Vec<Vec<ObservedStep>>, StoreError> {
        self.episodes_as::<ObservedStep>(id).await
    }

    async fn episodes_as<T: serde::de::DeserializeOwned>(
        &self,
        id: &str,
    ) -> Result<Vec<Vec<T>>, StoreError> {
        on_db!(self, |pool, sql| {
            let rows: Vec<(String,)> = sqlx::query_as(
                "SELECT steps FROM episodes WHERE dataset_id = $1 ORDER BY position",
            )
            .bind(id)
            .fetch_all(pool)
            .await?;
            rows.into_iter()
                .map(|(steps,)| {
                    serde_json::from_str::<Vec<T>>(&steps)
                        .map_err(|e| StoreError::Corrupt(format!("episode of {id}: {e}")))
                })
                .collect()
        })
    }

    /// Deletes dataset `id` of `user_id` with its episodes; false when there was none.
    pub async fn delete_dataset(&self, user_id: &str, id: &str) -> Result<bool, StoreError> {
        on_db!(self, |pool, sql| {
            let done = sqlx::query("DELETE FROM datasets WHERE id = $1 AND user_id = $2")
                .bind(id)
                .bind(user_id)
                .execute(pool)
                .await?;
            Ok(done.rows_affected() > 0)
        })
    }
}

/// Inserts one episode, its steps' JSON bound as `$3` at position `$2` of dataset `$1`, `$4`
/// where it came from.
const INSERT_EPISODE: &str =
    "INSERT INTO episodes (dataset_id, position, steps, source) VALUES ($1, $2, $3, $4)";

/// Each episode's steps as the JSON text stored.
fn episode_texts<T: Serialize>(episodes: &[Vec<T>]) -> Result<Vec<String>, StoreError> {
    episodes
        .iter()
        .map(|episode| {
            serde_json::to_string(episode).map_err(|e| StoreError::Corrupt(e.to_string()))
        })
        .collect()
}
