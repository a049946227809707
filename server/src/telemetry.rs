//! Logs and metrics. Logs go to stderr through `tracing` (text, or JSON lines when
//! `POMDP_CODER_LOG_FORMAT=json`); metrics are Prometheus counters and histograms in one process
//! registry, served as text at `/metrics`. Nothing here ever records an LLM key or a token.

use std::sync::OnceLock;
use std::time::Duration;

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

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct OutcomeLabels {
    pub outcome: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct OperationLabels {
    pub operation: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct TokenLabels {
    pub direction: String,
}

fn seconds() -> Histogram {
    // 100 µs to ~3 min.
    Histogram::new(exponential_buckets(0.0001, 2.0, 21))
}

/// The process's metrics.
pub struct Metrics {
    registry: Registry,
    pub requests: Family<RequestLabels, Counter>,
    pub request_seconds: Family<RouteLabels, Histogram, fn() -> Histogram>,
    pub compiles: Family<OutcomeLabels, Counter>,
    pub compile_seconds: Histogram,
    pub session_operations: Family<OperationLabels, Histogram, fn() -> Histogram>,
    pub live_sessions: Gauge,
    /// Set when `/metrics` is read (from `Sessions::shared_answer_bytes`).
    pub shared_answer_bytes: Gauge,
    pub running_learning_runs: Gauge,
    pub llm_tokens: Family<TokenLabels, Counter>,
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

impl Metrics {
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
        let compiles = Family::<OutcomeLabels, Counter>::default();
        registry.register(
            "compiles",
            "Program builds by outcome (cached builds included)",
            compiles.clone(),
        );
        let compile_seconds = seconds();
        registry.register(
            "compile_seconds",
            "Program build latency (cache hits included)",
            compile_seconds.clone(),
        );
        let session_operations =
            Family::<OperationLabels, Histogram, fn() -> Histogram>::new_with_constructor(seconds);
        registry.register(
            "session_operation_seconds",
            "Sandboxed session work (create, restore, plan, step, show, belief) by operation",
            session_operations.clone(),
        );
        let live_sessions = Gauge::default();
        registry.register(
            "live_sessions",
            "Sessions instantiated in memory",
            live_sessions.clone(),
        );
        let shared_answer_bytes = Gauge::default();
        registry.register(
            "shared_answer_bytes",
            "Estimated bytes of the exact model answers that live sessions' model sets share",
            shared_answer_bytes.clone(),
        );
        let running_learning_runs = Gauge::default();
        registry.register(
            "running_learning_runs",
            "Learning runs being driven by this process",
            running_learning_runs.clone(),
        );
        let llm_tokens = Family::<TokenLabels, Counter>::default();
        registry.register(
            "llm_tokens",
            "LLM tokens used, by direction (prompt, completion)",
            llm_tokens.clone(),
        );
        Metrics {
            registry,
            requests,
            request_seconds,
            compiles,
            compile_seconds,
            session_operations,
            live_sessions,
            shared_answer_bytes,
            running_learning_runs,
            llm_tokens,
        }
    }

    /// The Prometheus text exposition.
    pub fn encode(&self) -> String {
        let mut out = String::new();
        prometheus_client::encoding::text::encode(&mut out, &self.registry)
            .expect("metrics encode");
        out
    }

    /// Counts a live session for as long as the returned value lives.
    pub fn live_session(&self) -> Counted {
        Counted::new(&self.live_sessions)
    }

    /// Counts a learning run being driven for as long as the returned value lives.
    pub fn running_learning_run(&self) -> Counted {
        Counted::new(&self.running_learning_runs)
    }

    /// Counts the tokens an LLM answer reports having used.
    pub fn llm_tokens(&self, prompt: Option<i64>, completion: Option<i64>) {
        for (direction, tokens) in [("prompt", prompt), ("completion", completion)] {
            if let Some(tokens) = tokens.filter(|t| *t > 0) {
                self.llm_tokens
                    .get_or_create(&TokenLabels {
                        direction: direction.to_string(),
                    })
                    .inc_by(tokens as u64);
            }
        }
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

/// The process's metrics registry.
pub fn metrics() -> &'static Metrics {
    static METRICS: OnceLock<Metrics> = OnceLock::new();
    METRICS.get_or_init(Metrics::new)
}
