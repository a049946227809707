#!/usr/bin/env python3
"""The README's Tiger walkthrough with the generated Python client (clients/python/): a session
with the oracle model set and a simulated world seeded 1, planned and stepped until it ends.

    pip install clients/python/pomdp-coder-client
    export POMDP_CODER_URL=http://127.0.0.1:8080
    export POMDP_CODER_TOKEN=$(pomdp-coder admin create-user me)
    python3 examples/tiger_walkthrough.py

It prints each step, then one JSON line: the steps, whether the episode is done, the last
reward and the actions of the history (the test `the_python_client_plays_the_readme_walkthrough`
reads it).
"""

import json
import os
import sys

from pomdp_coder_client import AuthenticatedClient
from pomdp_coder_client.api.sessions import create_session, plan_session, show_session, step_session
from pomdp_coder_client.models import CreateSession, ErrorBody, StepInput, WorldRequest


def expect(answer):
    """The typed answer, or the server's error as one sentence."""
    if isinstance(answer, ErrorBody) or answer is None:
        sys.exit(f"the server refused: {answer.code}: {answer.message}" if answer else "no answer")
    return answer


def main():
    client = AuthenticatedClient(
        base_url=os.environ.get("POMDP_CODER_URL", "http://127.0.0.1:8080"),
        token=os.environ["POMDP_CODER_TOKEN"],
    )
    with client:
        session = expect(
            create_session.sync(
                client=client,
                body=CreateSession(domain="tiger", models="oracle", world=WorldRequest(seed=1)),
            )
        )
        print(session.belief.picture)
        while True:
            plan = expect(plan_session.sync(session.id, client=client))
            step = expect(step_session.sync(session.id, client=client, body=StepInput(action=plan.action)))
            print(f"step {step.step}: {plan.action} -> {step.observation}, reward {step.reward}")
            print(f"  {step.belief.picture}")
            if step.ended:
                break
        shown = expect(show_session.sync(session.id, client=client))
        print(
            json.dumps(
                {
                    "steps": shown.steps,
                    "done": shown.done,
                    "last_reward": step.reward,
                    "history": [h.action for h in shown.history],
                }
            )
        )


if __name__ == "__main__":
    main()
