//! Datasets and their episodes. Episodes are stored as the demos format's JSON steps, in order;
//! appending is one transaction, so a dataset never holds half a batch. An observation-only
//! dataset's steps carry no states (`domain::observed`); its episodes are read with
//! [`Store::observed_episodes`], which reads a full dataset's as what its agent saw too.

use serde::Serialize;

use super::{new_id, Store, StoreError};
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

const DATASET_COLUMNS: &str = "d.id, d.user_id, d.domain, d.name, d.created_at, d.observation_only, \
     (SELECT COUNT(*) FROM episodes e WHERE e.dataset_id = d.id) AS episodes, \
     (SELECT COALESCE(SUM(json_array_length(e.steps)), 0) FROM episodes e WHERE e.dataset_id = d.id) AS steps";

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
        let id = new_id();
        let mut tx = self.pool.begin_with("BEGIN IMMEDIATE").await?;
        sqlx::query(
            "INSERT INTO datasets (id, user_id, domain, name, observation_only) VALUES (?, ?, ?, ?, ?)",
        )
        .bind(&id)
        .bind(user_id)
        .bind(domain)
        .bind(name)
        .bind(observation_only)
        .execute(&mut *tx)
        .await?;
        insert_episodes(&mut tx, &id, 0, episodes, source).await?;
        tx.commit().await?;
        self.dataset(user_id, &id)
            .await?
            .ok_or_else(|| StoreError::Corrupt("dataset vanished".into()))
    }

    /// The dataset `id` if it belongs to `user_id`.
    pub async fn dataset(&self, user_id: &str, id: &str) -> Result<Option<DatasetRow>, StoreError> {
        Ok(sqlx::query_as::<_, DatasetRow>(&format!(
            "SELECT {DATASET_COLUMNS} FROM datasets d WHERE d.id = ? AND d.user_id = ?"
        ))
        .bind(id)
        .bind(user_id)
        .fetch_optional(&self.pool)
        .await?)
    }

    /// The datasets of `user_id`, newest first.
    pub async fn datasets(&self, user_id: &str) -> Result<Vec<DatasetRow>, StoreError> {
        Ok(sqlx::query_as::<_, DatasetRow>(&format!(
            "SELECT {DATASET_COLUMNS} FROM datasets d WHERE d.user_id = ? ORDER BY d.created_at DESC, d.id"
        ))
        .bind(user_id)
        .fetch_all(&self.pool)
        .await?)
    }

    /// Appends `episodes` (in order) to dataset `id`, all or nothing; returns the new count.
    /// The caller has checked them against the dataset's kind (full steps, or observed ones).
    pub async fn add_episodes<T: Serialize>(
        &self,
        id: &str,
        episodes: &[Vec<T>],
        source: &str,
    ) -> Result<i64, StoreError> {
        let mut tx = self.pool.begin_with("BEGIN IMMEDIATE").await?;
        // Write first: a transaction that reads first cannot become a writer once another
        // connection has written meanwhile (SQLite answers "database is locked" at once, without
        // waiting), so the dataset's row is touched before its episodes are counted.
        sqlx::query("UPDATE datasets SET name = name WHERE id = ?")
            .bind(id)
            .execute(&mut *tx)
            .await?;
        let (next,): (i64,) = sqlx::query_as(
            "SELECT COALESCE(MAX(position) + 1, 0) FROM episodes WHERE dataset_id = ?",
        )
        .bind(id)
        .fetch_one(&mut *tx)
        .await?;
        insert_episodes(&mut tx, id, next, episodes, source).await?;
        tx.commit().await?;
        Ok(next + episodes.len() as i64)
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
        let rows: Vec<(String,)> =
            sqlx::query_as("SELECT steps FROM episodes WHERE dataset_id = ? ORDER BY position")
                .bind(id)
                .fetch_all(&self.pool)
                .await?;
        rows.into_iter()
            .map(|(steps,)| {
                serde_json::from_str::<Vec<T>>(&steps)
                    .map_err(|e| StoreError::Corrupt(format!("episode of {id}: {e}")))
            })
            .collect()
    }

    /// Deletes dataset `id` of `user_id` with its episodes; false when there was none.
    pub async fn delete_dataset(&self, user_id: &str, id: &str) -> Result<bool, StoreError> {
        let done = sqlx::query("DELETE FROM datasets WHERE id = ? AND user_id = ?")
            .bind(id)
            .bind(user_id)
            .execute(&self.pool)
            .await?;
        Ok(done.rows_affected() > 0)
    }
}

async fn insert_episodes<T: Serialize>(
    tx: &mut sqlx::Transaction<'_, sqlx::Sqlite>,
    id: &str,
    first: i64,
    episodes: &[Vec<T>],
    source: &str,
) -> Result<(), StoreError> {
    for (i, episode) in episodes.iter().enumerate() {
        let steps =
            serde_json::to_string(episode).map_err(|e| StoreError::Corrupt(e.to_string()))?;
        sqlx::query(
            "INSERT INTO episodes (dataset_id, position, steps, source) VALUES (?, ?, ?, ?)",
        )
        .bind(id)
        .bind(first + i as i64)
        .bind(steps)
        .bind(source)
        .execute(&mut **tx)
        .await?;
    }
    Ok(())
}
