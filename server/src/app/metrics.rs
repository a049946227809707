//! What the use cases count for `/metrics`: session operations and the sessions live in memory,
//! learning runs being driven, the bytes of exact answers the sessions share, and on a shared
//! database the work items of every process (read from the store when `/metrics` is read). The
//! telemetry edge registers these with the process's registry.

use std::sync::OnceLock;
use std::time::Duration;

use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::{exponential_buckets, Histogram};

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct OperationLabels {
    pub operation: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct StateLabels {
    pub state: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct WorkerLabels {
    pub worker: String,
}

/// The use cases' metrics.
pub struct AppMetrics {
    /// Sandboxed session work (create, restore, plan, step, show, belief) by operation.
    pub session_operations: Family<OperationLabels, Histogram, fn() -> Histogram>,
    /// Sessions instantiated in memory.
    pub live_sessions: Gauge,
    /// Estimated bytes of the exact model answers that live sessions' model sets share (set when
    /// `/metrics` is read).
    pub shared_answer_bytes: Gauge,
    /// Learning runs being driven by this process.
    pub running_learning_runs: Gauge,
    /// Work items of every experiment by state (a shared database's; every process's).
    pub work_items: Family<StateLabels, Gauge>,
    /// Work items running, by the worker holding their lease.
    pub work_held: Family<WorkerLabels, Gauge>,
    /// Leases renewed by heartbeats, over every item.
    pub work_renewals: Gauge,
    /// Claims after an item's first (its lease ran out, or it was queued again).
    pub work_reclaimed: Gauge,
    /// Leases that ran out (a worker died or stalled).
    pub work_lapsed: Gauge,
    /// Writes of superseded attempts refused.
    pub work_refused: Gauge,
}

fn seconds() -> Histogram {
    // 100 µs to about 3 minutes.
    Histogram::new(exponential_buckets(1e-4, 2.0, 21))
}

/// This process's use-case metrics.
pub fn metrics() -> &'static AppMetrics {
    static METRICS: OnceLock<AppMetrics> = OnceLock::new();
    METRICS.get_or_init(|| AppMetrics {
        session_operations: Family::new_with_constructor(seconds),
        live_sessions: Gauge::default(),
        shared_answer_bytes: Gauge::default(),
        running_learning_runs: Gauge::default(),
        work_items: Family::default(),
        work_held: Family::default(),
        work_renewals: Gauge::default(),
        work_reclaimed: Gauge::default(),
        work_lapsed: Gauge::default(),
        work_refused: Gauge::default(),
    })
}

/// One of the things a gauge counts: the gauge goes up when this is made and down when it is
/// dropped, on every path (an error, an eviction, a panic's unwinding).
#[derive(Debug)]
pub struct Counted(Gauge);

impl Counted {
    fn new(gauge: &Gauge) -> Counted {
        gauge.inc();
        Counted(gauge.clone())
    }
}

impl Drop for Counted {
    fn drop(&mut self) {
        self.0.dec();
    }
}

impl AppMetrics {
    /// Counts a live session for as long as the returned value lives.
    pub fn live_session(&self) -> Counted {
        Counted::new(&self.live_sessions)
    }

    /// Counts a learning run being driven for as long as the returned value lives.
    pub fn running_learning_run(&self) -> Counted {
        Counted::new(&self.running_learning_runs)
    }

    /// Shows the work of every process as `totals` counts it.
    pub fn show_work(&self, totals: &crate::store::work::WorkTotals) {
        self.work_items.clear();
        for (state, n) in &totals.by_state {
            self.work_items
                .get_or_create(&StateLabels {
                    state: state.clone(),
                })
                .set(*n);
        }
        self.work_held.clear();
        for (worker, n) in &totals.held {
            self.work_held
                .get_or_create(&WorkerLabels {
                    worker: worker.clone(),
                })
                .set(*n);
        }
        self.work_renewals.set(totals.renewals);
        self.work_reclaimed.set(totals.reclaimed);
        self.work_lapsed.set(totals.deaths);
        self.work_refused.set(totals.refused);
    }

    /// Records a session operation's duration.
    pub fn session_operation(&self, operation: &str, elapsed: Duration) {
        self.session_operations
            .get_or_create(&OperationLabels {
                operation: operation.to_string(),
            })
            .observe(elapsed.as_secs_f64());
    }
}
