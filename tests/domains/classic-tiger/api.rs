//! Classic Tiger: two doors, a tiger behind one and a treasure behind the other; listening costs
//! 1, the tiger's door costs 100, the treasure's door gives 10, and the problem starts over
//! after every opening.

use serde::{Deserialize, Serialize};

/// The hidden state of the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct State {
    /// Where the tiger is: 0 behind the left door, 1 behind the right door.
    pub tiger_location: u8,
}

/// What the agent can do. In JSON: "OPEN_LEFT", "OPEN_RIGHT", "LISTEN".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Action {
    /// Open the left door (action 0); the problem then starts over.
    OpenLeft,
    /// Open the right door (action 1); the problem then starts over.
    OpenRight,
    /// Listen for the tiger (action 2).
    Listen,
}

/// What the agent hears after acting. In JSON: "HEAR_LEFT", "HEAR_RIGHT".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Observation {
    /// A growl from behind the left door (observation 0).
    HearLeft,
    /// A growl from behind the right door (observation 1).
    HearRight,
}

/// The state `initial_func` starts from before it draws the tiger's location.
pub fn empty_state() -> State {
    State { tiger_location: 0 }
}
