//! Object search (small-cabinets): a robot looks for an apple in a small room with furniture.
//!
//! The room is a grid of cells `(x, y)`, zero-based; north is +y and east is +x. Each piece of
//! furniture occupies some cells and has a class. The map (the room's size and its furniture) is
//! known and never changes; the apple lies on one furniture cell, and the robot does not know
//! which until it sees it. The robot sees every cell within `VIEW_RADIUS` of its own cell
//! (Euclidean distance, furniture does not block the view).

use serde::{Deserialize, Serialize};

/// The room's width: `x` ranges over `0..WIDTH`.
pub const WIDTH: i32 = 6;
/// The room's height: `y` ranges over `0..HEIGHT`.
pub const HEIGHT: i32 = 6;
/// The robot sees the cell `(x, y)` when `(x - rx)² + (y - ry)² <= VIEW_RADIUS²`, `(rx, ry)`
/// being the robot's cell.
pub const VIEW_RADIUS: i32 = 2;

/// One piece of furniture. Its cells are blocked: the robot cannot stand on them.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Furniture {
    /// What it is: "drawer_cabinet", "round_table", "rectangular_table", "chair", "shelf" or
    /// "couch".
    pub class: String,
    /// The cells it occupies, each `(x, y)` (JSON `[x, y]`).
    pub cells: Vec<(i32, i32)>,
}

/// The hidden state of the world. In JSON: `{"robot": [x, y], "apple": [x, y], "holding": bool,
/// "furniture": [{"class": "...", "cells": [[x, y], ...]}, ...], "width": w, "height": h}`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct State {
    /// The robot's cell `(x, y)`; always a free cell (inside the room, not furniture).
    pub robot: (i32, i32),
    /// The apple's cell `(x, y)`; it lies on a furniture cell.
    pub apple: (i32, i32),
    /// Whether the robot holds the apple (it picked it up; the episode is then over).
    pub holding: bool,
    /// The room's furniture (the same in every state: the map is known).
    pub furniture: Vec<Furniture>,
    /// The room's width (`WIDTH`).
    pub width: i32,
    /// The room's height (`HEIGHT`).
    pub height: i32,
}

/// What the robot can do. In JSON: "NORTH", "SOUTH", "EAST", "WEST", "PICK" (action numbers 0
/// to 4 in that order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Action {
    /// Move one cell north, `y + 1` (action 0); the robot stays put if that cell is outside the
    /// room or furniture.
    North,
    /// Move one cell south, `y - 1` (action 1); blocked as for `North`.
    South,
    /// Move one cell east, `x + 1` (action 2); blocked as for `North`.
    East,
    /// Move one cell west, `x - 1` (action 3); blocked as for `North`.
    West,
    /// Try to pick up the apple (action 4); this works only when the apple's cell is next to the
    /// robot's cell, diagonals included (`max(|dx|, |dy|) <= 1`).
    Pick,
}

/// What the robot perceives after acting. In JSON: `{"robot": [x, y], "apple": null | [x, y],
/// "holding": bool}`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Observation {
    /// The robot's cell after the action (the robot always knows where it is).
    pub robot: (i32, i32),
    /// The apple's cell if it is within the robot's view after the action, else `None` (JSON
    /// `null`: the apple is not on any cell in view).
    pub apple: Option<(i32, i32)>,
    /// Whether the robot holds the apple after the action.
    pub holding: bool,
}

fn item(class: &str, cells: &[(i32, i32)]) -> Furniture {
    Furniture {
        class: class.to_string(),
        cells: cells.to_vec(),
    }
}

/// The state `initial_func` starts from: the room's fixed furniture, the robot at (0, 0), the
/// apple not yet placed (at the placeholder (0, 0)) and not held.
pub fn empty_state() -> State {
    State {
        robot: (0, 0),
        apple: (0, 0),
        holding: false,
        furniture: vec![
            item("drawer_cabinet", &[(5, 0), (5, 1)]),
            item("rectangular_table", &[(2, 2), (3, 2)]),
            item("chair", &[(2, 1)]),
            item("drawer_cabinet", &[(0, 5), (1, 5)]),
            item("chair", &[(3, 3)]),
            item("shelf", &[(0, 2), (0, 3)]),
            item("drawer_cabinet", &[(5, 4), (5, 5)]),
        ],
        width: WIDTH,
        height: HEIGHT,
    }
}
