// The ground truth of the noisy corridor.

fn clamp(cell: i64) -> u8 {
    cell.clamp(0, LAST as i64) as u8
}

fn initial_func(_empty_state: &State, rng: &mut Rng) -> State {
    // Somewhere in the first four cells, each equally likely.
    State {
        position: rng.uniform_int(0, 3) as u8,
    }
}

fn transition_func(state: &State, action: Action, rng: &mut Rng) -> State {
    let direction = match action {
        Action::Left => -1,
        Action::Right => 1,
        Action::Dock => return *state,
    };
    // One cell with probability 0.8, none with 0.1, two (a slip) with 0.1; walls stop the robot.
    let cells = [1, 0, 2][rng.categorical(&[0.8, 0.1, 0.1])];
    State {
        position: clamp(state.position as i64 + direction * cells),
    }
}

fn observation_func(next_state: &State, _action: Action, rng: &mut Rng) -> Observation {
    // The true cell with probability 0.7, one off either way with 0.15 each (within the walls).
    let error = [0, -1, 1][rng.categorical(&[0.7, 0.15, 0.15])];
    Observation {
        sensed: clamp(next_state.position as i64 + error),
    }
}

fn reward_func(state: &State, action: Action, _next_state: &State, _rng: &mut Rng) -> (f64, bool) {
    // Docking in the last cell is the only reward, and ends the episode.
    if action == Action::Dock && state.position == LAST {
        (1.0, true)
    } else {
        (0.0, false)
    }
}
