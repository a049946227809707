// The ground truth of classic Tiger.

fn initial_func(_empty_state: &State, rng: &mut Rng) -> State {
    // The tiger is behind either door with probability 1/2.
    State {
        tiger_location: rng.uniform_int(0, 1) as u8,
    }
}

fn transition_func(state: &State, action: Action, rng: &mut Rng) -> State {
    match action {
        // Listening changes nothing.
        Action::Listen => *state,
        // Opening a door starts the problem over.
        Action::OpenLeft | Action::OpenRight => State {
            tiger_location: rng.uniform_int(0, 1) as u8,
        },
    }
}

fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => {
            // The correct side with probability 0.85.
            let correct = rng.bernoulli(0.85);
            if (next_state.tiger_location == 0) == correct {
                Observation::HearLeft
            } else {
                Observation::HearRight
            }
        }
        // Right after an opening, either sound is equally likely.
        Action::OpenLeft | Action::OpenRight => {
            if rng.bernoulli(0.5) {
                Observation::HearLeft
            } else {
                Observation::HearRight
            }
        }
    }
}

fn reward_func(state: &State, action: Action, _next_state: &State, _rng: &mut Rng) -> (f64, bool) {
    // The reward depends on where the tiger was when the door was opened; nothing ends the
    // episode but the step limit.
    let opened = match action {
        Action::Listen => return (-1.0, false),
        Action::OpenLeft => 0,
        Action::OpenRight => 1,
    };
    if state.tiger_location == opened {
        (-100.0, false)
    } else {
        (10.0, false)
    }
}
