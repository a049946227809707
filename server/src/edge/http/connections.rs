//! Serving HTTP/1.1 connections with the hygiene a shared server needs, which `axum::serve`
//! does not offer: a deadline on reading each request's headers (a client that trickles them
//! is cut off), a cap on the connections served at once (more wait in the listener's backlog
//! until one closes), and a graceful shutdown that stops accepting, lets the requests in flight
//! finish (event streams end by themselves at shutdown, see `events`) and closes what is left
//! after a grace period.
//!
//! A request whose client goes away is dropped by hyper with its connection, which drops the
//! handler's future and so stops its sandbox work (`guest::pool`).

use std::future::Future;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use tokio::net::TcpListener;
use tokio::sync::Semaphore;
use tokio_util::sync::CancellationToken;

/// How connections are served.
#[derive(Clone, Copy, Debug)]
pub struct ConnectionSettings {
    /// Time a client has to send a request's headers.
    pub header_read_timeout: Duration,
    /// Connections served at once.
    pub max_connections: usize,
    /// How long requests in flight are given to finish at shutdown.
    pub grace: Duration,
}

/// Serves `app` on `listener` until `shutdown` resolves, then shuts down gracefully.
pub async fn serve(
    listener: TcpListener,
    app: Router,
    settings: ConnectionSettings,
    shutdown: impl Future<Output = ()>,
) -> std::io::Result<()> {
    let slots = Arc::new(Semaphore::new(settings.max_connections.max(1)));
    let closing = CancellationToken::new();
    // One clone per open connection: the count of clones is the connections still open.
    let open = Arc::new(());
    let mut http = hyper::server::conn::http1::Builder::new();
    http.timer(TokioTimer::new())
        .header_read_timeout(settings.header_read_timeout);
    let metrics = crate::edge::telemetry::metrics();
    tokio::pin!(shutdown);
    loop {
        let slot = tokio::select! {
            slot = slots.clone().acquire_owned() => slot.expect("the semaphore is never closed"),
            _ = &mut shutdown => break,
        };
        let stream = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok((stream, _)) => stream,
                Err(e) => {
                    // Out of file descriptors, say: wait a moment rather than spin.
                    tracing::warn!(error = %e, "a connection was not accepted");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
            _ = &mut shutdown => break,
        };
        let _ = stream.set_nodelay(true);
        let service = TowerToHyperService::new(app.clone());
        let connection = http.serve_connection(TokioIo::new(stream), service);
        let (closing, open) = (closing.clone(), open.clone());
        metrics.connections.inc();
        tokio::spawn(async move {
            let mut connection = std::pin::pin!(connection);
            tokio::select! {
                _ = connection.as_mut() => {}
                _ = closing.cancelled() => {
                    // Finish the request in flight, take no more.
                    connection.as_mut().graceful_shutdown();
                    let _ = connection.await;
                }
            }
            metrics.connections.dec();
            drop((slot, open));
        });
    }
    drop(listener);
    closing.cancel();
    let ended = async {
        while Arc::strong_count(&open) > 1 {
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    };
    if tokio::time::timeout(settings.grace, ended).await.is_err() {
        tracing::warn!(
            open = Arc::strong_count(&open) - 1,
            "connections still open after the grace period are closed"
        );
    }
    Ok(())
}
