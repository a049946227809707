"""The built-in MiniGrid domains against the real `minigrid` engine (the extra `[minigrid]`).

`make(domain)` gives the engine's environment laid out as the domain's folder says and the
adapter between them: `EmptyEnv(size=5)` for `minigrid-empty` and `LavaGapEnv(size=10)` for
`minigrid-lava` (the engine's own, which match), and a `MiniGridEnv` subclass of this module for
`minigrid-corners`, `minigrid-unlock` and `minigrid-rooms` (the engine has none laid out as they
are). Every one is configured as the paper's released code configures the engine: a 3 × 3 view
(`agent_view_size=3`) that sees through walls (`see_through_walls=True`), 100 steps.

The adapter converts the engine's observation (`image`: the view's (object, colour, state)
triples, already rotated so the agent looks up; `direction`) into the domain's: the cell codes
of `api.rs` (a door's code by its state), the agent drawn as 12 at `image[1][2]` where the engine
draws what it carries, the position read from the engine, the carried object from that cell.
The reward is 1 when the engine's is positive (its success reward decays with the step count;
the paper's code and the domains count 1), else 0; `done` is the engine's termination.
"""

from __future__ import annotations

from typing import Any

from minigrid.core.constants import IDX_TO_OBJECT
from minigrid.core.grid import Grid
from minigrid.core.mission import MissionSpace
from minigrid.core.world_object import Door, Goal, Key
from minigrid.envs import EmptyEnv, LavaGapEnv
from minigrid.minigrid_env import MiniGridEnv

from .adapter import Adapter
from .codecs import Grid as GridCodec
from .codecs import Integer, Ints, Optional, Record

ACTIONS = ["LEFT", "RIGHT", "FORWARD", "PICKUP", "DROP", "TOGGLE"]
UNSEEN, EMPTY, WALL, OPEN_DOOR, CLOSED_DOOR, LOCKED_DOOR = 0, 1, 2, 4, 5, 6
AGENT = 12
CODES = {"unseen": UNSEEN, "empty": EMPTY, "wall": WALL, "key": 7, "ball": 8, "box": 9, "goal": 10, "lava": 11}
MAX_STEPS = 100


def object_code(obj: Any) -> int:
    """The domain's cell code of an engine object (None is an empty cell)."""
    if obj is None:
        return EMPTY
    if obj.type == "door":
        return OPEN_DOOR if obj.is_open else LOCKED_DOOR if obj.is_locked else CLOSED_DOOR
    if obj.type not in CODES:
        raise ValueError(f"the domain has no cell code for the engine's {obj.type}")
    return CODES[obj.type]


def encoded_code(triple: Any) -> int:
    """The domain's cell code of one cell of the engine's encoded view (object, colour, state);
    a door's state is 0 open, 1 closed, 2 locked."""
    name = IDX_TO_OBJECT[int(triple[0])]
    if name == "door":
        return OPEN_DOOR + int(triple[2])
    if name not in CODES:
        raise ValueError(f"the domain has no cell code for the engine's {name}")
    return CODES[name]


class CornersEnv(MiniGridEnv):
    """`minigrid-corners`: a 10 × 10 room, the goal in one of the interior's four corners, the
    agent at any other interior cell facing any direction, each uniformly."""

    def __init__(self, size: int = 10, **kwargs: Any):
        super().__init__(mission_space=MissionSpace(mission_func=lambda: "get to the green goal square"),
                         grid_size=size, **kwargs)

    def _gen_grid(self, width: int, height: int) -> None:
        self.grid = Grid(width, height)
        self.grid.wall_rect(0, 0, width, height)
        corners = [(1, 1), (1, height - 2), (width - 2, 1), (width - 2, height - 2)]
        self.put_obj(Goal(), *self._rand_elem(corners))
        cells = [(x, y) for x in range(1, width - 1) for y in range(1, height - 1) if (x, y) not in corners]
        self.agent_pos = self._rand_elem(cells)
        self.agent_dir = self._rand_int(0, 4)
        self.mission = "get to the green goal square"


class UnlockEnv(MiniGridEnv):
    """`minigrid-unlock`: 11 × 6, two rooms split by a wall at x = 5 with a locked door at (5, 3);
    its key (the door's colour) at a random cell of the left room, the agent at another random
    cell of it facing a random direction, the goal at (8, 3)."""

    def __init__(self, **kwargs: Any):
        super().__init__(mission_space=MissionSpace(mission_func=lambda: "open the door and get to the goal"),
                         width=11, height=6, **kwargs)

    def _gen_grid(self, width: int, height: int) -> None:
        self.grid = Grid(width, height)
        self.grid.wall_rect(0, 0, width, height)
        self.grid.vert_wall(5, 0, height)
        self.put_obj(Door("yellow", is_locked=True), 5, 3)
        self.put_obj(Goal(), 8, 3)
        room = [(x, y) for x in range(1, 5) for y in range(1, 5)]
        key = self._rand_elem(room)
        self.put_obj(Key("yellow"), *key)
        self.agent_pos = self._rand_elem([c for c in room if c != key])
        self.agent_dir = self._rand_int(0, 4)
        self.mission = "open the door and get to the goal"


class RoomsEnv(MiniGridEnv):
    """`minigrid-rooms`: 15 × 15, four rooms split by walls at x = 7 and y = 7 with open doors at
    (7, 3), (7, 11), (3, 7) and (11, 7); the agent at (1, 1) facing +x; the goal at a random cell
    of the bottom-right room (x, y in 8..=13)."""

    def __init__(self, **kwargs: Any):
        super().__init__(mission_space=MissionSpace(mission_func=lambda: "get to the green goal square"),
                         grid_size=15, **kwargs)

    def _gen_grid(self, width: int, height: int) -> None:
        self.grid = Grid(width, height)
        self.grid.wall_rect(0, 0, width, height)
        self.grid.vert_wall(7, 0, height)
        self.grid.horz_wall(0, 7, width)
        for x, y in [(7, 3), (7, 11), (3, 7), (11, 7)]:
            self.put_obj(Door("blue", is_open=True), x, y)
        room = [(x, y) for x in range(8, 14) for y in range(8, 14)]
        self.put_obj(Goal(), *self._rand_elem(room))
        self.agent_pos = (1, 1)
        self.agent_dir = 0
        self.mission = "get to the green goal square"


class MiniGridAdapter(Adapter):
    """A MiniGrid engine environment ↔ a MiniGrid domain of the server (the five built-in ones
    share `api.rs`'s types). `reward="binary"` counts the engine's success as 1 (the domains'
    reward); `reward="engine"` passes the engine's decaying reward through (the checker shows it
    does not match)."""

    def __init__(self, domain: str, width: int, height: int, reward: str = "binary"):
        codec = Record(
            {
                "image": GridCodec((3, 3), 13),
                "agent_pos": Ints([width, height]),
                "agent_dir": Integer(0, 3),
                "carrying": Optional(Integer(0, 12)),
            }
        )
        super().__init__(domain, ACTIONS, env_actions=list(range(len(ACTIONS))), codec=codec)
        if reward not in ("binary", "engine"):
            raise ValueError("reward is `binary` or `engine`")
        self.binary_reward = reward == "binary"

    def observation(self, env: Any, observation: Any) -> dict:
        image = [[encoded_code(observation["image"][i][j]) for j in range(3)] for i in range(3)]
        # The engine draws the carried object (or nothing) where the agent stands.
        held = image[1][2]
        image[1][2] = AGENT
        x, y = env.unwrapped.agent_pos
        return {
            "image": image,
            "agent_pos": [int(x), int(y)],
            "agent_dir": int(observation["direction"]),
            "carrying": None if held == EMPTY else held,
        }

    def reward(self, env: Any, reward: float) -> float:
        if self.binary_reward:
            return 1.0 if reward > 0 else 0.0
        return float(reward)

    def state(self, env: Any) -> dict:
        u = env.unwrapped
        x, y = u.agent_pos
        return {
            "grid": [[object_code(u.grid.get(i, j)) for j in range(u.height)] for i in range(u.width)],
            "agent_pos": [int(x), int(y)],
            "agent_dir": int(u.agent_dir),
            "carrying": None if u.carrying is None else object_code(u.carrying),
        }


# domain -> (the engine environment's factory, width, height).
LAYOUTS = {
    "minigrid-empty": (lambda **kw: EmptyEnv(size=5, agent_start_pos=(1, 1), agent_start_dir=0, **kw), 5, 5),
    "minigrid-corners": (lambda **kw: CornersEnv(size=10, **kw), 10, 10),
    "minigrid-lava": (lambda **kw: LavaGapEnv(size=10, **kw), 10, 10),
    "minigrid-unlock": (lambda **kw: UnlockEnv(**kw), 11, 6),
    "minigrid-rooms": (lambda **kw: RoomsEnv(**kw), 15, 15),
}
DOMAINS = list(LAYOUTS)


def make(
    domain: str,
    render_mode: str | None = None,
    see_through_walls: bool = True,
    reward: str = "binary",
    max_steps: int = MAX_STEPS,
) -> tuple[MiniGridEnv, MiniGridAdapter]:
    """The real engine's environment for the MiniGrid domain `domain`, configured as the paper's
    code does (3 × 3 view, seeing through walls, 100 steps), and its adapter."""
    if domain not in LAYOUTS:
        raise ValueError(f"{domain!r} is none of {DOMAINS}")
    factory, width, height = LAYOUTS[domain]
    env = factory(agent_view_size=3, max_steps=max_steps, render_mode=render_mode)
    # Set after construction: EmptyEnv and LavaGapEnv pass their own value to MiniGridEnv.
    env.unwrapped.see_through_walls = see_through_walls
    return env, MiniGridAdapter(domain, width, height, reward=reward)
