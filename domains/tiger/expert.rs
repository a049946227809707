// Tiger's demonstrator: it knows where the tiger is, yet listens first (one to three times, as a
// person showing what listening tells would), then opens the treasure door.

fn expert_func(state: &State, step: usize, rng: &mut Rng) -> Action {
    // Always listen first; after that, listen again with probability 1/2, at most three times.
    if step == 0 || (step < 3 && rng.bernoulli(0.5)) {
        return Action::Listen;
    }
    if state.tiger_location == 0 {
        Action::OpenRight
    } else {
        Action::OpenLeft
    }
}
