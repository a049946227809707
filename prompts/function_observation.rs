/// Args:
///     next_state: the state of the environment after the action
///     action: the action that was just taken
///     rng: the source of all randomness
/// Returns:
///     the agent's observation, drawn from P(observation | next_state, action)
fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation {
    todo!()
}
