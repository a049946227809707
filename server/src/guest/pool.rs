//! The one bounded, fair pool for sandbox work: every guest call made for a request or a job
//! (coverage, distributions, evidence, a session's plan and step, learning's scoring, an
//! experiment's episodes) runs inside [`SandboxPool::run`], on one of a fixed number of
//! workers (the cores by default), granted between users as the compile slots are
//! ([`FairSlots`]: the user with the fewest in flight first).
//!
//! The pool has two levels, as a multilevel feedback queue does. Work starts at the short
//! level, on a thread of its own at the priority of the threads that handle requests; once it
//! has held a worker for [`LONG_WORK`] in all, its thread moves to the idle class with the
//! compiles ([`priority::demote_this_thread`]) and it waits for a worker of the long level,
//! giving its short one back. Each level has the pool's number of workers. A request that needs
//! a few milliseconds of guest time (a session's plan or step) therefore neither waits for a
//! worker held by anyone's long work (a distribution at the sample limit, a learning run's
//! scoring) nor shares a core with it or with a compile: the kernel preempts the idle class at
//! once. The long work of two users shares what is left, in the fair order.
//!
//! Within a level a unit holds its worker only for its turn: at every [`checkpoint`] (the start
//! of each guest call, each question a planner asks a model, each epoch tick inside a long
//! call) a holder that has had its slice while someone else waits gives its worker back and
//! waits in the fair order again, and a holder whose user holds at least two workers more than
//! a waiting user gives one back at once ([`FairSlots::should_give_way`]). The same checkpoint
//! ends the work early, with an [`Interrupted`] error, once its wall-clock budget is spent or
//! once the future that asked for it is dropped (its client went away, its job stopped): the
//! work stops at its next guest call instead of running on unobserved. Whatever the work
//! returns after it was interrupted is thrown away, so nothing half done is stored or counted
//! as a program's outcome.
//!
//! The current work is a thread-local of its thread; code outside [`SandboxPool::run`] (the
//! command line) passes every checkpoint.

use std::cell::RefCell;
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use tokio_util::sync::CancellationToken;

use crate::guest::fair::{self, FairSlots, Slot};
use crate::guest::priority;

/// How long a unit of work keeps its worker while others wait, by default.
pub const DEFAULT_SLICE: Duration = Duration::from_millis(2);

/// How long a unit of work holds a worker, in all, before it counts as long work and gives way
/// to short requests (its thread is demoted to the idle class).
pub const LONG_WORK: Duration = Duration::from_millis(20);

/// Why sandbox work stopped before its end.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Interrupted {
    /// The request's wall-clock budget ran out.
    #[error("the request ran past its budget of {} s of wall-clock time", .0.as_secs_f64())]
    OverBudget(Duration),
    /// Whoever asked for the work went away (a client that disconnected, a job that stopped).
    #[error("the work was cancelled: whoever asked for it went away")]
    Cancelled,
    /// The work panicked (a bug of the host, not of a guest).
    #[error("the work failed: {0}")]
    Failed(String),
}

/// What the pool counts for `/metrics` (the telemetry edge registers it).
#[derive(Default)]
pub struct PoolMetrics {
    pub running: Gauge,
    pub waiting: Gauge,
    pub stopped: Family<StopLabels, Counter>,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct StopLabels {
    pub reason: String,
}

pub fn pool_metrics() -> &'static PoolMetrics {
    static METRICS: OnceLock<PoolMetrics> = OnceLock::new();
    METRICS.get_or_init(PoolMetrics::default)
}

/// Whether any unit of work is in flight on its thread (holding a worker or waiting for one
/// again): the epoch ticks fast only then.
pub fn busy() -> bool {
    pool_metrics().running.get() > 0
}

/// Counts one more unit of work in a state for as long as it lives.
struct Counted(&'static Gauge);

impl Counted {
    fn new(gauge: &'static Gauge) -> Counted {
        gauge.inc();
        Counted(gauge)
    }
}

impl Drop for Counted {
    fn drop(&mut self) {
        self.0.dec();
    }
}

/// The pool: its workers (at each level), the slice a holder keeps its worker while others wait.
pub struct SandboxPool {
    short: Arc<FairSlots>,
    long: Arc<FairSlots>,
    workers: usize,
    slice: Duration,
}

/// One unit of work: its cancellation, its deadline, and why it stopped, once it did.
struct Work {
    token: CancellationToken,
    deadline: Option<Instant>,
    budget: Duration,
    stopped: OnceLock<Interrupted>,
}

impl Work {
    fn stop(&self, why: Interrupted) -> Interrupted {
        let mut first = false;
        let why = self
            .stopped
            .get_or_init(|| {
                first = true;
                why
            })
            .clone();
        if first {
            let reason = match why {
                Interrupted::OverBudget(_) => "budget",
                Interrupted::Cancelled => "cancelled",
                Interrupted::Failed(_) => "failed",
            };
            pool_metrics()
                .stopped
                .get_or_create(&StopLabels {
                    reason: reason.into(),
                })
                .inc();
        }
        why
    }

    /// Waits for `acquire` unless the work is cancelled or its deadline passes first.
    async fn wait_for(
        &self,
        acquire: impl std::future::Future<Output = Slot>,
    ) -> Result<Slot, Interrupted> {
        let _waiting = Counted::new(&pool_metrics().waiting);
        let deadline = async {
            match self.deadline {
                Some(at) => tokio::time::sleep_until(at.into()).await,
                None => std::future::pending().await,
            }
        };
        tokio::select! {
            slot = acquire => Ok(slot),
            _ = self.token.cancelled() => Err(self.stop(Interrupted::Cancelled)),
            _ = deadline => Err(self.stop(Interrupted::OverBudget(self.budget))),
        }
    }
}

/// What the thread running a unit of work holds.
struct Held {
    work: Arc<Work>,
    /// The level's workers it holds or waits for: the short level's, then the long level's.
    slots: Arc<FairSlots>,
    long: Arc<FairSlots>,
    user: String,
    slot: Option<Slot>,
    since: Instant,
    slice: Duration,
    runtime: tokio::runtime::Handle,
    /// How long the work held a worker in the turns before this one.
    held_before: Duration,
    /// Whether its thread is in the idle class yet.
    demoted: bool,
}

thread_local! {
    static CURRENT: RefCell<Option<Held>> = const { RefCell::new(None) };
}

impl Held {
    fn check(&mut self) -> Result<(), Interrupted> {
        if let Some(why) = self.work.stopped.get() {
            return Err(why.clone());
        }
        if self.work.token.is_cancelled() {
            return Err(self.work.stop(Interrupted::Cancelled));
        }
        if self.work.deadline.is_some_and(|at| Instant::now() >= at) {
            return Err(self.work.stop(Interrupted::OverBudget(self.work.budget)));
        }
        if !self.demoted && self.held_before + self.since.elapsed() >= LONG_WORK {
            priority::demote_this_thread();
            self.demoted = true;
            self.slots = self.long.clone();
            if self.slot.take().is_some() {
                self.reacquire()?;
            }
            return Ok(());
        }
        if self.slot.is_some()
            && self
                .slots
                .should_give_way(&self.user, self.since.elapsed() >= self.slice)
        {
            self.held_before += self.since.elapsed();
            self.slot = None;
            self.reacquire()?;
        }
        Ok(())
    }

    /// Waits for a worker again, in the fair order.
    fn reacquire(&mut self) -> Result<(), Interrupted> {
        let (work, slots, user) = (self.work.clone(), self.slots.clone(), self.user.clone());
        let slot = self
            .runtime
            .block_on(async move { work.wait_for(slots.acquire_for(user)).await })?;
        self.slot = Some(slot);
        self.since = Instant::now();
        Ok(())
    }
}

/// Clears the thread's current work however the work ends (a panic too), which gives its
/// worker back.
struct ClearOnExit;

impl Drop for ClearOnExit {
    fn drop(&mut self) {
        let held = CURRENT.with(|current| current.borrow_mut().take());
        drop(held);
    }
}

/// Passes unless the current unit of work must stop; gives the worker back for a while when
/// the work has had its slice and others wait. Called before every guest call.
pub fn checkpoint() -> Result<(), Interrupted> {
    CURRENT.with(|current| match current.borrow_mut().as_mut() {
        Some(held) => held.check(),
        None => Ok(()),
    })
}

/// Runs `f` (which waits, off the CPU: on the LLM, on another task) with the current unit of
/// work's worker given back, and waits for one again afterwards.
pub fn without_worker<T>(f: impl FnOnce() -> T) -> T {
    let had = CURRENT.with(|current| {
        current
            .borrow_mut()
            .as_mut()
            .map(|held| {
                held.held_before += held.since.elapsed();
                held.slot.take().is_some()
            })
            .unwrap_or(false)
    });
    let out = f();
    if had {
        CURRENT.with(|current| {
            if let Some(held) = current.borrow_mut().as_mut() {
                // A failure is the work's stop, which its next checkpoint reports.
                let _ = held.reacquire();
            }
        });
    }
    out
}

impl SandboxPool {
    /// A pool of `workers` (at least one), each holder keeping its worker for `slice` while
    /// others wait.
    pub fn new(workers: usize, slice: Duration) -> SandboxPool {
        let workers = workers.max(1);
        SandboxPool {
            short: Arc::new(FairSlots::new(workers)),
            long: Arc::new(FairSlots::new(workers)),
            workers,
            slice,
        }
    }

    /// The cores of this machine, the default number of workers.
    pub fn default_workers() -> usize {
        std::thread::available_parallelism().map_or(2, |n| n.get())
    }

    pub fn workers(&self) -> usize {
        self.workers
    }

    /// Runs blocking `f` for the current task's user (see [`fair::as_user`]) on a worker,
    /// within `budget` of wall-clock time from now (none for jobs).
    pub async fn run<T: Send + 'static>(
        &self,
        budget: Option<Duration>,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Result<T, Interrupted> {
        self.run_for(fair::current_user(), budget, f).await
    }

    /// Runs blocking `f` for `user` on a worker, within `budget` of wall-clock time from now.
    /// Dropping the returned future stops the work at its next checkpoint; what it returns
    /// after a stop is discarded and the stop is the answer.
    pub async fn run_for<T: Send + 'static>(
        &self,
        user: impl Into<String>,
        budget: Option<Duration>,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Result<T, Interrupted> {
        let user = user.into();
        let work = Arc::new(Work {
            token: CancellationToken::new(),
            deadline: budget.map(|b| Instant::now() + b),
            budget: budget.unwrap_or_default(),
            stopped: OnceLock::new(),
        });
        // Dropped with this future (its request went away): the work stops at its next
        // checkpoint. Dropped at the end as well, when nothing checks any more.
        let _stop_when_dropped = work.token.clone().drop_guard();
        let slot = work.wait_for(self.short.acquire_for(user.clone())).await?;
        let held = Held {
            work: work.clone(),
            slots: self.short.clone(),
            long: self.long.clone(),
            user,
            slot: Some(slot),
            since: Instant::now(),
            slice: self.slice,
            runtime: tokio::runtime::Handle::current(),
            held_before: Duration::ZERO,
            demoted: false,
        };
        let span = tracing::Span::current();
        let (done, ran) = tokio::sync::oneshot::channel();
        // A thread of its own: one demoted with long work is never reused for a short one.
        std::thread::Builder::new()
            .name("sandbox".into())
            .spawn(move || {
                CURRENT.with(|current| *current.borrow_mut() = Some(held));
                let _clear = ClearOnExit;
                let _running = Counted::new(&pool_metrics().running);
                let _ = done.send(span.in_scope(f));
            })
            .map_err(|e| Interrupted::Failed(format!("could not start a sandbox thread: {e}")))?;
        match ran.await {
            // The sender went away unanswered: the work panicked.
            Err(_) => Err(Interrupted::Failed("the work panicked".into())),
            Ok(out) => match work.stopped.get() {
                Some(why) => Err(why.clone()),
                None => Ok(out),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Spins for `for_how_long`, passing checkpoints as guest calls would.
    fn spin(for_how_long: Duration) -> Result<(), Interrupted> {
        let start = Instant::now();
        while start.elapsed() < for_how_long {
            checkpoint()?;
            std::thread::sleep(Duration::from_micros(200));
        }
        Ok(())
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn a_short_request_is_not_held_behind_a_long_one_of_another_user() {
        let pool = Arc::new(SandboxPool::new(1, Duration::from_millis(2)));
        let long = {
            let pool = pool.clone();
            tokio::spawn(async move {
                pool.run_for("a", None, || spin(Duration::from_millis(800)))
                    .await
            })
        };
        tokio::time::sleep(Duration::from_millis(50)).await;
        let start = Instant::now();
        pool.run_for("b", None, || spin(Duration::from_millis(5)))
            .await
            .unwrap()
            .unwrap();
        let waited = start.elapsed();
        assert!(!long.is_finished(), "the long work is still going");
        assert!(
            waited < Duration::from_millis(400),
            "the short work waited {waited:?} behind the long one"
        );
        long.await.unwrap().unwrap().unwrap();
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn work_past_its_budget_stops_and_says_so() {
        let pool = SandboxPool::new(1, DEFAULT_SLICE);
        let calls = Arc::new(AtomicUsize::new(0));
        let counted = calls.clone();
        let out = pool
            .run_for("a", Some(Duration::from_millis(50)), move || loop {
                counted.fetch_add(1, Ordering::Relaxed);
                if checkpoint().is_err() {
                    // Whatever the work answers after its stop is not the answer.
                    return "swallowed";
                }
                std::thread::sleep(Duration::from_millis(1));
            })
            .await;
        assert_eq!(out, Err(Interrupted::OverBudget(Duration::from_millis(50))));
        assert!(calls.load(Ordering::Relaxed) > 1);
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn work_whose_caller_goes_away_stops_and_frees_its_worker() {
        let pool = Arc::new(SandboxPool::new(1, DEFAULT_SLICE));
        let ended = Arc::new(AtomicUsize::new(0));
        let flag = ended.clone();
        let abandoned = {
            let pool = pool.clone();
            tokio::spawn(async move {
                pool.run_for("a", None, move || {
                    let stopped = spin(Duration::from_secs(60));
                    flag.fetch_add(1, Ordering::SeqCst);
                    stopped
                })
                .await
            })
        };
        tokio::time::sleep(Duration::from_millis(50)).await;
        abandoned.abort();
        // The worker comes back: the next work runs at once.
        let next = tokio::time::timeout(Duration::from_secs(5), pool.run_for("b", None, || 7))
            .await
            .expect("the worker came back");
        assert_eq!(next, Ok(7));
        // The abandoned work stops at its next checkpoint (the next work may have had its turn
        // first: the abort reaches the work only once the runtime drops its future).
        let waited = std::time::Instant::now();
        while ended.load(Ordering::SeqCst) == 0 && waited.elapsed() < Duration::from_secs(5) {
            tokio::time::sleep(Duration::from_millis(5)).await;
        }
        assert_eq!(ended.load(Ordering::SeqCst), 1, "the abandoned work ended");
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn a_user_holding_every_worker_gives_one_to_a_newcomer_before_its_turn_ends() {
        // Turns of a minute: only the rule for a user two workers ahead can let b in.
        let pool = Arc::new(SandboxPool::new(2, Duration::from_secs(60)));
        let long: Vec<_> = (0..2)
            .map(|_| {
                let pool = pool.clone();
                tokio::spawn(async move {
                    pool.run_for("a", None, || spin(Duration::from_millis(1500)))
                        .await
                })
            })
            .collect();
        tokio::time::sleep(Duration::from_millis(50)).await;
        let start = Instant::now();
        pool.run_for("b", None, || spin(Duration::from_millis(5)))
            .await
            .unwrap()
            .unwrap();
        let waited = start.elapsed();
        assert!(
            waited < Duration::from_millis(500),
            "b waited {waited:?} for one of a's two workers"
        );
        for task in long {
            task.await.unwrap().unwrap().unwrap();
        }
    }

    /// Whether the calling thread is in the idle class.
    fn idle_class() -> bool {
        // SAFETY: sched_getscheduler reads the calling thread's policy, no memory effects.
        unsafe { libc::sched_getscheduler(0) == libc::SCHED_IDLE }
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn short_work_keeps_the_request_threads_priority_and_long_work_gives_way() {
        let pool = SandboxPool::new(1, DEFAULT_SLICE);
        let short = pool.run_for("a", None, || {
            spin(Duration::from_millis(2)).unwrap();
            idle_class()
        });
        assert_eq!(
            short.await,
            Ok(false),
            "a short request runs at the requests' priority"
        );
        let long = pool.run_for("a", None, || {
            spin(LONG_WORK * 2).unwrap();
            idle_class()
        });
        assert_eq!(long.await, Ok(true), "long work moves to the idle class");
        assert!(!idle_class(), "the caller's thread keeps its priority");
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn no_more_than_the_workers_run_at_once() {
        let pool = Arc::new(SandboxPool::new(2, DEFAULT_SLICE));
        let (now, most) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
        let tasks: Vec<_> = (0..6)
            .map(|i| {
                let (pool, now, most) = (pool.clone(), now.clone(), most.clone());
                tokio::spawn(async move {
                    pool.run_for(format!("u{}", i % 3), None, move || {
                        let running = now.fetch_add(1, Ordering::SeqCst) + 1;
                        most.fetch_max(running, Ordering::SeqCst);
                        std::thread::sleep(Duration::from_millis(20));
                        now.fetch_sub(1, Ordering::SeqCst);
                    })
                    .await
                })
            })
            .collect();
        for task in tasks {
            task.await.unwrap().unwrap();
        }
        assert_eq!(most.load(Ordering::SeqCst), 2);
    }
}
