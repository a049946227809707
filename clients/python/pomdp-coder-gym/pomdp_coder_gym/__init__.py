"""Gymnasium environments meet POMDP Coder.

- `Adapter`: the mapping between an environment and a domain (actions, observations,
  optionally states); `check` steps the environment and reports the first step the domain's
  models cannot produce (the server's evidence and coverage routes).
- `record`: episodes of the environment uploaded as a dataset (full where the adapter gives
  states, observation-only where it does not).
- `play`: a session without a world plans, the environment acts, the session is told what it saw.
- `ModelEnv`: a Gymnasium environment whose dynamics are a model set on the server.
- `pomdp_coder_gym.minigrid` (the extra `[minigrid]`): the built-in MiniGrid domains against the
  real `minigrid` engine.
"""

from .adapter import Adapter, Rollout, Step, rollouts
from .check import CheckReport, Mismatch, check
from .codecs import Choice, Codec, Grid, Integer, Ints, Json, Optional, Record
from .model_env import ModelEnv
from .play import Played, play, play_world, record
from .server import Server, ServerError

__all__ = [
    "Adapter",
    "CheckReport",
    "Choice",
    "Codec",
    "Grid",
    "Integer",
    "Ints",
    "Json",
    "Mismatch",
    "ModelEnv",
    "Optional",
    "Played",
    "Record",
    "Rollout",
    "Server",
    "ServerError",
    "Step",
    "check",
    "play",
    "play_world",
    "record",
    "rollouts",
]
