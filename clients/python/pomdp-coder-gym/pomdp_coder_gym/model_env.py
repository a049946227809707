"""`ModelEnv`: a Gymnasium environment whose dynamics are a model set on the server (the
domain's oracle or a learned set), so any Gymnasium agent can train or be evaluated in a learned
simulator.

Each `reset` and `step` is one stateless call (`POST /v1/simulate/reset`, `/v1/simulate/step`);
the environment holds the state, in the domain's JSON (`info["state"]`). The draws are a
session world's: `reset(seed=s)` followed by the same actions plays the episode a session with
`"world": {"seed": s, "models": ...}` plays. A `reset()` without a seed draws the world's seed
from the environment's own generator (seeded by the last seed given), as Gymnasium expects.
"""

from __future__ import annotations

import json
from typing import Any

import gymnasium as gym
from gymnasium import spaces

from .codecs import Codec, Json
from .server import Server


class ModelEnv(gym.Env):
    """`ModelEnv(server, domain, models="oracle", codec=None)`: the domain's actions as
    `Discrete(len(actions))`, its observations through `codec` (a `Dict`/`MultiDiscrete` where
    an adapter's codec describes them; the JSON text otherwise). Episodes are truncated at the
    domain's `max_steps` (or `max_steps`). `render_mode="ansi"` renders the state's JSON."""

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def __init__(
        self,
        server: Server,
        domain: str,
        models: str = "oracle",
        codec: Codec | None = None,
        render_mode: str | None = None,
        max_steps: int | None = None,
        observe_with: Any = None,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is none of {self.metadata['render_modes']}")
        self.server, self.domain, self.models = server, domain, models
        view = server.domain(domain)
        self.actions = list(view["actions"])
        self.max_steps = int(max_steps or view["max_steps"])
        self.codec = codec or Json()
        self.action_space = spaces.Discrete(len(self.actions))
        self.observation_space = self.codec.space
        self.render_mode = render_mode
        self.observe_with = observe_with
        self._world_seed: int | None = None
        self._state: Any = None
        self._observation: Any = None
        self._k = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        world_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**62))
        if world_seed < 0:
            raise ValueError("a world's seed is a non-negative integer")
        body = {"domain": self.domain, "models": self.models, "seed": world_seed}
        if self.observe_with is not None:
            body["observe_with"] = self.observe_with
        answer = self.server.simulate_reset(body)
        self._world_seed, self._state, self._k = world_seed, answer["state"], 0
        self._observation = answer["observation"]
        return self.codec.encode(self._observation), {"state": self._state, "world_seed": world_seed}

    def step(self, action: Any):
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        if not self.action_space.contains(action):
            raise ValueError(f"{action!r} is not in {self.action_space}")
        answer = self.server.simulate_step(
            {
                "domain": self.domain,
                "models": self.models,
                "seed": self._world_seed,
                "step": self._k,
                "state": self._state,
                "action": self.actions[int(action)],
            }
        )
        self._k += 1
        self._state, self._observation = answer["next_state"], answer["observation"]
        terminated = bool(answer["done"])
        truncated = not terminated and self._k >= self.max_steps
        info = {"state": self._state, "action": self.actions[int(action)], "step": self._k - 1}
        return self.codec.encode(self._observation), float(answer["reward"]), terminated, truncated, info

    def render(self) -> str | None:
        if self.render_mode == "ansi":
            return json.dumps({"state": self._state, "observation": self._observation})
        return None

    def close(self) -> None:
        """Nothing to free on the server (it holds no state for this environment); the
        `Server` is the caller's to close."""
        self._state = None
