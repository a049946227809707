//! Slots shared fairly between users: a free slot goes to the waiting user with the fewest
//! running, among equals the one served least recently (round robin), so one user's queue of
//! work cannot hold another user's first request behind it; each user's own work starts in the
//! order it asked. The compile slots (`guest::compile`), the sandbox pool's workers
//! (`guest::pool`) and the LLM client's requests in flight (`llm::client`) are each a
//! [`FairSlots`], for the same user.
//!
//! Who is compiling is a task-local ([`as_user`]) set by the request or the run that compiles,
//! so the programs' build path needs no user parameter; compiles outside one share the empty
//! user's queue.

use std::collections::{HashMap, VecDeque};
use std::future::Future;
use std::sync::Arc;

use parking_lot::Mutex;

use tokio::sync::oneshot;

tokio::task_local! {
    static COMPILING_FOR: String;
}

/// Runs `future` with its compiles counted as `user_id`'s (an owned id keeps the future
/// `'static`, for spawned tasks).
pub async fn as_user<F: Future>(user_id: impl Into<String>, future: F) -> F::Output {
    COMPILING_FOR.scope(user_id.into(), future).await
}

/// The user the current task compiles for (empty outside [`as_user`]).
pub fn current_user() -> String {
    COMPILING_FOR.try_with(|u| u.clone()).unwrap_or_default()
}

/// A fixed number of compile slots, granted fairly between users.
pub struct FairSlots {
    state: Arc<Mutex<State>>,
}

#[derive(Default)]
struct State {
    free: usize,
    /// Compiles running, per user.
    running: HashMap<String, usize>,
    /// Waiters per user, oldest first.
    waiting: HashMap<String, VecDeque<oneshot::Sender<()>>>,
    /// When each user with compiles running or waiting was last granted a slot.
    served: HashMap<String, u64>,
    grants: u64,
}

impl State {
    /// Hands free slots to waiters: the user with the fewest running first, among equals the
    /// one served least recently (never served first).
    fn grant(&mut self) {
        while self.free > 0 {
            let next = self
                .waiting
                .keys()
                .min_by_key(|user| {
                    (
                        self.running.get(*user).copied().unwrap_or(0),
                        self.served.get(*user).copied().unwrap_or(0),
                    )
                })
                .cloned();
            let Some(user) = next else { break };
            let queue = self.waiting.get_mut(&user).expect("just found");
            let waiter = queue.pop_front().expect("queues are never left empty");
            if queue.is_empty() {
                self.waiting.remove(&user);
            }
            // A waiter that gave up (its request went away) takes nothing.
            if waiter.send(()).is_ok() {
                self.free -= 1;
                self.grants += 1;
                self.served.insert(user.clone(), self.grants);
                *self.running.entry(user).or_default() += 1;
            }
        }
        // Forget users with nothing running or waiting.
        let (running, waiting) = (&self.running, &self.waiting);
        self.served
            .retain(|user, _| running.contains_key(user) || waiting.contains_key(user));
    }
}

/// A held compile slot, given back when dropped.
pub struct Slot {
    state: Arc<Mutex<State>>,
    user: String,
}

impl State {
    /// `user`'s slot given back, and handed on.
    fn release(&mut self, user: &str) {
        if let Some(n) = self.running.get_mut(user) {
            *n -= 1;
            if *n == 0 {
                self.running.remove(user);
            }
        }
        self.free += 1;
        self.grant();
    }
}

impl Drop for Slot {
    fn drop(&mut self) {
        self.state.lock().release(&self.user);
    }
}

/// A request waiting for a slot. Dropped before it is answered (its request went away), it
/// gives back a slot granted in the meantime; one not granted yet is skipped when reached.
struct Waiter {
    state: Arc<Mutex<State>>,
    user: String,
    receiver: Option<oneshot::Receiver<()>>,
}

impl Drop for Waiter {
    fn drop(&mut self) {
        if let Some(mut receiver) = self.receiver.take() {
            let mut state = self.state.lock();
            receiver.close();
            if receiver.try_recv().is_ok() {
                state.release(&self.user);
            }
        }
    }
}

impl FairSlots {
    pub fn new(slots: usize) -> FairSlots {
        FairSlots {
            state: Arc::new(Mutex::new(State {
                free: slots.max(1),
                ..State::default()
            })),
        }
    }

    /// A slot for the current task's user, once the fair order reaches it.
    pub async fn acquire(&self) -> Slot {
        self.acquire_for(current_user()).await
    }

    /// Whether a holder for `holder` should give its slot back now: once it has had its turn
    /// (`had_turn`) while anyone waits, and at once, turn or not, while a user waits who holds
    /// at least two slots fewer (one user's long work does not keep a newcomer waiting for its
    /// turn to end; the swap leaves the two no further apart, so it never ping-pongs).
    pub fn should_give_way(&self, holder: &str, had_turn: bool) -> bool {
        let state = self.state.lock();
        if state.waiting.is_empty() {
            return false;
        }
        if had_turn {
            return true;
        }
        let running = |user: &str| state.running.get(user).copied().unwrap_or(0);
        let held = running(holder);
        state.waiting.keys().any(|user| running(user) + 1 < held)
    }

    /// A slot for `user`, once the fair order reaches it.
    pub async fn acquire_for(&self, user: String) -> Slot {
        let receiver = {
            let mut state = self.state.lock();
            let (sender, receiver) = oneshot::channel();
            state
                .waiting
                .entry(user.clone())
                .or_default()
                .push_back(sender);
            state.grant();
            receiver
        };
        let mut waiter = Waiter {
            state: self.state.clone(),
            user,
            receiver: Some(receiver),
        };
        let granted = waiter.receiver.as_mut().expect("set above").await;
        // A sender is dropped only after sending, or with the state, which `self` keeps alive.
        assert!(granted.is_ok(), "a slot's waiter was dropped unanswered");
        waiter.receiver = None;
        Slot {
            state: self.state.clone(),
            user: std::mem::take(&mut waiter.user),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The order in which `users`' compiles get a slot, one slot, each compile holding its slot
    /// until the next is asked for.
    #[tokio::test]
    async fn a_second_users_first_compile_goes_before_the_first_users_queue() {
        let slots = Arc::new(FairSlots::new(1));
        let order = Arc::new(Mutex::new(Vec::new()));
        let first = as_user("a", slots.acquire()).await;
        let mut tasks = Vec::new();
        for (user, n) in [("a", 1), ("a", 2), ("a", 3), ("b", 1), ("a", 4)] {
            let (slots, order) = (slots.clone(), order.clone());
            tasks.push(tokio::spawn(as_user(user, async move {
                let _slot = slots.acquire().await;
                order.lock().push(format!("{user}{n}"));
            })));
            // Let each waiter queue before the next one asks.
            tokio::task::yield_now().await;
            tokio::time::sleep(std::time::Duration::from_millis(5)).await;
        }
        drop(first);
        for task in tasks {
            task.await.unwrap();
        }
        assert_eq!(*order.lock(), ["b1", "a1", "a2", "a3", "a4"]);
    }

    #[tokio::test]
    async fn a_holder_gives_way_after_its_turn_or_to_a_user_two_slots_behind() {
        let slots = Arc::new(FairSlots::new(3));
        let _a1 = as_user("a", slots.acquire()).await;
        let _a2 = as_user("a", slots.acquire()).await;
        assert!(!slots.should_give_way("a", true), "nobody waits");
        let _b1 = as_user("b", slots.acquire()).await;
        let waiting = tokio::spawn({
            let slots = slots.clone();
            as_user("c", async move { slots.acquire().await })
        });
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
        assert!(slots.should_give_way("a", false), "a holds two, c none");
        assert!(
            !slots.should_give_way("b", false),
            "b holds one, c none: b keeps its turn"
        );
        assert!(
            slots.should_give_way("b", true),
            "b's turn is over and c waits"
        );
        waiting.abort();
    }

    #[tokio::test]
    async fn a_waiter_that_gives_up_takes_no_slot() {
        let slots = Arc::new(FairSlots::new(1));
        let held = slots.acquire().await;
        let gave_up = tokio::time::timeout(
            std::time::Duration::from_millis(20),
            as_user("x", slots.acquire()),
        )
        .await;
        assert!(gave_up.is_err());
        drop(held);
        let _again = tokio::time::timeout(std::time::Duration::from_secs(5), slots.acquire())
            .await
            .expect("the slot came back");
    }
}
