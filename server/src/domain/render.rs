//! Text pictures of states, observations and beliefs, for the command line, the API's answers
//! and logs.
//!
//! A domain says how its JSON is drawn in its `[picture]` description ([`Picture`]): a board of
//! cells (a grid of codes, fixed places, areas, marks at positions, y growing up or down) with
//! lines for its categorical fields below it, an observation's egocentric view drawn like the
//! grid. Without a description a value is drawn by its shape alone: a field that is a list of
//! columns of numbers as a grid of digits (`0`-`9`, then `a`-`z`), the other fields as
//! `key: value` lines, anything else as JSON. No domain and no field is known here by its name.

use std::collections::BTreeMap;

use serde_json::Value;

use super::picture::{Category, Extent, Mark, Picture, YAxis, MAX_CELLS};

/// A value read as a code: a number, or `false`/`true` as 0/1.
fn code_of(value: &Value) -> Option<u64> {
    value.as_u64().or_else(|| value.as_bool().map(u64::from))
}

fn pair(value: &Value) -> Option<(i64, i64)> {
    Some((value.get(0)?.as_i64()?, value.get(1)?.as_i64()?))
}

/// A list of columns of codes (`grid[x][y]`), what is not a code left out.
fn columns(value: &Value) -> Option<Vec<Vec<u64>>> {
    let columns: Vec<Vec<u64>> = value
        .as_array()?
        .iter()
        .map(|column| {
            Some(
                column
                    .as_array()?
                    .iter()
                    .filter_map(Value::as_u64)
                    .collect(),
            )
        })
        .collect::<Option<_>>()?;
    (!columns.is_empty()).then_some(columns)
}

/// A board being drawn: one character per cell, column by column.
struct Board {
    width: usize,
    height: usize,
    cells: Vec<char>,
    y_up: bool,
}

impl Board {
    fn new(width: usize, height: usize, y_up: bool) -> Board {
        Board {
            width,
            height,
            cells: vec!['.'; width * height],
            y_up,
        }
    }

    fn index(&self, (x, y): (i64, i64)) -> Option<usize> {
        let (x, y) = (usize::try_from(x).ok()?, usize::try_from(y).ok()?);
        (x < self.width && y < self.height).then_some(x * self.height + y)
    }

    fn set(&mut self, cell: (i64, i64), c: char) {
        if let Some(i) = self.index(cell) {
            self.cells[i] = c;
        }
    }

    /// The rows, top first, `note` beside the last.
    fn draw(&self, note: Option<&str>) -> String {
        let rows: Vec<usize> = if self.y_up {
            (0..self.height).rev().collect()
        } else {
            (0..self.height).collect()
        };
        let mut out = String::new();
        for (n, &y) in rows.iter().enumerate() {
            out.extend((0..self.width).map(|x| self.cells[x * self.height + y]));
            if let (Some(note), true) = (note, n + 1 == rows.len()) {
                out.push_str(&format!("  ({note})"));
            }
            out.push('\n');
        }
        out
    }
}

fn extent(state: &Value, extent: &Extent) -> Option<usize> {
    let n = match extent {
        Extent::Cells(n) => *n,
        Extent::Field(field) => state.get(field)?.as_u64()?,
    };
    if (1..=MAX_CELLS).contains(&n) {
        usize::try_from(n).ok()
    } else {
        None
    }
}

fn code_char(picture: &Picture, code: u64) -> char {
    picture.code(code).map_or('?', |c| c.char)
}

/// Where `mark` is in `state`.
fn mark_cell(state: &Value, mark: &Mark) -> Option<(i64, i64)> {
    if let Some(field) = &mark.field {
        return pair(state.get(field)?);
    }
    let x = state.get(mark.x.as_deref()?)?.as_i64()?;
    let y = match &mark.y {
        Some(field) => state.get(field)?.as_i64()?,
        None => 0,
    };
    Some((x, y))
}

/// The arrow of a mark that faces a direction, as the board is drawn.
fn arrow(picture: &Picture, state: &Value, mark: &Mark) -> Option<char> {
    let direction = state.get(mark.facing.as_deref()?)?.as_u64()?;
    let [dx, dy] = *picture.directions.get(usize::try_from(direction).ok()?)?;
    let down = picture.y_axis == YAxis::Down;
    match (dx, dy) {
        (1, 0) => Some('>'),
        (-1, 0) => Some('<'),
        (0, 1) => Some(if down { 'v' } else { '^' }),
        (0, -1) => Some(if down { '^' } else { 'v' }),
        _ => None,
    }
}

/// The codes of the fixed places of `state`, cell by cell.
fn place_codes<'a>(
    picture: &'a Picture,
    state: &'a Value,
) -> impl Iterator<Item = ((i64, i64), u64)> + 'a {
    picture.places.iter().flat_map(move |place| {
        place.at.iter().enumerate().filter_map(move |(i, &[x, y])| {
            let code = match &place.field {
                Some(field) => code_of(state.get(field)?.get(i)?)?,
                None => place.code?,
            };
            Some(((x, y), code))
        })
    })
}

/// The board of `state` as `picture` describes it, the mark named `hidden` left out.
fn board(picture: &Picture, state: &Value, hidden: Option<&str>) -> Option<Board> {
    if !picture.has_board() {
        return None;
    }
    let y_up = picture.y_axis == YAxis::Up;
    let mut board = match &picture.grid {
        Some(field) => {
            let grid = columns(state.get(field)?)?;
            let height = grid.iter().map(Vec::len).max().unwrap_or(0);
            let mut board = Board::new(grid.len(), height, y_up);
            for (x, column) in grid.iter().enumerate() {
                for (y, &code) in column.iter().enumerate() {
                    board.set((x as i64, y as i64), code_char(picture, code));
                }
            }
            board
        }
        None => Board::new(
            extent(state, picture.width.as_ref()?)?,
            extent(state, picture.height.as_ref()?)?,
            y_up,
        ),
    };
    for (cell, code) in place_codes(picture, state) {
        board.set(cell, code_char(picture, code));
    }
    for area in &picture.areas {
        for item in state
            .get(&area.field)
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let label = area.label.as_ref().and_then(|l| item.get(l)?.as_str());
            let c = match label {
                Some(label) => label.chars().next().unwrap_or('?').to_ascii_uppercase(),
                None => area.char.unwrap_or('?'),
            };
            for cell in item
                .get(&area.cells)
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                if let Some(cell) = pair(cell) {
                    board.set(cell, c);
                }
            }
        }
    }
    for mark in picture
        .marks
        .iter()
        .filter(|m| Some(m.name.as_str()) != hidden)
    {
        if let Some(cell) = mark_cell(state, mark) {
            board.set(cell, arrow(picture, state, mark).unwrap_or(mark.char));
        }
    }
    Some(board)
}

/// The cells where `state` has the thing `name` names: a mark's cell, or every cell holding a
/// code of that name.
fn located(picture: &Picture, state: &Value, name: &str) -> Vec<(i64, i64)> {
    if let Some(mark) = picture.marks.iter().find(|m| m.name == name) {
        return mark_cell(state, mark).into_iter().collect();
    }
    let named = |code: u64| picture.code(code).is_some_and(|c| c.name == name);
    let mut cells: Vec<(i64, i64)> = place_codes(picture, state)
        .filter(|&(_, code)| named(code))
        .map(|(cell, _)| cell)
        .collect();
    if let Some(grid) = picture.grid.as_ref().and_then(|f| columns(state.get(f)?)) {
        for (x, column) in grid.iter().enumerate() {
            for (y, &code) in column.iter().enumerate() {
                if named(code) {
                    cells.push((x as i64, y as i64));
                }
            }
        }
    }
    cells
}

/// A categorical field's line for `state` (none when it holds null).
fn category_line(picture: &Picture, category: &Category, state: &Value) -> Option<String> {
    let value = state.get(&category.field)?;
    if value.is_null() {
        return None;
    }
    let what = &category.what;
    let Some(code) = code_of(value) else {
        return Some(format!("{what}: {value}\n"));
    };
    let index = usize::try_from(code).ok();
    if let (Some(slot), Some(here), Some(elsewhere)) =
        (&category.slot, &category.here, &category.elsewhere)
    {
        let places: Vec<String> = category
            .names
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let shown = if Some(i) == index { here } else { elsewhere };
                format!("[ {name} {slot}: {shown} ]")
            })
            .collect();
        return Some(places.join("  ") + "\n");
    }
    let name = if category.names.is_empty() {
        picture.code(code).map(|c| c.name.clone())
    } else {
        index.and_then(|i| category.names.get(i).cloned())
    };
    Some(format!(
        "{what}: {}\n",
        name.unwrap_or_else(|| value.to_string())
    ))
}

/// A state as `picture` describes it (none when the description draws nothing of it).
fn described(picture: &Picture, state: &Value) -> Option<String> {
    let mut out =
        board(picture, state, None).map_or_else(String::new, |b| b.draw(picture.note.as_deref()));
    for category in &picture.categories {
        out.extend(category_line(picture, category, state));
    }
    (!out.is_empty()).then_some(out)
}

/// One character per code when nothing names the codes: `0`-`9`, then `a`-`z`.
fn generic_char(code: u64) -> char {
    u32::try_from(code)
        .ok()
        .and_then(|c| char::from_digit(c, 36))
        .unwrap_or('?')
}

/// A value drawn by its shape alone: its first field that is a list of columns of numbers as a
/// grid (y down), the other fields as `key: value` lines; anything else as JSON.
fn generic(value: &Value) -> String {
    let grid = value.as_object().and_then(|fields| {
        fields.iter().find_map(|(key, v)| {
            let grid = columns(v)?;
            let n = v.as_array()?.first()?.as_array()?.len();
            let rectangular = n > 0
                && grid.iter().all(|c| c.len() == n)
                && v.as_array()?
                    .iter()
                    .all(|c| c.as_array().is_some_and(|c| c.len() == n));
            rectangular.then_some((key, grid))
        })
    });
    let (Some((key, grid)), Value::Object(fields)) = (grid, value) else {
        return serde_json::to_string_pretty(value).unwrap_or_default() + "\n";
    };
    let height = grid[0].len();
    let mut out = String::new();
    for y in 0..height {
        out.extend(grid.iter().map(|column| generic_char(column[y])));
        out.push('\n');
    }
    for (k, v) in fields.iter().filter(|(k, _)| *k != key) {
        out.push_str(&format!("{k}: {v}\n"));
    }
    out
}

/// A picture of one state: as the domain's description says, else by its shape.
pub fn state(state: &Value, picture: Option<&Picture>) -> String {
    picture
        .and_then(|p| described(p, state))
        .unwrap_or_else(|| generic(state))
}

/// A picture of one observation: the description's egocentric `view` (its cells by their
/// codes' characters) with the other fields below it; else by its shape.
pub fn observation(observation: &Value, picture: Option<&Picture>) -> String {
    let view = picture.and_then(|p| {
        let field = p.view.as_ref()?;
        Some((p, field, columns(observation.get(field)?)?))
    });
    let (Some((picture, field, columns)), Value::Object(fields)) = (view, observation) else {
        return generic(observation);
    };
    let height = columns.iter().map(Vec::len).max().unwrap_or(0);
    let mut out = String::new();
    for y in 0..height {
        out.extend(columns.iter().map(|column| match column.get(y) {
            Some(&code) => code_char(picture, code),
            None => ' ',
        }));
        out.push('\n');
    }
    for (key, value) in fields.iter().filter(|(k, _)| *k != field) {
        out.push_str(&format!("{key}: {value}\n"));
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

/// A picture of a belief (weighted states). With a description: the most likely state's
/// board, each cell where the description's `belief` thing may be showing how much weight puts
/// it there (digits are tenths of the weight, `*` all of it), then each named category's
/// distribution (`P(tiger left) = 0.750, P(tiger right) = 0.250`) and the most likely state's
/// other lines. Without one: the most likely state's picture, with its weight.
pub fn belief(particles: &[(Value, f64)], picture: Option<&Picture>) -> String {
    let Some((best, weight)) = particles.iter().max_by(|a, b| a.1.total_cmp(&b.1)) else {
        return "empty belief\n".to_string();
    };
    let total: f64 = particles.iter().map(|(_, w)| w).sum();
    let fallback = || {
        format!(
            "most likely state (weight {:.3}):\n{}",
            weight / total,
            state(best, picture)
        )
    };
    let Some(picture) = picture else {
        return fallback();
    };
    let hidden = picture.belief.as_deref();
    let mut out = String::new();
    if let Some(mut board) = board(picture, best, hidden) {
        if let Some(name) = hidden {
            let mut counts: BTreeMap<(i64, i64), f64> = BTreeMap::new();
            for (s, w) in particles {
                for cell in located(picture, s, name) {
                    *counts.entry(cell).or_insert(0.0) += w / total;
                }
            }
            for (cell, w) in counts {
                board.set(cell, digit(w));
            }
        }
        out.push_str(&board.draw(picture.note.as_deref()));
    }
    for category in &picture.categories {
        if category.names.is_empty() {
            out.extend(category_line(picture, category, best));
            continue;
        }
        let mut shares = vec![0.0; category.names.len()];
        for (s, w) in particles {
            let index = s
                .get(&category.field)
                .and_then(code_of)
                .and_then(|c| usize::try_from(c).ok());
            if let Some(share) = index.and_then(|i| shares.get_mut(i)) {
                *share += w / total;
            }
        }
        let line: Vec<String> = category
            .names
            .iter()
            .zip(&shares)
            .map(|(name, p)| format!("P({} {name}) = {p:.3}", category.what))
            .collect();
        out.push_str(&(line.join(", ") + "\n"));
    }
    if out.is_empty() {
        fallback()
    } else {
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Domain;
    use serde_json::json;

    /// A built-in domain's own description, read from its folder.
    fn built_in(name: &str) -> Picture {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../domains")
            .join(name);
        let domain = Domain::load(&dir).expect("a built-in domain");
        domain
            .spec
            .picture
            .unwrap_or_else(|| panic!("{name} describes its pictures"))
    }

    fn walled(size: usize, goal: (usize, usize)) -> Vec<Vec<u8>> {
        (0..size)
            .map(|x| {
                (0..size)
                    .map(|y| {
                        let border = x == 0 || y == 0 || x == size - 1 || y == size - 1;
                        if border {
                            2
                        } else if (x, y) == goal {
                            10
                        } else {
                            1
                        }
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_description_draws_the_picture_and_without_one_the_shape_does() {
        let s =
            json!({"grid": walled(4, (2, 2)), "agent_pos": [1, 1], "agent_dir": 1, "carrying": 7});
        let minigrid = built_in("minigrid-empty");
        assert_eq!(
            state(&s, Some(&minigrid)),
            "####\n#v.#\n#.G#\n####\ncarrying: key\n"
        );
        // Another description of the same JSON draws it otherwise: the picture is the data's.
        let mut other = minigrid.clone();
        other
            .codes
            .iter_mut()
            .for_each(|c| c.char = if c.name == "wall" { 'W' } else { c.char });
        other.marks.clear();
        other.categories.clear();
        assert_eq!(state(&s, Some(&other)), "WWWW\nW..W\nW.GW\nWWWW\n");
        // No description: the grid by its shape (codes as digits), the other fields as lines.
        assert_eq!(
            state(&s, None),
            "2222\n2112\n21a2\n2222\nagent_dir: 1\nagent_pos: [1,1]\ncarrying: 7\n"
        );
        assert_eq!(
            state(&json!({"position": 3}), None),
            "{\n  \"position\": 3\n}\n"
        );
        // The observation's view: the agent's code drawn as the description says.
        let o = json!({"image": [[2, 2, 2], [1, 1, 12], [2, 2, 2]], "agent_dir": 0});
        assert_eq!(
            observation(&o, Some(&minigrid)),
            "#.#\n#.#\n#^#\nagent_dir: 0\n"
        );
        assert!(observation(&o, None).starts_with("212\n212\n2c2\n"));
    }

    #[test]
    fn the_built_in_descriptions_draw_their_domains_as_before() {
        let tiger = built_in("tiger");
        assert_eq!(
            state(&json!({"tiger_location": 0}), Some(&tiger)),
            "[ left door: TIGER ]  [ right door: treasure ]\n"
        );
        let doors = belief(
            &[
                (json!({"tiger_location": 0}), 3.0),
                (json!({"tiger_location": 1}), 1.0),
            ],
            Some(&tiger),
        );
        assert_eq!(doors, "P(tiger left) = 0.750, P(tiger right) = 0.250\n");

        let rocks = built_in("rocksample");
        let s = json!({"x": 0, "y": 0, "rocks": [true, false]});
        assert_eq!(
            state(&s, Some(&rocks)),
            ".b...\n.....\n.....\n.G...\nA....  (G good rock, b bad rock, A agent; exit east)\n"
        );
        let other = json!({"x": 0, "y": 0, "rocks": [false, false]});
        // The belief: how likely each rock is good, over the most likely state's board.
        let picture = belief(&[(s.clone(), 0.6), (other, 0.4)], Some(&rocks));
        assert!(
            picture.starts_with(".b...\n.....\n.....\n.6...\nA....  ("),
            "{picture}"
        );

        let room = |apple: [i64; 2]| {
            json!({"width": 3, "height": 1, "robot": [0, 0], "apple": apple, "holding": false,
                   "furniture": [{"class": "table", "cells": [[1, 0], [2, 0]]}]})
        };
        let search = built_in("object-search-small");
        assert_eq!(state(&room([2, 0]), Some(&search)), "@Ta\n");
        let picture = belief(&[(room([1, 0]), 0.5), (room([2, 0]), 0.5)], Some(&search));
        assert_eq!(picture, "@55\n");

        let goal = |at| json!({"grid": walled(4, at), "agent_pos": [1, 1], "agent_dir": 0, "carrying": null});
        let corners = built_in("minigrid-corners");
        let picture = belief(&[(goal((2, 2)), 1.0), (goal((1, 2)), 3.0)], Some(&corners));
        assert_eq!(picture, "####\n#>.#\n#83#\n####\n");
    }

    #[test]
    fn every_built_in_domain_and_the_test_rover_describe_their_pictures() {
        for name in [
            "tiger",
            "rocksample",
            "minigrid-empty",
            "minigrid-corners",
            "minigrid-lava",
            "minigrid-unlock",
            "minigrid-rooms",
            "object-search-small",
            "object-search-large",
        ] {
            built_in(name);
        }
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/domains/rover");
        let rover = Domain::load(&dir)
            .unwrap()
            .spec
            .picture
            .expect("rover's picture");
        let at = |cell, charge| json!({"cell": cell, "charge": charge});
        assert_eq!(state(&at(1, 0), Some(&rover)), ".R..C\ncharge: empty\n");
        assert_eq!(
            belief(&[(at(0, 0), 0.5), (at(1, 0), 0.5)], Some(&rover)),
            "55..C\nP(charge empty) = 1.000, P(charge half) = 0.000, P(charge full) = 0.000\n"
        );
    }

    #[test]
    fn without_a_description_a_belief_is_its_most_likely_state() {
        let picture = belief(
            &[(json!({"position": 1}), 1.0), (json!({"position": 2}), 3.0)],
            None,
        );
        assert_eq!(
            picture,
            "most likely state (weight 0.750):\n{\n  \"position\": 2\n}\n"
        );
        assert_eq!(belief(&[], None), "empty belief\n");
    }
}
