//! Object search's demonstrator: it sees where the apple is, walks (breadth-first over the free
//! cells) to the nearest cell next to the apple, diagonals included, and picks it up.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use rand_chacha::ChaCha8Rng;
use serde_json::Value;

use super::ExpertMemory;

type Cell = (i64, i64);

/// The moves in the domain's action order, with their displacements.
const MOVES: [(&str, Cell); 4] = [
    ("NORTH", (0, 1)),
    ("SOUTH", (0, -1)),
    ("EAST", (1, 0)),
    ("WEST", (-1, 0)),
];

pub fn expert(state: &Value, _memory: &mut ExpertMemory, _rng: &mut ChaCha8Rng) -> Option<Value> {
    let robot = cell(&state["robot"])?;
    let apple = cell(&state["apple"])?;
    let width = state["width"].as_i64()?;
    let height = state["height"].as_i64()?;
    let mut blocked = BTreeSet::new();
    for item in state["furniture"].as_array()? {
        for c in item["cells"].as_array()? {
            blocked.insert(cell(c)?);
        }
    }
    let free =
        |c: Cell| c.0 >= 0 && c.1 >= 0 && c.0 < width && c.1 < height && !blocked.contains(&c);
    let next_to_apple = |c: Cell| (c.0 - apple.0).abs() <= 1 && (c.1 - apple.1).abs() <= 1;
    if next_to_apple(robot) {
        return Some(Value::from("PICK"));
    }
    // Breadth-first search from the robot, remembering each cell's first move.
    let mut first_move = BTreeMap::new();
    let mut queue = VecDeque::new();
    first_move.insert(robot, "");
    queue.push_back(robot);
    while let Some(c) = queue.pop_front() {
        for (name, (dx, dy)) in MOVES {
            let n = (c.0 + dx, c.1 + dy);
            if !free(n) || first_move.contains_key(&n) {
                continue;
            }
            let first = if c == robot { name } else { first_move[&c] };
            if next_to_apple(n) {
                return Some(Value::from(first));
            }
            first_move.insert(n, first);
            queue.push_back(n);
        }
    }
    None
}

/// A JSON `[x, y]` as a cell.
fn cell(value: &Value) -> Option<Cell> {
    Some((value.get(0)?.as_i64()?, value.get(1)?.as_i64()?))
}
