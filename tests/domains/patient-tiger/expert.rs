// A patient demonstrator: it knows where the tiger is, yet listens ten times (as someone showing
// how reliable hearing is would), then opens the treasure door.

fn expert_func(state: &State, step: usize, _rng: &mut Rng) -> Action {
    if step < 10 {
        return Action::Listen;
    }
    if state.tiger_location == 0 {
        Action::OpenRight
    } else {
        Action::OpenLeft
    }
}
