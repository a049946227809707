//! Deleting what a user stored, and nothing else by accident: a resource that other stored work
//! refers to is deleted only together with that work, when the caller asks for the cascade, and
//! never while some of it is live (a session still planning, a job queued or running).
//!
//! What refers to what (every reference within one user's resources):
//! - a dataset: the learning runs on it, the experiments that made it, the programs scored on it;
//! - a learning run: its model set, the experiments that made it, the runs that continue or
//!   replay it;
//! - a model set: the sessions that plan with it, the experiments whose episodes planned with
//!   it, the runs that take their given kinds from it;
//! - a program: the model sets assembled from it;
//! - a registered domain: every dataset, run, model set, program, session and experiment of it;
//! - an experiment and a session: nothing.
//!
//! [`Store::delete_resource`] finds everything a delete would reach (the referrers, theirs, and
//! so on), in the database's write transaction, and deletes exactly that in the same
//! transaction, or nothing. The foreign keys between resources are `RESTRICT` (migration 0012),
//! so a delete that missed a referrer fails in the database instead of cascading.

use std::collections::BTreeSet;

use serde::Serialize;
use utoipa::ToSchema;

use super::learning::ModelSetPrograms;
use super::run_settings::{ProposerSpec, RunSettings};
use super::{json_column, on_db, Store, StoreError, WritePool};
use crate::guest::modelset::Models;

/// A kind of resource a user can delete.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ResourceKind {
    Dataset,
    LearningRun,
    ModelSet,
    Program,
    Experiment,
    Session,
}

impl ResourceKind {
    /// The kind as people read it ("learning run").
    pub fn label(self) -> &'static str {
        match self {
            ResourceKind::Dataset => "dataset",
            ResourceKind::LearningRun => "learning run",
            ResourceKind::ModelSet => "model set",
            ResourceKind::Program => "program",
            ResourceKind::Experiment => "experiment",
            ResourceKind::Session => "session",
        }
    }

    fn table(self) -> &'static str {
        match self {
            ResourceKind::Dataset => "datasets",
            ResourceKind::LearningRun => "learning_runs",
            ResourceKind::ModelSet => "model_sets",
            ResourceKind::Program => "programs",
            ResourceKind::Experiment => "experiments",
            ResourceKind::Session => "sessions",
        }
    }

    /// The order deletes go in: what refers before what it refers to.
    const DELETE_ORDER: [ResourceKind; 6] = [
        ResourceKind::Session,
        ResourceKind::Experiment,
        ResourceKind::ModelSet,
        ResourceKind::LearningRun,
        ResourceKind::Program,
        ResourceKind::Dataset,
    ];
}

/// What is deleted: one resource, or a registered domain (its stored work and its registration's
/// row; its folder is the domain registry's).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    Resource(ResourceKind, String),
    Domain(String),
}

/// The resources a delete reaches besides its target, by kind, each list sorted.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, ToSchema)]
pub struct Dependents {
    pub datasets: Vec<String>,
    pub learning_runs: Vec<String>,
    pub model_sets: Vec<String>,
    pub programs: Vec<String>,
    pub experiments: Vec<String>,
    pub sessions: Vec<String>,
}

impl Dependents {
    fn of(found: &BTreeSet<(ResourceKind, String)>) -> Dependents {
        let mut out = Dependents::default();
        for (kind, id) in found {
            out.list_mut(*kind).push(id.clone());
        }
        out
    }

    fn list_mut(&mut self, kind: ResourceKind) -> &mut Vec<String> {
        match kind {
            ResourceKind::Dataset => &mut self.datasets,
            ResourceKind::LearningRun => &mut self.learning_runs,
            ResourceKind::ModelSet => &mut self.model_sets,
            ResourceKind::Program => &mut self.programs,
            ResourceKind::Experiment => &mut self.experiments,
            ResourceKind::Session => &mut self.sessions,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.count() == 0
    }

    pub fn count(&self) -> usize {
        self.datasets.len()
            + self.learning_runs.len()
            + self.model_sets.len()
            + self.programs.len()
            + self.experiments.len()
            + self.sessions.len()
    }

    /// "2 learning runs (a, b), 1 model set (c)", for messages.
    pub fn describe(&self) -> String {
        let lists = [
            ("dataset", &self.datasets),
            ("learning run", &self.learning_runs),
            ("model set", &self.model_sets),
            ("program", &self.programs),
            ("experiment", &self.experiments),
            ("session", &self.sessions),
        ];
        lists
            .iter()
            .filter(|(_, ids)| !ids.is_empty())
            .map(|(what, ids)| {
                let plural = if ids.len() == 1 { "" } else { "s" };
                format!("{} {what}{plural} ({})", ids.len(), ids.join(", "))
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// How a delete ended.
#[derive(Debug, PartialEq, Eq)]
pub enum Deletion {
    /// The target is not the user's (or not there).
    NotFound,
    /// Other stored work refers to the target and the cascade was not asked for: nothing was
    /// deleted; these are what the cascade would delete.
    Referenced(Dependents),
    /// Something the delete would reach is live (the message says what): nothing was deleted,
    /// cascade or not.
    Live(String, Dependents),
    /// The target and these dependents were deleted.
    Deleted(Dependents),
}

/// The queries that find who refers to a resource of a kind: `(referrer kind, SQL)`, each SQL
/// taking the user as `$1` and the resource's id as `$2` and returning referrers' ids.
fn referrer_queries(kind: ResourceKind) -> &'static [(ResourceKind, &'static str)] {
    use ResourceKind::*;
    match kind {
        Dataset => &[
            (
                LearningRun,
                "SELECT id FROM learning_runs WHERE user_id = $1 AND dataset_id = $2",
            ),
            (
                Experiment,
                "SELECT DISTINCT e.id FROM experiment_datasets d JOIN experiments e \
                 ON e.id = d.experiment_id WHERE e.user_id = $1 AND d.dataset_id = $2",
            ),
            (
                Program,
                "SELECT id FROM programs WHERE user_id = $1 AND dataset_id = $2",
            ),
        ],
        LearningRun => &[
            (
                ModelSet,
                "SELECT id FROM model_sets WHERE user_id = $1 AND run_id = $2",
            ),
            (
                Experiment,
                "SELECT DISTINCT e.id FROM experiment_runs r JOIN experiments e \
                 ON e.id = r.experiment_id WHERE e.user_id = $1 AND r.run_id = $2",
            ),
        ],
        ModelSet => &[
            (
                Session,
                "SELECT id FROM sessions WHERE user_id = $1 AND models = $2",
            ),
            (
                Experiment,
                "SELECT DISTINCT e.id FROM experiment_episodes x JOIN experiments e \
                 ON e.id = x.experiment_id WHERE e.user_id = $1 AND x.model_set_id = $2",
            ),
        ],
        Program | Experiment | Session => &[],
    }
}

/// The user's resources of a domain: `(kind, SQL)`, user `$1`, domain `$2`.
const OF_DOMAIN: [(ResourceKind, &str); 5] = [
    (
        ResourceKind::Dataset,
        "SELECT id FROM datasets WHERE user_id = $1 AND domain = $2",
    ),
    (
        ResourceKind::LearningRun,
        "SELECT id FROM learning_runs WHERE user_id = $1 AND domain = $2",
    ),
    (
        ResourceKind::ModelSet,
        "SELECT id FROM model_sets WHERE user_id = $1 AND domain = $2",
    ),
    (
        ResourceKind::Program,
        "SELECT id FROM programs WHERE user_id = $1 AND domain = $2",
    ),
    (
        ResourceKind::Session,
        "SELECT id FROM sessions WHERE user_id = $1 AND domain = $2",
    ),
];

/// Who refers to `(kind, id)` through a JSON column, read from the user's rows: runs that
/// continue, replay or take their given kinds from it, model sets assembled from a program,
/// experiments of a domain.
fn json_referrers(
    kind: ResourceKind,
    id: &str,
    runs: &[(String, String)],
    model_sets: &[(String, String)],
) -> Result<Vec<(ResourceKind, String)>, StoreError> {
    let mut found = Vec::new();
    let settings =
        |run: &str, text: &str| json_column::<RunSettings>("learning_runs", run, "settings", text);
    match kind {
        ResourceKind::LearningRun => {
            for (run, text) in runs {
                let settings = settings(run, text)?;
                let continues = settings.continue_from.as_deref() == Some(id);
                let replays = matches!(&settings.proposer, ProposerSpec::Replay(r) if r == id);
                if continues || replays {
                    found.push((ResourceKind::LearningRun, run.clone()));
                }
            }
        }
        ResourceKind::ModelSet => {
            for (run, text) in runs {
                let given = settings(run, text)?.given;
                if given.as_ref().and_then(Models::set_id) == Some(id) {
                    found.push((ResourceKind::LearningRun, run.clone()));
                }
            }
        }
        ResourceKind::Program => {
            for (set, text) in model_sets {
                let programs: ModelSetPrograms = json_column("model_sets", set, "programs", text)?;
                let uses = programs
                    .0
                    .values()
                    .any(|p| p.program_id.as_deref() == Some(id));
                if uses {
                    found.push((ResourceKind::ModelSet, set.clone()));
                }
            }
        }
        _ => {}
    }
    Ok(found)
}

/// Whether a resource is live (what deletes never reach): an open session that can still take
/// a step, a job queued or running. `(kind, SQL)`: user `$1`, id `$2`, a row when live.
fn live_query(kind: ResourceKind) -> Option<&'static str> {
    match kind {
        ResourceKind::Session => Some(
            "SELECT id FROM sessions WHERE user_id = $1 AND id = $2 \
             AND closed_at IS NULL AND NOT done",
        ),
        ResourceKind::LearningRun => Some(
            "SELECT id FROM learning_runs WHERE user_id = $1 AND id = $2 \
             AND state IN ('queued', 'running')",
        ),
        ResourceKind::Experiment => Some(
            "SELECT id FROM experiments WHERE user_id = $1 AND id = $2 \
             AND state IN ('queued', 'running')",
        ),
        _ => None,
    }
}

fn live_label(kind: ResourceKind) -> &'static str {
    match kind {
        ResourceKind::Session => "open session that is still planning (close it first)",
        ResourceKind::LearningRun => "learning run queued or running (cancel it first)",
        ResourceKind::Experiment => "experiment queued or running (cancel it first)",
        _ => "resource in use",
    }
}

/// The few statements a delete runs, on either backend's transaction: every id a query of
/// `(user, key)` returns, every `(id, column)` pair of the user's rows, and one write of
/// `(user, key)`.
trait DeleteTx {
    async fn ids(
        &mut self,
        query: &str,
        user_id: &str,
        key: &str,
    ) -> Result<Vec<String>, StoreError>;
    async fn pairs(
        &mut self,
        query: &str,
        user_id: &str,
    ) -> Result<Vec<(String, String)>, StoreError>;
    async fn write(&mut self, statement: &str, user_id: &str, key: &str) -> Result<(), StoreError>;
}

macro_rules! delete_tx {
    ($db:ty) => {
        impl DeleteTx for sqlx::Transaction<'_, $db> {
            async fn ids(
                &mut self,
                query: &str,
                user_id: &str,
                key: &str,
            ) -> Result<Vec<String>, StoreError> {
                let rows: Vec<(String,)> = sqlx::query_as(query)
                    .bind(user_id)
                    .bind(key)
                    .fetch_all(&mut **self)
                    .await?;
                Ok(rows.into_iter().map(|(id,)| id).collect())
            }

            async fn pairs(
                &mut self,
                query: &str,
                user_id: &str,
            ) -> Result<Vec<(String, String)>, StoreError> {
                Ok(sqlx::query_as(query)
                    .bind(user_id)
                    .fetch_all(&mut **self)
                    .await?)
            }

            async fn write(
                &mut self,
                statement: &str,
                user_id: &str,
                key: &str,
            ) -> Result<(), StoreError> {
                sqlx::query(statement)
                    .bind(user_id)
                    .bind(key)
                    .execute(&mut **self)
                    .await?;
                Ok(())
            }
        }
    };
}

delete_tx!(sqlx::Sqlite);
delete_tx!(sqlx::Postgres);

/// What a delete has found so far: its target when it is one resource, what it reaches, and
/// what is still to be followed.
#[derive(Default)]
struct Reach {
    root: Option<(ResourceKind, String)>,
    found: BTreeSet<(ResourceKind, String)>,
    queue: Vec<(ResourceKind, String)>,
}

impl Reach {
    /// Adds a resource reached (once; never the target itself).
    fn reach(&mut self, resource: (ResourceKind, String)) {
        if Some(&resource) != self.root.as_ref() && self.found.insert(resource.clone()) {
            self.queue.push(resource);
        }
    }
}

/// Where a delete of `target` starts: the resource itself (`None` when it is not the user's),
/// or a domain's resources and the experiments whose grid names it.
async fn starting_points(
    tx: &mut impl DeleteTx,
    user_id: &str,
    target: &Target,
) -> Result<Option<Reach>, StoreError> {
    let mut reach = Reach::default();
    match target {
        Target::Resource(kind, id) => {
            let query = format!(
                "SELECT id FROM {} WHERE user_id = $1 AND id = $2",
                kind.table()
            );
            if tx.ids(&query, user_id, id).await?.is_empty() {
                return Ok(None);
            }
            reach.root = Some((*kind, id.clone()));
            reach.queue.push((*kind, id.clone()));
        }
        Target::Domain(name) => {
            for (kind, query) in OF_DOMAIN {
                for id in tx.ids(query, user_id, name).await? {
                    reach.reach((kind, id));
                }
            }
            let experiments = tx
                .pairs(
                    "SELECT id, spec FROM experiments WHERE user_id = $1",
                    user_id,
                )
                .await?;
            for (id, spec) in experiments {
                if grid_names(&id, &spec, name)? {
                    reach.reach((ResourceKind::Experiment, id));
                }
            }
        }
    }
    Ok(Some(reach))
}

/// Whether experiment `id`'s stored `spec` has domain `name` in its grid.
fn grid_names(id: &str, spec: &str, name: &str) -> Result<bool, StoreError> {
    let spec: serde_json::Value = json_column("experiments", id, "spec", spec)?;
    Ok(spec["grid"]
        .as_array()
        .is_some_and(|grid| grid.iter().any(|d| d["domain"].as_str() == Some(name))))
}

/// Follows every reference to what `reach` has found, and so on, until nothing new is reached.
async fn follow(
    tx: &mut impl DeleteTx,
    user_id: &str,
    reach: &mut Reach,
) -> Result<(), StoreError> {
    let runs = tx
        .pairs(
            "SELECT id, settings FROM learning_runs WHERE user_id = $1",
            user_id,
        )
        .await?;
    let model_sets = tx
        .pairs(
            "SELECT id, programs FROM model_sets WHERE user_id = $1",
            user_id,
        )
        .await?;
    while let Some((kind, id)) = reach.queue.pop() {
        let mut referrers = json_referrers(kind, &id, &runs, &model_sets)?;
        for (by, query) in referrer_queries(kind) {
            referrers.extend(
                tx.ids(query, user_id, &id)
                    .await?
                    .into_iter()
                    .map(|r| (*by, r)),
            );
        }
        for referrer in referrers {
            reach.reach(referrer);
        }
    }
    Ok(())
}

/// What among the target and what it reaches is live, in words (empty when nothing is).
async fn live_among(
    tx: &mut impl DeleteTx,
    user_id: &str,
    reach: &Reach,
) -> Result<Vec<String>, StoreError> {
    let mut live = Vec::new();
    for (kind, id) in reach.root.iter().chain(reach.found.iter()) {
        if let Some(query) = live_query(*kind) {
            if !tx.ids(query, user_id, id).await?.is_empty() {
                live.push(format!("{} `{id}`", live_label(*kind)));
            }
        }
    }
    Ok(live)
}

/// Deletes the target and everything it reaches, referrers before what they refer to so that
/// no RESTRICT key is ever hit, and a domain's registration with its work.
async fn delete_reached(
    tx: &mut impl DeleteTx,
    user_id: &str,
    target: &Target,
    reach: &Reach,
) -> Result<(), StoreError> {
    let everything: Vec<&(ResourceKind, String)> =
        reach.found.iter().chain(reach.root.iter()).collect();
    for kind in ResourceKind::DELETE_ORDER {
        for (_, id) in everything.iter().filter(|(k, _)| *k == kind) {
            if kind == ResourceKind::ModelSet {
                // The run that made it no longer names it as its result.
                let unset = "UPDATE learning_runs SET model_set_id = NULL \
                             WHERE user_id = $1 AND model_set_id = $2";
                tx.write(unset, user_id, id).await?;
            }
            let delete = format!(
                "DELETE FROM {} WHERE user_id = $1 AND id = $2",
                kind.table()
            );
            tx.write(&delete, user_id, id).await?;
        }
    }
    if let Target::Domain(name) = target {
        // The registration itself, in the same transaction as its work.
        let unregister = "DELETE FROM user_domains WHERE user_id = $1 AND name = $2";
        tx.write(unregister, user_id, name).await?;
    }
    Ok(())
}

impl Store {
    /// Deletes `target` of `user_id`: with `cascade`, together with everything that refers to
    /// it (and so on); without, only when nothing does. Never while anything it would reach is
    /// live. All in one write transaction: exactly what is reported is deleted, or nothing.
    pub async fn delete_resource(
        &self,
        user_id: &str,
        target: &Target,
        cascade: bool,
    ) -> Result<Deletion, StoreError> {
        on_db!(self, |pool, sql| {
            let _turn = self.write_turn().await;
            let mut tx = pool.begin_write().await?;
            let Some(mut reach) = starting_points(&mut tx, user_id, target).await? else {
                return Ok(Deletion::NotFound);
            };
            follow(&mut tx, user_id, &mut reach).await?;
            let dependents = Dependents::of(&reach.found);
            // Nothing live is reached, cascade or not.
            let live = live_among(&mut tx, user_id, &reach).await?;
            if !live.is_empty() {
                return Ok(Deletion::Live(
                    format!("it would reach {}", live.join(", ")),
                    dependents,
                ));
            }
            if !cascade && !dependents.is_empty() {
                return Ok(Deletion::Referenced(dependents));
            }
            delete_reached(&mut tx, user_id, target, &reach).await?;
            tx.commit().await?;
            Ok(Deletion::Deleted(dependents))
        })
    }
}
