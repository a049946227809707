"""The README's example (`examples/walkthrough.py`) runs against the server: the oracle covers
the engine's episodes, and the tabular model set learned from the engine reaches the goal in the
engine and in the simulator it makes."""

import json
import os
import subprocess
import sys
from pathlib import Path


def test_the_readmes_walkthrough_runs():
    script = Path(__file__).resolve().parent.parent / "examples" / "walkthrough.py"
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=os.environ, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    last = json.loads(out.stdout.strip().splitlines()[-1])
    assert last["coverage"] == {"initial": 1.0, "transition": 1.0, "observation": 1.0, "reward": 1.0}
    assert last["engine_successes"] == 2, out.stdout
    assert last["simulated_return"] == 1.0, out.stdout
