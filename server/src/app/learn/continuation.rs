//! Keep learning from new episodes (the paper's outer loop, Algorithm 1): the new episodes join
//! the dataset, and a run continues an earlier run's trees on it, every carried node re-scored
//! on the new data. `learn --continue`, `episode --relearn` and the experiments' online methods
//! all come through [`Learner::keep_learning`].

use guest_sdk::ModelKind;

use super::{LearnError, Learner, ProposerSpec, RunRequest};
use crate::domain::dataset::Episode;
use crate::store::learning::RunRow;
use crate::store::StoreError;

/// The episodes a dataset gains before it is learned from again.
#[derive(Clone, Copy, Debug)]
pub enum NewEpisodes<'a> {
    /// Added after what the dataset holds.
    Append(&'a [Episode]),
    /// The dataset holds `base` episodes of its own, then a prefix of these: the rest are
    /// added, so that a caller resumed after a stop adds nothing twice. A dataset that holds
    /// fewer than `base` or more than `base` + these is an error.
    Sync {
        base: usize,
        episodes: &'a [Episode],
    },
}

/// One turn of learning from new episodes.
#[derive(Clone, Debug)]
pub struct KeepLearning<'a> {
    /// The run whose trees the new run starts from; `None` starts fresh trees on the dataset
    /// (an online method's first episode).
    pub from: Option<String>,
    /// The dataset learned from and where the episodes go (default: `from`'s).
    pub dataset_id: Option<String>,
    pub episodes: NewEpisodes<'a>,
    /// Where the episodes came from, as the dataset records it (`online`, `upload`).
    pub source: &'a str,
    /// The new run's settings; each one left out is `from`'s (or the default without `from`).
    pub proposer: Option<ProposerSpec>,
    pub kinds: Option<Vec<ModelKind>>,
    pub budget: Option<usize>,
    pub smoothing: Option<f64>,
    pub seed: Option<u64>,
    /// Candidates in flight per kind (default: `from`'s).
    pub parallel: Option<usize>,
}

impl<'a> KeepLearning<'a> {
    /// Continue `from` on its own dataset with `episodes` appended, every setting `from`'s.
    pub fn after(from: &str, episodes: &'a [Episode], source: &'a str) -> KeepLearning<'a> {
        KeepLearning {
            from: Some(from.to_string()),
            dataset_id: None,
            episodes: NewEpisodes::Append(episodes),
            source,
            proposer: None,
            kinds: None,
            budget: None,
            smoothing: None,
            seed: None,
            parallel: None,
        }
    }
}

impl Learner {
    /// Adds the new episodes to the dataset and stores the run that learns from it again
    /// (state `queued`; `drive` runs it). A run that replays another cannot be continued.
    pub async fn keep_learning(
        &self,
        user_id: &str,
        turn: KeepLearning<'_>,
    ) -> Result<RunRow, LearnError> {
        let store = &self.inner.store;
        let from = match &turn.from {
            Some(id) => Some(store.run(user_id, id).await?.ok_or_else(|| {
                LearnError::NotFound(format!("no learning run {id} to continue"))
            })?),
            None => None,
        };
        let settings = from.as_ref().map(|r| r.settings.clone());
        if let Some(ProposerSpec::Replay(_)) = settings.as_ref().map(|s| &s.proposer) {
            return Err(LearnError::BadRequest(format!(
                "run {} replays another run: it cannot learn from new episodes",
                from.as_ref().map(|r| r.id.as_str()).unwrap_or_default()
            )));
        }
        let dataset_id = turn
            .dataset_id
            .clone()
            .or_else(|| from.as_ref().map(|r| r.dataset_id.clone()))
            .ok_or_else(|| LearnError::BadRequest("name the dataset to learn from".into()))?;
        self.add_episodes(user_id, &dataset_id, turn.episodes, turn.source)
            .await?;
        let kinds = match (&turn.kinds, &from) {
            (Some(kinds), _) => Some(kinds.clone()),
            (None, Some(run)) => Some(run.model_kinds()),
            (None, None) => None,
        };
        let proposer = match (turn.proposer, &settings) {
            (Some(p), _) => p,
            (None, Some(s)) => s.proposer.clone(),
            (None, None) => {
                return Err(LearnError::BadRequest(
                    "a run without one to continue needs a proposer".into(),
                ))
            }
        };
        let request = RunRequest {
            dataset_id: Some(dataset_id),
            kinds,
            proposer,
            budget: turn.budget.or(settings.as_ref().map(|s| s.budget)),
            smoothing: turn.smoothing.or(settings.as_ref().map(|s| s.smoothing)),
            seed: turn.seed.or(settings.as_ref().map(|s| s.seed)),
            continue_from: from.map(|r| r.id),
            record: None,
            floor: settings.as_ref().and_then(|s| s.floor),
            given: settings.as_ref().and_then(|s| s.given.clone()),
            parallel: turn.parallel.or(settings.as_ref().map(|s| s.parallel)),
            max_tokens: settings.as_ref().and_then(|s| s.max_tokens),
            fit: settings.as_ref().map(|s| s.fit),
        };
        self.create_run(user_id, request).await
    }

    /// Adds `episodes` to dataset `dataset_id` of `user_id`; the number of episodes it holds
    /// after.
    pub async fn add_episodes(
        &self,
        user_id: &str,
        dataset_id: &str,
        episodes: NewEpisodes<'_>,
        source: &str,
    ) -> Result<usize, LearnError> {
        let store = &self.inner.store;
        let have = store
            .dataset(user_id, dataset_id)
            .await?
            .ok_or_else(|| LearnError::NotFound(format!("no dataset {dataset_id}")))?
            .episodes as usize;
        let new = match episodes {
            NewEpisodes::Append(episodes) => episodes,
            NewEpisodes::Sync { base, episodes } => {
                let want = base + episodes.len();
                if have < base || have > want {
                    return Err(StoreError::Corrupt(format!(
                        "dataset {dataset_id} has {have} episodes; {base} to {want} were expected"
                    ))
                    .into());
                }
                &episodes[have - base..]
            }
        };
        if new.is_empty() {
            return Ok(have);
        }
        Ok(store.add_episodes(dataset_id, new, source).await? as usize)
    }
}
