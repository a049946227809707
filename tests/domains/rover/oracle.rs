// The ground-truth rover model.

fn initial_func(empty_state: &Rover, rng: &mut Rng) -> Rover {
    // The rover starts in cell 0 or 1, with an empty battery.
    Rover {
        cell: rng.uniform_int(0, 1) as u8,
        ..*empty_state
    }
}

fn transition_func(state: &Rover, action: Drive, _rng: &mut Rng) -> Rover {
    let mut next = *state;
    match action {
        Drive::West => next.cell = state.cell.saturating_sub(1),
        Drive::East => next.cell = (state.cell + 1).min(CELLS - 1),
        Drive::Plug => {
            if state.cell == CHARGER && state.charge < FULL {
                next.charge += 1;
            }
        }
    }
    next
}

fn observation_func(next_state: &Rover, _action: Drive, rng: &mut Rng) -> Beacon {
    let near = next_state.cell >= 3;
    // The beacon is right nine times in ten.
    Beacon {
        near: if rng.bernoulli(0.9) { near } else { !near },
    }
}

fn reward_func(state: &Rover, action: Drive, _next_state: &Rover, _rng: &mut Rng) -> (f64, bool) {
    // The episode never ends here: only the step limit ends it.
    match action {
        Drive::West | Drive::East => (-1.0, false),
        Drive::Plug if state.cell == CHARGER && state.charge < FULL => (5.0, false),
        Drive::Plug if state.cell == CHARGER => (0.0, false),
        Drive::Plug => (-2.0, false),
    }
}
