#!/usr/bin/env python3
"""The checker on every MiniGrid domain against the real engine: `--episodes` episodes of
random actions each (reset seeds 0, 1, ...), and what they went through (goals, lava, pickups,
doors opened). Prints one line a domain, then one JSON line with the figures.

    export POMDP_CODER_URL=http://127.0.0.1:8080 POMDP_CODER_TOKEN=...
    python3 clients/python/pomdp-coder-gym/examples/check_minigrid.py --episodes 30
"""

import argparse
import json

from pomdp_coder_gym import Server, check
from pomdp_coder_gym import minigrid as mg


def events(report):
    steps = [s for r in report.rollouts for s in r.steps]
    opened = sum(
        1
        for s in steps
        if s.action == "TOGGLE" and sum(c.count(mg.OPEN_DOOR) for c in s.next_state["grid"])
        > sum(c.count(mg.OPEN_DOOR) for c in s.state["grid"])
    )
    return {
        "goals": sum(1 for s in steps if s.done and s.reward > 0),
        "lava": sum(1 for s in steps if s.done and s.reward == 0),
        "pickups": sum(1 for s in steps if s.action == "PICKUP" and s.state["carrying"] != s.next_state["carrying"]),
        "drops": sum(1 for s in steps if s.action == "DROP" and s.state["carrying"] != s.next_state["carrying"]),
        "doors_opened": opened,
    }


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--episodes", type=int, default=30)
    parser.add_argument("--domains", nargs="*", default=mg.DOMAINS)
    parser.add_argument("--reward", default="binary", choices=["binary", "engine"])
    parser.add_argument("--occluding", action="store_true", help="the engine's walls occlude (not the paper's setting)")
    args = parser.parse_args()
    figures = {}
    with Server.from_env() as server:
        for domain in args.domains:
            env, adapter = mg.make(domain, reward=args.reward, see_through_walls=not args.occluding)
            report = check(server, env, adapter, episodes=args.episodes, seed=0)
            figures[domain] = {
                "steps": report.steps,
                "coverage": report.coverage,
                "log_evidence": report.log_evidence,
                "first_mismatch": str(report.first_mismatch) if report.first_mismatch else None,
                **events(report),
            }
            print(domain, json.dumps(figures[domain]), flush=True)
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
