"""`ModelEnv`: a model set on the server as a Gymnasium environment. Over the oracle it passes
Gymnasium's environment checker, and under a fixed policy its episodes are exactly the ones a
session's world with the same seed plays (the same draws), for Tiger (stochastic observations
and initial state) and MiniGrid Corners (a random layout)."""

import numpy as np
from gymnasium.utils.env_checker import check_env

from pomdp_coder_gym import Choice, ModelEnv
from pomdp_coder_gym import minigrid as mg

TIGER = Choice(["HEAR_LEFT", "HEAR_RIGHT", "NONE"])


def test_model_env_passes_gymnasiums_checker(server):
    _, adapter = mg.make("minigrid-corners")
    check_env(ModelEnv(server, "minigrid-corners", codec=adapter.codec), skip_render_check=False)
    check_env(ModelEnv(server, "tiger", codec=TIGER, render_mode="ansi"), skip_render_check=False)


def fixed_policy(k, actions):
    # Tiger: listen twice, then open the left door; elsewhere a fixed walk.
    if actions == ["OPEN_LEFT", "OPEN_RIGHT", "LISTEN"]:
        return [2, 2, 0][k]
    return [2, 2, 1, 2, 0, 2, 2][k % 7]


def model_env_episode(env, seed):
    obs, info = env.reset(seed=seed)
    rewards, observations, k = [], [], 0
    while True:
        obs, reward, terminated, truncated, info = env.step(fixed_policy(k, env.actions))
        rewards.append(reward)
        observations.append(env.codec.decode(obs))
        k += 1
        if terminated or truncated:
            return rewards, observations


def world_episode(server, domain, seed, models="oracle"):
    session = server.create_session({"domain": domain, "world": {"seed": seed, "models": models}, "seed": 0, "max_steps": 12})
    actions = server.domain(domain)["actions"]
    rewards, observations, k = [], [], 0
    try:
        while True:
            answer = server.step(session["id"], {"action": actions[fixed_policy(k, actions)]})
            rewards.append(answer["reward"])
            observations.append(answer["observation"])
            k += 1
            if answer["ended"]:
                return rewards, observations
    finally:
        server.close_session(session["id"])


def test_model_env_episodes_are_the_session_worlds_for_the_same_seeds(server):
    _, adapter = mg.make("minigrid-corners")
    for domain, codec, seeds in [("tiger", TIGER, range(6)), ("minigrid-corners", adapter.codec, range(3))]:
        env = ModelEnv(server, domain, codec=codec, max_steps=12)
        returns = []
        for seed in seeds:
            model = model_env_episode(env, seed)
            world = world_episode(server, domain, seed)
            assert model[0] == world[0][: len(model[0])], (domain, seed, model, world)
            assert model[1] == world[1][: len(model[1])], (domain, seed)
            returns.append(sum(model[0]))
        if domain == "tiger":
            # The seeds draw different tigers: the fixed policy wins some and loses some.
            assert 0 < sum(returns) < len(returns), returns
        env.close()


def test_model_env_reset_without_a_seed_draws_from_its_generator(server):
    env = ModelEnv(server, "tiger", codec=TIGER)
    env.reset(seed=5)
    first = [env.reset()[1]["world_seed"] for _ in range(3)]
    env.reset(seed=5)
    again = [env.reset()[1]["world_seed"] for _ in range(3)]
    assert first == again and len(set(first)) == 3
    assert isinstance(env.observation_space.sample(), np.integer | int)
