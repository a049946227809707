//! The glue the server's generated crate roots expand: a domain's codecs and a program's exports.
//!
//! A domain library's root calls [`domain_codecs!`] next to its API types; it implements
//! [`Domain`] on a unit struct, with every serde instantiation in the (prebuilt, cached) domain
//! library so that candidates compile fast. A program's root calls [`export_program!`] with the
//! model functions it defines; that produces `__dispatch` (callable natively), `__dispatch_into`
//! (the same, appending to a buffer the caller keeps) and, on wasm, the `pc_input`/`pc_run`
//! exports of [`crate::abi`]. Model sources never write any of this: the server validates them to
//! keep them out of the ABI.

use crate::abi::{STATUS_BAD_INPUT, STATUS_UNSUPPORTED};
use crate::Rng;

/// A domain's API types and their wire and JSON codecs, implemented by [`domain_codecs!`].
pub trait Domain {
    type State;
    type Action;
    type Observation;
    /// The state the initial model starts from.
    fn empty_state() -> Self::State;
    /// Decodes a state from the front of `input` and advances it (as does the one below).
    fn take_state(input: &mut &[u8]) -> Result<Self::State, crate::wire::DecodeError>;
    fn take_action(input: &mut &[u8]) -> Result<Self::Action, crate::wire::DecodeError>;
    /// Appends the canonical encoding of `value` to `out` (as do the three below).
    fn encode_state(value: &Self::State, out: &mut Vec<u8>);
    fn encode_observation(value: &Self::Observation, out: &mut Vec<u8>);
    fn encode_action(value: &Self::Action, out: &mut Vec<u8>);
    fn encode_reward(value: &(f64, bool), out: &mut Vec<u8>);
    /// The JSON/wire conversion operations, or `None` for any other operation.
    fn convert(op: u32, input: &[u8]) -> Option<Result<Vec<u8>, String>>;
}

/// What a model run returns to the ABI: output bytes, or a status with a message.
pub type RunResult = Result<Vec<u8>, (u32, String)>;

/// What a model run that appends its output to a buffer returns: done, or the status of its
/// failure, the failure's message then in the buffer in place of an output (a small value, so
/// that the guest's calls pass it in registers).
pub type RunInto = Result<(), u32>;

/// Puts `message` in `out` in place of an output; returns `status`.
#[cold]
fn fail(out: &mut Vec<u8>, status: u32, message: impl std::fmt::Display) -> u32 {
    use std::io::Write;
    out.clear();
    let _ = write!(out, "{message}");
    status
}

fn bad_input(out: &mut Vec<u8>, message: impl std::fmt::Display) -> u32 {
    fail(out, STATUS_BAD_INPUT, message)
}

#[inline]
fn finish(input: &[u8], out: &mut Vec<u8>) -> RunInto {
    if input.is_empty() {
        Ok(())
    } else {
        let message = format!("{} trailing bytes after the condition", input.len());
        Err(bad_input(out, message))
    }
}

#[doc(hidden)]
pub fn run_initial<D: Domain>(
    f: fn(&D::State, &mut Rng) -> D::State,
    input: &[u8],
    rng: &mut Rng,
    out: &mut Vec<u8>,
) -> RunInto {
    finish(input, out)?;
    D::encode_state(&f(&D::empty_state(), rng), out);
    Ok(())
}

#[doc(hidden)]
pub fn run_transition<D: Domain>(
    f: fn(&D::State, D::Action, &mut Rng) -> D::State,
    mut input: &[u8],
    rng: &mut Rng,
    out: &mut Vec<u8>,
) -> RunInto {
    let state = D::take_state(&mut input).map_err(|e| bad_input(out, e))?;
    let action = D::take_action(&mut input).map_err(|e| bad_input(out, e))?;
    finish(input, out)?;
    D::encode_state(&f(&state, action, rng), out);
    Ok(())
}

#[doc(hidden)]
pub fn run_observation<D: Domain>(
    f: fn(&D::State, D::Action, &mut Rng) -> D::Observation,
    mut input: &[u8],
    rng: &mut Rng,
    out: &mut Vec<u8>,
) -> RunInto {
    let next_state = D::take_state(&mut input).map_err(|e| bad_input(out, e))?;
    let action = D::take_action(&mut input).map_err(|e| bad_input(out, e))?;
    finish(input, out)?;
    D::encode_observation(&f(&next_state, action, rng), out);
    Ok(())
}

/// The signature of a reward function over `D`'s types.
pub type RewardFn<D> = fn(
    &<D as Domain>::State,
    <D as Domain>::Action,
    &<D as Domain>::State,
    &mut Rng,
) -> (f64, bool);

#[doc(hidden)]
pub fn run_reward<D: Domain>(
    f: RewardFn<D>,
    mut input: &[u8],
    rng: &mut Rng,
    out: &mut Vec<u8>,
) -> RunInto {
    let state = D::take_state(&mut input).map_err(|e| bad_input(out, e))?;
    let action = D::take_action(&mut input).map_err(|e| bad_input(out, e))?;
    let next_state = D::take_state(&mut input).map_err(|e| bad_input(out, e))?;
    finish(input, out)?;
    D::encode_reward(&f(&state, action, &next_state, rng), out);
    Ok(())
}

/// The signature of a domain's demonstrator over `D`'s types.
pub type ExpertFn<D> = fn(&<D as Domain>::State, usize, &mut Rng) -> <D as Domain>::Action;

#[doc(hidden)]
pub fn run_expert<D: Domain>(
    f: ExpertFn<D>,
    mut input: &[u8],
    rng: &mut Rng,
    out: &mut Vec<u8>,
) -> RunInto {
    let state = D::take_state(&mut input).map_err(|e| bad_input(out, e))?;
    let step: usize = crate::wire::take_raw(&mut input).map_err(|e| bad_input(out, e))?;
    finish(input, out)?;
    D::encode_action(&f(&state, step, rng), out);
    Ok(())
}

/// The operations every program answers whatever model functions it defines: the empty state
/// and the JSON/wire conversions of the domain.
#[doc(hidden)]
pub fn run_domain_op<D: Domain>(op: u32, input: &[u8], out: &mut Vec<u8>) -> RunInto {
    if op == crate::abi::OP_EMPTY_STATE {
        D::encode_state(&D::empty_state(), out);
        return Ok(());
    }
    match D::convert(op, input) {
        Some(Ok(bytes)) => {
            out.extend_from_slice(&bytes);
            Ok(())
        }
        Some(Err(message)) => Err(bad_input(out, message)),
        None => Err(fail(
            out,
            STATUS_UNSUPPORTED,
            format_args!("operation {op} is not defined by this program"),
        )),
    }
}

/// Runs `dispatch_into` into a new buffer (the native callers' form): the output, or the
/// failure's status and message.
#[doc(hidden)]
pub fn run_to_vec(result: impl FnOnce(&mut Vec<u8>) -> RunInto) -> RunResult {
    let mut out = Vec::new();
    match result(&mut out) {
        Ok(()) => Ok(out),
        Err(status) => Err((status, String::from_utf8_lossy(&out).into_owned())),
    }
}

/// Converts between JSON and wire bytes for the value type `ty` (see [`crate::abi`]).
#[doc(hidden)]
pub fn convert<S, A, O>(op: u32, input: &[u8]) -> Option<Result<Vec<u8>, String>>
where
    S: serde::Serialize + serde::de::DeserializeOwned,
    A: serde::Serialize + serde::de::DeserializeOwned,
    O: serde::Serialize + serde::de::DeserializeOwned,
{
    use crate::abi::*;
    use crate::wire::{json_to_wire, wire_to_json};
    let (to_wire, ty) = match op {
        o if (OP_JSON_TO_WIRE..OP_JSON_TO_WIRE + 4).contains(&o) => (true, o - OP_JSON_TO_WIRE),
        o if (OP_WIRE_TO_JSON..OP_WIRE_TO_JSON + 4).contains(&o) => (false, o - OP_WIRE_TO_JSON),
        _ => return None,
    };
    Some(match (to_wire, ty) {
        (true, TYPE_STATE) => json_to_wire::<S>(input),
        (true, TYPE_ACTION) => json_to_wire::<A>(input),
        (true, TYPE_OBSERVATION) => json_to_wire::<O>(input),
        (true, _) => json_to_wire::<(f64, bool)>(input),
        (false, TYPE_STATE) => wire_to_json::<S>(input),
        (false, TYPE_ACTION) => wire_to_json::<A>(input),
        (false, TYPE_OBSERVATION) => wire_to_json::<O>(input),
        (false, _) => wire_to_json::<(f64, bool)>(input),
    })
}

/// Implements [`Domain`] for the `State`, `Action`, `Observation` and `empty_state` in scope, on
/// a unit struct `__Domain`. Used by the generated root of a domain library.
#[macro_export]
macro_rules! domain_codecs {
    () => {
        #[doc(hidden)]
        pub struct __Domain;

        impl $crate::glue::Domain for __Domain {
            type State = State;
            type Action = Action;
            type Observation = Observation;
            fn empty_state() -> State {
                empty_state()
            }
            fn take_state(input: &mut &[u8]) -> Result<State, $crate::wire::DecodeError> {
                $crate::wire::take_raw(input)
            }
            fn take_action(input: &mut &[u8]) -> Result<Action, $crate::wire::DecodeError> {
                $crate::wire::take_raw(input)
            }
            fn encode_state(value: &State, out: &mut Vec<u8>) {
                $crate::wire::encode_into(value, out)
            }
            fn encode_observation(value: &Observation, out: &mut Vec<u8>) {
                $crate::wire::encode_into(value, out)
            }
            fn encode_action(value: &Action, out: &mut Vec<u8>) {
                $crate::wire::encode_into(value, out)
            }
            fn encode_reward(value: &(f64, bool), out: &mut Vec<u8>) {
                $crate::wire::encode_into(value, out)
            }
            fn convert(op: u32, input: &[u8]) -> Option<Result<Vec<u8>, String>> {
                $crate::glue::convert::<State, Action, Observation>(op, input)
            }
        }
    };
}

/// Exports a program's functions: `export_program!(Domain; initial => f, reward => g)` (the
/// model kinds by name, and `expert` for a demonstrator). Produces
/// `__dispatch_into(op, input, rng, out)`, `__dispatch(op, input, rng)` and, on wasm, the ABI's
/// exports.
#[macro_export]
macro_rules! export_program {
    ($domain:ty; $($kind:ident => $func:path),* $(,)?) => {
        /// Runs operation `op` on `input`, appending its output to `out`.
        #[doc(hidden)]
        pub fn __dispatch_into(
            op: u32,
            input: &[u8],
            rng: &mut $crate::Rng,
            out: &mut Vec<u8>,
        ) -> $crate::glue::RunInto {
            $(
                if op == $crate::__op!($kind) {
                    return $crate::__run_kind!($kind, $domain, $func, input, rng, out);
                }
            )*
            $crate::glue::run_domain_op::<$domain>(op, input, out)
        }

        /// Runs operation `op` on `input`; its output in a new buffer.
        #[doc(hidden)]
        pub fn __dispatch(op: u32, input: &[u8], rng: &mut $crate::Rng) -> $crate::glue::RunResult {
            $crate::glue::run_to_vec(|out| __dispatch_into(op, input, rng, out))
        }

        #[cfg(target_arch = "wasm32")]
        #[no_mangle]
        pub extern "C" fn pc_input(len: u32) -> u32 {
            $crate::abi::guest::input(len)
        }

        #[cfg(target_arch = "wasm32")]
        #[no_mangle]
        pub extern "C" fn pc_run(op: u32, len: u32, draws: u32) -> u64 {
            $crate::abi::guest::run(op, len, draws, __dispatch_into)
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __op {
    (initial) => {
        $crate::ModelKind::Initial.op()
    };
    (transition) => {
        $crate::ModelKind::Transition.op()
    };
    (observation) => {
        $crate::ModelKind::Observation.op()
    };
    (reward) => {
        $crate::ModelKind::Reward.op()
    };
    (expert) => {
        $crate::abi::OP_EXPERT
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __run_kind {
    (initial, $d:ty, $f:path, $input:expr, $rng:expr, $out:expr) => {
        $crate::glue::run_initial::<$d>($f, $input, $rng, $out)
    };
    (transition, $d:ty, $f:path, $input:expr, $rng:expr, $out:expr) => {
        $crate::glue::run_transition::<$d>($f, $input, $rng, $out)
    };
    (observation, $d:ty, $f:path, $input:expr, $rng:expr, $out:expr) => {
        $crate::glue::run_observation::<$d>($f, $input, $rng, $out)
    };
    (reward, $d:ty, $f:path, $input:expr, $rng:expr, $out:expr) => {
        $crate::glue::run_reward::<$d>($f, $input, $rng, $out)
    };
    (expert, $d:ty, $f:path, $input:expr, $rng:expr, $out:expr) => {
        $crate::glue::run_expert::<$d>($f, $input, $rng, $out)
    };
}
