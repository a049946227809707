"""The MiniGrid domains against the real engine: episodes of random actions recorded in the
engine are covered 1.0 by each domain's oracle for all four kinds, and their observation-only
evidence is finite; the checker finds what a wrong adapter gets wrong.

Three episodes of 100 random steps a domain (the engine's randomness: the layouts of three reset
seeds; the four kinds are deterministic but for the initial state), enough to reach the walls,
turns, pickups and, in Empty, the goal.
"""

import math

import pytest

from pomdp_coder_gym import check
from pomdp_coder_gym import minigrid as mg

EPISODES = 3


@pytest.mark.parametrize("domain", mg.DOMAINS)
def test_the_oracle_covers_random_episodes_of_the_real_engine(server, domain):
    env, adapter = mg.make(domain)
    report = check(server, env, adapter, episodes=EPISODES, seed=0)
    assert report.first_mismatch is None, str(report.first_mismatch)
    assert report.coverage == {"initial": 1.0, "transition": 1.0, "observation": 1.0, "reward": 1.0}, report.coverage
    assert report.log_evidence is not None and math.isfinite(report.log_evidence)
    assert report.steps >= 50 and report.dataset_id


def test_the_engines_decaying_reward_is_not_the_domains(server):
    # The engine pays 1 - 0.9 * steps / max_steps for the goal; the domain says 1. Passed
    # through unconverted, the first goal step is one the oracle cannot produce.
    env, adapter = mg.make("minigrid-empty", reward="engine")
    report = check(server, env, adapter, episodes=EPISODES, seed=0)
    m = report.first_mismatch
    assert m is not None and m.done and 0 < m.env_reward < 1 and m.reward == m.env_reward, str(m)
    assert report.log_evidence is None
    assert report.coverage["reward"] < 1.0


def test_an_engine_that_does_not_see_through_walls_is_caught(server):
    # The engine's default for LavaGap: walls occlude, so a cell behind a wall reads unseen (0),
    # which the domain's view never shows.
    env, adapter = mg.make("minigrid-lava", see_through_walls=False)
    report = check(server, env, adapter, episodes=EPISODES, seed=0)
    m = report.first_mismatch
    assert m is not None, "the checker found nothing"
    assert any(0 in column for column in m.observation["image"]), str(m)
    assert report.coverage["observation"] < 1.0
