//! RockSample (5, 2): a rover on a 5×5 grid with two rocks, each either good or bad.
//!
//! The rover always knows where it is, but not which rocks are good. It can check a rock from
//! afar with a noisy sensor (the closer, the more reliable), sample the rock it stands on, and
//! leave the grid through its east edge. Coordinates are `(x, y)`, zero-based; north is +y and
//! east is +x.

use serde::{Deserialize, Serialize};

/// The grid is `SIZE` × `SIZE`: `x` and `y` both range over `0..SIZE` (0 to 4).
pub const SIZE: i32 = 5;

/// The rocks' cells, `(x, y)`: rock 0 is at (1, 1) and rock 1 at (1, 4). They never move.
pub const ROCKS: [(i32, i32); 2] = [(1, 1), (1, 4)];

/// The hidden state of the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct State {
    /// The rover's column, 0 (west edge) to 4 (east edge).
    pub x: i32,
    /// The rover's row, 0 (south edge) to 4 (north edge).
    pub y: i32,
    /// `rocks[i]` is `true` when rock `i` (at `ROCKS[i]`) is good, `false` when it is bad.
    pub rocks: [bool; 2],
}

/// What the rover can do. In JSON: "N", "S", "E", "W", "SAMPLE", "EXIT", "CHECK_0", "CHECK_1"
/// (action numbers 0 to 7 in that order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Action {
    /// Move one cell north: `y + 1` (action 0).
    #[serde(rename = "N")]
    North,
    /// Move one cell south: `y - 1` (action 1).
    #[serde(rename = "S")]
    South,
    /// Move one cell east: `x + 1` (action 2).
    #[serde(rename = "E")]
    East,
    /// Move one cell west: `x - 1` (action 3).
    #[serde(rename = "W")]
    West,
    /// Sample the rock on the rover's cell, if there is one (action 4).
    #[serde(rename = "SAMPLE")]
    Sample,
    /// Leave the grid; only possible from the east column (action 5).
    #[serde(rename = "EXIT")]
    Exit,
    /// Point the sensor at rock 0 (action 6).
    #[serde(rename = "CHECK_0")]
    Check0,
    /// Point the sensor at rock 1 (action 7).
    #[serde(rename = "CHECK_1")]
    Check1,
}

/// What the rover perceives after every action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Observation {
    /// The rover's column after the action.
    pub x: i32,
    /// The rover's row after the action.
    pub y: i32,
    /// After `CHECK_0` or `CHECK_1`, the index of the rock checked (0 or 1); otherwise `None`
    /// (JSON `null`).
    pub checked: Option<u8>,
    /// After a check, the sensor's reading: `true` means the rock seems good, `false` bad;
    /// otherwise `None` (JSON `null`).
    pub reading: Option<bool>,
}

/// The state `initial_func` starts from: the rover at (0, 0) and both rocks bad, before the
/// rover's position and the rocks' qualities are drawn.
pub fn empty_state() -> State {
    State {
        x: 0,
        y: 0,
        rocks: [false, false],
    }
}
