#!/usr/bin/env python3
"""The oracle's planner in the real MiniGrid engine and in the server's own world, side by side:
for each MiniGrid domain, `--episodes` episodes played in the engine through sessions without a
world (reset seeds 0, 1, ...) and as many in sessions with the server's world (world seeds 0, 1,
...), each with the domain's planner settings. Prints a table of success rates and mean
(discounted) returns, then one JSON line with the figures.

    export POMDP_CODER_URL=http://127.0.0.1:8080 POMDP_CODER_TOKEN=...
    python3 clients/python/pomdp-coder-gym/examples/minigrid_real_vs_world.py --episodes 10
"""

import argparse
import json
import statistics

from pomdp_coder_gym import Server, play, play_world
from pomdp_coder_gym import minigrid as mg


def summary(episodes):
    return {
        "episodes": len(episodes),
        "success": sum(e.success for e in episodes) / len(episodes),
        "mean_return": statistics.fmean(e.total_return for e in episodes),
        "mean_discounted": statistics.fmean(e.discounted_return for e in episodes),
        "mean_steps": statistics.fmean(len(e.steps) for e in episodes),
        "unexplained_steps": sum(len(e.unexplained) for e in episodes),
        "random_actions": sum(e.random_actions for e in episodes),
    }


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--domains", nargs="*", default=mg.DOMAINS)
    parser.add_argument("--session-seed", type=int, default=0, help="the sessions' planner and filter seed")
    args = parser.parse_args()
    figures = {}
    with Server.from_env() as server:
        for domain in args.domains:
            env, adapter = mg.make(domain)
            session = {"seed": args.session_seed}
            real = summary(play(server, env, adapter, session, seed=0, episodes=args.episodes))
            world = summary(play_world(server, domain, session, seed=0, episodes=args.episodes))
            figures[domain] = {"engine": real, "world": world}
            print(
                f"{domain:18} engine: success {real['success']:.2f}, return {real['mean_return']:.2f}, "
                f"discounted {real['mean_discounted']:.3f}, {real['mean_steps']:.1f} steps, "
                f"{real['unexplained_steps']} unexplained | world: success {world['success']:.2f}, "
                f"return {world['mean_return']:.2f}, discounted {world['mean_discounted']:.3f}, "
                f"{world['mean_steps']:.1f} steps",
                flush=True,
            )
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
