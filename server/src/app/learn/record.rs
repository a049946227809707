//! A learning run on demonstrations recorded for it: a run request that names `record` instead
//! of a dataset (for a domain whose folder has no demonstrations, or to learn from fresh ones)
//! has them recorded in the domain's world by its demonstrator (its `expert.rs` where it ships
//! one, else its planner acting on the true state), stored as a new dataset of the caller's,
//! and learns from that. A request refused after the recording leaves no dataset behind.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{LearnError, Learner, RunRequest};
use crate::domain::demos::{self, Policy, Recording};
use crate::store::jobs::Jobs;
use crate::store::learning::RunRow;

/// `record` in a run request: what to record, and where.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RunRecording {
    /// The domain whose world is recorded (built in, or the caller's own).
    pub domain: String,
    /// `expert`, `planner` or `random` (default: `expert` where the domain ships `expert.rs`,
    /// else `planner`).
    #[serde(default)]
    pub policy: Option<Policy>,
    /// Episodes to record (default 10, the paper's; at most 1000).
    #[serde(default)]
    pub episodes: Option<usize>,
    /// The seed of the worlds and of the demonstrator (default 0).
    #[serde(default)]
    pub seed: Option<u64>,
    /// The share of steps on which a random action replaces the demonstrator's (default: the
    /// domain's `[demos] epsilon`).
    #[serde(default)]
    pub epsilon: Option<f64>,
    /// Record only what the agent saw (no states): the run learns the four kinds jointly from
    /// their evidence.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub observation_only: bool,
}

impl Learner {
    /// Records `recording`'s demonstrations as a new dataset of `user_id`, then creates the run
    /// on it; the dataset is deleted again when the run is refused.
    pub(super) async fn create_run_on_recording(
        &self,
        user_id: &str,
        mut request: RunRequest,
        max_active: Option<usize>,
    ) -> Result<RunRow, LearnError> {
        let Some(record) = request.record.take() else {
            return self.create_run_checked(user_id, request, max_active).await;
        };
        if matches!(request.proposer, super::ProposerSpec::Replay(_)) {
            return Err(LearnError::BadRequest(
                "a replay learns from the replayed run's data; it records nothing".into(),
            ));
        }
        if request.dataset_id.is_some() {
            return Err(LearnError::BadRequest(
                "name either `dataset_id` or `record`, not both".into(),
            ));
        }
        // Refused before the recording's work when the cap is reached already.
        self.inner
            .store
            .check_job_cap(Jobs::LearningRuns, user_id, max_active)
            .await?;
        let domain = self.domain(user_id, &record.domain)?;
        let recording = Recording::resolve(
            &domain,
            record.policy,
            record.epsilon,
            record.episodes.unwrap_or(demos::EPISODES),
            record.seed.unwrap_or(0),
        )?;
        let episodes = demos::record(&self.inner.programs, domain.clone(), recording, None).await?;
        let name = format!(
            "{} demonstrations recorded by the {} policy (seed {}) for a learning run",
            recording.episodes,
            recording.policy.name(),
            recording.seed
        );
        let store = &self.inner.store;
        let dataset = if record.observation_only {
            let seen = crate::domain::observed::ObservedStep::episodes(&episodes);
            let name = format!("{name} (what the agent saw)");
            store
                .create_observed_dataset(user_id, domain.name(), &name, &seen, "record")
                .await?
        } else {
            store
                .create_dataset(user_id, domain.name(), &name, &episodes, "record")
                .await?
        };
        request.dataset_id = Some(dataset.id.clone());
        let created = self.create_run_checked(user_id, request, max_active).await;
        if created.is_err() {
            store.delete_dataset(user_id, &dataset.id).await?;
        }
        created
    }
}
