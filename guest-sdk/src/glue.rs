//! The glue the server's generated crate roots expand: a domain's codecs and a program's exports.
//!
//! A domain library's root calls [`domain_codecs!`] next to its API types; it implements
//! [`Domain`] on a unit struct, with every serde instantiation in the (prebuilt, cached) domain
//! library so that candidates compile fast. A program's root calls [`export_program!`] with the
//! model functions it defines; that produces `__dispatch` (callable natively) and, on wasm, the
//! `pc_input`/`pc_run` exports of [`crate::abi`]. Model sources never write any of
//! this: the server validates them to keep them out of the ABI.

use crate::abi::{STATUS_BAD_INPUT, STATUS_UNSUPPORTED};
use crate::Rng;

/// A domain's API types and their wire and JSON codecs, implemented by [`domain_codecs!`].
pub trait Domain {
    type State;
    type Action;
    type Observation;
    /// The state the initial model starts from.
    fn empty_state() -> Self::State;
    fn take_state(input: &mut &[u8]) -> Result<Self::State, String>;
    fn take_action(input: &mut &[u8]) -> Result<Self::Action, String>;
    fn encode_state(value: &Self::State) -> Vec<u8>;
    fn encode_observation(value: &Self::Observation) -> Vec<u8>;
    fn encode_action(value: &Self::Action) -> Vec<u8>;
    fn encode_reward(value: &(f64, bool)) -> Vec<u8>;
    /// The JSON/wire conversion operations, or `None` for any other operation.
    fn convert(op: u32, input: &[u8]) -> Option<Result<Vec<u8>, String>>;
}

/// What a model run returns to the ABI: output bytes, or a status with a message.
pub type RunResult = Result<Vec<u8>, (u32, String)>;

fn bad_input(message: String) -> (u32, String) {
    (STATUS_BAD_INPUT, message)
}

fn finish(input: &[u8]) -> Result<(), (u32, String)> {
    if input.is_empty() {
        Ok(())
    } else {
        Err(bad_input(format!(
            "{} trailing bytes after the condition",
            input.len()
        )))
    }
}

#[doc(hidden)]
pub fn run_initial<D: Domain>(
    f: fn(&D::State, &mut Rng) -> D::State,
    input: &[u8],
    rng: &mut Rng,
) -> RunResult {
    finish(input)?;
    Ok(D::encode_state(&f(&D::empty_state(), rng)))
}

#[doc(hidden)]
pub fn run_transition<D: Domain>(
    f: fn(&D::State, D::Action, &mut Rng) -> D::State,
    mut input: &[u8],
    rng: &mut Rng,
) -> RunResult {
    let state = D::take_state(&mut input).map_err(bad_input)?;
    let action = D::take_action(&mut input).map_err(bad_input)?;
    finish(input)?;
    Ok(D::encode_state(&f(&state, action, rng)))
}

#[doc(hidden)]
pub fn run_observation<D: Domain>(
    f: fn(&D::State, D::Action, &mut Rng) -> D::Observation,
    mut input: &[u8],
    rng: &mut Rng,
) -> RunResult {
    let next_state = D::take_state(&mut input).map_err(bad_input)?;
    let action = D::take_action(&mut input).map_err(bad_input)?;
    finish(input)?;
    Ok(D::encode_observation(&f(&next_state, action, rng)))
}

/// The signature of a reward function over `D`'s types.
pub type RewardFn<D> = fn(
    &<D as Domain>::State,
    <D as Domain>::Action,
    &<D as Domain>::State,
    &mut Rng,
) -> (f64, bool);

#[doc(hidden)]
pub fn run_reward<D: Domain>(f: RewardFn<D>, mut input: &[u8], rng: &mut Rng) -> RunResult {
    let state = D::take_state(&mut input).map_err(bad_input)?;
    let action = D::take_action(&mut input).map_err(bad_input)?;
    let next_state = D::take_state(&mut input).map_err(bad_input)?;
    finish(input)?;
    Ok(D::encode_reward(&f(&state, action, &next_state, rng)))
}

/// The signature of a domain's demonstrator over `D`'s types.
pub type ExpertFn<D> = fn(&<D as Domain>::State, usize, &mut Rng) -> <D as Domain>::Action;

#[doc(hidden)]
pub fn run_expert<D: Domain>(f: ExpertFn<D>, mut input: &[u8], rng: &mut Rng) -> RunResult {
    let state = D::take_state(&mut input).map_err(bad_input)?;
    let step: usize = crate::wire::take(&mut input).map_err(bad_input)?;
    finish(input)?;
    Ok(D::encode_action(&f(&state, step, rng)))
}

/// The operations every program answers whatever model functions it defines: the empty state
/// and the JSON/wire conversions of the domain.
#[doc(hidden)]
pub fn run_domain_op<D: Domain>(op: u32, input: &[u8]) -> RunResult {
    if op == crate::abi::OP_EMPTY_STATE {
        return Ok(D::encode_state(&D::empty_state()));
    }
    match D::convert(op, input) {
        Some(result) => result.map_err(bad_input),
        None => Err((
            STATUS_UNSUPPORTED,
            format!("operation {op} is not defined by this program"),
        )),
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
            fn take_state(input: &mut &[u8]) -> Result<State, String> {
                $crate::wire::take(input)
            }
            fn take_action(input: &mut &[u8]) -> Result<Action, String> {
                $crate::wire::take(input)
            }
            fn encode_state(value: &State) -> Vec<u8> {
                $crate::wire::encode(value)
            }
            fn encode_observation(value: &Observation) -> Vec<u8> {
                $crate::wire::encode(value)
            }
            fn encode_action(value: &Action) -> Vec<u8> {
                $crate::wire::encode(value)
            }
            fn encode_reward(value: &(f64, bool)) -> Vec<u8> {
                $crate::wire::encode(value)
            }
            fn convert(op: u32, input: &[u8]) -> Option<Result<Vec<u8>, String>> {
                $crate::glue::convert::<State, Action, Observation>(op, input)
            }
        }
    };
}

/// Exports a program's functions: `export_program!(Domain; initial => f, reward => g)` (the
/// model kinds by name, and `expert` for a demonstrator). Produces `__dispatch(op, input, rng)`
/// and, on wasm, the ABI's exports.
#[macro_export]
macro_rules! export_program {
    ($domain:ty; $($kind:ident => $func:path),* $(,)?) => {
        #[doc(hidden)]
        pub fn __dispatch(op: u32, input: &[u8], rng: &mut $crate::Rng) -> $crate::glue::RunResult {
            $(
                if op == $crate::__op!($kind) {
                    return $crate::__run_kind!($kind, $domain, $func, input, rng);
                }
            )*
            $crate::glue::run_domain_op::<$domain>(op, input)
        }

        #[cfg(target_arch = "wasm32")]
        #[no_mangle]
        pub extern "C" fn pc_input(len: u32) -> u32 {
            $crate::abi::guest::input(len)
        }

        #[cfg(target_arch = "wasm32")]
        #[no_mangle]
        pub extern "C" fn pc_run(op: u32, len: u32) -> u64 {
            $crate::abi::guest::run(op, len, __dispatch)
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
    (initial, $d:ty, $f:path, $input:expr, $rng:expr) => {
        $crate::glue::run_initial::<$d>($f, $input, $rng)
    };
    (transition, $d:ty, $f:path, $input:expr, $rng:expr) => {
        $crate::glue::run_transition::<$d>($f, $input, $rng)
    };
    (observation, $d:ty, $f:path, $input:expr, $rng:expr) => {
        $crate::glue::run_observation::<$d>($f, $input, $rng)
    };
    (reward, $d:ty, $f:path, $input:expr, $rng:expr) => {
        $crate::glue::run_reward::<$d>($f, $input, $rng)
    };
    (expert, $d:ty, $f:path, $input:expr, $rng:expr) => {
        $crate::glue::run_expert::<$d>($f, $input, $rng)
    };
}
