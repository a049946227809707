/// Input:
///     empty_state: the empty state (`empty_state()` of the API), to fill in
///     rng: the source of all randomness
/// Returns:
///     a state drawn from the initial state distribution
fn initial_func(empty_state: &State, rng: &mut Rng) -> State {
    todo!()
}
