// The ground-truth object-search model (small-cabinets): the apple is on a drawer cabinet.

const APPLE_CLASS: &str = "drawer_cabinet";

fn blocked(state: &State, cell: (i32, i32)) -> bool {
    let (x, y) = cell;
    x < 0
        || y < 0
        || x >= state.width
        || y >= state.height
        || state.furniture.iter().any(|f| f.cells.contains(&cell))
}

fn next_to_apple(state: &State) -> bool {
    let (rx, ry) = state.robot;
    let (ax, ay) = state.apple;
    (rx - ax).abs() <= 1 && (ry - ay).abs() <= 1
}

fn initial_func(empty_state: &State, rng: &mut Rng) -> State {
    // The robot starts at (0, 0); the apple is on a drawer cabinet, uniform over their cells.
    let mut cells = Vec::new();
    for f in &empty_state.furniture {
        if f.class == APPLE_CLASS {
            cells.extend(f.cells.iter().copied());
        }
    }
    let mut state = empty_state.clone();
    state.robot = (0, 0);
    state.apple = *rng.choice(&cells);
    state.holding = false;
    state
}

fn transition_func(state: &State, action: Action, _rng: &mut Rng) -> State {
    // Moves go to the neighbouring cell unless it is a wall or furniture; PICK takes the apple
    // when it is next to the robot (diagonals included). Once held, nothing changes.
    let mut next = state.clone();
    if state.holding {
        return next;
    }
    let (x, y) = state.robot;
    let target = match action {
        Action::North => (x, y + 1),
        Action::South => (x, y - 1),
        Action::East => (x + 1, y),
        Action::West => (x - 1, y),
        Action::Pick => {
            if next_to_apple(state) {
                next.holding = true;
            }
            return next;
        }
    };
    if !blocked(state, target) {
        next.robot = target;
    }
    next
}

fn observation_func(next_state: &State, _action: Action, _rng: &mut Rng) -> Observation {
    // The robot sees its own cell and the apple's cell when it is within the view radius.
    let (rx, ry) = next_state.robot;
    let (ax, ay) = next_state.apple;
    let in_view = (ax - rx) * (ax - rx) + (ay - ry) * (ay - ry) <= VIEW_RADIUS * VIEW_RADIUS;
    Observation {
        robot: next_state.robot,
        apple: in_view.then_some(next_state.apple),
        holding: next_state.holding,
    }
}

fn reward_func(state: &State, action: Action, _next_state: &State, _rng: &mut Rng) -> (f64, bool) {
    // Picking while next to the apple gives 1 and ends the episode; everything else gives 0.
    if action == Action::Pick && !state.holding && next_to_apple(state) {
        (1.0, true)
    } else {
        (0.0, false)
    }
}
