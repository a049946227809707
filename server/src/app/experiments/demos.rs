//! An experiment's demonstrations of a domain: its folder's `demos.jsonl`, or, when the folder
//! has none, episodes the experiment records itself with the domain's demonstrator (its
//! `expert.rs` when it ships one, else its planner acting on the true state), the paper's ten
//! unless the experiment says `demos`. The recording is stored with the experiment as a dataset
//! under the role [`RECORDED`], so a resumed drive learns from the same episodes and the report
//! names them.

use std::sync::Arc;

use super::spec::ExperimentSpec;
use super::Experiments;
use crate::domain::dataset::{self, Episode};
use crate::domain::demos::{self, Recording};
use crate::domain::Domain;
use crate::store::experiments::ExperimentRow;

/// The role of a recorded dataset among the experiment's datasets (stored at seed 0).
pub const RECORDED: &str = "recorded-demos";
/// The recording's seed: every experiment on a folder without demonstrations learns from the
/// same episodes, as it would from a `demos.jsonl` (the demonstrator's own draws are mixed from
/// it by `logic::seeds::demonstrator`).
pub const SEED: u64 = 0;

impl Experiments {
    /// The demonstrations `domain`'s learning methods read in experiment `row`: the folder's,
    /// else the ones this experiment recorded (recorded now when there are none yet).
    pub(super) async fn demonstrations(
        &self,
        row: &ExperimentRow,
        spec: &ExperimentSpec,
        domain: &Arc<Domain>,
    ) -> Result<Vec<Episode>, String> {
        let path = domain.demos_path();
        if path.is_file() {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            return dataset::parse_jsonl(&text).map_err(|e| format!("{}: {e}", path.display()));
        }
        let store = &self.inner.store;
        let name = domain.name();
        let failed = |e: crate::store::StoreError| e.to_string();
        if let Some(id) = store
            .experiment_dataset(&row.id, name, 0, RECORDED)
            .await
            .map_err(failed)?
        {
            return store.episodes(&id).await.map_err(failed);
        }
        let recording = Recording::resolve(
            domain,
            None,
            None,
            spec.demos.unwrap_or(demos::EPISODES),
            SEED,
        )
        .map_err(|e| format!("{name}: {e}"))?;
        let label = format!(
            "experiment {}: {name}, {} demonstrations recorded by the {} policy (seed {SEED}, random share {}), the folder having no demos.jsonl",
            row.id,
            recording.episodes,
            recording.policy.name(),
            recording.epsilon,
        );
        // A drive that stopped after storing the dataset but before recording its role.
        let found = store
            .datasets(&row.user_id)
            .await
            .map_err(failed)?
            .into_iter()
            .find(|d| d.name == label && d.domain == name);
        let id = match found {
            Some(d) => d.id,
            None => {
                let episodes = demos::record(&self.inner.programs, domain.clone(), recording, None)
                    .await
                    .map_err(|e| format!("recording demonstrations of `{name}`: {e}"))?;
                store
                    .create_dataset(&row.user_id, name, &label, &episodes, "record")
                    .await
                    .map_err(failed)?
                    .id
            }
        };
        store
            .record_experiment_dataset(&row.id, name, 0, RECORDED, &id)
            .await
            .map_err(failed)?;
        // Read back as stored, so that this drive learns from exactly what a resumed one reads.
        store.episodes(&id).await.map_err(failed)
    }

    /// Per domain of `spec`, the dataset experiment `id` recorded as its demonstrations (its
    /// name says by what and with which seed), for the report.
    pub(super) async fn recorded_demonstrations(
        &self,
        user_id: &str,
        id: &str,
        spec: &ExperimentSpec,
    ) -> Result<Vec<(String, String)>, crate::store::StoreError> {
        let store = &self.inner.store;
        let mut recorded = Vec::new();
        for dm in &spec.grid {
            if let Some(dataset_id) = store
                .experiment_dataset(id, &dm.domain, 0, RECORDED)
                .await?
            {
                if let Some(row) = store.dataset(user_id, &dataset_id).await? {
                    recorded.push((
                        dm.domain.clone(),
                        format!("{} (dataset {})", row.name, row.id),
                    ));
                }
            }
        }
        Ok(recorded)
    }
}
