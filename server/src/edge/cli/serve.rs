//! `pomdp-coder serve`: the HTTP service.

use clap::Args;

use super::{runtime, Caps, DataDir, ServiceLimits};
use crate::edge::config::{Rate, Rates, Secret};
use crate::edge::telemetry::init_tracing;
use std::time::Duration;

/// Start the HTTP service.
#[derive(Args)]
pub struct ServeArgs {
    /// Address to listen on.
    #[arg(long, env = "POMDP_CODER_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: String,
    #[command(flatten)]
    pub dir: DataDir,
    /// Single-user mode for a laptop: requests without a token act as the user `local`
    /// (refused unless the address is loopback).
    #[arg(long, env = "POMDP_CODER_LOCAL")]
    pub local: bool,
    /// Largest request body, in bytes.
    #[arg(long, env = "POMDP_CODER_MAX_BODY_BYTES", default_value_t = ServiceLimits::default().max_body_bytes)]
    pub max_body_bytes: usize,
    /// Open sessions allowed per user.
    #[arg(long, env = "POMDP_CODER_MAX_SESSIONS", default_value_t = ServiceLimits::default().caps.sessions)]
    pub max_sessions: usize,
    /// Learning runs queued or running per user.
    #[arg(long, env = "POMDP_CODER_MAX_RUNS", default_value_t = ServiceLimits::default().caps.runs)]
    pub max_runs: usize,
    /// Experiments queued or running per user.
    #[arg(long, env = "POMDP_CODER_MAX_EXPERIMENTS", default_value_t = ServiceLimits::default().caps.experiments)]
    pub max_experiments: usize,
    /// Domains one user may register.
    #[arg(long, env = "POMDP_CODER_MAX_DOMAINS", default_value_t = ServiceLimits::default().caps.domains)]
    pub max_domains: usize,
    /// Reads (`GET`s) per second per user: `N` (bursts of 2N) or `N/BURST`.
    #[arg(long, env = "POMDP_CODER_RATE_READ", default_value_t = Rates::default().read)]
    pub rate_read: Rate,
    /// Session creates, plans and steps per second per user.
    #[arg(long, env = "POMDP_CODER_RATE_SESSIONS", default_value_t = Rates::default().sessions)]
    pub rate_sessions: Rate,
    /// Requests that run untrusted code at once (programs, distributions, evidence, domain
    /// registrations, datasets) per second per user.
    #[arg(long, env = "POMDP_CODER_RATE_SANDBOX", default_value_t = Rates::default().sandbox)]
    pub rate_sandbox: Rate,
    /// Every other write per second per user.
    #[arg(long, env = "POMDP_CODER_RATE_WRITE", default_value_t = Rates::default().write)]
    pub rate_write: Rate,
    /// Refused: the rate is per route class now (`--rate-read`, `--rate-sessions`,
    /// `--rate-sandbox`, `--rate-write`).
    #[arg(long, hide = true)]
    pub rate: Option<String>,
    /// Refused, as `--rate`.
    #[arg(long, hide = true)]
    pub rate_burst: Option<String>,
    /// Seconds of wall-clock time one request's sandbox work may take (waiting for a worker
    /// included); past it the request answers 422 `budget_exceeded` and stores nothing.
    #[arg(long, env = "POMDP_CODER_REQUEST_BUDGET", default_value_t = ServiceLimits::default().request_budget.as_secs())]
    pub request_budget: u64,
    /// Seconds any request but an event stream may take, its body included.
    #[arg(long, env = "POMDP_CODER_REQUEST_TIMEOUT", default_value_t = ServiceLimits::default().request_timeout.as_secs())]
    pub request_timeout: u64,
    /// Seconds a client has to send a request's headers.
    #[arg(long, env = "POMDP_CODER_HEADER_TIMEOUT", default_value_t = ServiceLimits::default().header_read_timeout.as_secs())]
    pub header_timeout: u64,
    /// Connections served at once.
    #[arg(long, env = "POMDP_CODER_MAX_CONNECTIONS", default_value_t = ServiceLimits::default().max_connections)]
    pub max_connections: usize,
    /// Event streams one user may hold open at once.
    #[arg(long, env = "POMDP_CODER_MAX_STREAMS", default_value_t = ServiceLimits::default().max_streams_per_user)]
    pub max_streams: usize,
    /// Workers of the sandbox pool every guest call runs on (default: the cores).
    #[arg(long, env = "POMDP_CODER_SANDBOX_WORKERS")]
    pub sandbox_workers: Option<usize>,
    /// A token `/metrics` requires (`Authorization: Bearer <token>`); without one it is open.
    #[arg(long, env = "POMDP_CODER_METRICS_TOKEN", hide_env_values = true)]
    pub metrics_token: Option<String>,
    /// MiB the live sessions kept in memory may hold (least recently used dropped past it).
    #[arg(long, env = "POMDP_CODER_SESSION_CACHE_MIB", default_value_t = ServiceLimits::default().session_cache_bytes >> 20)]
    pub session_cache_mib: usize,
    /// On a PostgreSQL database, only answer requests: play no experiment's cells here (start
    /// `pomdp-coder worker` processes for them).
    #[arg(long, env = "POMDP_CODER_NO_WORK")]
    pub no_work: bool,
}

/// Runs `serve`.
pub fn run(args: ServeArgs) -> anyhow::Result<()> {
    let ServeArgs {
        addr,
        dir,
        local,
        max_body_bytes,
        max_sessions,
        max_runs,
        max_experiments,
        max_domains,
        rate_read,
        rate_sessions,
        rate_sandbox,
        rate_write,
        rate,
        rate_burst,
        request_budget,
        request_timeout,
        header_timeout,
        max_connections,
        max_streams,
        sandbox_workers,
        metrics_token,
        session_cache_mib,
        no_work,
    } = args;
    if rate.is_some() || rate_burst.is_some() {
        anyhow::bail!(
            "--rate and --rate-burst are gone: rates are per user and route class now, \
             --rate-read, --rate-sessions, --rate-sandbox and --rate-write, each N or N/BURST"
        );
    }
    init_tracing();
    let mut config = dir.config();
    if let Some(workers) = sandbox_workers {
        anyhow::ensure!(workers > 0, "--sandbox-workers must be at least 1");
        config.limits.sandbox_workers = workers;
    }
    let seconds = |name: &str, s: u64| -> anyhow::Result<Duration> {
        anyhow::ensure!(s > 0, "--{name} must be at least 1 second");
        Ok(Duration::from_secs(s))
    };
    config.service = ServiceLimits {
        max_body_bytes,
        caps: Caps {
            sessions: max_sessions,
            runs: max_runs,
            experiments: max_experiments,
            domains: max_domains,
        },
        rates: Rates {
            read: rate_read,
            sessions: rate_sessions,
            sandbox: rate_sandbox,
            write: rate_write,
        },
        session_cache_bytes: session_cache_mib << 20,
        request_budget: seconds("request-budget", request_budget)?,
        request_timeout: seconds("request-timeout", request_timeout)?,
        header_read_timeout: seconds("header-timeout", header_timeout)?,
        max_connections: max_connections.max(1),
        max_streams_per_user: max_streams.max(1),
        metrics_token: metrics_token.filter(|t| !t.is_empty()).map(Secret),
        ..ServiceLimits::default()
    };
    runtime()?.block_on(async {
        let options = crate::edge::http::Options {
            local,
            no_work,
            ..Default::default()
        };
        let app = crate::edge::http::Application::build(config, &addr, options).await?;
        let bound = app.local_addr()?;
        if app.is_local() {
            tracing::warn!(addr = %bound, "local mode: requests without a token act as the user `local`");
        }
        tracing::info!(addr = %bound, "pomdp-coder listening");
        // The tests and scripts read this line to find the port.
        println!("listening on http://{bound}");
        app.run().await
    })
}
