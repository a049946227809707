/// Args:
///     state: the state of the environment
///     action: the action taken in `state`
///     next_state: the state after the action
///     rng: the source of all randomness
/// Returns:
///     (reward, done): the reward of the step, and whether the episode ends
fn reward_func(state: &State, action: Action, next_state: &State, rng: &mut Rng) -> (f64, bool) {
    todo!()
}
