// The ground-truth MiniGrid Corners model: a 10×10 room with the goal in a random interior
// corner and the agent at a random interior non-corner cell, facing a random direction.

const CORNERS: [(i32, i32); 4] = [(1, 1), (1, 8), (8, 1), (8, 8)];

fn initial_func(empty_state: &State, rng: &mut Rng) -> State {
    let mut state = empty_state.clone();
    add_outer_walls(&mut state.grid);
    let (gx, gy) = *rng.choice(&CORNERS);
    state.grid[gx as usize][gy as usize] = GOAL;
    let mut cells = Vec::new();
    for x in 1..=8 {
        for y in 1..=8 {
            if !CORNERS.contains(&(x, y)) {
                cells.push((x, y));
            }
        }
    }
    state.agent_pos = *rng.choice(&cells);
    state.agent_dir = rng.uniform_int(0, 3) as u8;
    state.carrying = None;
    state
}

fn in_bounds(grid: &[Vec<u8>], x: i32, y: i32) -> bool {
    x >= 0 && y >= 0 && (x as usize) < grid.len() && (y as usize) < grid[x as usize].len()
}

fn cell_at(grid: &[Vec<u8>], x: i32, y: i32) -> u8 {
    // Cells outside the grid read as wall.
    if in_bounds(grid, x, y) {
        grid[x as usize][y as usize]
    } else {
        WALL
    }
}

fn front_of(state: &State) -> (i32, i32) {
    let (dx, dy) = DIR_TO_VEC[(state.agent_dir % 4) as usize];
    (state.agent_pos.0 + dx, state.agent_pos.1 + dy)
}

fn add_outer_walls(grid: &mut [Vec<u8>]) {
    let w = grid.len();
    for x in 0..w {
        let h = grid[x].len();
        for y in 0..h {
            if x == 0 || y == 0 || x == w - 1 || y == h - 1 {
                grid[x][y] = WALL;
            }
        }
    }
}

fn transition_func(state: &State, action: Action, _rng: &mut Rng) -> State {
    let mut next = state.clone();
    let (fx, fy) = front_of(state);
    let front = cell_at(&state.grid, fx, fy);
    match action {
        Action::Left => next.agent_dir = (state.agent_dir + 3) % 4,
        Action::Right => next.agent_dir = (state.agent_dir + 1) % 4,
        Action::Forward => {
            // Empty floor, open doors, the goal and lava can be entered; anything else blocks.
            if matches!(front, EMPTY | OPEN_DOOR | GOAL | LAVA) {
                next.agent_pos = (fx, fy);
            }
        }
        Action::Pickup => {
            if state.carrying.is_none() && matches!(front, KEY | BALL) {
                next.carrying = Some(front);
                next.grid[fx as usize][fy as usize] = EMPTY;
            }
        }
        Action::Drop => {
            if let Some(object) = state.carrying {
                if front == EMPTY && in_bounds(&state.grid, fx, fy) {
                    next.grid[fx as usize][fy as usize] = object;
                    next.carrying = None;
                }
            }
        }
        Action::Toggle => {
            if in_bounds(&state.grid, fx, fy) {
                let toggled = match front {
                    CLOSED_DOOR => OPEN_DOOR,
                    LOCKED_DOOR if state.carrying == Some(KEY) => OPEN_DOOR,
                    OPEN_DOOR => CLOSED_DOOR,
                    other => other,
                };
                next.grid[fx as usize][fy as usize] = toggled;
            }
        }
    }
    next
}

fn observation_func(next_state: &State, _action: Action, _rng: &mut Rng) -> Observation {
    // The 3×3 view in front of the agent, rotated so the agent looks "up"; no occlusion.
    let d = (next_state.agent_dir % 4) as usize;
    let (fx, fy) = DIR_TO_VEC[d];
    let (rx, ry) = DIR_TO_VEC[(d + 1) % 4];
    let (ax, ay) = next_state.agent_pos;
    let mut image = vec![vec![UNSEEN; 3]; 3];
    for i in 0..3i32 {
        for j in 0..3i32 {
            let x = ax + fx * (2 - j) + rx * (i - 1);
            let y = ay + fy * (2 - j) + ry * (i - 1);
            image[i as usize][j as usize] = cell_at(&next_state.grid, x, y);
        }
    }
    image[1][2] = AGENT;
    Observation {
        image,
        agent_pos: next_state.agent_pos,
        agent_dir: next_state.agent_dir,
        carrying: next_state.carrying,
    }
}

fn reward_func(_state: &State, _action: Action, next_state: &State, _rng: &mut Rng) -> (f64, bool) {
    // Reaching the goal gives 1 and ends the episode; stepping onto lava ends it with 0.
    let (x, y) = next_state.agent_pos;
    match cell_at(&next_state.grid, x, y) {
        GOAL => (1.0, true),
        LAVA => (0.0, true),
        _ => (0.0, false),
    }
}
