//! One instance of a program in its own store: calls through the ABI, with every limit applied.
//!
//! Each call gets fresh fuel and a fresh wall-clock deadline; output pointers and lengths are
//! checked against the guest's memory and [`abi::MAX_IO_BYTES`]. After any failure the instance
//! is dropped and the next call starts from a fresh one, so a trap mid-call cannot leave state
//! that a later call sees.
//!
//! Inside a call, every epoch tick runs [`on_epoch`]: past the call's deadline the call is
//! interrupted; otherwise it passes the sandbox pool's [`crate::guest::pool::checkpoint`], so
//! one long call gives its worker to a waiting user after its slice and stops
//! when its request's budget runs out or its client goes away, instead of only between calls.

use guest_sdk::abi;
use rand::SeedableRng;
use std::time::Instant;

use wasmtime::{Memory, Store, Trap, TypedFunc, UpdateDeadline};

use super::draws::{HostAbort, HostState, Replay};
use super::{Program, RunFailure};
use crate::logic::coverage::{Replayed, Runner};

struct Live {
    store: Store<HostState>,
    memory: Memory,
    input: TypedFunc<u32, u32>,
    run: TypedFunc<(u32, u32, u32), u64>,
    /// Where the guest's input buffer is and how long it is (asked for again only when an input
    /// is longer).
    input_ptr: usize,
    input_capacity: usize,
}

impl Live {
    fn run(
        &mut self,
        op: u32,
        input: &[u8],
        fuel: u64,
        timeout: std::time::Duration,
    ) -> Result<Vec<u8>, CallError> {
        let store = &mut self.store;
        store.set_fuel(fuel).ok();
        store.set_epoch_deadline(1);
        let state = store.data_mut();
        state.call_deadline = Instant::now() + timeout;
        if state.panic_message.is_some() {
            state.panic_message = None;
        }
        let draws = if state.replay.is_some() {
            abi::DRAWS_REPLAYED
        } else if std::mem::take(&mut state.fresh_words) {
            abi::DRAWS_SAMPLED_FRESH
        } else {
            abi::DRAWS_SAMPLED
        };
        if input.len() > self.input_capacity {
            let ptr = self
                .input
                .call(&mut *store, input.len() as u32)
                .map_err(|e| classify(store, e))?;
            self.input_ptr = ptr as usize;
            self.input_capacity = input.len();
        }
        self.memory
            .write(&mut *store, self.input_ptr, input)
            .map_err(|_| CallError::Failure(bad_output("input buffer out of bounds")))?;
        let packed = self
            .run
            .call(&mut *store, (op, input.len() as u32, draws))
            .map_err(|e| classify(store, e))?;
        let (ptr, status, len) = abi::unpack(packed);
        let (ptr, len) = (ptr as usize, len as usize);
        if len > abi::MAX_IO_BYTES as usize || status == abi::STATUS_TOO_LARGE {
            return Err(CallError::Failure(bad_output(&format!(
                "the output is over the limit of {} bytes",
                abi::MAX_IO_BYTES
            ))));
        }
        let bytes = self
            .memory
            .data(&*store)
            .get(ptr..ptr.saturating_add(len))
            .ok_or_else(|| CallError::Failure(bad_output("output out of bounds")))?;
        match status {
            abi::STATUS_OK => Ok(bytes.to_vec()),
            abi::STATUS_BAD_INPUT => Err(CallError::Failure(RunFailure::BadInput(
                String::from_utf8_lossy(bytes).into_owned(),
            ))),
            abi::STATUS_UNSUPPORTED => Err(CallError::Failure(RunFailure::Unsupported(
                String::from_utf8_lossy(bytes).into_owned(),
            ))),
            other => Err(CallError::Failure(bad_output(&format!("status {other}")))),
        }
    }
}

/// A program instance that calls run in.
pub struct GuestInstance {
    program: Program,
    seed: u64,
    fuel: u64,
    call_timeout: std::time::Duration,
    live: Option<Live>,
    /// Instances made so far (the seed of each is derived from the job's seed and this count).
    generation: u64,
}

/// How one call ended, before it is turned into a result.
enum CallError {
    Failure(RunFailure),
    Abort(HostAbort),
}

impl GuestInstance {
    pub(super) fn new(program: Program, seed: u64) -> Result<GuestInstance, RunFailure> {
        let limits = &program.shared.limits;
        let (fuel, call_timeout) = (limits.fuel_per_call, limits.call_timeout);
        let mut instance = GuestInstance {
            program,
            seed,
            fuel,
            call_timeout,
            live: None,
            generation: 0,
        };
        instance.live()?;
        Ok(instance)
    }

    /// Refuses what a caller keeps of this program's outputs (a distribution's distinct
    /// outcomes, a belief's distinct states) once it holds more than `SandboxLimits::
    /// outcome_bytes`: `bytes` is what it holds now, `what` names it for the message.
    pub fn check_kept(&self, bytes: usize, what: &str) -> Result<(), RunFailure> {
        let budget = self.program.shared.limits.outcome_bytes;
        if bytes <= budget {
            return Ok(());
        }
        Err(RunFailure::OutOfMemory(format!(
            "{what} held more than the budget of {} MiB of distinct values the server keeps \
             from one program (outputs that differ on every draw, or are large, fill it: \
             fewer samples or particles, or smaller values)",
            budget >> 20
        )))
    }

    fn live(&mut self) -> Result<&mut Live, RunFailure> {
        if self.live.is_none() {
            let shared = &self.program.shared;
            let seed = crate::logic::seeds::generation(self.seed, self.generation);
            self.generation += 1;
            let mut store = Store::new(
                &shared.engine,
                HostState::new(shared.limits.guest_memory_bytes, seed),
            );
            store.limiter(|s| &mut s.cap);
            store.set_fuel(shared.limits.fuel_per_call).ok();
            store.data_mut().call_deadline = Instant::now() + shared.limits.call_timeout;
            store.set_epoch_deadline(1);
            store.epoch_deadline_callback(on_epoch);
            let instance = match self.program.pre.instantiate(&mut store) {
                Ok(instance) => instance,
                Err(e) => {
                    return Err(match store.data().cap.refused {
                        Some(bytes) => RunFailure::OutOfMemory(format!(
                            "the program needs {} MiB of memory at start, over the limit of {} MiB",
                            bytes >> 20,
                            shared.limits.guest_memory_bytes >> 20
                        )),
                        None => RunFailure::Trapped(format!("instantiation failed: {e}")),
                    })
                }
            };
            let bad = |e: wasmtime::Error| RunFailure::BadModule(e.to_string());
            let memory = instance
                .get_memory(&mut store, abi::EXPORT_MEMORY)
                .ok_or_else(|| RunFailure::BadModule("no memory".into()))?;
            store.data_mut().memory = Some(memory);
            let input = instance
                .get_typed_func(&mut store, abi::EXPORT_INPUT)
                .map_err(bad)?;
            let run = instance
                .get_typed_func(&mut store, abi::EXPORT_RUN)
                .map_err(bad)?;
            self.live = Some(Live {
                store,
                memory,
                input,
                run,
                input_ptr: 0,
                input_capacity: 0,
            });
        }
        Ok(self.live.as_mut().expect("just made"))
    }

    /// Restarts the instance's random draws from `seed`, as if it had just been made with it
    /// (sessions reseed before each step so that a restored session draws the same).
    pub fn reseed(&mut self, seed: u64) {
        self.seed = seed;
        self.generation = 1;
        if let Some(live) = self.live.as_mut() {
            let state = live.store.data_mut();
            state.rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            state.fresh_words = true;
        } else {
            self.generation = 0;
        }
    }

    /// The bytes of the guest's linear memory now (0 between a failure and the next call).
    pub fn memory_bytes(&self) -> usize {
        self.live
            .as_ref()
            .map_or(0, |live| live.memory.data_size(&live.store))
    }

    /// Runs operation `op` on `input` with sampled draws.
    pub fn call(&mut self, op: u32, input: &[u8]) -> Result<Vec<u8>, RunFailure> {
        self.run(op, input).map_err(|e| match e {
            CallError::Failure(f) => f,
            CallError::Abort(a) => RunFailure::Trapped(a.to_string()),
        })
    }

    /// One call of `pc_run` with fresh fuel and deadline: the input written to the guest's
    /// buffer, the output's pointer and length checked and its bytes copied out.
    fn run(&mut self, op: u32, input: &[u8]) -> Result<Vec<u8>, CallError> {
        // The work this call belongs to may have to stop, or to give its worker to another.
        crate::guest::pool::checkpoint()
            .map_err(|why| CallError::Failure(RunFailure::Interrupted(why.to_string())))?;
        if input.len() > abi::MAX_IO_BYTES as usize {
            return Err(CallError::Failure(RunFailure::BadInput(format!(
                "the input has {} bytes, over the limit of {}",
                input.len(),
                abi::MAX_IO_BYTES
            ))));
        }
        let (fuel, timeout) = (self.fuel, self.call_timeout);
        let live = match self.live {
            Some(ref mut live) => live,
            None => self.live().map_err(CallError::Failure)?,
        };
        let result = live.run(op, input, fuel, timeout);
        if result.is_err() {
            // The instance may be in any state after a failure: start the next call afresh.
            self.live = None;
        }
        result
    }

    /// Runs `op` on `condition` with choices replayed from `prefix` (see `coverage`).
    pub fn replay(
        &mut self,
        op: u32,
        condition: &[u8],
        prefix: &[u32],
        max_alternatives: usize,
    ) -> Result<Replayed, RunFailure> {
        let replay = Replay {
            prefix: prefix.to_vec(),
            position: 0,
            new_points: Vec::new(),
            max_alternatives,
        };
        let live = self.live()?;
        live.store.data_mut().replay = Some(replay);
        let result = self.run(op, condition).map(|outcome| {
            let replay = self
                .live
                .as_mut()
                .and_then(|l| l.store.data_mut().replay.take());
            (outcome, replay)
        });
        match result {
            Ok((outcome, replay)) => Ok(Replayed::Done {
                outcome,
                new_points: replay.map(|r| r.new_points).unwrap_or_default(),
            }),
            Err(CallError::Abort(HostAbort::ContinuousDraw)) => Ok(Replayed::NotEnumerable {
                reason: "the program makes continuous draws".into(),
            }),
            Err(CallError::Abort(HostAbort::TooManyAlternatives(n))) => {
                Ok(Replayed::NotEnumerable {
                    reason: format!("a choice point has {n} alternatives"),
                })
            }
            Err(CallError::Abort(other)) => Err(RunFailure::Trapped(other.to_string())),
            Err(CallError::Failure(f)) => Err(f),
        }
    }
}

fn bad_output(message: &str) -> RunFailure {
    RunFailure::BadOutput(message.to_string())
}

/// A call's sandbox work was interrupted at an epoch tick inside it (see [`on_epoch`]).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct Preempted(crate::guest::pool::Interrupted);

/// Runs at every epoch tick inside a guest call: interrupts the call past its deadline, and
/// otherwise passes the pool's checkpoint (which may give the worker to another user for a
/// while: that wait moves the deadline on, since it is not the program's time).
fn on_epoch(
    mut store: wasmtime::StoreContextMut<'_, HostState>,
) -> wasmtime::Result<UpdateDeadline> {
    if Instant::now() >= store.data().call_deadline {
        return Ok(UpdateDeadline::Interrupt);
    }
    let before = Instant::now();
    crate::guest::pool::checkpoint().map_err(|why| wasmtime::Error::new(Preempted(why)))?;
    store.data_mut().call_deadline += before.elapsed();
    Ok(UpdateDeadline::Continue(1))
}

/// Turns a wasmtime error from a guest call into what happened.
fn classify(store: &mut Store<HostState>, error: wasmtime::Error) -> CallError {
    if let Some(Preempted(why)) = error.downcast_ref::<Preempted>() {
        return CallError::Failure(RunFailure::Interrupted(why.to_string()));
    }
    if let Some(abort) = error.downcast_ref::<HostAbort>() {
        return CallError::Abort(match abort {
            HostAbort::ContinuousDraw => HostAbort::ContinuousDraw,
            HostAbort::TooManyAlternatives(n) => HostAbort::TooManyAlternatives(*n),
            HostAbort::Nondeterministic => HostAbort::Nondeterministic,
            HostAbort::BadDraw(m) => HostAbort::BadDraw(m.clone()),
        });
    }
    let state = store.data_mut();
    let limits_note = |what: &str| what.to_string();
    let failure = match error.downcast_ref::<Trap>() {
        Some(Trap::OutOfFuel) => {
            RunFailure::OutOfFuel(limits_note("the call used up its fuel (an endless loop?)"))
        }
        Some(Trap::Interrupt) => {
            RunFailure::TimedOut(limits_note("the call ran past its wall-clock deadline"))
        }
        Some(Trap::StackOverflow) => {
            RunFailure::Trapped("call stack exhausted (unbounded recursion?)".into())
        }
        _ if state.cap.refused.is_some() => RunFailure::OutOfMemory(format!(
            "the program asked for {} MiB of memory, over the limit of {} MiB",
            state.cap.refused.unwrap_or(0) >> 20,
            state.cap.max_bytes >> 20
        )),
        _ => match state.panic_message.take() {
            Some(message) => RunFailure::Panicked(message),
            None => RunFailure::Trapped(
                error
                    .downcast_ref::<Trap>()
                    .map(|t| t.to_string())
                    .unwrap_or_else(|| format!("{error}")),
            ),
        },
    };
    CallError::Failure(failure)
}

/// A program instance bound to one operation and condition, for `coverage::outcome_distribution`.
pub struct ConditionRunner<'a> {
    pub instance: &'a mut GuestInstance,
    pub op: u32,
    pub condition: &'a [u8],
    pub max_alternatives: usize,
}

impl Runner for ConditionRunner<'_> {
    type Error = RunFailure;

    fn replay(&mut self, prefix: &[u32]) -> Result<Replayed, RunFailure> {
        self.instance
            .replay(self.op, self.condition, prefix, self.max_alternatives)
    }

    fn sample(&mut self) -> Result<Vec<u8>, RunFailure> {
        self.instance.call(self.op, self.condition)
    }

    fn check_kept(&self, bytes: usize) -> Result<(), RunFailure> {
        self.instance
            .check_kept(bytes, "the outcomes of one condition")
    }
}
