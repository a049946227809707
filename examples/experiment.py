#!/usr/bin/env python3
"""A small experiment against a POMDP Coder server, with the generated Python client.

Uploads a dataset (a domain's demonstrations, or your own JSON-lines file), learns a model set
from it, then runs episodes in the domain's simulated world planning with the learned models,
and prints the success rate and mean discounted return next to the oracle's.

    pip install clients/python/pomdp-coder-client
    export POMDP_CODER_URL=http://127.0.0.1:8080
    export POMDP_CODER_TOKEN=$(pomdp-coder admin create-user me)
    python3 examples/experiment.py --domain tiger --proposer tabular

`--proposer openai` asks the LLM the server was started with (LLM_BASE_URL, LLM_MODEL,
LLM_API_KEY); `tabular` is the paper's lookup-table baseline and needs no LLM. (The whole
comparison of the paper, every baseline included, is `pomdp-coder experiment` or
`POST /v1/experiments`.)
"""

import argparse
import json
import os
import sys
import time

from pomdp_coder_client import AuthenticatedClient
from pomdp_coder_client.api.datasets import create_dataset
from pomdp_coder_client.api.learning import create_learning_run, show_learning_run
from pomdp_coder_client.api.sessions import close_session, create_session, plan_session, step_session
from pomdp_coder_client.models import (
    CreateDataset,
    CreateSession,
    ErrorBody,
    RunRequest,
    RunState,
    StepInput,
    WorldRequest,
)
from pomdp_coder_client.models.step import Step
from pomdp_coder_client.types import UNSET


def expect(what, answer):
    """The typed answer, or the server's error as one sentence."""
    if isinstance(answer, ErrorBody) or answer is None:
        sys.exit(f"{what}: {answer.code}: {answer.message}" if answer else f"{what}: no answer")
    return answer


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

    with AuthenticatedClient(base_url=args.url, token=args.token, timeout=600, raise_on_unexpected_status=True) as client:
        # 1. The dataset.
        if args.data:
            with open(args.data) as f:
                episodes = [[Step.from_dict(s) for s in json.loads(line)] for line in f if line.strip()]
            body = CreateDataset(domain=args.domain, episodes=episodes)
        else:
            body = CreateDataset(domain=args.domain, demos=True)
        dataset = expect("the dataset", create_dataset.sync(client=client, body=body))
        print(f"dataset {dataset.id}: {dataset.episodes} episodes, {dataset.steps} steps")

        # 2. Learn.
        request = RunRequest.from_dict(
            {"dataset_id": dataset.id, "proposer": args.proposer, "budget": args.budget}
            | ({"kinds": args.kinds.split(",")} if args.kinds else {})
        )
        run = expect("the learning run", create_learning_run.sync(client=client, body=request))
        print(f"learning run {run.id} ({run.proposer_label})")
        while run.state in (RunState.QUEUED, RunState.RUNNING):
            time.sleep(2)
            run = expect("the learning run", show_learning_run.sync(run.id, client=client))
            kinds = run.kinds.additional_properties
            progress = ", ".join(f"{kind}: {k.coverage} ({k.nodes} nodes)" for kind, k in sorted(kinds.items()))
            print(f"  {run.state.value}: {progress}")
        if run.state != RunState.SUCCEEDED:
            sys.exit(f"the run {run.state.value}: {run.error}")

        # 3. Episodes, with the learned model set and with the oracle.
        def play(models):
            results = []
            for seed in range(args.episodes):
                body = CreateSession(
                    domain=args.domain,
                    models=models,
                    world=WorldRequest(seed=seed),
                    seed=seed,
                    particles=args.particles if args.particles else UNSET,
                )
                session = expect("the session", create_session.sync(client=client, body=body))
                discounted, discount = 0.0, 1.0
                while True:
                    plan = expect("plan", plan_session.sync(session.id, client=client))
                    step = expect(
                        "step", step_session.sync(session.id, client=client, body=StepInput(action=plan.action))
                    )
                    discounted += discount * (step.reward or 0.0)
                    discount *= session.settings.discount
                    if step.ended:
                        success = step.done and (step.reward or 0.0) > 0
                        break
                close_session.sync_detailed(session.id, client=client)
                results.append((success, discounted))
            return results

        for name, models in (("learned", run.model_set_id), ("oracle", "oracle")):
            results = play(models)
            wins = sum(1 for s, _ in results if s)
            mean = sum(r for _, r in results) / len(results)
            print(f"{name}: success {wins}/{len(results)}, mean discounted return {mean:.3f}")


if __name__ == "__main__":
    main()
