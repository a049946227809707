//! Events across processes: on a shared database the process that drives a job is not always
//! the one a client streams its events from, so every event a use case sends to its own
//! broadcast channel is also published on the database (PostgreSQL's `NOTIFY`, in order, from
//! one task), and each server listens and passes on the events other processes published
//! (`LISTEN`). Each publisher names itself (`origin`), so nothing comes back to where it
//! started. On SQLite one process drives everything and nothing is relayed. An event too long
//! for a notification (8000 bytes) stays in its process, and a listener that reconnects misses
//! what was published meanwhile: a stream's first event, the job's status, is read from the
//! store, so a client that reconnects sees where the job is.

use std::sync::OnceLock;

use futures_util::StreamExt;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use tokio::sync::{broadcast, mpsc};

use crate::store::Store;

/// The largest payload a notification carries.
const MAX_PAYLOAD: usize = 7900;

/// One use case's events, relayed on one channel.
pub struct Relay {
    store: Store,
    channel: &'static str,
    /// Who publishes here: one per use-case instance (two servers in one test process relay to
    /// each other).
    origin: String,
    out: OnceLock<mpsc::UnboundedSender<String>>,
}

/// A relayed event as published: `{"origin", "event"}`.
#[derive(Deserialize)]
struct Envelope<E> {
    origin: String,
    event: E,
}

impl Relay {
    pub fn new(store: Store, channel: &'static str) -> Relay {
        Relay {
            store,
            channel,
            origin: crate::store::new_id(),
            out: OnceLock::new(),
        }
    }

    /// Publishes `event` for the other processes (on a shared database; in order).
    pub fn publish<E: Serialize>(&self, event: &E) {
        if self.store.postgres_url().is_none() {
            return;
        }
        let payload = serde_json::json!({"origin": self.origin, "event": event}).to_string();
        if payload.len() > MAX_PAYLOAD {
            tracing::debug!(
                channel = self.channel,
                "an event too long to relay stays here"
            );
            return;
        }
        let out = self.out.get_or_init(|| {
            let (tx, mut rx) = mpsc::unbounded_channel::<String>();
            let (store, channel) = (self.store.clone(), self.channel);
            tokio::spawn(async move {
                while let Some(payload) = rx.recv().await {
                    if let Err(e) = store.notify(channel, &payload).await {
                        tracing::warn!(channel, error = %e, "an event was not relayed");
                    }
                }
            });
            tx
        });
        let _ = out.send(payload);
    }

    /// Passes the events other processes publish on this channel into `into`, from a task of
    /// its own, for as long as the process lives (on a shared database).
    pub fn listen<E>(&self, into: broadcast::Sender<E>)
    where
        E: DeserializeOwned + Send + 'static,
    {
        if self.store.postgres_url().is_none() {
            return;
        }
        let (store, channel, origin) = (self.store.clone(), self.channel, self.origin.clone());
        tokio::spawn(async move {
            let mut payloads = match store.listen(channel).await {
                Ok(payloads) => Box::pin(payloads),
                Err(e) => {
                    tracing::error!(channel, error = %e, "cannot listen for other processes' events");
                    return;
                }
            };
            while let Some(payload) = payloads.next().await {
                match serde_json::from_str::<Envelope<E>>(&payload) {
                    Ok(envelope) if envelope.origin != origin => {
                        let _ = into.send(envelope.event);
                    }
                    Ok(_) => {}
                    Err(e) => tracing::warn!(channel, error = %e, "a relayed event does not read"),
                }
            }
        });
    }
}
