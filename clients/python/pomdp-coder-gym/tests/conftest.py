"""The server the tests talk to: `POMDP_CODER_URL` and `POMDP_CODER_TOKEN` (the Rust test
`gym::` starts a real one and sets them)."""

import pytest

from pomdp_coder_gym import Server


@pytest.fixture(scope="session")
def server():
    with Server.from_env() as s:
        yield s
