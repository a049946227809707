//! A noisy corridor of 12 cells with a docking station at the far end (cell 11).
//!
//! The robot does not know its cell: it starts in one of the first four, its moves sometimes
//! fail or slip, and its position sensor is off by one cell now and then.

use serde::{Deserialize, Serialize};

/// Cells are numbered 0 (the near wall) to `LAST` (the far wall, where the dock is).
pub const LAST: u8 = 11;

/// The hidden state of the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct State {
    /// The robot's cell, 0 to 11.
    pub position: u8,
}

/// What the robot can do. In JSON: "LEFT", "RIGHT", "DOCK".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Action {
    /// Move toward cell 0 (action 0).
    Left,
    /// Move toward cell 11 (action 1).
    Right,
    /// Try to dock (action 2): it works only in cell 11.
    Dock,
}

/// What the robot perceives after acting.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Observation {
    /// The cell the position sensor reports, 0 to 11.
    pub sensed: u8,
}

/// The state `initial_func` starts from before it draws the robot's cell.
pub fn empty_state() -> State {
    State { position: 0 }
}
