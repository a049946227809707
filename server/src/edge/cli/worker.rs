//! `pomdp-coder worker`: a process that plays queued experiment cells from a shared PostgreSQL
//! database, beside the servers, on any machine that reaches it (`app::experiments::work`).
//!
//! It migrates nothing (a server does) and refuses a database at another migration, and it
//! refuses SQLite: a worker beside one server on one file would only compete with it. Ctrl-c or
//! SIGTERM stops it: the cells it plays stop at their next episode and go back to the queue.

use anyhow::anyhow;
use clap::Args;
use tokio_util::sync::CancellationToken;

use super::DataDir;
use crate::app::domains::SharedDomains;
use crate::app::experiments::default_jobs;
use crate::app::experiments::work::{default_worker_name, work, work_until_stopped, WorkSettings};
use crate::edge::telemetry::init_tracing;
use crate::store::Store;

/// `pomdp-coder worker`.
#[derive(Args)]
pub struct WorkerArgs {
    #[command(flatten)]
    dir: DataDir,
    /// Cells played at once (default: the machine's cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// The name its claims carry (default: host:pid).
    #[arg(long, env = "POMDP_CODER_WORKER_NAME")]
    name: Option<String>,
    /// Seconds a claim is leased for; a heartbeat renews it every third of that.
    #[arg(long, default_value_t = WorkSettings::default().lease_seconds)]
    lease_seconds: u64,
    /// Leases that may run out on one cell (its worker died or stalled) before it is failed.
    #[arg(long, default_value_t = WorkSettings::default().max_deaths)]
    max_deaths: i64,
    /// Milliseconds between looks for work when there was none.
    #[arg(long, default_value_t = 1000)]
    poll_ms: u64,
    /// Exit once no item of any experiment or run is queued or running, here or elsewhere (a
    /// batch worker).
    #[arg(long)]
    until_idle: bool,
}

/// Runs `worker`.
pub fn run(args: WorkerArgs) -> anyhow::Result<()> {
    init_tracing();
    let config = args.dir.config();
    let Some(url) = config.database_url.clone() else {
        return Err(anyhow!(
            "a worker plays cells from a shared PostgreSQL database: pass --database \
             postgres://user:password@host:port/name (or POMDP_CODER_DATABASE_URL); on the data \
             folder's SQLite file the server plays its experiments itself"
        ));
    };
    if !(url.starts_with("postgres://") || url.starts_with("postgresql://")) {
        return Err(anyhow!(
            "a worker needs a PostgreSQL database (postgres://…), not {}; on SQLite the server \
             plays its experiments itself",
            crate::store::redacted(&url)
        ));
    }
    super::runtime()?.block_on(async {
        let store = Store::open_postgres_migrated(&url, 8).await?;
        let experiments = super::experiment::experiments(&config, store)?;
        let settings = WorkSettings {
            worker: args.name.clone().unwrap_or_else(default_worker_name),
            jobs: args.jobs.unwrap_or_else(default_jobs).max(1),
            lease_seconds: args.lease_seconds.max(1),
            max_deaths: args.max_deaths.max(1),
            poll: std::time::Duration::from_millis(args.poll_ms.max(10)),
            in_drive: false,
        };
        experiments.set_work_settings(settings.clone());
        // The domains users registered through any server, written here as they come.
        let domains = std::sync::Arc::new(SharedDomains::new(
            experiments.store().clone(),
            experiments.registry().clone(),
            experiments.programs().clone(),
        ));
        domains.follow().await?;
        tracing::info!(
            worker = %settings.worker,
            jobs = settings.jobs,
            lease_seconds = settings.lease_seconds,
            database = %crate::store::redacted(&url),
            "worker started"
        );
        let stop = CancellationToken::new();
        {
            let stop = stop.clone();
            tokio::spawn(async move {
                crate::edge::http::shutdown_signal().await;
                stop.cancel();
            });
        }
        if args.until_idle {
            // Every experiment's items, until none is left to claim.
            work_until_idle(&experiments, &settings, stop).await
        } else {
            work_until_stopped(&experiments, &settings, stop).await;
            Ok(())
        }
    })
}

/// Works until a look finds no item queued or running anywhere.
async fn work_until_idle(
    experiments: &crate::app::experiments::Experiments,
    settings: &WorkSettings,
    stop: CancellationToken,
) -> anyhow::Result<()> {
    let idle = CancellationToken::new();
    let watcher = {
        let (idle, stop) = (idle.clone(), stop.clone());
        let store = experiments.store().clone();
        tokio::spawn(async move {
            loop {
                tokio::select! {
                    _ = stop.cancelled() => break,
                    _ = tokio::time::sleep(std::time::Duration::from_millis(200)) => {}
                }
                match store.work_totals().await {
                    Ok(t)
                        if !t
                            .by_state
                            .iter()
                            .any(|(s, n)| (s == "queued" || s == "running") && *n > 0) =>
                    {
                        break
                    }
                    _ => {}
                }
            }
            idle.cancel();
        })
    };
    let result = work(experiments, settings, None, idle.clone()).await;
    watcher.abort();
    Ok(result?)
}
