//! Work on a shared database: an experiment's cells, and the learning runs created over HTTP, as
//! work items that any process claims (a `pomdp-coder worker`, a `serve` that works, the
//! `experiment` command for its own cells), so a lab adds machines by starting workers.
//!
//! An experiment driven on PostgreSQL queues its items (`store::work`) and waits for them to
//! end ([`drive_queued`]); [`work`] claims items one at a time up to `jobs`, each under a lease
//! that a [`Heartbeat`] renews from a thread of its own (its own runtime and connection, so CPU
//! work cannot starve it), and plays the item's cells with every episode fenced by the attempt.
//! A lease the heartbeat cannot renew (a later attempt took the item, or the experiment was
//! cancelled) stops the item's cells at their next episode. Whoever ends an experiment's last
//! item ends the experiment. Results depend only on seeds, so an experiment played by three
//! workers gives the episodes one process gives.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use parking_lot::Mutex;
use tokio::task::JoinSet;
use tokio_util::sync::CancellationToken;

use super::spec::{Cell, ExperimentSpec, Method};
use super::{driver, parse_spec, ExperimentError, ExperimentEvent, ExperimentStatus, Experiments};
use crate::app::learn::{LearnError, RunState};
use crate::store::experiments::ExperimentRow;
use crate::store::jobs::Jobs;
use crate::store::work::{Fence, Lease, NewItem, WorkRow};
use crate::store::{Store, StoreError};

/// How this process works on queued items.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WorkSettings {
    /// The name this process's claims carry (host and process id by default).
    pub worker: String,
    /// Items played at once.
    pub jobs: usize,
    /// A claim's lease, renewed every third of it.
    pub lease_seconds: u64,
    /// Leases that may run out on one item before it is failed.
    pub max_deaths: i64,
    /// How often to look for work when there was none.
    pub poll: Duration,
    /// Whether an experiment's drive in this process claims its items itself (the `experiment`
    /// command), or leaves them to this process's workers or others' (`serve`).
    pub in_drive: bool,
}

impl Default for WorkSettings {
    fn default() -> WorkSettings {
        WorkSettings {
            worker: default_worker_name(),
            jobs: super::default_jobs(),
            lease_seconds: 30,
            max_deaths: 3,
            poll: Duration::from_secs(1),
            in_drive: true,
        }
    }
}

impl WorkSettings {
    fn lease(&self) -> Lease {
        Lease {
            seconds: self.lease_seconds.max(1),
            max_deaths: self.max_deaths.max(1),
        }
    }
}

/// `host:pid`, unique among the processes of a lab.
pub fn default_worker_name() -> String {
    let host = std::env::var("HOSTNAME")
        .ok()
        .filter(|h| !h.is_empty())
        .or_else(|| {
            std::fs::read_to_string("/etc/hostname")
                .ok()
                .map(|h| h.trim().to_string())
        })
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "localhost".into());
    format!("{host}:{}", std::process::id())
}

/// The work items of `spec`, in its cells' order: one per cell, except that ours and
/// ours-offline of one (domain, seed) share an item, since both plan first with the one
/// learning run `offline` (two processes would make it twice).
pub fn items_of(spec: &ExperimentSpec) -> Vec<NewItem> {
    let mut items: Vec<NewItem> = Vec::new();
    let shares = |m: Method| matches!(m, Method::Ours | Method::OursOffline);
    for cell in spec.cells() {
        let seed = cell.seed as i64;
        if shares(cell.method) {
            if let Some(item) = items.iter_mut().find(|i| {
                i.domain == cell.domain
                    && i.seed == seed
                    && i.methods
                        .split(',')
                        .all(|m| Method::parse(m).is_some_and(shares))
            }) {
                item.methods = format!("{},{}", item.methods, cell.method.name());
                continue;
            }
        }
        items.push(NewItem {
            domain: cell.domain.clone(),
            seed,
            methods: cell.method.name().to_string(),
        });
    }
    items
}

/// The cells a stored item plays.
fn cells_of(item: &WorkRow) -> Result<Vec<Cell>, StoreError> {
    item.methods
        .split(',')
        .map(|m| {
            Ok(Cell {
                domain: item.domain.clone(),
                method: Method::parse(m).ok_or_else(|| {
                    StoreError::Corrupt(format!("work item {}: method `{m}`", item.id))
                })?,
                seed: item.seed as usize,
            })
        })
        .collect()
}

/// Drives experiment `row` (claimed by this process, stopped by `token`) on a shared database:
/// queues its items (again, those that ended unfinished, unless it is still running), claims
/// them here, `jobs` at once (the experiment's own setting when `None`), when this process's
/// settings say so, and waits until its last item has ended (here or in another process) or
/// its owner cancels it.
pub(super) async fn drive_queued(
    x: &Experiments,
    row: ExperimentRow,
    jobs: Option<usize>,
    token: CancellationToken,
) -> Result<ExperimentStatus, ExperimentError> {
    let store = &x.inner.store;
    let id = row.id.as_str();
    let spec = parse_spec(&row)?;
    queue(x, &row).await?;
    let settings = WorkSettings {
        jobs: jobs.unwrap_or(spec.jobs).max(1),
        ..x.work_settings()
    };
    let start = Instant::now();
    loop {
        if settings.in_drive {
            work(x, &settings, Some(id), token.clone()).await?;
        }
        end_if_done(x, id).await?;
        let now = x.row(id).await?;
        if now.state.is_terminal() || token.is_cancelled() {
            break;
        }
        tokio::select! {
            _ = tokio::time::sleep(settings.poll) => {}
            _ = token.cancelled() => break,
        }
    }
    store
        .add_experiment_wall(id, start.elapsed().as_millis() as i64)
        .await?;
    x.status_of(&x.row(id).await?, true).await
}

/// Queues experiment `row`'s items (again, those that ended unfinished, unless it is still
/// running) and marks it running: whoever ends its last item ends it.
async fn queue(x: &Experiments, row: &ExperimentRow) -> Result<(), ExperimentError> {
    let store = &x.inner.store;
    let spec = parse_spec(row)?;
    let again = row.state != RunState::Running;
    store.enqueue_work(&row.id, &items_of(&spec), again).await?;
    store
        .set_job_state(Jobs::Experiments, &row.id, RunState::Running, None)
        .await?;
    x.emit(ExperimentEvent::State {
        experiment_id: row.id.clone(),
        state: RunState::Running,
        error: None,
    });
    Ok(())
}

/// Ends experiment `id` if its last item has ended, and says so.
async fn end_if_done(x: &Experiments, id: &str) -> Result<(), StoreError> {
    if let Some((state, error)) = x.inner.store.finish_experiment_if_done(id).await? {
        tracing::info!(experiment = id, state = %state, "experiment ended");
        x.emit(ExperimentEvent::State {
            experiment_id: id.to_string(),
            state,
            error,
        });
    }
    Ok(())
}

/// Claims and plays items (of experiment `only`, when given) up to `settings.jobs` at once,
/// until `stop` is cancelled, or, with `only`, until none of its items can be claimed and
/// none is playing here. A stop gives the items playing here back to the queue.
pub async fn work(
    x: &Experiments,
    settings: &WorkSettings,
    only: Option<&str>,
    stop: CancellationToken,
) -> Result<(), ExperimentError> {
    let store = &x.inner.store;
    let heartbeat = x.heartbeat(settings)?;
    let mut playing = JoinSet::new();
    loop {
        while playing.len() < settings.jobs.max(1) && !stop.is_cancelled() {
            let claim = store
                .claim_work(&settings.worker, settings.lease(), only)
                .await;
            let (claimed, ended) = match claim {
                Ok(claim) => claim,
                // Nothing playing is lost to a failed claim: only return when idle.
                Err(e) if playing.is_empty() => return Err(e.into()),
                Err(e) => {
                    tracing::warn!(error = %e, "claiming work failed; trying again later");
                    break;
                }
            };
            for id in ended {
                if let Err(e) = end_if_done(x, &id).await {
                    tracing::warn!(experiment = %id, error = %e, "an experiment was not ended");
                }
            }
            let Some(item) = claimed else { break };
            let fence = Fence {
                item: item.id.clone(),
                attempt: item.attempt,
                worker: settings.worker.clone(),
            };
            tracing::info!(
                item = %item.id,
                attempt = item.attempt,
                worker = %settings.worker,
                "claimed"
            );
            let (token, held) = heartbeat.hold(&fence, &stop);
            playing.spawn(play(x.clone(), item, fence, token, held));
        }
        if playing.is_empty() && (only.is_some() || stop.is_cancelled()) {
            return Ok(());
        }
        let full = playing.len() >= settings.jobs.max(1);
        tokio::select! {
            Some(ended) = playing.join_next(), if !playing.is_empty() => {
                if let Err(e) = ended {
                    tracing::error!(error = %e, "a work item's task ended without an answer");
                }
            }
            _ = tokio::time::sleep(settings.poll), if !full && !stop.is_cancelled() => {}
            _ = stop.cancelled(), if !stop.is_cancelled() => {}
        }
    }
}

/// [`work`] on every experiment's and run's items until `stop` is cancelled, starting again
/// after a failure (the database unreachable, say): what a worker process and a server that
/// works run for as long as they live.
pub async fn work_until_stopped(x: &Experiments, settings: &WorkSettings, stop: CancellationToken) {
    tracing::info!(worker = %settings.worker, "playing queued work items");
    while !stop.is_cancelled() {
        if let Err(e) = work(x, settings, None, stop.clone()).await {
            tracing::error!(error = %e, "working on queued items failed; trying again");
            tokio::time::sleep(settings.poll).await;
        }
    }
}

/// Plays one claimed item (an experiment's cells, or a learning run) and reports how its
/// attempt ended (refused when superseded).
async fn play(x: Experiments, item: WorkRow, fence: Fence, token: CancellationToken, held: Held) {
    let store = x.inner.store.clone();
    let ended = async {
        let (state, error) = match (&item.experiment_id, &item.run_id) {
            (Some(experiment_id), _) => {
                let row = store.experiment_any(experiment_id).await?.ok_or_else(|| {
                    StoreError::Corrupt(format!("work item {} lost its experiment", item.id))
                })?;
                let cells = cells_of(&item)?;
                let (mut state, error) =
                    driver::drive_item(&x, row, cells, fence.clone(), token).await;
                if state == RunState::Queued {
                    let now = store.experiment_any(experiment_id).await?;
                    if now.is_some_and(|r| r.state == RunState::Cancelled) {
                        state = RunState::Cancelled;
                    }
                }
                (state, error)
            }
            (None, Some(run_id)) => drive_run(&x, run_id, token).await,
            (None, None) => {
                return Err(StoreError::Corrupt(format!(
                    "work item {} names no job",
                    item.id
                )))
            }
        };
        let accepted = store.finish_work(&fence, state, error.as_deref()).await?;
        if accepted {
            tracing::info!(item = %item.id, attempt = fence.attempt, state = %state, "item ended");
        } else {
            tracing::warn!(
                item = %item.id,
                attempt = fence.attempt,
                "this attempt was superseded (its lease ran out and another claimed the item); its result was refused"
            );
        }
        if let Some(experiment_id) = &item.experiment_id {
            end_if_done(&x, experiment_id).await?;
        }
        Ok::<(), StoreError>(())
    }
    .await;
    drop(held);
    if let Err(e) = ended {
        tracing::error!(item = %item.id, error = %e, "a work item failed to end");
    }
}

/// Drives learning run `run_id` (the `Learner`'s drive, stopped here when `token` is) and says
/// how its item ends: in the run's own state once it has ended, `queued` when it was stopped
/// before.
async fn drive_run(
    x: &Experiments,
    run_id: &str,
    token: CancellationToken,
) -> (RunState, Option<String>) {
    let learner = x.learner().clone();
    let stopper = {
        let (learner, run_id, token) = (learner.clone(), run_id.to_string(), token.clone());
        tokio::spawn(async move {
            token.cancelled().await;
            learner.stop_here(&run_id);
        })
    };
    let driven = learner.drive(run_id).await;
    stopper.abort();
    match driven {
        Ok(summary) if summary.state.is_terminal() => (summary.state, summary.error),
        Ok(_) => (RunState::Queued, None),
        Err(LearnError::Busy(_)) => (
            RunState::Queued,
            Some("another task of this process was driving it".into()),
        ),
        Err(e) => (RunState::Failed, Some(e.to_string())),
    }
}

/// Renews the leases this process holds, from a thread of its own with its own runtime and
/// database connection, every third of a lease; a lease it cannot renew cancels its item.
pub struct Heartbeat {
    held: Mutex<HashMap<String, (Fence, CancellationToken)>>,
}

impl Heartbeat {
    /// Starts the heartbeat of `store`'s database (PostgreSQL only: on SQLite one process
    /// drives its experiments itself).
    fn start(store: &Store, settings: &WorkSettings) -> Result<Arc<Heartbeat>, StoreError> {
        let url = store.postgres_url().ok_or_else(|| {
            StoreError::Unusable(
                "work items are claimed from a shared PostgreSQL database only".into(),
            )
        })?;
        let heartbeat = Arc::new(Heartbeat {
            held: Mutex::new(HashMap::new()),
        });
        let (url, beat) = (url.to_string(), heartbeat.clone());
        let seconds = settings.lease().seconds;
        let every = Duration::from_millis((seconds * 1000 / 3).max(100));
        std::thread::Builder::new()
            .name("lease-heartbeat".into())
            .spawn(move || {
                let runtime = tokio::runtime::Builder::new_current_thread()
                    .enable_all()
                    .build()
                    .expect("a heartbeat runtime");
                runtime.block_on(beat.run(url, seconds, every));
            })
            .map_err(|e| StoreError::Unusable(format!("cannot start the heartbeat: {e}")))?;
        Ok(heartbeat)
    }

    async fn run(self: Arc<Heartbeat>, url: String, seconds: u64, every: Duration) {
        let store = loop {
            match Store::open_postgres_migrated(&url, 1).await {
                Ok(store) => break store,
                Err(e) => {
                    tracing::error!(error = %e, "the heartbeat cannot reach the database");
                    tokio::time::sleep(every).await;
                }
            }
        };
        loop {
            tokio::time::sleep(every).await;
            let held: Vec<(Fence, CancellationToken)> =
                self.held.lock().values().cloned().collect();
            for (fence, token) in held {
                match store.renew_lease(&fence, seconds).await {
                    Ok(true) => {}
                    Ok(false) => {
                        tracing::warn!(
                            item = %fence.item,
                            attempt = fence.attempt,
                            "the lease is lost (superseded, or the experiment was cancelled): stopping the item"
                        );
                        token.cancel();
                        self.release(&fence);
                    }
                    Err(e) => {
                        tracing::warn!(item = %fence.item, error = %e, "a lease was not renewed")
                    }
                }
            }
        }
    }

    /// Holds `fence`'s lease until the returned [`Held`] drops (however its task ends: done,
    /// failed, aborted, unwound by a panic); the token stops its item (a child of `stop`).
    fn hold(
        self: &Arc<Self>,
        fence: &Fence,
        stop: &CancellationToken,
    ) -> (CancellationToken, Held) {
        let token = stop.child_token();
        self.held
            .lock()
            .insert(fence.item.clone(), (fence.clone(), token.clone()));
        let held = Held {
            heartbeat: self.clone(),
            fence: fence.clone(),
        };
        (token, held)
    }

    fn release(&self, fence: &Fence) {
        let mut held = self.held.lock();
        if held.get(&fence.item).is_some_and(|(f, _)| f == fence) {
            held.remove(&fence.item);
        }
    }
}

/// A lease the heartbeat renews for as long as this lives.
struct Held {
    heartbeat: Arc<Heartbeat>,
    fence: Fence,
}

impl Drop for Held {
    fn drop(&mut self) {
        self.heartbeat.release(&self.fence);
    }
}

impl Experiments {
    /// Queues learning run `run_id` for a worker (or this process's) to drive: `again` for a
    /// resume, which queues an item that had ended again.
    pub async fn queue_run(&self, run_id: &str, again: bool) -> Result<(), ExperimentError> {
        let store = &self.inner.store;
        let run = store
            .run_any(run_id)
            .await?
            .ok_or_else(|| ExperimentError::NotFound(format!("no learning run {run_id}")))?;
        store.enqueue_run(run_id, &run.domain, again).await?;
        Ok(())
    }

    /// Queues experiment `id`'s cells on the shared database for workers to play, without
    /// playing or waiting for them here (`experiment --queue-only`).
    pub async fn queue_only(&self, id: &str) -> Result<(), ExperimentError> {
        if self.inner.store.postgres_url().is_none() {
            return Err(ExperimentError::Conflict(
                "only a shared PostgreSQL database queues cells for workers; on SQLite the \
                 experiment is played by the process that drives it"
                    .into(),
            ));
        }
        let row = self.row(id).await?;
        if row.state.is_settled() {
            return Ok(());
        }
        queue(self, &row).await
    }

    /// This process's work settings.
    pub fn work_settings(&self) -> WorkSettings {
        self.inner.work.lock().clone()
    }

    /// Sets how this process works on queued items (before any work starts).
    pub fn set_work_settings(&self, settings: WorkSettings) {
        *self.inner.work.lock() = settings;
    }

    /// The one heartbeat of this process, started on first use.
    fn heartbeat(&self, settings: &WorkSettings) -> Result<Arc<Heartbeat>, StoreError> {
        let mut slot = self.inner.heartbeat.lock();
        if let Some(h) = slot.as_ref() {
            return Ok(h.clone());
        }
        let started = Heartbeat::start(&self.inner.store, settings)?;
        *slot = Some(started.clone());
        Ok(started)
    }
}
