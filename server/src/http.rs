//! The HTTP edge (axum): for now the health check and the service's start-up; the REST API
//! under `/v1` grows here.

use std::net::SocketAddr;
use std::sync::Arc;

use axum::{routing::get, Json, Router};
use serde_json::json;

use crate::config::Config;
use crate::programs::Programs;

/// What every handler shares.
#[derive(Clone)]
pub struct AppState {
    pub config: Config,
    pub programs: Arc<Programs>,
}

/// The routes, without a socket (tests call it directly).
pub fn router(state: AppState) -> Router {
    Router::new()
        .route("/healthz", get(healthz))
        .with_state(state)
}

async fn healthz() -> Json<serde_json::Value> {
    Json(json!({"status": "ok"}))
}

/// A bound, not yet serving, application: `main` and the tests both use it.
pub struct Application {
    listener: tokio::net::TcpListener,
    state: AppState,
}

impl Application {
    /// Binds `addr` (port 0 picks a free port).
    pub async fn build(config: Config, addr: &str) -> anyhow::Result<Application> {
        std::fs::create_dir_all(&config.data_dir)?;
        let programs = Arc::new(Programs::new(&config)?);
        let listener = tokio::net::TcpListener::bind(addr).await?;
        Ok(Application {
            listener,
            state: AppState { config, programs },
        })
    }

    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.listener.local_addr()
    }

    /// Serves until ctrl-c or SIGTERM, letting in-flight requests finish.
    pub async fn run(self) -> anyhow::Result<()> {
        let app = router(self.state);
        axum::serve(self.listener, app)
            .with_graceful_shutdown(shutdown_signal())
            .await?;
        Ok(())
    }
}

async fn shutdown_signal() {
    let ctrl_c = tokio::signal::ctrl_c();
    let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        .expect("SIGTERM handler");
    tokio::select! {
        _ = ctrl_c => {},
        _ = term.recv() => {},
    }
}
