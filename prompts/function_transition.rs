/// Args:
///     state: the state of the environment
///     action: the action taken in `state`
///     rng: the source of all randomness
/// Returns:
///     the next state of the environment, drawn from P(next_state | state, action)
fn transition_func(state: &State, action: Action, rng: &mut Rng) -> State {
    todo!()
}
