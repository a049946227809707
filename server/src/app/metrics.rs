//! What the use cases count for `/metrics`: session operations and the sessions live in memory,
//! learning runs being driven, the bytes of exact answers the sessions share. The telemetry edge
//! registers these with the process's registry.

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

    /// Records a session operation's duration.
    pub fn session_operation(&self, operation: &str, elapsed: Duration) {
        self.session_operations
            .get_or_create(&OperationLabels {
                operation: operation.to_string(),
            })
            .observe(elapsed.as_secs_f64());
    }
}
