//! The built-in domains through the real compile and run path: every oracle covers its own demos,
//! the rules of DOMAINS.md hold exactly, a user's domain folder works like a built-in one, and
//! the command line lists, renders and scores domains.

use std::path::PathBuf;
use std::sync::Arc;

use guest_sdk::abi::{TYPE_ACTION, TYPE_OBSERVATION, TYPE_REWARD, TYPE_STATE};
use guest_sdk::ModelKind;
use pomdp_coder::app::evaluate;
use pomdp_coder::domain::dataset;
use pomdp_coder::domain::{self, Domain};
use pomdp_coder::edge::config::Config;
use pomdp_coder::guest::outcomes::Effort;
use pomdp_coder::guest::sandbox::Program;
use pomdp_coder::logic::coverage::CoverageReport;
use serde_json::{json, Value};

use crate::support::{self, programs};

/// The nine built-in domains, sorted as `domain::list` sorts them.
const DOMAINS: [&str; 9] = [
    "minigrid-corners",
    "minigrid-empty",
    "minigrid-lava",
    "minigrid-rooms",
    "minigrid-unlock",
    "object-search-large",
    "object-search-small",
    "rocksample",
    "tiger",
];

// Cell codes (DOMAINS.md).
const EMPTY: u8 = 1;
const WALL: u8 = 2;
const OPEN_DOOR: u8 = 4;
const LOCKED_DOOR: u8 = 6;
const KEY: u8 = 7;
const BALL: u8 = 8;
const GOAL: u8 = 10;
const LAVA: u8 = 11;
const AGENT: u8 = 12;

/// Enough paths to enumerate every condition of the built-in oracles exactly (the largest is an
/// initial distribution of 960 paths).
const EFFORT: Effort = Effort {
    paths: 4096,
    samples: 50,
    seed: 11,
};

fn domains_dir() -> PathBuf {
    Config::new(std::env::temp_dir()).domains_dir()
}

fn builtin(name: &str) -> Domain {
    support::builtin(name)
}

/// The domain's oracle built with all four kinds.
async fn oracle(domain: &Domain) -> Arc<Program> {
    let source = support::oracle_source(domain);
    let built = programs()
        .build(&domain.api, &source, &ModelKind::ALL)
        .await
        .expect("the compiler itself works");
    match built.program {
        Ok(program) => program,
        Err(f) => panic!(
            "{}: the oracle does not build ({}):\n{}",
            domain.name(),
            f.outcome(),
            f.diagnostics()
        ),
    }
}

/// The exact outcome distribution of the built-in `name`'s oracle (kind `kind`) for a condition
/// given as JSON: each outcome's JSON with its probability, most probable first.
async fn outcomes(name: &str, kind: ModelKind, condition: Value) -> Vec<(Value, f64)> {
    let domain = builtin(name);
    let program = oracle(&domain).await;
    let codec = programs().codec(&domain.api).await.expect("codec");
    let name = name.to_string();
    tokio::task::spawn_blocking(move || {
        let mut codec = codec.instantiate(0).expect("codec instance");
        let wire = dataset::condition_wire(&mut codec, kind, &condition)
            .unwrap_or_else(|e| panic!("{name} {kind} condition {condition}: {e}"));
        let mut instance = program.instantiate(EFFORT.seed).expect("instance");
        let d = pomdp_coder::guest::outcomes::distribution(&mut instance, kind, &wire, EFFORT)
            .unwrap_or_else(|e| panic!("{name} {kind} {condition}: {e}"));
        assert!(d.is_exact(), "{name} {kind} {condition}: {d:?}");
        let shown =
            serde_json::to_value(evaluate::DistributionAnswer::of(kind, &d, &mut codec)).unwrap();
        assert_eq!(shown["exact"], true);
        let listed: Vec<(Value, f64)> = shown["outcomes"]
            .as_array()
            .expect("outcomes")
            .iter()
            .map(|o| {
                let p = o["probability"].as_f64().expect("a probability");
                assert!(!o["outcome"].is_null(), "an outcome that does not decode");
                (o["outcome"].clone(), p)
            })
            .collect();
        let total: f64 = listed.iter().map(|(_, p)| p).sum();
        assert!((total - 1.0).abs() < 1e-9, "{name} {kind}: total {total}");
        listed
    })
    .await
    .expect("distribution thread")
}

/// The total probability of `outcome` in `listed` (0 when it is not there).
fn probability(listed: &[(Value, f64)], outcome: &Value) -> f64 {
    listed
        .iter()
        .filter(|(o, _)| o == outcome)
        .map(|(_, p)| p)
        .sum()
}

/// `listed` puts all its mass on `outcome`.
fn certain(listed: &[(Value, f64)], outcome: &Value) {
    let p = probability(listed, outcome);
    assert!(
        (p - 1.0).abs() < 1e-12,
        "expected {outcome} with probability 1, got {listed:?}"
    );
}

/// The coverage of `program` (kind `kind`) over the domain's demos, and the number of episodes.
async fn demo_coverage(
    domain: &Domain,
    program: Arc<Program>,
    kind: ModelKind,
) -> (CoverageReport, usize) {
    let text = std::fs::read_to_string(domain.demos_path()).expect("demos.jsonl");
    let episodes = dataset::parse_jsonl(&text)
        .unwrap_or_else(|e| panic!("{}: demos.jsonl: {e}", domain.name()));
    let codec = programs().codec(&domain.api).await.expect("codec");
    let effort = Effort {
        samples: domain.samples_for(kind) as u32,
        ..EFFORT
    };
    let name = domain.name().to_string();
    tokio::task::spawn_blocking(move || {
        let mut codec = codec.instantiate(0).expect("codec instance");
        let wire = dataset::encode(&mut codec, &episodes, &[])
            .unwrap_or_else(|e| panic!("{name}: demos do not encode: {e}"));
        let report = evaluate::coverage(&program, kind, &wire, effort)
            .unwrap_or_else(|e| panic!("{name} {kind}: {e}"));
        (report, episodes.len())
    })
    .await
    .expect("coverage thread")
}

fn assert_full_exact_coverage(name: &str, kind: ModelKind, report: &CoverageReport) {
    assert_eq!(report.coverage, Some(1.0), "{name} {kind}: {report:?}");
    assert_eq!(
        report.train_coverage,
        Some(1.0),
        "{name} {kind}: {report:?}"
    );
    assert_eq!(report.test_coverage, Some(1.0), "{name} {kind}: {report:?}");
    assert!(report.exact, "{name} {kind} should be enumerated exactly");
    assert!(report.uncovered.is_empty(), "{name} {kind}");
    assert!(
        report.train_samples > 0 && report.test_samples > 0,
        "{name} {kind}"
    );
}

#[tokio::test]
async fn every_oracle_covers_its_own_ten_demos_exactly_for_every_kind() {
    let names = domain::list(&domains_dir());
    assert_eq!(names, DOMAINS, "the built-in domains");
    let mut jobs = tokio::task::JoinSet::new();
    for name in names {
        jobs.spawn(async move {
            let domain = builtin(&name);
            let program = oracle(&domain).await;
            for kind in ModelKind::ALL {
                let (report, episodes) = demo_coverage(&domain, program.clone(), kind).await;
                assert_eq!(episodes, 10, "{name}: demo episodes");
                assert_full_exact_coverage(&name, kind, &report);
            }
        });
    }
    while let Some(done) = jobs.join_next().await {
        done.expect("a domain's check panicked");
    }
}

/// Every checked-in `demos.jsonl` is exactly what `pomdp-coder demos --domain D --seed 0`
/// records with the domain's default demonstrator (its `expert.rs` run in the sandbox, or its
/// planner on the true state), so the files are reproducible by the documented command.
#[tokio::test]
async fn every_checked_in_demos_file_is_what_the_demos_command_records() {
    use pomdp_coder::domain::demos::{self, Policy, Recording};
    let mut jobs = tokio::task::JoinSet::new();
    for name in DOMAINS {
        jobs.spawn(async move {
            let domain = Arc::new(builtin(name));
            let recording = Recording::resolve(&domain, None, None, 10, 0).unwrap();
            let expected = if domain.expert_path().is_file() {
                Policy::Expert
            } else {
                Policy::Planner
            };
            assert_eq!(recording.policy, expected, "{name}");
            let recorded = demos::record(programs(), domain.clone(), recording, None)
                .await
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let text = std::fs::read_to_string(domain.demos_path()).unwrap();
            let checked_in = dataset::parse_jsonl(&text).unwrap();
            assert!(
                recorded == checked_in,
                "{name}: demos.jsonl differs from what `demos --seed 0` records"
            );
        });
    }
    while let Some(done) = jobs.join_next().await {
        done.expect("a domain's recording panicked");
    }
}

// RockSample.

fn rover(x: i32, y: i32, rocks: [bool; 2]) -> Value {
    json!({"x": x, "y": y, "rocks": rocks})
}

fn reading(x: i32, y: i32, rock: u8, good: bool) -> Value {
    json!({"x": x, "y": y, "checked": rock, "reading": good})
}

#[tokio::test]
async fn rocksample_checks_are_as_accurate_as_their_distance_says() {
    // On rock 0: d = 0, the reading is always right.
    let on_rock = rover(1, 1, [true, false]);
    let listed = outcomes(
        "rocksample",
        ModelKind::Observation,
        json!({"next_state": on_rock, "action": "CHECK_0"}),
    )
    .await;
    certain(&listed, &reading(1, 1, 0, true));

    // At (4, 0) checking rock 1 at (1, 4): d = 5.
    let accuracy = 0.5 + 0.5 * 2f64.powf(-5.0 / 20.0);
    for good in [true, false] {
        let state = rover(4, 0, [false, good]);
        let listed = outcomes(
            "rocksample",
            ModelKind::Observation,
            json!({"next_state": state, "action": "CHECK_1"}),
        )
        .await;
        let right = probability(&listed, &reading(4, 0, 1, good));
        let wrong = probability(&listed, &reading(4, 0, 1, !good));
        assert!((right - accuracy).abs() < 1e-12, "{right} vs {accuracy}");
        assert!((wrong - (1.0 - accuracy)).abs() < 1e-12, "{wrong}");
    }

    // Checking costs 1 wherever the rover is.
    let state = rover(4, 0, [false, true]);
    let listed = outcomes(
        "rocksample",
        ModelKind::Reward,
        json!({"state": state, "action": "CHECK_1", "next_state": state}),
    )
    .await;
    certain(&listed, &json!([-1.0, false]));

    // Any other action reveals only the position.
    let listed = outcomes(
        "rocksample",
        ModelKind::Observation,
        json!({"next_state": rover(2, 3, [true, true]), "action": "N"}),
    )
    .await;
    certain(
        &listed,
        &json!({"x": 2, "y": 3, "checked": null, "reading": null}),
    );
}

#[tokio::test]
async fn rocksample_sampling_exiting_and_moving() {
    // Sampling a good rock: +10, and the rock becomes bad.
    let before = rover(1, 4, [true, true]);
    let after = rover(1, 4, [true, false]);
    let listed = outcomes(
        "rocksample",
        ModelKind::Transition,
        json!({"state": before, "action": "SAMPLE"}),
    )
    .await;
    certain(&listed, &after);
    let listed = outcomes(
        "rocksample",
        ModelKind::Reward,
        json!({"state": before, "action": "SAMPLE", "next_state": after}),
    )
    .await;
    certain(&listed, &json!([10.0, false]));
    // Sampling it again (now bad): −10.
    let listed = outcomes(
        "rocksample",
        ModelKind::Reward,
        json!({"state": after, "action": "SAMPLE", "next_state": after}),
    )
    .await;
    certain(&listed, &json!([-10.0, false]));
    // Sampling off any rock changes nothing and gives 0.
    let off = rover(2, 2, [true, true]);
    let listed = outcomes(
        "rocksample",
        ModelKind::Transition,
        json!({"state": off, "action": "SAMPLE"}),
    )
    .await;
    certain(&listed, &off);

    // EXIT: +10 and done only from x = 4.
    for (x, expected) in [
        (4, json!([10.0, true])),
        (3, json!([0.0, false])),
        (0, json!([0.0, false])),
    ] {
        let state = rover(x, 2, [false, true]);
        let listed = outcomes(
            "rocksample",
            ModelKind::Reward,
            json!({"state": state, "action": "EXIT", "next_state": state}),
        )
        .await;
        certain(&listed, &expected);
    }

    // Moves go one cell and are clamped at the edges.
    let moves = [
        ((0, 0), "S", (0, 0)),
        ((0, 0), "W", (0, 0)),
        ((4, 4), "N", (4, 4)),
        ((4, 4), "E", (4, 4)),
        ((2, 2), "N", (2, 3)),
        ((2, 2), "S", (2, 1)),
        ((2, 2), "E", (3, 2)),
        ((2, 2), "W", (1, 2)),
    ];
    for ((x, y), action, (nx, ny)) in moves {
        let listed = outcomes(
            "rocksample",
            ModelKind::Transition,
            json!({"state": rover(x, y, [true, false]), "action": action}),
        )
        .await;
        certain(&listed, &rover(nx, ny, [true, false]));
    }
}

// MiniGrid.

/// A `width` × `height` grid, `grid[x][y]`, of empty cells inside a border of walls.
fn walled(width: usize, height: usize) -> Vec<Vec<u8>> {
    (0..width)
        .map(|x| {
            (0..height)
                .map(|y| {
                    if x == 0 || y == 0 || x == width - 1 || y == height - 1 {
                        WALL
                    } else {
                        EMPTY
                    }
                })
                .collect()
        })
        .collect()
}

fn agent(grid: &[Vec<u8>], pos: (i32, i32), dir: u8, carrying: Option<u8>) -> Value {
    json!({"grid": grid, "agent_pos": [pos.0, pos.1], "agent_dir": dir, "carrying": carrying})
}

/// The single next state of a deterministic MiniGrid transition.
async fn step(name: &str, state: &Value, action: &str) -> Value {
    let listed = outcomes(
        name,
        ModelKind::Transition,
        json!({"state": state, "action": action}),
    )
    .await;
    assert_eq!(listed.len(), 1, "{name} {action}: {listed:?}");
    assert!((listed[0].1 - 1.0).abs() < 1e-12);
    listed[0].0.clone()
}

async fn reward(name: &str, state: &Value, action: &str, next: &Value) -> Vec<(Value, f64)> {
    outcomes(
        name,
        ModelKind::Reward,
        json!({"state": state, "action": action, "next_state": next}),
    )
    .await
}

async fn image(name: &str, state: &Value) -> Vec<Vec<u8>> {
    let listed = outcomes(
        name,
        ModelKind::Observation,
        json!({"next_state": state, "action": "LEFT"}),
    )
    .await;
    assert_eq!(listed.len(), 1, "{listed:?}");
    let observation = &listed[0].0;
    assert_eq!(observation["agent_pos"], state["agent_pos"]);
    assert_eq!(observation["agent_dir"], state["agent_dir"]);
    assert_eq!(observation["carrying"], state["carrying"]);
    serde_json::from_value(observation["image"].clone()).expect("a 3×3 image")
}

#[tokio::test]
async fn minigrid_forward_is_blocked_by_walls_and_ends_on_lava_or_the_goal() {
    // Into a wall (Empty, 5×5): nothing changes.
    let mut grid = walled(5, 5);
    grid[3][3] = GOAL;
    for (pos, dir) in [((1, 1), 2), ((1, 1), 3), ((3, 1), 0), ((1, 3), 1)] {
        let state = agent(&grid, pos, dir, None);
        assert_eq!(step("minigrid-empty", &state, "FORWARD").await, state);
        certain(
            &reward("minigrid-empty", &state, "FORWARD", &state).await,
            &json!([0.0, false]),
        );
    }
    // Onto empty floor: one cell forward, nothing else.
    let state = agent(&grid, (1, 1), 0, None);
    let next = step("minigrid-empty", &state, "FORWARD").await;
    assert_eq!(next, agent(&grid, (2, 1), 0, None));
    certain(
        &reward("minigrid-empty", &state, "FORWARD", &next).await,
        &json!([0.0, false]),
    );
    // Onto the goal: reward 1, done.
    let state = agent(&grid, (3, 2), 1, None);
    let next = step("minigrid-empty", &state, "FORWARD").await;
    assert_eq!(next, agent(&grid, (3, 3), 1, None));
    certain(
        &reward("minigrid-empty", &state, "FORWARD", &next).await,
        &json!([1.0, true]),
    );

    // Onto lava (Lava, 10×10): reward 0, done.
    let mut grid = walled(10, 10);
    grid[8][8] = GOAL;
    for (y, cell) in grid[2].iter_mut().enumerate() {
        if (1..=8).contains(&y) && y != 5 {
            *cell = LAVA;
        }
    }
    let state = agent(&grid, (1, 1), 0, None);
    let next = step("minigrid-lava", &state, "FORWARD").await;
    assert_eq!(next, agent(&grid, (2, 1), 0, None));
    certain(
        &reward("minigrid-lava", &state, "FORWARD", &next).await,
        &json!([0.0, true]),
    );
    // Through the gap: no reward, not done.
    let state = agent(&grid, (1, 5), 0, None);
    let next = step("minigrid-lava", &state, "FORWARD").await;
    assert_eq!(next, agent(&grid, (2, 5), 0, None));
    certain(
        &reward("minigrid-lava", &state, "FORWARD", &next).await,
        &json!([0.0, false]),
    );
}

#[tokio::test]
async fn minigrid_unlock_toggle_opens_the_locked_door_only_with_the_key() {
    let mut grid = walled(11, 6);
    for row in grid[5].iter_mut() {
        *row = WALL;
    }
    grid[5][3] = LOCKED_DOOR;
    grid[8][3] = GOAL;

    // Carrying a key, facing the door: it opens (6 → 4).
    let state = agent(&grid, (4, 3), 0, Some(KEY));
    let mut opened = grid.clone();
    opened[5][3] = OPEN_DOOR;
    let next = step("minigrid-unlock", &state, "TOGGLE").await;
    assert_eq!(next, agent(&opened, (4, 3), 0, Some(KEY)));
    assert_eq!(next["grid"][5][3], OPEN_DOOR);

    // Without a key, or with a ball: unchanged; and the locked door blocks FORWARD.
    for carrying in [None, Some(BALL)] {
        let state = agent(&grid, (4, 3), 0, carrying);
        assert_eq!(step("minigrid-unlock", &state, "TOGGLE").await, state);
        assert_eq!(step("minigrid-unlock", &state, "FORWARD").await, state);
    }
    // With the key but not facing the door: unchanged.
    let state = agent(&grid, (4, 3), 1, Some(KEY));
    assert_eq!(step("minigrid-unlock", &state, "TOGGLE").await, state);

    // Once open, the agent walks through.
    let state = agent(&opened, (4, 3), 0, Some(KEY));
    let next = step("minigrid-unlock", &state, "FORWARD").await;
    assert_eq!(next, agent(&opened, (5, 3), 0, Some(KEY)));

    // Picking up the key in front: carried, and its cell becomes empty.
    let mut with_key = grid.clone();
    with_key[2][2] = KEY;
    let state = agent(&with_key, (1, 2), 0, None);
    let next = step("minigrid-unlock", &state, "PICKUP").await;
    assert_eq!(next, agent(&grid, (1, 2), 0, Some(KEY)));
}

#[tokio::test]
async fn minigrid_view_is_egocentric_rotated_and_walls_outside_the_map() {
    // The agent in the middle of the Empty room, a ball one cell ahead and a key on its right,
    // for each direction: they must show at image[1][1] and image[2][2] whatever the direction.
    let dirs: [(i32, i32); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];
    for dir in 0..4u8 {
        let (fx, fy) = dirs[dir as usize];
        let (rx, ry) = dirs[(dir as usize + 1) % 4];
        let mut grid = walled(5, 5);
        grid[(2 + fx) as usize][(2 + fy) as usize] = BALL;
        grid[(2 + rx) as usize][(2 + ry) as usize] = KEY;
        let state = agent(&grid, (2, 2), dir, None);
        let view = image("minigrid-empty", &state).await;
        assert_eq!(view.len(), 3, "{view:?}");
        assert!(view.iter().all(|column| column.len() == 3), "{view:?}");
        assert_eq!(view[1][2], AGENT, "dir {dir}: {view:?}");
        assert_eq!(view[1][1], BALL, "dir {dir}: the ball ahead, {view:?}");
        assert_eq!(view[2][2], KEY, "dir {dir}: the key on the right, {view:?}");
        assert_eq!(view[0][2], EMPTY, "dir {dir}: the left, {view:?}");
        // Two cells ahead of the centre of a 5×5 room is the border wall.
        assert_eq!(view[1][0], WALL, "dir {dir}: {view:?}");
        assert_eq!(view[0][1], EMPTY, "dir {dir}: {view:?}");
        assert_eq!(view[2][1], EMPTY, "dir {dir}: {view:?}");
    }

    // A grid without walls, the agent on its edge facing out: what lies beyond reads as wall.
    let open = vec![vec![EMPTY; 5]; 5];
    for (pos, dir) in [((0, 2), 2), ((4, 2), 0), ((2, 4), 1), ((2, 0), 3)] {
        let view = image("minigrid-empty", &agent(&open, pos, dir, None)).await;
        assert_eq!(view[1][2], AGENT);
        for (i, column) in view.iter().enumerate() {
            assert_eq!(column[0], WALL, "{pos:?} dir {dir}: {view:?}");
            assert_eq!(column[1], WALL, "{pos:?} dir {dir}: {view:?}");
            if i != 1 {
                assert_eq!(column[2], EMPTY, "{pos:?} dir {dir}: {view:?}");
            }
        }
    }
    // In a corner facing along the edge: the side beyond the map reads as wall, the other empty.
    let view = image("minigrid-empty", &agent(&open, (0, 0), 0, None)).await;
    // Facing +x at (0, 0): the right is +y (inside), the left is −y (outside).
    for j in 0..3 {
        assert_eq!(view[0][j], WALL, "{view:?}");
        assert_eq!(view[2][j], EMPTY, "{view:?}");
    }
    assert_eq!(view[1], vec![EMPTY, EMPTY, AGENT], "{view:?}");
}

#[tokio::test]
async fn minigrid_corners_puts_the_goal_in_each_corner_with_probability_one_quarter() {
    let listed = outcomes("minigrid-corners", ModelKind::Initial, json!({})).await;
    let mut by_goal = std::collections::BTreeMap::<(usize, usize), f64>::new();
    for (state, p) in &listed {
        let grid: Vec<Vec<u8>> = serde_json::from_value(state["grid"].clone()).unwrap();
        assert_eq!((grid.len(), grid[0].len()), (10, 10));
        let goals: Vec<(usize, usize)> = (0..10)
            .flat_map(|x| (0..10).map(move |y| (x, y)))
            .filter(|&(x, y)| grid[x][y] == GOAL)
            .collect();
        assert_eq!(goals.len(), 1, "one goal per state: {state}");
        *by_goal.entry(goals[0]).or_default() += p;
        let pos: (usize, usize) = serde_json::from_value(state["agent_pos"].clone()).unwrap();
        assert_eq!(
            grid[pos.0][pos.1], EMPTY,
            "the agent on an empty cell: {state}"
        );
    }
    let corners: Vec<(usize, usize)> = by_goal.keys().copied().collect();
    assert_eq!(corners, vec![(1, 1), (1, 8), (8, 1), (8, 8)]);
    for (corner, p) in by_goal {
        assert!((p - 0.25).abs() < 1e-12, "{corner:?}: {p}");
    }
}

// Object search.

async fn apple_on_its_class(name: &str, class: &str, items: usize, cells: usize) {
    let listed = outcomes(name, ModelKind::Initial, json!({})).await;
    let total: f64 = listed.iter().map(|(_, p)| p).sum();
    assert!((total - 1.0).abs() < 1e-12, "{name}: {total}");
    let mut items_seen = std::collections::BTreeSet::new();
    for (state, p) in &listed {
        assert!(*p > 0.0);
        let apple = &state["apple"];
        let furniture = state["furniture"].as_array().expect("furniture");
        let holder = furniture
            .iter()
            .position(|f| f["cells"].as_array().unwrap().contains(apple))
            .unwrap_or_else(|| panic!("{name}: the apple {apple} is on no furniture"));
        assert_eq!(
            furniture[holder]["class"], class,
            "{name}: the apple {apple} is on a {}",
            furniture[holder]["class"]
        );
        items_seen.insert(holder);
        assert_eq!(state["holding"], false);
    }
    assert_eq!(items_seen.len(), items, "{name}: every {class} can hold it");
    assert_eq!(listed.len(), cells, "{name}: one outcome per {class} cell");
}

#[tokio::test]
async fn object_search_puts_the_apple_on_furniture_of_the_configured_class() {
    apple_on_its_class("object-search-small", "drawer_cabinet", 3, 6).await;
    apple_on_its_class("object-search-large", "round_table", 5, 20).await;
}

// A user's own domain.

/// Tiger copied into a temporary folder outside the repository, with a renamed doc comment and
/// an extra (defaulted) field in its `State`, and its oracle adapted.
fn user_tiger() -> tempfile::TempDir {
    let dir = tempfile::Builder::new()
        .prefix("pomdp-coder-user-domain-")
        .tempdir()
        .expect("temp folder");
    let tiger = builtin("tiger");
    for file in ["domain.toml", "api.rs", "oracle.rs", "demos.jsonl"] {
        std::fs::copy(tiger.dir.join(file), dir.path().join(file)).expect("copy");
    }
    let edit = |file: &str, from: &str, to: &str| {
        let path = dir.path().join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains(from), "{file} has no `{from}`");
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    };
    edit("domain.toml", "name = \"tiger\"", "name = \"user-tiger\"");
    edit(
        "api.rs",
        "/// The hidden state of the world.",
        "/// Where the tiger hides (the user's wording).",
    );
    edit(
        "api.rs",
        "    pub tiger_location: u8,\n",
        "    pub tiger_location: u8,\n    /// How loud the tiger is (always 0 here).\n    #[serde(default)]\n    pub loudness: u8,\n",
    );
    edit(
        "api.rs",
        "State { tiger_location: 0 }",
        "State { tiger_location: 0, loudness: 0 }",
    );
    edit(
        "oracle.rs",
        "tiger_location: rng.uniform_int(0, 1) as u8,",
        "tiger_location: rng.uniform_int(0, 1) as u8,\n        loudness: 0,",
    );
    dir
}

#[tokio::test]
async fn a_user_domain_folder_builds_and_scores_like_a_built_in_one() {
    let dir = user_tiger();
    let domain = Domain::load(dir.path()).expect("the user's domain loads");
    assert_eq!(domain.name(), "user-tiger");
    assert!(domain.api.source.contains("the user's wording"));
    let program = oracle(&domain).await;
    for kind in ModelKind::ALL {
        let (report, episodes) = demo_coverage(&domain, program.clone(), kind).await;
        assert_eq!(episodes, 10);
        assert_full_exact_coverage("user-tiger", kind, &report);
    }

    // Its codec knows the new field, and the oracle's listening is still right 85% of the time.
    let codec = programs().codec(&domain.api).await.expect("codec");
    tokio::task::spawn_blocking(move || {
        let mut codec = codec.instantiate(0).unwrap();
        let state = json!({"tiger_location": 1, "loudness": 0});
        let wire = dataset::to_wire(&mut codec, TYPE_STATE, &state).unwrap();
        assert_eq!(
            dataset::to_json(&mut codec, TYPE_STATE, &wire).unwrap(),
            state
        );
        assert!(dataset::to_wire(&mut codec, TYPE_ACTION, &json!("LISTEN")).is_ok());
        let condition = dataset::condition_wire(
            &mut codec,
            ModelKind::Observation,
            &json!({"next_state": state, "action": "LISTEN"}),
        )
        .unwrap();
        let mut instance = program.instantiate(1).unwrap();
        let d = pomdp_coder::guest::outcomes::distribution(
            &mut instance,
            ModelKind::Observation,
            &condition,
            EFFORT,
        )
        .unwrap();
        let right = dataset::to_wire(&mut codec, TYPE_OBSERVATION, &json!("HEAR_RIGHT")).unwrap();
        assert!(d.is_exact());
        assert!((d.probability(&right) - 0.85).abs() < 1e-12, "{d:?}");
        let done = dataset::to_wire(&mut codec, TYPE_REWARD, &json!([1.0, true])).unwrap();
        assert_eq!(done, dataset::reward_wire(1.0, true));
    })
    .await
    .unwrap();
}

/// A user domain whose `api.rs` has `line` inserted as line 7 (after the `use`).
async fn refused(line: &str, construct: &str) {
    let dir = user_tiger();
    let path = dir.path().join("api.rs");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[5], "use serde::{Deserialize, Serialize};");
    lines.insert(6, line);
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let domain = Domain::load(dir.path()).expect("the folder itself reads");
    let message = match programs().codec(&domain.api).await {
        Ok(_) => panic!("an api.rs with `{line}` must be refused"),
        Err(e) => e.to_string(),
    };
    assert!(message.contains("line 7"), "{message}");
    assert!(message.contains(construct), "{message}");
    // Building a candidate against it is refused the same way, not compiled.
    let source = support::oracle_source(&domain);
    match programs()
        .build(&domain.api, &source, &[ModelKind::Observation])
        .await
    {
        Err(e) => assert!(e.to_string().contains("line 7"), "{e}"),
        Ok(built) => assert!(built.program.is_err(), "built against a refused api.rs"),
    }
}

#[tokio::test]
async fn a_user_api_that_reads_files_or_uses_unsafe_is_refused_naming_the_line() {
    refused(
        "pub const SECRET: &str = include_str!(\"/etc/passwd\");",
        "include_str",
    )
    .await;
    refused(
        "pub fn zero() -> u8 { unsafe { core::mem::zeroed() } }",
        "unsafe",
    )
    .await;
}

// The command line.

fn run(args: &[&str]) -> std::process::Output {
    let config = support::config();
    support::cli(&config.data_dir).args(args).output().unwrap()
}

#[test]
fn cli_domains_json_lists_every_domain_with_its_kinds_actions_and_planner() {
    let out = run(&["domains", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let value: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let listed = value["domains"].as_array().expect("domains");
    let names: Vec<&str> = listed.iter().map(|d| d["name"].as_str().unwrap()).collect();
    assert_eq!(names, DOMAINS);
    for d in listed {
        let name = d["name"].as_str().unwrap();
        let spec = builtin(name).spec;
        assert_eq!(d["actions"], json!(spec.actions), "{name}");
        assert!(!d["actions"].as_array().unwrap().is_empty(), "{name}");
        assert_eq!(d["kinds"], json!(spec.kinds), "{name}");
        assert_eq!(
            d["kinds"],
            json!(["initial", "transition", "observation", "reward"]),
            "{name}"
        );
        assert!(d["planner"]["particles"].as_u64().unwrap() > 0, "{name}");
        assert!(d["planner"]["expansions"].as_u64().unwrap() > 0, "{name}");
    }
    let tiger = &listed[8];
    assert_eq!(
        tiger["actions"],
        json!(["OPEN_LEFT", "OPEN_RIGHT", "LISTEN"])
    );
    assert_eq!(tiger["planner"]["particles"], 3000);
}

#[test]
fn cli_render_draws_a_minigrid_state_and_refuses_a_state_of_the_wrong_shape() {
    let mut grid = walled(5, 5);
    grid[3][3] = GOAL;
    let state = agent(&grid, (1, 1), 0, None).to_string();
    let out = run(&["render", "--domain", "minigrid-empty", "--state", &state]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let picture = String::from_utf8_lossy(&out.stdout);
    assert!(picture.contains('#'), "{picture}");
    assert!(picture.contains('>'), "the agent's arrow: {picture}");
    assert!(picture.contains('G'), "the goal: {picture}");
    let rows: Vec<&str> = picture.lines().collect();
    assert_eq!(rows.len(), 5, "{picture}");
    assert_eq!(rows[0], "#####", "{picture}");
    assert_eq!(rows[1], "#>..#", "{picture}");
    assert_eq!(rows[3], "#..G#", "{picture}");

    // Tiger's state for a MiniGrid domain.
    let out = run(&[
        "render",
        "--domain",
        "minigrid-empty",
        "--state",
        r#"{"tiger_location": 0}"#,
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "a Tiger state rendered as MiniGrid");
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(stderr.contains("State"), "{stderr}");
    assert!(stderr.contains("grid"), "names the missing field: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.trim().lines().count() == 1, "one sentence: {stderr}");

    // Not JSON at all.
    let out = run(&["render", "--domain", "minigrid-empty", "--state", "{grid"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("not JSON"), "{stderr}");
    assert!(stderr.trim().lines().count() == 1, "one sentence: {stderr}");
}

#[test]
fn cli_coverage_of_a_user_domain_folder() {
    let dir = user_tiger();
    let domain_dir = dir.path().to_str().unwrap();
    let program = dir.path().join("oracle.rs");
    for kind in ["initial", "observation", "reward"] {
        let out = run(&[
            "coverage",
            "--domain-dir",
            domain_dir,
            "--kind",
            kind,
            "--program",
            program.to_str().unwrap(),
            "--json",
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{kind}: {stderr}");
        let value: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
        assert_eq!(value["outcome"], "ok", "{kind}: {value}");
        assert_eq!(value["coverage"], 1.0, "{kind}: {value}");
        assert_eq!(value["train_coverage"], 1.0, "{kind}");
        assert_eq!(value["test_coverage"], 1.0, "{kind}");
        assert_eq!(value["exact"], true, "{kind}");
    }
    // A program that never hears correctly covers less, through the same folder.
    let narrow = dir.path().join("narrow.rs");
    std::fs::write(
        &narrow,
        "fn observation_func(_s: &State, a: Action, _r: &mut Rng) -> Observation {\n    \
         if a == Action::Listen { Observation::HearLeft } else { Observation::None }\n}\n",
    )
    .unwrap();
    let out = run(&[
        "coverage",
        "--domain-dir",
        domain_dir,
        "--kind",
        "observation",
        "--program",
        narrow.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let value: Value = serde_json::from_slice(&out.stdout).unwrap();
    let coverage = value["coverage"].as_f64().unwrap();
    assert!(coverage > 0.0 && coverage < 1.0, "{value}");
}
