//! Logs and metrics. Logs go to stderr through `tracing` (text, or JSON lines when
//! `POMDP_CODER_LOG_FORMAT=json`); metrics are Prometheus counters and histograms in one process
//! registry, served as text at `/metrics`: the HTTP edge's own (requests by route, method and
//! status, and their latency) beside those each layer counts where it works (builds in
//! `guest::builder`, LLM tokens in `llm::client`, sessions and learning runs in `app::metrics`),
//! registered here. Nothing here ever records an LLM key or a token.

use std::sync::OnceLock;

use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::{exponential_buckets, Histogram};
use prometheus_client::registry::Registry;

/// Starts logging to stderr; `RUST_LOG` filters (default `info`).
pub fn init_tracing() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    let json =
        std::env::var("POMDP_CODER_LOG_FORMAT").is_ok_and(|f| f.eq_ignore_ascii_case("json"));
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr);
    let _ = if json {
        builder.json().flatten_event(true).try_init()
    } else {
        builder.try_init()
    };
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct RequestLabels {
    pub route: String,
    pub method: String,
    pub status: u16,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct RouteLabels {
    pub route: String,
}

fn seconds() -> Histogram {
    // 100 µs to about 3 minutes.
    Histogram::new(exponential_buckets(1e-4, 2.0, 21))
}

/// The process's metrics registry, with the HTTP edge's own metrics.
pub struct Metrics {
    registry: Registry,
    pub requests: Family<RequestLabels, Counter>,
    pub request_seconds: Family<RouteLabels, Histogram, fn() -> Histogram>,
    /// Connections open now.
    pub connections: Gauge,
    /// Event streams open now.
    pub event_streams: Gauge,
}

impl Metrics {
    /// The registry with every layer's metrics, in the order `/metrics` lists them.
    fn new() -> Metrics {
        let mut registry = Registry::with_prefix("pomdp_coder");
        let requests = Family::<RequestLabels, Counter>::default();
        registry.register(
            "http_requests",
            "HTTP requests by route, method and status",
            requests.clone(),
        );
        let request_seconds =
            Family::<RouteLabels, Histogram, fn() -> Histogram>::new_with_constructor(seconds);
        registry.register(
            "http_request_seconds",
            "HTTP request latency by route",
            request_seconds.clone(),
        );
        register_builds(&mut registry);
        register_app(&mut registry);
        register_llm(&mut registry);
        let connections = Gauge::default();
        registry.register(
            "http_connections",
            "HTTP connections open now",
            connections.clone(),
        );
        let event_streams = Gauge::default();
        registry.register(
            "event_streams",
            "Server-sent event streams open now",
            event_streams.clone(),
        );
        register_pool(&mut registry);
        Metrics {
            registry,
            requests,
            request_seconds,
            connections,
            event_streams,
        }
    }

    /// The Prometheus text exposition.
    pub fn encode(&self) -> String {
        let mut out = String::new();
        prometheus_client::encoding::text::encode(&mut out, &self.registry)
            .expect("metrics encode");
        out
    }
}

/// The guest builder's metrics: builds by outcome and their latency.
fn register_builds(registry: &mut Registry) {
    let builds = crate::guest::builder::build_metrics();
    registry.register(
        "compiles",
        "Program builds by outcome (cached builds included)",
        builds.builds.clone(),
    );
    registry.register(
        "compile_seconds",
        "Program build latency (cache hits included)",
        builds.seconds.clone(),
    );
}

/// The use cases' metrics: sandboxed session work, live sessions and their shared answers,
/// learning runs, and the work items' leases and states.
fn register_app(registry: &mut Registry) {
    let app = crate::app::metrics::metrics();
    registry.register(
        "session_operation_seconds",
        "Sandboxed session work (create, restore, plan, step, show, belief) by operation",
        app.session_operations.clone(),
    );
    registry.register(
        "live_sessions",
        "Sessions instantiated in memory",
        app.live_sessions.clone(),
    );
    registry.register(
        "shared_answer_bytes",
        "Estimated bytes of the exact model answers that live sessions' model sets share",
        app.shared_answer_bytes.clone(),
    );
    registry.register(
        "running_learning_runs",
        "Learning runs being driven by this process",
        app.running_learning_runs.clone(),
    );
    for (name, help, gauge) in [
        (
            "work_lease_renewals",
            "Work-item leases renewed by heartbeats (every process's, on a shared database)",
            &app.work_renewals,
        ),
        (
            "work_reclaimed",
            "Work-item claims after an item's first (a lease ran out, or it was queued again)",
            &app.work_reclaimed,
        ),
        (
            "work_lapsed_leases",
            "Work-item leases that ran out (a worker died or stalled)",
            &app.work_lapsed,
        ),
        (
            "work_refused_writes",
            "Writes of superseded work-item attempts refused",
            &app.work_refused,
        ),
    ] {
        registry.register(name, help, gauge.clone());
    }
    registry.register(
        "work_items",
        "Work items of every experiment by state (on a shared database)",
        app.work_items.clone(),
    );
    registry.register(
        "work_items_held",
        "Work items running, by the worker that holds their lease",
        app.work_held.clone(),
    );
}

/// The LLM client's metrics: tokens by direction and requests in flight.
fn register_llm(registry: &mut Registry) {
    registry.register(
        "llm_tokens",
        "LLM tokens used, by direction (prompt, completion)",
        crate::llm::client::token_counter().clone(),
    );
    registry.register(
        "llm_requests_in_flight",
        "LLM requests out now, each holding one of the LLM_MAX_CONCURRENT slots",
        crate::llm::client::in_flight_gauge().clone(),
    );
}

/// The sandbox pool's metrics: units of work running, waiting and stopped.
fn register_pool(registry: &mut Registry) {
    let pool = crate::guest::pool::pool_metrics();
    registry.register(
        "sandbox_work_running",
        "Units of sandbox work started on the pool and not ended (some may be waiting for their next turn)",
        pool.running.clone(),
    );
    registry.register(
        "sandbox_work_waiting",
        "Units of sandbox work waiting for a worker",
        pool.waiting.clone(),
    );
    registry.register(
        "sandbox_work_stopped",
        "Units of sandbox work stopped before their end, by reason (budget, cancelled)",
        pool.stopped.clone(),
    );
}

/// The process's metrics registry.
pub fn metrics() -> &'static Metrics {
    static METRICS: OnceLock<Metrics> = OnceLock::new();
    METRICS.get_or_init(Metrics::new)
}
