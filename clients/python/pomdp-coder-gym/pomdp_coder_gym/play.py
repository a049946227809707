"""`record`: episodes of a real environment uploaded as a dataset. `play`: a session without a
world plans, the real environment acts, and the session is told what it saw."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from .adapter import Adapter, Step, rollouts
from .server import Server


def record(
    server: Server,
    env: Any,
    adapter: Adapter,
    policy: Callable[..., int] | None = None,
    episodes: int = 10,
    seed: int = 0,
    name: str | None = None,
    max_steps: int | None = None,
) -> dict:
    """Records `episodes` episodes of `policy` (default: random domain actions) in `env`, reset
    seeds `seed`, `seed + 1`, ..., and uploads them as a dataset of `adapter.domain`: full
    episodes where the adapter gives states, observation-only ones where it does not. Returns
    the dataset as the server shows it (`id`, `episodes`, `steps`, `observation_only`)."""
    runs = [r for r in rollouts(env, adapter, policy, episodes, seed, max_steps) if r.steps]
    with_states = bool(runs) and all(r.has_states for r in runs)
    return server.create_dataset(
        {
            "domain": adapter.domain,
            "name": name or f"{adapter.domain} recorded in {type(env.unwrapped).__name__}, seeds {seed}..",
            "episodes": [[s.record(with_states) for s in r.steps] for r in runs],
            "observation_only": not with_states,
        }
    )


@dataclass
class Played:
    """One episode played in the real environment through a session."""

    session_id: str
    seed: int
    steps: list[Step] = field(default_factory=list)
    # What the session answered each step: the filter's report and the belief's summary.
    filters: list[dict] = field(default_factory=list)
    # The steps the belief could not explain (the filter lost the belief there): their numbers.
    unexplained: list[int] = field(default_factory=list)
    # Steps where the plan was a random fallback (the belief was lost).
    random_actions: int = 0
    total_return: float = 0.0
    discounted_return: float = 0.0
    # The episode ended with a positive reward (the goal reached).
    success: bool = False
    final_belief: dict | None = None


def play(
    server: Server,
    env: Any,
    adapter: Adapter,
    session: dict | None = None,
    seed: int = 0,
    episodes: int = 1,
    close: bool = True,
) -> list[Played]:
    """Plays `episodes` episodes of `env` (reset seeds `seed`, `seed + 1`, ...): each with a new
    session of `adapter.domain` without a world (`session` adds to the create request: `models`,
    `seed`, `planner`, `particles`, ...), whose planner chooses every action; the environment
    acts, and the session is sent what it saw (observation, reward, done). A step the belief
    cannot explain is reported in `unexplained`, not hidden. Each session is closed at the end
    unless `close` is false."""
    domain = server.domain(adapter.domain)
    discount = float(domain["discount"])
    played = []
    for i in range(episodes):
        request = {"models": "oracle", **(session or {}), "domain": adapter.domain}
        request.pop("world", None)
        created = server.create_session(request)
        result = Played(session_id=created["id"], seed=seed + i)
        env_obs, _ = env.reset(seed=seed + i)
        state = adapter.state(env)
        try:
            while True:
                plan = server.plan(created["id"])
                if plan.get("fallback"):
                    result.random_actions += 1
                index = int(plan["index"])
                env_obs, env_reward, terminated, truncated, _ = env.step(adapter.env_action(index))
                step = Step(
                    action=adapter.actions[index],
                    observation=adapter.observation(env, env_obs),
                    reward=adapter.reward(env, env_reward),
                    done=adapter.done(env, terminated, truncated),
                    state=state,
                    next_state=adapter.state(env),
                    env_reward=float(env_reward),
                    terminated=bool(terminated),
                    truncated=bool(truncated),
                )
                state = step.next_state
                answer = server.step(
                    created["id"],
                    {"action": step.action, "observation": step.observation, "reward": step.reward, "done": step.done},
                )
                result.discounted_return += discount ** len(result.steps) * step.reward
                result.total_return += step.reward
                result.steps.append(step)
                result.filters.append(answer["filter"])
                if answer["filter"].get("belief_lost"):
                    result.unexplained.append(answer["step"])
                result.final_belief = answer["belief"]
                if terminated or truncated or answer["ended"]:
                    result.success = bool(terminated) and step.reward > 0
                    break
        finally:
            if close:
                server.close_session(created["id"])
        played.append(result)
    return played


def play_world(
    server: Server,
    domain: str,
    session: dict | None = None,
    seed: int = 0,
    episodes: int = 1,
    close: bool = True,
) -> list[Played]:
    """The same sessions as `play`, in the server's own world instead of an environment: each
    with `"world": {"seed": seed + i, "models": ...}` (the oracle unless `session["world"]`
    names a model set), planned and stepped until it ends. What `play`'s episodes compare with."""
    discount = float(server.domain(domain)["discount"])
    played = []
    for i in range(episodes):
        request = {"models": "oracle", **(session or {}), "domain": domain}
        request["world"] = {**request.get("world", {}), "seed": seed + i}
        created = server.create_session(request)
        result = Played(session_id=created["id"], seed=seed + i)
        try:
            while True:
                plan = server.plan(created["id"])
                if plan.get("fallback"):
                    result.random_actions += 1
                answer = server.step(created["id"], {"action": plan["action"]})
                reward = float(answer["reward"] or 0.0)
                result.discounted_return += discount ** len(result.steps) * reward
                result.total_return += reward
                result.steps.append(Step(action=plan["action"], observation=answer["observation"], reward=reward,
                                         done=answer["done"], env_reward=reward, terminated=answer["done"]))
                result.filters.append(answer["filter"])
                if answer["filter"].get("belief_lost"):
                    result.unexplained.append(answer["step"])
                result.final_belief = answer["belief"]
                if answer["ended"]:
                    result.success = bool(answer["done"]) and reward > 0
                    break
        finally:
            if close:
                server.close_session(created["id"])
        played.append(result)
    return played
