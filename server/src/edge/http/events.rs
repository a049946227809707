//! Server-sent progress of a job (a learning run, an experiment): its current state first
//! (event `status`), then each of its events from the use case's broadcast channel as they
//! happen, until the one that ends the job. Subscribe before reading the state, so that no event
//! falls between the two.

use std::convert::Infallible;

use axum::response::sse::{Event, KeepAlive, Sse};
use futures_util::stream::{self, Stream, StreamExt};
use serde::Serialize;
use tokio::sync::broadcast::{self, error::RecvError};

/// The stream of one job: `status` first (`done`: the job has already ended, so nothing
/// follows), then every event of `receiver` that `classify` names: `Some((name, ends))` for an
/// event of this job (`ends`: the last one), `None` for another job's. `job` names the job in
/// the notice sent when a slow client missed events.
pub fn job_events<E, S, F>(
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
    Sse::new(stream::once(async move { Ok(first) }).chain(events)).keep_alive(KeepAlive::default())
}
