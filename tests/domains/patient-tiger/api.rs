//! Tiger: two doors, a tiger behind one of them and a treasure behind the other.
//!
//! The agent cannot see the tiger. It can listen, which tells it (not always truly) which side
//! the tiger is on, or open a door, which ends the episode.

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
    /// Open the left door (action 0). Ends the episode.
    OpenLeft,
    /// Open the right door (action 1). Ends the episode.
    OpenRight,
    /// Listen for the tiger (action 2).
    Listen,
}

/// What the agent perceives after acting. In JSON: "HEAR_LEFT", "HEAR_RIGHT", "NONE".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Observation {
    /// A growl from behind the left door (observation 0).
    HearLeft,
    /// A growl from behind the right door (observation 1).
    HearRight,
    /// Nothing heard (observation 2).
    None,
}

/// The state `initial_func` starts from before it draws the tiger's location.
pub fn empty_state() -> State {
    State { tiger_location: 0 }
}
