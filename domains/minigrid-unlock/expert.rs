// MiniGrid's demonstrator: a breadth-first search over (cell, direction) with turns and forward
// moves, replanned every step. It heads for the goal, avoiding lava and walking through doors
// (toggling a closed door, or a locked one while carrying the key, when it faces one on its
// path); when the goal cannot be reached (a locked door and the key on the floor) it first goes
// to face the key and picks it up. It sees the full state, as the paper's human demonstrators saw
// the whole map. Like a person at a keyboard it sometimes bumps into what it faces (a wall, the
// key, a locked door), so that the data shows blocked moves too, and now and then slips into
// lava it faces, so that the data shows lava ending an episode. (The five MiniGrid folders ship
// the same file: each domain folder is complete on its own.)

/// The probability of a deliberate bump (forward into a blocking cell in front).
const BUMP: f64 = 0.2;
/// The probability of a slip forward into lava when facing it.
const LAVA_SLIP: f64 = 0.3;

const ACTIONS: [Action; 6] = [
    Action::Left,
    Action::Right,
    Action::Forward,
    Action::Pickup,
    Action::Drop,
    Action::Toggle,
];

/// The cell code at `(x, y)`; outside the grid reads as wall.
fn cell(state: &State, (x, y): (i32, i32)) -> u8 {
    if x < 0 || y < 0 || x as usize >= state.grid.len() || y as usize >= state.grid[0].len() {
        WALL
    } else {
        state.grid[x as usize][y as usize]
    }
}

/// The cell in front of pose `(pos, dir)`.
fn ahead(pos: (i32, i32), dir: usize) -> (i32, i32) {
    let (dx, dy) = DIR_TO_VEC[dir];
    (pos.0 + dx, pos.1 + dy)
}

/// The first cell holding `code`, scanning x then y.
fn find(state: &State, code: u8) -> Option<(i32, i32)> {
    for (x, column) in state.grid.iter().enumerate() {
        for (y, &c) in column.iter().enumerate() {
            if c == code {
                return Some((x as i32, y as i32));
            }
        }
    }
    None
}

/// Whether the plan may walk through a cell (doors count: the expert toggles them open).
fn passable(state: &State, code: u8) -> bool {
    code == EMPTY
        || code == OPEN_DOOR
        || code == GOAL
        || code == CLOSED_DOOR
        || (code == LOCKED_DOOR && state.carrying == Some(KEY))
}

/// Breadth-first search from the agent's pose to the nearest pose satisfying `arrived`: None if
/// none is reachable, Some(None) if the agent is already there, else the first move of a
/// shortest plan (Left, Right or Forward).
fn first_move(state: &State, arrived: &dyn Fn((i32, i32), usize) -> bool) -> Option<Option<Action>> {
    let start = (state.agent_pos, state.agent_dir as usize % 4);
    if arrived(start.0, start.1) {
        return Some(None);
    }
    let width = state.grid.len() as i32;
    let height = state.grid.first().map_or(0, |c| c.len()) as i32;
    let inside = |(x, y): (i32, i32)| x >= 0 && y >= 0 && x < width && y < height;
    if !inside(start.0) {
        return None;
    }
    let index = |(x, y): (i32, i32), d: usize| ((x * height + y) * 4) as usize + d;
    let mut seen = vec![false; (width * height * 4) as usize];
    seen[index(start.0, start.1)] = true;
    let mut queue = std::collections::VecDeque::new();
    queue.push_back((start.0, start.1, None::<Action>));
    while let Some((pos, dir, first)) = queue.pop_front() {
        let front = ahead(pos, dir);
        let mut next = vec![
            (pos, (dir + 3) % 4, Action::Left),
            (pos, (dir + 1) % 4, Action::Right),
        ];
        if inside(front) && passable(state, cell(state, front)) {
            next.insert(0, (front, dir, Action::Forward));
        }
        for (p, d, m) in next {
            if seen[index(p, d)] {
                continue;
            }
            seen[index(p, d)] = true;
            let first = first.unwrap_or(m);
            if arrived(p, d) {
                return Some(Some(first));
            }
            queue.push_back((p, d, Some(first)));
        }
    }
    None
}

/// The action that carries out a planned move: forward into a closed (or locked) door toggles
/// it first.
fn act(state: &State, m: Action) -> Action {
    let front = cell(state, ahead(state.agent_pos, state.agent_dir as usize % 4));
    if m == Action::Forward && (front == CLOSED_DOOR || front == LOCKED_DOOR) {
        Action::Toggle
    } else {
        m
    }
}

fn expert_func(state: &State, _step: usize, rng: &mut Rng) -> Action {
    let front = cell(state, ahead(state.agent_pos, state.agent_dir as usize % 4));
    if (front == WALL || front == KEY || front == LOCKED_DOOR) && rng.bernoulli(BUMP) {
        return Action::Forward;
    }
    if front == LAVA && rng.bernoulli(LAVA_SLIP) {
        return Action::Forward;
    }
    if let Some(goal) = find(state, GOAL) {
        match first_move(state, &|p, _| p == goal) {
            Some(Some(m)) => return act(state, m),
            Some(None) => return *rng.choice(&ACTIONS),
            None => {}
        }
    }
    if state.carrying.is_none() {
        if let Some(key) = find(state, KEY) {
            match first_move(state, &|p, d| ahead(p, d) == key) {
                Some(Some(m)) => return act(state, m),
                Some(None) => return Action::Pickup,
                None => {}
            }
        }
    }
    *rng.choice(&ACTIONS)
}
