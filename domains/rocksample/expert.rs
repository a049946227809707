// RockSample's demonstrator: it sees which rocks are good, walks to each good rock (nearest
// first) and samples it, then walks east and exits. In half of the episodes it first checks one
// rock with the sensor, so that the data shows readings too; now and then it samples a bad rock
// it stands on, as a person's mistake would.

/// The probability of sampling a bad rock the demonstrator stands on.
const BAD_SAMPLE: f64 = 0.15;

fn expert_func(state: &State, step: usize, rng: &mut Rng) -> Action {
    if step == 0 {
        // 0: check rock 0 first, 1: check rock 1 first, 2 or 3: no check.
        match rng.uniform_int(0, 3) {
            0 => return Action::Check0,
            1 => return Action::Check1,
            _ => {}
        }
    }
    let here = (state.x, state.y);
    let on_bad_rock = ROCKS
        .iter()
        .zip(state.rocks.iter())
        .any(|(&cell, &good)| cell == here && !good);
    if on_bad_rock && rng.bernoulli(BAD_SAMPLE) {
        return Action::Sample;
    }
    let target = ROCKS
        .iter()
        .zip(state.rocks.iter())
        .filter(|(_, &good)| good)
        .map(|(&cell, _)| cell)
        .min_by_key(|&(rx, ry)| (rx - state.x).abs() + (ry - state.y).abs());
    match target {
        Some(cell) if cell == here => Action::Sample,
        Some((rx, ry)) => step_towards(here, (rx, ry)),
        None if state.x == SIZE - 1 => Action::Exit,
        None => Action::East,
    }
}

/// One move from `from` towards `to` (a different cell), along x first.
fn step_towards(from: (i32, i32), to: (i32, i32)) -> Action {
    if to.0 > from.0 {
        Action::East
    } else if to.0 < from.0 {
        Action::West
    } else if to.1 > from.1 {
        Action::North
    } else {
        Action::South
    }
}
