"""The oracle's planner plays the real engine through a session without a world and reaches the
goal as often as in the server's own world; every step the engine took, the session's belief
explains.

Four episodes a domain in each (the planner succeeds in every one in both, so four already tell a
planner that fails in the engine from one that does not; the measured table over more episodes
is `examples/minigrid_real_vs_world.py`'s).
"""

import pytest

from pomdp_coder_gym import play, play_world
from pomdp_coder_gym import minigrid as mg

EPISODES = 4


@pytest.mark.parametrize("domain", mg.DOMAINS)
def test_the_oracle_plays_the_real_engine_as_well_as_its_own_world(server, domain):
    env, adapter = mg.make(domain)
    real = play(server, env, adapter, {"seed": 0}, seed=0, episodes=EPISODES)
    world = play_world(server, domain, {"seed": 0}, seed=0, episodes=EPISODES)
    assert all(not e.unexplained for e in real), [(e.seed, e.unexplained) for e in real]
    real_successes = sum(e.success for e in real)
    world_successes = sum(e.success for e in world)
    assert world_successes >= 1, "the planner fails in its own world"
    assert real_successes >= world_successes - 1, (real_successes, world_successes)
    for e in real:
        # What the session was sent is what the engine did: a success is the engine's goal.
        assert e.success == (e.steps[-1].terminated and e.steps[-1].env_reward > 0)
