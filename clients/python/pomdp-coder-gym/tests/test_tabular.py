"""A tabular model set learned from episodes recorded in the real engine (the paper's tabular
baseline: counts of what was seen) plans in the real engine, and, as a session's world and as a
`ModelEnv`, plays the same episodes.

MiniGrid Empty, where random actions reach the goal: twenty episodes of uniformly random
actions (reset seeds 0..19) recorded with states, all four kinds counted from the training half
(the paper's split), then two episodes played in the engine with the learned set. (A table knows
only the actions it saw: recorded with turns and forward moves only, it sends the planner's
first PICKUP to its most common next state and the belief is lost at once.)
"""

import random
import time

from pomdp_coder_gym import ModelEnv, play, record
from pomdp_coder_gym import minigrid as mg


def learned(server, dataset_id):
    run = server.create_learning_run({"dataset_id": dataset_id, "proposer": "tabular", "seed": 0})
    deadline = time.monotonic() + 600
    while run["state"] in ("queued", "running"):
        assert time.monotonic() < deadline, run
        time.sleep(1)
        run = server.learning_run(run["id"])
    assert run["state"] == "succeeded", run
    return run["model_set_id"]


def test_a_tabular_model_from_the_real_engine_plans_in_it(server):
    env, adapter = mg.make("minigrid-empty")
    dataset = record(server, env, adapter, episodes=20, seed=0)
    assert not dataset["observation_only"] and dataset["episodes"] == 20
    models = learned(server, dataset["id"])
    real = play(server, env, adapter, {"models": models, "seed": 0}, seed=100, episodes=2)
    assert all(e.success for e in real), [(len(e.steps), e.total_return, e.unexplained) for e in real]

    # The learned simulator: a session's world and a ModelEnv over it play alike.
    sim = ModelEnv(server, "minigrid-empty", models=models, codec=adapter.codec, max_steps=20)
    obs, info = sim.reset(seed=3)
    session = server.create_session(
        {"domain": "minigrid-empty", "world": {"seed": 3, "models": models}, "seed": 0, "max_steps": 20}
    )
    rng = random.Random(0)
    for k in range(20):
        action = rng.randrange(len(sim.actions))
        obs, reward, terminated, truncated, info = sim.step(action)
        answer = server.step(session["id"], {"action": sim.actions[action]})
        assert answer["observation"] == sim.codec.decode(obs) and answer["reward"] == reward, k
        if terminated or truncated:
            break
    server.close_session(session["id"])
