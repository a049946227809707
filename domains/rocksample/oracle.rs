// The ground-truth RockSample (5, 2) model, as the paper's released code defines it.

fn rock_at(x: i32, y: i32) -> Option<usize> {
    ROCKS.iter().position(|&(rx, ry)| rx == x && ry == y)
}

fn initial_func(empty_state: &State, rng: &mut Rng) -> State {
    // The rover starts anywhere on the grid; each rock is good with probability 1/2.
    let mut state = *empty_state;
    state.x = rng.uniform_int(0, (SIZE - 1) as i64) as i32;
    state.y = rng.uniform_int(0, (SIZE - 1) as i64) as i32;
    for i in 0..ROCKS.len() {
        state.rocks[i] = rng.bernoulli(0.5);
    }
    state
}

fn transition_func(state: &State, action: Action, _rng: &mut Rng) -> State {
    // Moves are clamped at the edges; sampling a rock makes it bad; other actions change nothing.
    let mut next = *state;
    match action {
        Action::North => next.y = (state.y + 1).min(SIZE - 1),
        Action::South => next.y = (state.y - 1).max(0),
        Action::East => next.x = (state.x + 1).min(SIZE - 1),
        Action::West => next.x = (state.x - 1).max(0),
        Action::Sample => {
            if let Some(i) = rock_at(state.x, state.y) {
                next.rocks[i] = false;
            }
        }
        Action::Exit | Action::Check0 | Action::Check1 => {}
    }
    next
}

fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    // The position is always seen; a check reads the rock's quality correctly with probability
    // 0.5 + 0.5 * 2^(-d / 20), d the Euclidean distance from the rover to the rock.
    let rock = match action {
        Action::Check0 => Some(0usize),
        Action::Check1 => Some(1usize),
        _ => None,
    };
    let mut observation = Observation {
        x: next_state.x,
        y: next_state.y,
        checked: None,
        reading: None,
    };
    if let Some(i) = rock {
        let (rx, ry) = ROCKS[i];
        let dx = (next_state.x - rx) as f64;
        let dy = (next_state.y - ry) as f64;
        let distance = (dx * dx + dy * dy).sqrt();
        let accuracy = 0.5 + 0.5 * 2f64.powf(-distance / 20.0);
        let correct = rng.bernoulli(accuracy);
        observation.checked = Some(i as u8);
        observation.reading = Some(if correct {
            next_state.rocks[i]
        } else {
            !next_state.rocks[i]
        });
    }
    observation
}

fn reward_func(state: &State, action: Action, _next_state: &State, _rng: &mut Rng) -> (f64, bool) {
    // Sampling a good rock +10, a bad one -10, nothing elsewhere; checking -1; exiting from the
    // east column +10 and ends the episode (elsewhere it does nothing); moves 0.
    match action {
        Action::Sample => match rock_at(state.x, state.y) {
            Some(i) if state.rocks[i] => (10.0, false),
            Some(_) => (-10.0, false),
            None => (0.0, false),
        },
        Action::Check0 | Action::Check1 => (-1.0, false),
        Action::Exit => {
            if state.x == SIZE - 1 {
                (10.0, true)
            } else {
                (0.0, false)
            }
        }
        Action::North | Action::South | Action::East | Action::West => (0.0, false),
    }
}
