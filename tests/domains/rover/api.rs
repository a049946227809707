//! A rover on a track of five cells with a charger at the east end, and a beacon that tells (not
//! always truly) whether the rover is near the charger.

use serde::{Deserialize, Serialize};

/// The track's cells are 0 (west end) to `CELLS - 1` (east end).
pub const CELLS: u8 = 5;
/// The charger's cell.
pub const CHARGER: u8 = 4;
/// The battery holds at most this many charges.
pub const FULL: u8 = 2;

/// Where the rover is and how many charges its battery holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rover {
    /// 0 (west end) to 4 (east end).
    pub cell: u8,
    /// 0 to `FULL`.
    pub charge: u8,
}

/// What the rover can do. In JSON: "west", "east", "plug".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Drive {
    /// Drive one cell west (stays at the west end); costs 1.
    West,
    /// Drive one cell east (stays at the east end); costs 1.
    East,
    /// Plug in: at the charger, one charge more (+5) until the battery is full; elsewhere a
    /// wasted effort (−2).
    Plug,
}

/// What the beacon says after each action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Beacon {
    /// Whether the rover seems to be near the charger (cells 3 and 4); wrong one time in ten.
    pub near: bool,
}

pub type State = Rover;
pub type Action = Drive;
pub type Observation = Beacon;

/// The state `initial_func` starts from.
pub fn empty_state() -> Rover {
    Rover { cell: 0, charge: 0 }
}
