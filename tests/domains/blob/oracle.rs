// The ground truth of the byte store: two small states, kept as they are.

fn initial_func(_empty_state: &State, rng: &mut Rng) -> State {
    State {
        data: vec![rng.uniform_int(0, 1) as u8],
    }
}

fn transition_func(state: &State, _action: Action, _rng: &mut Rng) -> State {
    state.clone()
}

fn observation_func(next_state: &State, _action: Action, _rng: &mut Rng) -> Observation {
    Observation {
        size: next_state.data.len() as u32,
    }
}

fn reward_func(_state: &State, _action: Action, _next_state: &State, _rng: &mut Rng) -> (f64, bool) {
    (0.0, true)
}
