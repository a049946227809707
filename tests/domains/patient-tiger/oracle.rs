// The ground-truth Tiger model, as the paper's released code defines it.

fn initial_func(_empty_state: &State, rng: &mut Rng) -> State {
    // The tiger is behind either door with probability 1/2.
    State {
        tiger_location: rng.uniform_int(0, 1) as u8,
    }
}

fn transition_func(state: &State, _action: Action, _rng: &mut Rng) -> State {
    // The tiger never moves.
    *state
}

fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    match action {
        Action::Listen => {
            // Listening reports the correct side with probability 0.85.
            let correct = rng.bernoulli(0.85);
            let tiger_left = next_state.tiger_location == 0;
            if tiger_left == correct {
                Observation::HearLeft
            } else {
                Observation::HearRight
            }
        }
        Action::OpenLeft | Action::OpenRight => Observation::None,
    }
}

fn reward_func(state: &State, action: Action, _next_state: &State, _rng: &mut Rng) -> (f64, bool) {
    // Opening the tiger's door gives 0, the other door 1; any opening ends the episode.
    match action {
        Action::Listen => (0.0, false),
        Action::OpenLeft => (if state.tiger_location == 0 { 0.0 } else { 1.0 }, true),
        Action::OpenRight => (if state.tiger_location == 1 { 0.0 } else { 1.0 }, true),
    }
}
