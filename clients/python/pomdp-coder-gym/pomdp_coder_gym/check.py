"""`check`: does a domain (its oracle, or a model set) produce what an environment does?

The checker steps the environment with a policy (random actions by default), converts every
step with the adapter, and asks the server:

- the evidence of the models over the episodes as seen without states
  (`POST /v1/programs/evidence`): the first step whose observation, reward or `done` the models
  give probability zero, given the actions and everything seen before;
- where the adapter gives states, the coverage of each model kind (`POST /v1/programs`, each
  kind's source scored on the episodes uploaded as a dataset): the first initial state,
  transition, observation or reward the models cannot produce, with what they would have.

The report names the first mismatch, with the environment's raw reward and termination beside
the converted ones, so a wrong conversion in the adapter and a wrong domain look different.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from .adapter import Adapter, Rollout, rollouts
from .server import Server

KINDS = ["initial", "transition", "observation", "reward"]


@dataclass
class Mismatch:
    """A step the models cannot produce."""

    # `evidence`, or the model kind whose coverage missed it.
    what: str
    episode: int
    step: int
    # The environment's reset seed of the episode.
    seed: int
    action: Any
    observation: Any
    reward: float
    done: bool
    env_reward: float
    terminated: bool
    truncated: bool
    # For a kind: the condition, the recorded outcome, and the models' own outcomes.
    condition: Any = None
    outcome: Any = None
    model_outcomes: list = field(default_factory=list)

    def __str__(self) -> str:
        text = (
            f"{self.what}: episode {self.episode} (reset seed {self.seed}), step {self.step}: action {self.action}, "
            f"observation {self.observation}, reward {self.reward} (the environment's {self.env_reward}), "
            f"done {self.done} (terminated {self.terminated}, truncated {self.truncated})"
        )
        if self.what in KINDS:
            text += f"; recorded {self.outcome}, the models give {self.model_outcomes}"
        return text


@dataclass
class CheckReport:
    episodes: int
    steps: int
    # The log-evidence of all episodes (None: some step is unexplained).
    log_evidence: float | None
    # Kind -> coverage, where the adapter gives states.
    coverage: dict[str, float | None]
    first_mismatch: Mismatch | None
    # The dataset the episodes were uploaded as (with states only).
    dataset_id: str | None
    evidence: dict
    rollouts: list[Rollout]

    @property
    def ok(self) -> bool:
        covered = all(c == 1.0 for c in self.coverage.values())
        return self.first_mismatch is None and self.log_evidence is not None and covered


def _mismatch(what: str, rollout: Rollout, episode: int, step: int, **extra: Any) -> Mismatch:
    s = rollout.steps[step]
    return Mismatch(
        what=what,
        episode=episode,
        step=step,
        seed=rollout.seed,
        action=s.action,
        observation=s.observation,
        reward=s.reward,
        done=s.done,
        env_reward=s.env_reward,
        terminated=s.terminated,
        truncated=s.truncated,
        **extra,
    )


def model_sources(server: Server, domain: str, models: str) -> dict[str, str]:
    """Kind -> source of `models`: the oracle's `oracle.rs` for every kind, or a model set's
    kinds (a kind it lacks is the oracle's, as in a session)."""
    oracle = server.domain(domain).get("oracle")
    sources = {kind: oracle for kind in KINDS if oracle}
    if models != "oracle":
        for kind, program in server.model_set(models)["programs"].items():
            if program.get("source"):
                sources[kind] = program["source"]
    return sources


def check(
    server: Server,
    env: Any,
    adapter: Adapter,
    episodes: int = 5,
    seed: int = 0,
    models: str = "oracle",
    policy: Callable[..., int] | None = None,
    max_steps: int | None = None,
    coverage: bool = True,
) -> CheckReport:
    """Steps `env` for `episodes` episodes (reset seeds `seed`, `seed + 1`, ...) and reports the
    first step the domain's `models` (`"oracle"` or a model set's id) cannot produce."""
    runs = [r for r in rollouts(env, adapter, policy, episodes, seed, max_steps) if r.steps]
    body: dict[str, Any] = {
        "domain": adapter.domain,
        "episodes": [[s.record(with_states=False) for s in r.steps] for r in runs],
    }
    if models != "oracle":
        sources = model_sources(server, adapter.domain, models)
        body["kinds"] = {k: v for k, v in sources.items() if v != server.domain(adapter.domain).get("oracle")}
    evidence = server.evidence(body)
    first: Mismatch | None = None
    for answer in evidence["episodes"]:
        unexplained = answer.get("first_unexplained")
        if unexplained:
            first = _mismatch("evidence", runs[answer["episode"]], answer["episode"], unexplained["step"])
            break
    covered: dict[str, float | None] = {}
    dataset_id = None
    if coverage and runs and all(r.has_states for r in runs):
        dataset = server.create_dataset(
            {
                "domain": adapter.domain,
                "name": f"check of {adapter.domain}, seeds {seed}..{seed + episodes - 1}",
                "episodes": [[s.record(with_states=True) for s in r.steps] for r in runs],
            }
        )
        dataset_id = dataset["id"]
        sources = model_sources(server, adapter.domain, models)
        for kind in KINDS:
            if kind not in sources:
                continue
            report = server.submit_program(
                {"domain": adapter.domain, "kind": kind, "source": sources[kind], "dataset": dataset_id}
            )["report"]
            covered[kind] = report.get("coverage")
            uncovered = report.get("uncovered") or []
            if uncovered and first is None:
                u = min(uncovered, key=lambda u: (u["episode"], u["step"]))
                first = _mismatch(
                    kind,
                    runs[u["episode"]],
                    u["episode"],
                    u["step"],
                    condition=u["condition"],
                    outcome=u["outcome"],
                    model_outcomes=u["model_outcomes"],
                )
    return CheckReport(
        episodes=len(runs),
        steps=sum(len(r.steps) for r in runs),
        log_evidence=evidence.get("log_evidence"),
        coverage=covered,
        first_mismatch=first,
        dataset_id=dataset_id,
        evidence=evidence,
        rollouts=runs,
    )
