// The hand-made initial model of the `uniform-prior` baseline (the paper's real-robot table): the
// apple lies on any furniture cell with equal probability, whatever the furniture's class. The
// experiment plans with it beside the oracle's transition, observation and reward.

fn initial_func(empty_state: &State, rng: &mut Rng) -> State {
    let mut cells = Vec::new();
    for f in &empty_state.furniture {
        cells.extend(f.cells.iter().copied());
    }
    let mut state = empty_state.clone();
    state.robot = (0, 0);
    state.apple = *rng.choice(&cells);
    state.holding = false;
    state
}
