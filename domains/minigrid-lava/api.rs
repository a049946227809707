//! MiniGrid Lava: a 10×10 grid (walls on the border), start (1, 1) facing +x, goal (8, 8); a
//! vertical column of lava at a random x in 2..=7 spans y 1..=8 except a one-cell gap at a
//! random y.
//!
//! The world is a grid of cells indexed `grid[x][y]` (x is the column, 0..W, y is the row, 0..H;
//! y grows downwards). Each cell holds one cell code (below). The agent is not stored in the
//! grid: its position, direction and carried object are separate fields. The agent sees a 3×3
//! patch in front of it, plus its own position, direction and carried object, so only the grid's
//! contents are hidden.

use serde::{Deserialize, Serialize};

/// Cell code: never seen (not used in states).
pub const UNSEEN: u8 = 0;
/// Cell code: an empty floor cell.
pub const EMPTY: u8 = 1;
/// Cell code: a wall (impassable).
pub const WALL: u8 = 2;
/// Cell code: an open door (passable).
pub const OPEN_DOOR: u8 = 4;
/// Cell code: a closed door (impassable until toggled open).
pub const CLOSED_DOOR: u8 = 5;
/// Cell code: a locked door (impassable; toggling it while carrying a key opens it).
pub const LOCKED_DOOR: u8 = 6;
/// Cell code: a key (impassable; can be picked up).
pub const KEY: u8 = 7;
/// Cell code: a ball (impassable; can be picked up).
pub const BALL: u8 = 8;
/// Cell code: a box (impassable).
pub const BOX: u8 = 9;
/// Cell code: the goal (passable; stepping onto it ends the episode with reward 1).
pub const GOAL: u8 = 10;
/// Cell code: lava (passable; stepping onto it ends the episode with reward 0).
pub const LAVA: u8 = 11;
/// Cell code: the agent (only in observations, at `image[1][2]`).
pub const AGENT: u8 = 12;

/// The (dx, dy) step of each direction: 0 faces +x, 1 faces +y, 2 faces −x, 3 faces −y.
/// Turning left makes direction d into (d + 3) % 4, turning right into (d + 1) % 4.
pub const DIR_TO_VEC: [(i32, i32); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// The full state of the world.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct State {
    /// The cells, `grid[x][y]`: `grid.len()` is the width W, `grid[x].len()` the height H.
    /// Holds walls, doors, keys, balls, boxes, the goal and lava (cell codes above), never the
    /// agent.
    pub grid: Vec<Vec<u8>>,
    /// The agent's cell `(x, y)` (JSON `[x, y]`).
    pub agent_pos: (i32, i32),
    /// The direction the agent faces: 0 +x, 1 +y, 2 −x, 3 −y (see `DIR_TO_VEC`).
    pub agent_dir: u8,
    /// The cell code of the object the agent carries (e.g. `KEY`), or `None` (JSON `null`).
    pub carrying: Option<u8>,
}

/// What the agent can do. In JSON: "LEFT", "RIGHT", "FORWARD", "PICKUP", "DROP", "TOGGLE".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Action {
    /// Turn left in place (action 0): direction d becomes (d + 3) % 4.
    Left,
    /// Turn right in place (action 1): direction d becomes (d + 1) % 4.
    Right,
    /// Move one cell forward (action 2), unless the cell in front is a wall, key, ball, box,
    /// closed door or locked door (then nothing changes).
    Forward,
    /// Pick up the key or ball in front (action 3) when carrying nothing; its cell becomes empty.
    Pickup,
    /// Put the carried object on the cell in front (action 4) if that cell is empty.
    Drop,
    /// Toggle the door in front (action 5): a closed door opens, an open door closes, a locked
    /// door opens only when the agent carries a key.
    Toggle,
}

/// What the agent perceives after acting.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Observation {
    /// The 3×3 view in front of the agent, `image[i][j]` (cell codes), rotated so that the agent
    /// looks "up": i = 0 left, 1 centre, 2 right; j = 0 two cells ahead, 1 one cell ahead, 2 the
    /// agent's own row. With f = `DIR_TO_VEC[agent_dir]` and r = `DIR_TO_VEC[(agent_dir + 1) % 4]`,
    /// `image[i][j]` shows the world cell `agent_pos + f * (2 - j) + r * (i - 1)`. Cells outside
    /// the grid read `WALL`; walls do not block the view; `image[1][2]` is always `AGENT` (12).
    pub image: Vec<Vec<u8>>,
    /// The agent's cell `(x, y)` (JSON `[x, y]`).
    pub agent_pos: (i32, i32),
    /// The direction the agent faces: 0 +x, 1 +y, 2 −x, 3 −y.
    pub agent_dir: u8,
    /// The cell code of the object the agent carries, or `None` (JSON `null`).
    pub carrying: Option<u8>,
}

/// The state `initial_func` starts from: a 10×10 grid of empty cells (no walls yet), the agent at
/// (0, 0) facing +x, carrying nothing. `initial_func` builds the walls, the lava, the goal and the
/// agent.
pub fn empty_state() -> State {
    State {
        grid: vec![vec![EMPTY; 10]; 10],
        agent_pos: (0, 0),
        agent_dir: 0,
        carrying: None,
    }
}
