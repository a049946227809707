//! RockSample's demonstrator: it sees which rocks are good, walks to each good rock (nearest
//! first) and samples it, then walks east and exits; in half of the episodes it first checks one
//! rock with the sensor, so that the data shows readings too.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

use super::ExpertMemory;

/// The rocks' cells, as in `domains/rocksample/api.rs`.
const ROCKS: [(i64, i64); 2] = [(1, 1), (1, 4)];
/// The east column, from which EXIT ends the episode.
const EAST: i64 = 4;

/// The probability of sampling a bad rock the demonstrator stands on.
const BAD_SAMPLE: f64 = 0.15;

pub fn expert(state: &Value, memory: &mut ExpertMemory, rng: &mut ChaCha8Rng) -> Option<Value> {
    if memory.steps == 0 {
        // 0: check rock 0 first, 1: check rock 1 first, 2 or 3: no check.
        memory.plan = rng.random_range(0..4);
        if memory.plan < ROCKS.len() {
            return Some(Value::from(format!("CHECK_{}", memory.plan)));
        }
    }
    let x = state["x"].as_i64()?;
    let y = state["y"].as_i64()?;
    let rocks = state["rocks"].as_array()?;
    // A demonstrator's mistake, now and then: sampling a bad rock it stands on (−10).
    let on_bad_rock = ROCKS
        .iter()
        .zip(rocks)
        .any(|(&cell, good)| cell == (x, y) && good.as_bool() == Some(false));
    if on_bad_rock && rng.random_bool(BAD_SAMPLE) {
        return Some(Value::from("SAMPLE"));
    }
    let target = ROCKS
        .iter()
        .zip(rocks)
        .filter(|(_, good)| good.as_bool() == Some(true))
        .map(|(&cell, _)| cell)
        .min_by_key(|&(rx, ry)| (rx - x).abs() + (ry - y).abs());
    let action = match target {
        Some((rx, ry)) if (rx, ry) == (x, y) => "SAMPLE",
        Some((rx, ry)) => step_towards(x, y, rx, ry),
        None if x == EAST => "EXIT",
        None => "E",
    };
    Some(Value::from(action))
}

/// One move from `(x, y)` towards `(tx, ty)`, along x first (not at the target).
fn step_towards(x: i64, y: i64, tx: i64, ty: i64) -> &'static str {
    if tx > x {
        "E"
    } else if tx < x {
        "W"
    } else if ty > y {
        "N"
    } else {
        "S"
    }
}
