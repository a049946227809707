"""`Adapter`: how a Gymnasium environment meets a domain of the server, and `rollouts`, the
episodes an adapter sees when a policy acts in the environment.

An adapter maps the domain's actions to the environment's, the environment's observation (and
reward and termination) to the domain's `Observation` JSON, and, where the environment exposes
it, its state to the domain's `State` JSON. Episodes converted by it are what `record` uploads,
what `check` scores and what `play` sends a session.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Any, Callable

from .codecs import Codec, Json

# A policy: (the domain's observation of the last step, or of the reset; a random generator)
# -> the index of a domain action.
Policy = Callable[[Any, random.Random], int]


class Adapter:
    """The mapping between an environment and the domain `domain`.

    `actions` are the domain's actions (their JSON, in the domain's order, as
    `GET /v1/domains/{name}` lists them); `env_actions[i]` is the environment's action for
    `actions[i]` (by default `i`). Subclasses define `observation` and, where the environment
    exposes its state, `state`; `reward` and `done` default to the environment's own reward and
    `terminated`. `codec` presents the domain's observations as a Gymnasium space (`ModelEnv`).
    """

    def __init__(self, domain: str, actions: list, env_actions: list | None = None, codec: Codec | None = None):
        self.domain = domain
        self.actions = list(actions)
        self.env_actions = list(range(len(self.actions))) if env_actions is None else list(env_actions)
        if len(self.env_actions) != len(self.actions):
            raise ValueError("one environment action per domain action")
        self.codec = codec or Json()

    def env_action(self, index: int) -> Any:
        """The environment's action for the domain's action number `index`."""
        return self.env_actions[index]

    def observation(self, env: Any, observation: Any) -> Any:
        """The domain's observation JSON of what `env` returned (`env` is there to read what the
        domain observes but the environment's observation leaves out, such as a position)."""
        raise NotImplementedError

    def reward(self, env: Any, reward: float) -> float:
        return float(reward)

    def done(self, env: Any, terminated: bool, truncated: bool) -> bool:
        """Whether the domain's episode ended: the environment's termination (a time limit's
        truncation is not the domain's `done`)."""
        return bool(terminated)

    def state(self, env: Any) -> Any | None:
        """The domain's state JSON of `env` now, or None where the environment does not expose
        one (then episodes are observation-only)."""
        return None


def random_policy(observation: Any, rng: random.Random, actions: int) -> int:
    return rng.randrange(actions)


@dataclass
class Step:
    """One step as the adapter saw it, and what the environment gave."""

    action: Any
    observation: Any
    reward: float
    done: bool
    state: Any = None
    next_state: Any = None
    env_reward: float = 0.0
    terminated: bool = False
    truncated: bool = False

    def record(self, with_states: bool) -> dict:
        """The step in the dataset format: `{state, action, observation, reward, done,
        next_state}`, or without the states."""
        step = {"action": self.action, "observation": self.observation, "reward": self.reward, "done": self.done}
        if with_states:
            step = {"state": self.state, **step, "next_state": self.next_state}
        return step


@dataclass
class Rollout:
    """One episode: its steps, and the observation the reset gave (converted)."""

    seed: int
    first_observation: Any
    steps: list[Step] = field(default_factory=list)

    @property
    def has_states(self) -> bool:
        return all(s.state is not None and s.next_state is not None for s in self.steps)


def rollouts(
    env: Any,
    adapter: Adapter,
    policy: Callable[..., int] | None = None,
    episodes: int = 10,
    seed: int = 0,
    max_steps: int | None = None,
) -> list[Rollout]:
    """`episodes` episodes of `policy` (default: uniformly random domain actions) in `env`,
    episode i reset with seed `seed + i` and its policy drawing from `random.Random(seed + i)`,
    each until the environment terminates or truncates it or after `max_steps`."""
    choose = policy or (lambda obs, rng: random_policy(obs, rng, len(adapter.actions)))
    out = []
    for i in range(episodes):
        rng = random.Random(seed + i)
        env_obs, _ = env.reset(seed=seed + i)
        observation = adapter.observation(env, env_obs)
        rollout = Rollout(seed=seed + i, first_observation=observation)
        state = adapter.state(env)
        while max_steps is None or len(rollout.steps) < max_steps:
            index = choose(observation, rng)
            env_obs, env_reward, terminated, truncated, _ = env.step(adapter.env_action(index))
            observation = adapter.observation(env, env_obs)
            next_state = adapter.state(env)
            step = Step(
                action=adapter.actions[index],
                observation=observation,
                reward=adapter.reward(env, env_reward),
                done=adapter.done(env, terminated, truncated),
                state=state,
                next_state=next_state,
                env_reward=float(env_reward),
                terminated=bool(terminated),
                truncated=bool(truncated),
            )
            rollout.steps.append(step)
            state = next_state
            if terminated or truncated:
                break
        out.append(rollout)
    return out
