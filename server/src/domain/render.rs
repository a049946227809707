//! Text pictures of states and beliefs, for the command line, logs and (later) the web view.
//!
//! Pictures are drawn from a state's JSON, by its shape: a MiniGrid grid (`grid`, `agent_pos`),
//! a RockSample board (`rocks`), an object-search room (`furniture`, `apple`, `robot`), Tiger's
//! two doors (`tiger_location`); anything else prints as JSON. Coordinates are `(x, y)`; rows are
//! drawn with y growing downward for MiniGrid (as MiniGrid draws it) and upward for RockSample
//! and object search (where north is y + 1).

use std::collections::BTreeMap;

use serde_json::Value;

/// One character per MiniGrid cell code.
fn cell_char(code: u64) -> char {
    match code {
        0 => ' ',
        1 => '.',
        2 => '#',
        4 => '/',
        5 => 'D',
        6 => 'L',
        7 => 'K',
        8 => 'o',
        9 => 'B',
        10 => 'G',
        11 => '~',
        _ => '?',
    }
}

fn pair(v: &Value) -> Option<(i64, i64)> {
    Some((v.get(0)?.as_i64()?, v.get(1)?.as_i64()?))
}

/// A picture of one state.
pub fn state(state: &Value) -> String {
    if state.get("grid").is_some() && state.get("agent_pos").is_some() {
        minigrid(state)
    } else if state.get("rocks").is_some() {
        rocksample(state)
    } else if state.get("furniture").is_some() {
        room(state, None)
    } else if let Some(side) = state.get("tiger_location").and_then(Value::as_u64) {
        let [left, right] = if side == 0 {
            ["TIGER", "treasure"]
        } else {
            ["treasure", "TIGER"]
        };
        format!("[ left door: {left} ]  [ right door: {right} ]\n")
    } else {
        serde_json::to_string_pretty(state).unwrap_or_default() + "\n"
    }
}

/// A picture of one observation: an egocentric MiniGrid view (`image`, the agent drawn as `^`
/// looking up) with the other fields below it; anything else prints as JSON.
pub fn observation(observation: &Value) -> String {
    let Some(image) = observation.get("image").and_then(Value::as_array) else {
        return serde_json::to_string_pretty(observation).unwrap_or_default() + "\n";
    };
    let columns: Vec<Vec<u64>> = image
        .iter()
        .map(|c| {
            c.as_array()
                .into_iter()
                .flatten()
                .filter_map(Value::as_u64)
                .collect()
        })
        .collect();
    let height = columns.iter().map(Vec::len).max().unwrap_or(0);
    let mut out = String::new();
    for y in 0..height {
        for column in &columns {
            out.push(match column.get(y).copied() {
                Some(12) => '^',
                Some(code) => cell_char(code),
                None => ' ',
            });
        }
        out.push('\n');
    }
    if let Value::Object(fields) = observation {
        for (key, value) in fields.iter().filter(|(k, _)| k.as_str() != "image") {
            out.push_str(&format!("{key}: {value}\n"));
        }
    }
    out
}

fn minigrid(state: &Value) -> String {
    let grid: Vec<Vec<u64>> = state["grid"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|col| {
            col.as_array()
                .into_iter()
                .flatten()
                .filter_map(Value::as_u64)
                .collect()
        })
        .collect();
    let agent = pair(&state["agent_pos"]);
    let arrow = match state["agent_dir"].as_u64() {
        Some(0) => '>',
        Some(1) => 'v',
        Some(2) => '<',
        _ => '^',
    };
    let height = grid.iter().map(Vec::len).max().unwrap_or(0);
    let mut out = String::new();
    for y in 0..height {
        for (x, column) in grid.iter().enumerate() {
            let here = agent == Some((x as i64, y as i64));
            out.push(if here {
                arrow
            } else {
                cell_char(column.get(y).copied().unwrap_or(0))
            });
        }
        out.push('\n');
    }
    if let Some(code) = state["carrying"].as_u64() {
        out.push_str(&format!("carrying {}\n", cell_char(code)));
    }
    out
}

fn rocksample(state: &Value) -> String {
    const ROCKS: [(i64, i64); 2] = [(1, 1), (1, 4)];
    let agent = (
        state["x"].as_i64().unwrap_or(-1),
        state["y"].as_i64().unwrap_or(-1),
    );
    let mut out = String::new();
    for y in (0..5).rev() {
        for x in 0..5 {
            let rock = ROCKS.iter().position(|&r| r == (x, y));
            let c = if (x, y) == agent {
                'A'
            } else if let Some(i) = rock {
                if state["rocks"][i] == true {
                    'G'
                } else {
                    'b'
                }
            } else {
                '.'
            };
            out.push(c);
        }
        out.push_str(if y == 0 {
            "  (G good rock, b bad rock, A agent; exit east)\n"
        } else {
            "\n"
        });
    }
    out
}

/// An object-search room: `@` the robot, `a` the apple, furniture by the first letter of its class
/// (upper case); with `counts`, each cell shows how much weight puts the apple there.
fn room(state: &Value, counts: Option<&BTreeMap<(i64, i64), f64>>) -> String {
    let width = state["width"].as_i64().unwrap_or(0);
    let height = state["height"].as_i64().unwrap_or(0);
    let mut furniture: BTreeMap<(i64, i64), char> = BTreeMap::new();
    for item in state["furniture"].as_array().into_iter().flatten() {
        let class = item["class"].as_str().unwrap_or("?");
        let c = class.chars().next().unwrap_or('?').to_ascii_uppercase();
        for cell in item["cells"].as_array().into_iter().flatten() {
            if let Some(p) = pair(cell) {
                furniture.insert(p, c);
            }
        }
    }
    let robot = pair(&state["robot"]);
    let apple = pair(&state["apple"]);
    let mut out = String::new();
    for y in (0..height).rev() {
        for x in 0..width {
            let p = (x, y);
            let c = match counts {
                Some(counts) if counts.contains_key(&p) => digit(counts[&p]),
                _ if Some(p) == robot => '@',
                _ if counts.is_none() && Some(p) == apple => 'a',
                _ => furniture.get(&p).copied().unwrap_or('.'),
            };
            out.push(c);
        }
        out.push('\n');
    }
    out
}

/// A weight in (0, 1] as one character: 1-9 tenths, `*` for all of it.
fn digit(weight: f64) -> char {
    if weight >= 0.95 {
        '*'
    } else {
        char::from_digit(((weight * 10.0).round() as u32).clamp(1, 9), 10).unwrap_or('?')
    }
}

/// Where a state's hidden object is: the apple, or MiniGrid's goal.
fn hidden_cell(state: &Value) -> Option<(i64, i64)> {
    if let Some(apple) = state.get("apple").and_then(pair) {
        return Some(apple);
    }
    let grid = state.get("grid")?.as_array()?;
    for (x, column) in grid.iter().enumerate() {
        for (y, code) in column.as_array()?.iter().enumerate() {
            if code.as_u64() == Some(10) {
                return Some((x as i64, y as i64));
            }
        }
    }
    None
}

/// A picture of a belief (weighted states): how much weight puts the hidden object at each
/// cell, drawn over the most likely state's map (digits are tenths of the weight, `*` all of it).
pub fn belief(particles: &[(Value, f64)]) -> String {
    let Some((best, _)) = particles.iter().max_by(|a, b| a.1.total_cmp(&b.1)) else {
        return "empty belief\n".to_string();
    };
    let total: f64 = particles.iter().map(|(_, w)| w).sum();
    if let Some(side) = best.get("tiger_location") {
        let _ = side;
        let left: f64 = particles
            .iter()
            .filter(|(s, _)| s["tiger_location"] == 0)
            .map(|(_, w)| w)
            .sum();
        return format!(
            "P(tiger left) = {:.3}, P(tiger right) = {:.3}\n",
            left / total,
            1.0 - left / total
        );
    }
    let mut counts: BTreeMap<(i64, i64), f64> = BTreeMap::new();
    for (s, w) in particles {
        if let Some(p) = hidden_cell(s) {
            *counts.entry(p).or_insert(0.0) += w / total;
        }
    }
    if best.get("furniture").is_some() {
        return room(best, Some(&counts));
    }
    if best.get("grid").is_some() {
        let picture = minigrid(best);
        let mut lines: Vec<Vec<char>> = picture.lines().map(|l| l.chars().collect()).collect();
        for (&(x, y), &w) in &counts {
            if let Some(c) = lines
                .get_mut(y as usize)
                .and_then(|l| l.get_mut(x as usize))
            {
                *c = digit(w);
            }
        }
        return lines
            .into_iter()
            .map(|l| l.into_iter().collect::<String>() + "\n")
            .collect();
    }
    state(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn draws_a_minigrid_state_with_the_agent_arrow() {
        let grid: Vec<Vec<u8>> = (0..3)
            .map(|x| {
                (0..3)
                    .map(|y| if x == 1 && y == 1 { 1 } else { 2 })
                    .collect()
            })
            .collect();
        let s = json!({"grid": grid, "agent_pos": [1, 1], "agent_dir": 1, "carrying": null});
        assert_eq!(state(&s), "###\n#v#\n###\n");
    }

    #[test]
    fn a_belief_counts_where_the_hidden_object_is() {
        let room = |apple: [i64; 2]| {
            json!({"width": 3, "height": 1, "robot": [0, 0], "apple": apple, "holding": false,
                   "furniture": [{"class": "table", "cells": [[1, 0], [2, 0]]}]})
        };
        let picture = belief(&[(room([1, 0]), 0.5), (room([2, 0]), 0.5)]);
        assert_eq!(picture, "@55\n");
        let tiger = belief(&[
            (json!({"tiger_location": 0}), 3.0),
            (json!({"tiger_location": 1}), 1.0),
        ]);
        assert!(tiger.contains("P(tiger left) = 0.750"), "{tiger}");
    }
}
