//! Server-sent progress of a job (a learning run, an experiment): its current state first
//! (event `status`), then each of its events from the use case's broadcast channel as they
//! happen, until the one that ends the job. Subscribe before reading the state, so that no event
//! falls between the two.
//!
//! A user holds at most a set number of streams at once ([`Streams::open`]; more answer 429),
//! and every stream ends when the server shuts down, so a graceful shutdown is not held open by
//! clients that listen for ever.

use std::collections::HashMap;
use std::convert::Infallible;
use std::sync::Arc;

use parking_lot::Mutex;
use tokio_util::sync::CancellationToken;

use super::error::ApiError;

use axum::response::sse::{Event, KeepAlive, Sse};
use futures_util::stream::{self, Stream, StreamExt};
use serde::Serialize;
use tokio::sync::broadcast::{self, error::RecvError};

/// The event streams open now, per user, and the server's shutdown, which ends them.
pub struct Streams {
    open: Arc<Mutex<HashMap<String, usize>>>,
    per_user: usize,
    shutdown: CancellationToken,
}

/// One open stream of a user, counted until it is dropped with its stream.
pub struct StreamSlot {
    open: Arc<Mutex<HashMap<String, usize>>>,
    user: String,
    shutdown: CancellationToken,
}

impl Drop for StreamSlot {
    fn drop(&mut self) {
        let mut open = self.open.lock();
        if let Some(n) = open.get_mut(&self.user) {
            *n -= 1;
            if *n == 0 {
                open.remove(&self.user);
            }
        }
        crate::edge::telemetry::metrics().event_streams.dec();
    }
}

impl Streams {
    pub fn new(per_user: usize, shutdown: CancellationToken) -> Streams {
        Streams {
            open: Arc::default(),
            per_user: per_user.max(1),
            shutdown,
        }
    }

    /// A stream for `user_id`, unless the user holds the most already (429).
    pub fn open(&self, user_id: &str) -> Result<StreamSlot, ApiError> {
        let mut open = self.open.lock();
        let n = open.entry(user_id.to_string()).or_default();
        if *n >= self.per_user {
            return Err(ApiError::too_many(
                "too_many_streams",
                format!(
                    "you have {} event streams open, the most one user may; close one first",
                    self.per_user
                ),
            ));
        }
        *n += 1;
        crate::edge::telemetry::metrics().event_streams.inc();
        Ok(StreamSlot {
            open: self.open.clone(),
            user: user_id.to_string(),
            shutdown: self.shutdown.clone(),
        })
    }
}

/// The stream of one job: `status` first (`done`: the job has already ended, so nothing
/// follows), then every event of `receiver` that `classify` names: `Some((name, ends))` for an
/// event of this job (`ends`: the last one), `None` for another job's. `job` names the job in
/// the notice sent when a slow client missed events.
pub fn job_events<E, S, F>(
    slot: StreamSlot,
    status: &S,
    done: bool,
    receiver: broadcast::Receiver<E>,
    job: &'static str,
    classify: F,
) -> Sse<impl Stream<Item = Result<Event, Infallible>>>
where
    E: Serialize + Clone + Send + 'static,
    S: Serialize,
    F: Fn(&E) -> Option<(&'static str, bool)> + Send + 'static,
{
    let first = Event::default()
        .event("status")
        .json_data(status)
        .expect("a status serializes");
    let events = stream::unfold(
        (receiver, classify, done),
        move |(mut receiver, classify, done)| async move {
            if done {
                return None;
            }
            loop {
                match receiver.recv().await {
                    Ok(event) => {
                        let Some((name, ends)) = classify(&event) else {
                            continue;
                        };
                        let sse = Event::default()
                            .event(name)
                            .json_data(&event)
                            .expect("an event serializes");
                        return Some((Ok(sse), (receiver, classify, ends)));
                    }
                    Err(RecvError::Lagged(n)) => {
                        let sse = Event::default().event("lagged").data(format!(
                            "{n} events were dropped; GET the {job} for its state"
                        ));
                        return Some((Ok(sse), (receiver, classify, false)));
                    }
                    Err(RecvError::Closed) => return None,
                }
            }
        },
    );
    let shutdown = slot.shutdown.clone();
    let events = stream::once(async move { Ok(first) })
        .chain(events)
        // The slot is counted for as long as the stream lives.
        .map(move |event| {
            let _held = &slot;
            event
        })
        .take_until(shutdown.cancelled_owned());
    Sse::new(events).keep_alive(KeepAlive::default())
}
