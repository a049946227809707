//! MiniGrid's demonstrator: a breadth-first search over (cell, direction) with turns and forward
//! moves, replanned every step. It heads for the goal, avoiding lava and walking through doors
//! (toggling a closed door, or a locked one while carrying the key, when it faces one on its
//! path); when the goal cannot be reached (Unlock's door is locked and the key is on the floor) it
//! first goes to face the key and picks it up. It sees the full state, as the paper's human
//! demonstrators saw the whole map. Like a person at a keyboard it sometimes bumps into what it
//! faces (a wall, the key, a locked door), so that the data shows blocked moves too, and now and
//! then slips into lava it faces, so that the data shows lava ending an episode.

use std::collections::VecDeque;

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

use super::ExpertMemory;

const EMPTY: u8 = 1;
const OPEN_DOOR: u8 = 4;
const CLOSED_DOOR: u8 = 5;
const LOCKED_DOOR: u8 = 6;
const KEY: u8 = 7;
const GOAL: u8 = 10;
const WALL: u8 = 2;

/// The probability of a deliberate bump (forward into a blocking cell in front).
const BUMP: f64 = 0.2;

/// The probability of a slip forward into lava when facing it, so that the data shows what
/// lava does (the episode ends with no reward), as a human demonstrator's mistakes would.
const LAVA_SLIP: f64 = 0.3;
const LAVA: u8 = 11;

/// The (dx, dy) step of each direction: 0 faces +x, 1 +y, 2 −x, 3 −y.
const DIR_TO_VEC: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// The parts of the state the expert plans with.
struct Scene {
    /// `grid[x][y]`, cell codes.
    grid: Vec<Vec<u8>>,
    pos: (i64, i64),
    dir: usize,
    carrying: Option<u8>,
}

/// A planned move (the search uses only these three).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Move {
    Left,
    Right,
    Forward,
}

impl Scene {
    fn parse(state: &Value) -> Option<Scene> {
        let grid = state["grid"]
            .as_array()?
            .iter()
            .map(|column| {
                column
                    .as_array()?
                    .iter()
                    .map(|c| c.as_u64().map(|v| v as u8))
                    .collect::<Option<Vec<u8>>>()
            })
            .collect::<Option<Vec<Vec<u8>>>>()?;
        let pos = (
            state["agent_pos"][0].as_i64()?,
            state["agent_pos"][1].as_i64()?,
        );
        let dir = (state["agent_dir"].as_u64()? % 4) as usize;
        let carrying = state["carrying"].as_u64().map(|c| c as u8);
        Some(Scene {
            grid,
            pos,
            dir,
            carrying,
        })
    }

    fn width(&self) -> i64 {
        self.grid.len() as i64
    }

    fn height(&self) -> i64 {
        self.grid.first().map_or(0, |c| c.len() as i64)
    }

    /// The cell code at `(x, y)`; outside the grid reads as wall.
    fn cell(&self, (x, y): (i64, i64)) -> u8 {
        if x < 0 || y < 0 || x >= self.width() || y >= self.height() {
            WALL
        } else {
            self.grid[x as usize][y as usize]
        }
    }

    /// The first cell holding `code`, scanning x then y.
    fn find(&self, code: u8) -> Option<(i64, i64)> {
        (0..self.width())
            .flat_map(|x| (0..self.height()).map(move |y| (x, y)))
            .find(|&c| self.cell(c) == code)
    }

    /// Whether the plan may walk through a cell (doors count: the expert toggles them open).
    fn passable(&self, code: u8) -> bool {
        match code {
            EMPTY | OPEN_DOOR | GOAL | CLOSED_DOOR => true,
            LOCKED_DOOR => self.carrying == Some(KEY),
            _ => false,
        }
    }

    /// Breadth-first search over (cell, direction) from the agent's pose to the nearest pose
    /// satisfying `arrived`: `None` if none is reachable, `Some(None)` if the agent is already
    /// there, else the first move of a shortest plan.
    fn first_move(&self, arrived: impl Fn((i64, i64), usize) -> bool) -> Option<Option<Move>> {
        if arrived(self.pos, self.dir) {
            return Some(None);
        }
        let (w, h) = (self.width(), self.height());
        let index = |(x, y): (i64, i64), d: usize| ((x * h + y) * 4) as usize + d;
        if self.pos.0 < 0 || self.pos.1 < 0 || self.pos.0 >= w || self.pos.1 >= h {
            return None;
        }
        let mut seen = vec![false; (w * h * 4) as usize];
        seen[index(self.pos, self.dir)] = true;
        let mut queue = VecDeque::new();
        queue.push_back((self.pos, self.dir, None::<Move>));
        while let Some((pos, dir, first)) = queue.pop_front() {
            let (dx, dy) = DIR_TO_VEC[dir];
            let ahead = (pos.0 + dx, pos.1 + dy);
            let mut next = vec![
                (pos, (dir + 3) % 4, Move::Left),
                (pos, (dir + 1) % 4, Move::Right),
            ];
            if self.passable(self.cell(ahead)) {
                next.insert(0, (ahead, dir, Move::Forward));
            }
            for (p, d, m) in next {
                if seen[index(p, d)] {
                    continue;
                }
                seen[index(p, d)] = true;
                let first = first.unwrap_or(m);
                if arrived(p, d) {
                    return Some(Some(first));
                }
                queue.push_back((p, d, Some(first)));
            }
        }
        None
    }

    /// The cell the agent faces.
    fn front(&self) -> (i64, i64) {
        let (dx, dy) = DIR_TO_VEC[self.dir];
        (self.pos.0 + dx, self.pos.1 + dy)
    }

    /// The action that carries out `m`: forward into a closed (or locked) door toggles it first.
    fn action(&self, m: Move) -> Value {
        let name = match m {
            Move::Left => "LEFT",
            Move::Right => "RIGHT",
            Move::Forward if matches!(self.cell(self.front()), CLOSED_DOOR | LOCKED_DOOR) => {
                "TOGGLE"
            }
            Move::Forward => "FORWARD",
        };
        Value::from(name)
    }
}

pub fn expert(state: &Value, _memory: &mut ExpertMemory, rng: &mut ChaCha8Rng) -> Option<Value> {
    let scene = Scene::parse(state)?;
    if matches!(scene.cell(scene.front()), WALL | KEY | LOCKED_DOOR) && rng.random_bool(BUMP) {
        return Some(Value::from("FORWARD"));
    }
    if scene.cell(scene.front()) == LAVA && rng.random_bool(LAVA_SLIP) {
        return Some(Value::from("FORWARD"));
    }
    if let Some(goal) = scene.find(GOAL) {
        match scene.first_move(|p, _| p == goal) {
            Some(Some(m)) => return Some(scene.action(m)),
            Some(None) => return None,
            None => {}
        }
    }
    if scene.carrying.is_none() {
        if let Some(key) = scene.find(KEY) {
            let facing = |p: (i64, i64), d: usize| {
                let (dx, dy) = DIR_TO_VEC[d];
                (p.0 + dx, p.1 + dy) == key
            };
            match scene.first_move(facing) {
                Some(Some(m)) => return Some(scene.action(m)),
                Some(None) => return Some(Value::from("PICKUP")),
                None => {}
            }
        }
    }
    None
}
