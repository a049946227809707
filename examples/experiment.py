#!/usr/bin/env python3
"""A small experiment against a POMDP Coder server, with plain `requests`.

Uploads a dataset (a domain's demonstrations, or your own JSON-lines file), learns a model set
from it, then runs ten episodes in the domain's simulated world planning with the learned models,
and prints the success rate and mean discounted return next to the oracle's.

    pip install requests
    export POMDP_CODER_URL=http://127.0.0.1:8080
    export POMDP_CODER_TOKEN=$(pomdp-coder admin create-user me)
    python3 examples/experiment.py --domain tiger --proposer tabular

`--proposer openai` asks the LLM the server was started with (LLM_BASE_URL, LLM_MODEL,
LLM_API_KEY); `tabular` is the paper's lookup-table baseline and needs no LLM.
"""

import argparse
import json
import os
import sys
import time

import requests


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--url", default=os.environ.get("POMDP_CODER_URL", "http://127.0.0.1:8080"))
    parser.add_argument("--token", default=os.environ.get("POMDP_CODER_TOKEN"))
    parser.add_argument("--domain", default="tiger")
    parser.add_argument("--data", help="a JSON-lines file of episodes (default: the domain's demonstrations)")
    parser.add_argument("--proposer", default="tabular", help="openai or tabular")
    parser.add_argument("--kinds", default=None, help="comma-separated kinds to learn (default: the domain's)")
    parser.add_argument("--budget", type=int, default=25)
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--particles", type=int, default=None)
    args = parser.parse_args()
    if not args.token:
        sys.exit("set POMDP_CODER_TOKEN (pomdp-coder admin create-user NAME prints one)")

    api = requests.Session()
    api.headers["Authorization"] = f"Bearer {args.token}"

    def call(method, path, body=None):
        response = api.request(method, args.url + path, json=body, timeout=600)
        if response.status_code >= 400:
            error = response.json()
            sys.exit(f"{method} {path}: {response.status_code} {error.get('code')}: {error.get('message')}")
        return response.json() if response.content else None

    # 1. The dataset.
    if args.data:
        with open(args.data) as f:
            episodes = [json.loads(line) for line in f if line.strip()]
        dataset = call("POST", "/v1/datasets", {"domain": args.domain, "episodes": episodes})
    else:
        dataset = call("POST", "/v1/datasets", {"domain": args.domain, "demos": True})
    print(f"dataset {dataset['id']}: {dataset['episodes']} episodes, {dataset['steps']} steps")

    # 2. Learn.
    request = {"dataset_id": dataset["id"], "proposer": args.proposer, "budget": args.budget}
    if args.kinds:
        request["kinds"] = args.kinds.split(",")
    run = call("POST", "/v1/learning-runs", request)
    print(f"learning run {run['run_id']} ({run['proposer_label']})")
    while run["state"] in ("queued", "running"):
        time.sleep(2)
        run = call("GET", f"/v1/learning-runs/{run['run_id']}")
        progress = ", ".join(
            f"{kind}: {k.get('coverage')} ({k.get('nodes')} nodes)" for kind, k in sorted(run["kinds"].items())
        )
        print(f"  {run['state']}: {progress}")
    if run["state"] != "succeeded":
        sys.exit(f"the run {run['state']}: {run.get('error')}")

    # 3. Episodes, with the learned model set and with the oracle.
    def episodes(models):
        results = []
        for seed in range(args.episodes):
            body = {"domain": args.domain, "models": models, "world": {"seed": seed}, "seed": seed}
            if args.particles:
                body["particles"] = args.particles
            session = call("POST", "/v1/sessions", body)
            discounted, discount, success = 0.0, 1.0, False
            gamma = session["settings"]["discount"]
            while True:
                action = call("POST", f"/v1/sessions/{session['id']}/plan")["action"]
                step = call("POST", f"/v1/sessions/{session['id']}/step", {"action": action})
                discounted += discount * (step["reward"] or 0.0)
                discount *= gamma
                if step["ended"]:
                    success = step["done"] and (step["reward"] or 0.0) > 0
                    break
            call("DELETE", f"/v1/sessions/{session['id']}")
            results.append((success, discounted))
        return results

    for name, models in (("learned", run["model_set_id"]), ("oracle", "oracle")):
        results = episodes(models)
        wins = sum(1 for s, _ in results if s)
        mean = sum(r for _, r in results) / len(results)
        print(f"{name}: success {wins}/{len(results)}, mean discounted return {mean:.3f}")


if __name__ == "__main__":
    main()
