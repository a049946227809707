//! A store of bytes of any length.

use serde::{Deserialize, Serialize};

/// The hidden state: the bytes.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct State {
    pub data: Vec<u8>,
}

/// The one action. In JSON: "WAIT".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Action {
    Wait,
}

/// What is seen: how many bytes there are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Observation {
    pub size: u32,
}

/// The state `initial_func` starts from.
pub fn empty_state() -> State {
    State { data: Vec::new() }
}
