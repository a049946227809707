//! Turns on the CPU: an experiment's cells all run at once, but at most `jobs` of them work on
//! the CPU at a time (playing episodes, building models, learning's compiles and scoring). A
//! cell gives its turn back while it waits on the LLM (a learning run driven to its end, a
//! direct-LLM request) and takes one again, in the semaphore's first-come order, when the
//! answer is in, so cells that only wait do not keep the ones that compute from the cores and
//! the endpoint sees every request the cells have to ask.
//!
//! A cell's turn is a task-local set around the cell's future ([`on_cpu`]); code below it gives
//! the turn back with [`off_cpu`] (async) or [`Turn::off_cpu_blocking`] (a blocking thread that
//! took the turn with [`current`]).

use std::future::Future;
use std::sync::Arc;

use parking_lot::Mutex;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

tokio::task_local! {
    static TURN: Arc<Turn>;
}

/// One cell's turn: held, or given back while it waits.
pub struct Turn {
    slots: Arc<Semaphore>,
    permit: Mutex<Option<OwnedSemaphorePermit>>,
}

impl Turn {
    async fn take(&self) {
        let permit = self
            .slots
            .clone()
            .acquire_owned()
            .await
            .expect("the semaphore is never closed");
        *self.permit.lock() = Some(permit);
    }

    async fn off<F: Future>(&self, future: F) -> F::Output {
        // The permit goes back to the semaphore here, before the wait.
        let held = self.permit.lock().take().is_some();
        let out = future.await;
        if held {
            self.take().await;
        }
        out
    }

    /// [`off_cpu`] from a blocking thread: `future` is awaited on `handle` without the turn.
    pub fn off_cpu_blocking<F: Future>(
        &self,
        handle: &tokio::runtime::Handle,
        future: F,
    ) -> F::Output {
        // The sandbox pool's worker goes back too: waiting holds no core.
        crate::guest::pool::without_worker(|| handle.block_on(self.off(future)))
    }
}

/// Runs `cell` with a turn on the CPU from `slots`, taken before it starts.
pub async fn on_cpu<F: Future>(slots: &Arc<Semaphore>, cell: F) -> F::Output {
    let turn = Arc::new(Turn {
        slots: slots.clone(),
        permit: Mutex::new(None),
    });
    turn.take().await;
    TURN.scope(turn, cell).await
}

/// Awaits `future` with the current cell's turn given back (as it is outside a cell).
pub async fn off_cpu<F: Future>(future: F) -> F::Output {
    match TURN.try_with(Arc::clone) {
        Ok(turn) => turn.off(future).await,
        Err(_) => future.await,
    }
}

/// The current cell's turn, for a blocking thread to give back while it waits.
pub fn current() -> Option<Arc<Turn>> {
    TURN.try_with(Arc::clone).ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::time::Duration;

    /// Four cells on one turn: each waits off the CPU, then works on it. All four wait at
    /// once; no two work at once.
    #[tokio::test]
    async fn cells_waiting_off_the_cpu_let_others_work() {
        let slots = Arc::new(Semaphore::new(1));
        let (working, most_working) =
            (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
        let (waiting, most_waiting) =
            (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
        let cells = (0..4).map(|_| {
            let slots = slots.clone();
            let (working, most_working) = (working.clone(), most_working.clone());
            let (waiting, most_waiting) = (waiting.clone(), most_waiting.clone());
            async move {
                on_cpu(&slots, async {
                    off_cpu(async {
                        let now = waiting.fetch_add(1, Ordering::SeqCst) + 1;
                        most_waiting.fetch_max(now, Ordering::SeqCst);
                        tokio::time::sleep(Duration::from_millis(50)).await;
                        waiting.fetch_sub(1, Ordering::SeqCst);
                    })
                    .await;
                    let now = working.fetch_add(1, Ordering::SeqCst) + 1;
                    most_working.fetch_max(now, Ordering::SeqCst);
                    tokio::time::sleep(Duration::from_millis(10)).await;
                    working.fetch_sub(1, Ordering::SeqCst);
                })
                .await
            }
        });
        futures_util::future::join_all(cells).await;
        assert_eq!(
            most_working.load(Ordering::SeqCst),
            1,
            "one cell on the CPU at a time"
        );
        assert_eq!(
            most_waiting.load(Ordering::SeqCst),
            4,
            "every cell waits at once"
        );
    }
}
