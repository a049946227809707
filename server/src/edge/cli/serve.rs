//! `pomdp-coder serve`: the HTTP service.

use clap::Args;

use super::*;
use crate::edge::telemetry::init_tracing;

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
    /// Requests per second per user (sustained).
    #[arg(long, env = "POMDP_CODER_RATE", default_value_t = ServiceLimits::default().rate_per_second)]
    pub rate: u32,
    /// Requests per user allowed in a burst.
    #[arg(long, env = "POMDP_CODER_RATE_BURST", default_value_t = ServiceLimits::default().rate_burst)]
    pub rate_burst: u32,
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
        rate,
        rate_burst,
        session_cache_mib,
        no_work,
    } = args;
    init_tracing();
    let mut config = dir.config();
    config.service = ServiceLimits {
        max_body_bytes,
        caps: Caps {
            sessions: max_sessions,
            runs: max_runs,
            experiments: max_experiments,
        },
        rate_per_second: rate,
        rate_burst,
        session_cache_bytes: session_cache_mib << 20,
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
