"""The server as this package talks to it: the generated client's calls, with plain JSON in and
out, and the server's `{code, message, field}` refusals raised as `ServerError`."""

from __future__ import annotations

import os
from typing import Any

from pomdp_coder_client import AuthenticatedClient
from pomdp_coder_client.api.datasets import create_dataset
from pomdp_coder_client.api.domains import show_domain
from pomdp_coder_client.api.learning import create_learning_run, show_learning_run, show_model_set
from pomdp_coder_client.api.programs import program_evidence, submit_program
from pomdp_coder_client.api.sessions import close_session, create_session, plan_session, step_session
from pomdp_coder_client.api.simulate import simulate_reset, simulate_step
from pomdp_coder_client.models import (
    CreateDataset,
    CreateSession,
    ErrorBody,
    EvidenceRequest,
    RunRequest,
    SimulateReset,
    SimulateStep,
    StepInput,
    SubmitProgram,
)
from pomdp_coder_client.types import UNSET


class ServerError(Exception):
    """A request the server refused: its status, stable `code`, `message` and `field`."""

    def __init__(self, status: int, code: str, message: str, field: str | None = None):
        super().__init__(f"{status} {code}: {message}" + (f" (field `{field}`)" if field else ""))
        self.status, self.code, self.message, self.field = status, code, message, field


class Server:
    """A POMDP Coder server: `Server(url, token)`, or `Server.from_env()` reading
    `POMDP_CODER_URL` and `POMDP_CODER_TOKEN`. Holds one HTTP connection pool; `close()` it (or
    use it in a `with` block)."""

    def __init__(self, url: str, token: str, timeout: float = 300.0):
        import httpx

        self.client = AuthenticatedClient(base_url=url, token=token, timeout=httpx.Timeout(timeout))
        self._domains: dict[str, dict] = {}

    @classmethod
    def from_env(cls) -> Server:
        return cls(os.environ.get("POMDP_CODER_URL", "http://127.0.0.1:8080"), os.environ["POMDP_CODER_TOKEN"])

    def close(self) -> None:
        self.client.get_httpx_client().close()

    def __enter__(self) -> Server:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _call(self, endpoint: Any, *path: Any, body: Any = None) -> dict | None:
        kwargs = {} if body is None else {"body": body}
        response = endpoint.sync_detailed(*path, client=self.client, **kwargs)
        parsed = response.parsed
        if response.status_code >= 400 or isinstance(parsed, ErrorBody):
            if isinstance(parsed, ErrorBody):
                field = None if parsed.field is UNSET else parsed.field
                raise ServerError(int(response.status_code), parsed.code, parsed.message, field)
            raise ServerError(int(response.status_code), "unexpected", response.content.decode(errors="replace"))
        return None if parsed is None else parsed.to_dict()

    # Domains.
    def domain(self, name: str) -> dict:
        """The domain's view with its details (actions, discount, max steps, api, oracle)."""
        if name not in self._domains:
            self._domains[name] = self._call(show_domain, name)
        return self._domains[name]

    # Datasets and programs.
    def create_dataset(self, body: dict) -> dict:
        return self._call(create_dataset, body=CreateDataset.from_dict(body))

    def submit_program(self, body: dict) -> dict:
        return self._call(submit_program, body=SubmitProgram.from_dict(body))

    def evidence(self, body: dict) -> dict:
        return self._call(program_evidence, body=EvidenceRequest.from_dict(body))

    # Learning.
    def create_learning_run(self, body: dict) -> dict:
        return self._call(create_learning_run, body=RunRequest.from_dict(body))

    def learning_run(self, run_id: str) -> dict:
        return self._call(show_learning_run, run_id)

    def model_set(self, set_id: str) -> dict:
        return self._call(show_model_set, set_id)

    # Sessions.
    def create_session(self, body: dict) -> dict:
        return self._call(create_session, body=CreateSession.from_dict(body))

    def plan(self, session_id: str) -> dict:
        return self._call(plan_session, session_id)

    def step(self, session_id: str, body: dict) -> dict:
        return self._call(step_session, session_id, body=StepInput.from_dict(body))

    def close_session(self, session_id: str) -> None:
        self._call(close_session, session_id)

    # Stateless simulation.
    def simulate_reset(self, body: dict) -> dict:
        return self._call(simulate_reset, body=SimulateReset.from_dict(body))

    def simulate_step(self, body: dict) -> dict:
        return self._call(simulate_step, body=SimulateStep.from_dict(body))
