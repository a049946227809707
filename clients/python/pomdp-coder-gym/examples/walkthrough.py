#!/usr/bin/env python3
"""README's "Your Gymnasium environment", end to end on MiniGrid Empty in the real engine:
check the adapter, record episodes, learn a tabular model set from them, plan with it in the
engine, and hand it to Gymnasium as an environment. Prints one JSON line at the end (the test
`test_walkthrough.py` reads it).

    pip install "clients/python/pomdp-coder-gym[minigrid]"
    export POMDP_CODER_URL=http://127.0.0.1:8080 POMDP_CODER_TOKEN=...
    python3 clients/python/pomdp-coder-gym/examples/walkthrough.py
"""

import json
import time

from pomdp_coder_gym import ModelEnv, Server, check, play, record
from pomdp_coder_gym import minigrid

with Server.from_env() as server:
    # The engine's EmptyEnv(size=5), 3 x 3 view seeing through walls, and its adapter.
    env, adapter = minigrid.make("minigrid-empty")

    # 1. Check: random episodes of the engine against the domain's oracle.
    report = check(server, env, adapter, episodes=3)
    print("coverage", report.coverage, "log-evidence", report.log_evidence, "mismatch", report.first_mismatch)

    # 2. Record 20 episodes of random actions (with states: the adapter reads the engine's).
    dataset = record(server, env, adapter, episodes=20, seed=0)

    # 3. Learn: the paper's tabular baseline (or "openai" with an LLM behind the server).
    run = server.create_learning_run({"dataset_id": dataset["id"], "proposer": "tabular"})
    while run["state"] in ("queued", "running"):
        time.sleep(1)
        run = server.learning_run(run["id"])
    models = run["model_set_id"]

    # 4. Plan in the real engine with the learned models.
    episodes = play(server, env, adapter, {"models": models, "seed": 0}, seed=100, episodes=2)
    for e in episodes:
        print(f"engine episode {e.seed}: {len(e.steps)} steps, return {e.total_return}, unexplained {e.unexplained}")

    # 5. The learned simulator as a Gymnasium environment.
    sim = ModelEnv(server, "minigrid-empty", models=models, codec=adapter.codec)
    obs, info = sim.reset(seed=0)
    total, done = 0.0, False
    for action in [2, 2, 1, 2, 2]:  # forward, forward, right, forward, forward: to the goal
        obs, reward, terminated, truncated, info = sim.step(action)
        total += reward
        if terminated or truncated:
            break

    print(json.dumps({
        "coverage": report.coverage,
        "dataset": dataset["id"],
        "models": models,
        "engine_successes": sum(e.success for e in episodes),
        "simulated_return": total,
    }))
