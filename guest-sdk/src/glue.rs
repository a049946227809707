//! The glue the server's generated crate roots expand: a domain's codecs and a program's exports.
//!
//! A domain library's root calls [`domain_codecs!`] next to its API types; it implements
//! [`Domain`] on a unit struct, with every serde instantiation in the (prebuilt, cached) domain
//! library so that candidates compile fast. A program's root calls [`export_program!`] with the
//! model functions it defines; that produces `__dispatch` (callable natively), `__dispatch_into`
//! (the same, appending to a buffer the caller keeps) and, on wasm, the `pc_input`/`pc_run`
//! exports of [`crate::abi`]. Model sources never write any of this: the server validates them to
//! keep them out of the ABI.
//!
//! [`domain_codecs!`]: crate::domain_codecs!
//! [`export_program!`]: crate::export_program!

use crate::abi::{STATUS_BAD_INPUT, STATUS_UNSUPPORTED};
use crate::Rng;

/// A domain's API types and their wire and JSON codecs, implemented by [`domain_codecs!`].
///
/// [`domain_codecs!`]: crate::domain_codecs!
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

#[cfg(test)]
mod tests {
    use crate::abi::*;
    use crate::wire::{decode, encode};
    use crate::{ChoiceSource, Rng};

    /// A domain as a domain library's generated root defines one.
    mod domain {
        use serde::{Deserialize, Serialize};

        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub struct State {
            pub position: i32,
            pub visited: Vec<i32>,
        }

        #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
        pub enum Action {
            Left,
            Right,
        }

        #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
        pub struct Observation {
            pub at_wall: bool,
        }

        pub fn empty_state() -> State {
            State {
                position: 0,
                visited: vec![],
            }
        }

        crate::domain_codecs!();
    }

    /// A program that defines every export but the observation model.
    mod program {
        use super::domain::{Action, State};
        use crate::Rng;

        fn initial(empty: &State, rng: &mut Rng) -> State {
            State {
                position: empty.position + rng.uniform_int(1, 3) as i32,
                visited: vec![empty.position],
            }
        }

        fn transition(state: &State, action: Action, rng: &mut Rng) -> State {
            let step = if rng.bernoulli(0.9) { 1 } else { 0 };
            let mut visited = state.visited.clone();
            visited.push(state.position);
            State {
                position: match action {
                    Action::Left => state.position - step,
                    Action::Right => state.position + step,
                },
                visited,
            }
        }

        fn reward(state: &State, _action: Action, next: &State, _rng: &mut Rng) -> (f64, bool) {
            ((next.position - state.position) as f64, next.position >= 5)
        }

        fn expert(state: &State, step: usize, _rng: &mut Rng) -> Action {
            if state.position < 5 && step < 10 {
                Action::Right
            } else {
                Action::Left
            }
        }

        crate::export_program!(
            super::domain::__Domain;
            initial => initial,
            transition => transition,
            reward => reward,
            expert => expert,
        );
    }

    use domain::{Action, Observation, State};

    /// Answers the last alternative of every choice point.
    struct Highest;

    impl ChoiceSource for Highest {
        fn choose(&mut self, weights: &[f64]) -> usize {
            weights.len() - 1
        }
        fn choose_uniform(&mut self, n: u32) -> u32 {
            n - 1
        }
        fn uniform01(&mut self) -> f64 {
            0.5
        }
    }

    fn run(op: u32, input: &[u8]) -> super::RunResult {
        program::__dispatch(op, input, &mut Rng::native(Box::new(Highest)))
    }

    fn state(position: i32) -> State {
        State {
            position,
            visited: vec![0, 1],
        }
    }

    fn concat(parts: &[Vec<u8>]) -> Vec<u8> {
        parts.concat()
    }

    #[test]
    fn each_model_kind_decodes_its_condition_and_encodes_its_outcome() {
        let initial = run(crate::ModelKind::Initial.op(), &[]).unwrap();
        let expected = State {
            position: 3,
            visited: vec![0],
        };
        assert_eq!(decode::<State>(&initial), Ok(expected));

        let condition = concat(&[encode(&state(2)), encode(&Action::Left)]);
        let next = run(crate::ModelKind::Transition.op(), &condition).unwrap();
        let expected = State {
            position: 1,
            visited: vec![0, 1, 2],
        };
        assert_eq!(decode::<State>(&next), Ok(expected));

        let condition = concat(&[encode(&state(4)), encode(&Action::Right), encode(&state(5))]);
        let reward = run(crate::ModelKind::Reward.op(), &condition).unwrap();
        assert_eq!(decode::<(f64, bool)>(&reward), Ok((1.0, true)));

        for (step, expected) in [(0usize, Action::Right), (10, Action::Left)] {
            let condition = concat(&[encode(&state(0)), encode(&step)]);
            let action = run(OP_EXPERT, &condition).unwrap();
            assert_eq!(decode::<Action>(&action), Ok(expected));
        }
    }

    #[test]
    fn a_condition_with_trailing_bytes_or_cut_short_is_bad_input() {
        let trailing = Err((
            STATUS_BAD_INPUT,
            "2 trailing bytes after the condition".to_string(),
        ));
        assert_eq!(run(crate::ModelKind::Initial.op(), &[0, 0]), trailing);
        let condition = concat(&[encode(&state(2)), encode(&Action::Left), vec![0, 0]]);
        assert_eq!(run(crate::ModelKind::Transition.op(), &condition), trailing);

        let mut condition = concat(&[encode(&state(4)), encode(&Action::Right), encode(&state(5))]);
        condition.pop();
        let (status, message) = run(crate::ModelKind::Reward.op(), &condition).unwrap_err();
        assert_eq!(status, STATUS_BAD_INPUT);
        assert!(!message.is_empty());
        // An action that is not one of the domain's.
        let condition = concat(&[encode(&state(2)), vec![7]]);
        let (status, _) = run(crate::ModelKind::Transition.op(), &condition).unwrap_err();
        assert_eq!(status, STATUS_BAD_INPUT);
    }

    #[test]
    fn an_operation_the_program_does_not_define_is_unsupported() {
        let condition = concat(&[encode(&state(2)), encode(&Action::Left)]);
        for op in [
            crate::ModelKind::Observation.op(),
            9,
            OP_JSON_TO_WIRE + 4,
            1000,
        ] {
            let expected = format!("operation {op} is not defined by this program");
            assert_eq!(run(op, &condition), Err((STATUS_UNSUPPORTED, expected)));
        }
    }

    #[test]
    fn every_program_answers_the_empty_state_and_the_conversions() {
        assert_eq!(run(OP_EMPTY_STATE, &[]), Ok(encode(&domain::empty_state())));
        let observation = Observation { at_wall: true };
        let values = [
            (
                TYPE_STATE,
                serde_json::to_vec(&state(3)).unwrap(),
                encode(&state(3)),
            ),
            (TYPE_ACTION, br#""Right""#.to_vec(), encode(&Action::Right)),
            (
                TYPE_OBSERVATION,
                br#"{"at_wall":true}"#.to_vec(),
                encode(&observation),
            ),
            (
                TYPE_REWARD,
                b"[-1.5,false]".to_vec(),
                encode(&(-1.5f64, false)),
            ),
        ];
        for (ty, json, wire) in values {
            assert_eq!(
                run(OP_JSON_TO_WIRE + ty, &json),
                Ok(wire.clone()),
                "type {ty}"
            );
            assert_eq!(run(OP_WIRE_TO_JSON + ty, &wire), Ok(json), "type {ty}");
        }
        let (status, message) = run(OP_JSON_TO_WIRE + TYPE_ACTION, br#""Up""#).unwrap_err();
        assert_eq!(status, STATUS_BAD_INPUT);
        assert!(message.contains("Up"), "{message}");
        let (status, _) = run(OP_WIRE_TO_JSON + TYPE_STATE, &[]).unwrap_err();
        assert_eq!(status, STATUS_BAD_INPUT);
    }

    #[test]
    fn dispatch_into_appends_an_output_and_replaces_everything_with_a_failure() {
        let mut rng = Rng::native(Box::new(Highest));
        let mut out = vec![0xEE];
        program::__dispatch_into(OP_EMPTY_STATE, &[], &mut rng, &mut out).unwrap();
        program::__dispatch_into(
            OP_JSON_TO_WIRE + TYPE_ACTION,
            b"\"Left\"",
            &mut rng,
            &mut out,
        )
        .unwrap();
        assert_eq!(
            out,
            concat(&[
                vec![0xEE],
                encode(&domain::empty_state()),
                encode(&Action::Left)
            ])
        );
        let status =
            program::__dispatch_into(crate::ModelKind::Observation.op(), &[], &mut rng, &mut out);
        assert_eq!(status, Err(STATUS_UNSUPPORTED));
        assert_eq!(out, b"operation 2 is not defined by this program");
    }
}
