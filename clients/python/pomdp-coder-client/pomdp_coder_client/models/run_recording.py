from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.policy import Policy
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="RunRecording")



@_attrs_define
class RunRecording:
    """ `record` in a run request: what to record, and where.

        Attributes:
            domain (str): The domain whose world is recorded (built in, or the caller's own).
            episodes (int | None | Unset): Episodes to record (default 10, the paper's; at most 1000).
            epsilon (float | None | Unset): The share of steps on which a random action replaces the demonstrator's
                (default: the
                domain's `[demos] epsilon`).
            observation_only (bool | Unset): Record only what the agent saw (no states): the run learns the four kinds
                jointly from
                their evidence.
            policy (None | Policy | Unset):
            seed (int | None | Unset): The seed of the worlds and of the demonstrator (default 0).
     """

    domain: str
    episodes: int | None | Unset = UNSET
    epsilon: float | None | Unset = UNSET
    observation_only: bool | Unset = UNSET
    policy: None | Policy | Unset = UNSET
    seed: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        episodes: int | None | Unset
        if isinstance(self.episodes, Unset):
            episodes = UNSET
        else:
            episodes = self.episodes

        epsilon: float | None | Unset
        if isinstance(self.epsilon, Unset):
            epsilon = UNSET
        else:
            epsilon = self.epsilon

        observation_only = self.observation_only

        policy: None | str | Unset
        if isinstance(self.policy, Unset):
            policy = UNSET
        elif isinstance(self.policy, Policy):
            policy = self.policy.value
        else:
            policy = self.policy

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "domain": domain,
        })
        if episodes is not UNSET:
            field_dict["episodes"] = episodes
        if epsilon is not UNSET:
            field_dict["epsilon"] = epsilon
        if observation_only is not UNSET:
            field_dict["observation_only"] = observation_only
        if policy is not UNSET:
            field_dict["policy"] = policy
        if seed is not UNSET:
            field_dict["seed"] = seed

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        def _parse_episodes(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        episodes = _parse_episodes(d.pop("episodes", UNSET))


        def _parse_epsilon(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        epsilon = _parse_epsilon(d.pop("epsilon", UNSET))


        observation_only = d.pop("observation_only", UNSET)

        def _parse_policy(data: object) -> None | Policy | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                policy_type_0 = Policy(data)



                return policy_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Policy | Unset, data)

        policy = _parse_policy(d.pop("policy", UNSET))


        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))


        run_recording = cls(
            domain=domain,
            episodes=episodes,
            epsilon=epsilon,
            observation_only=observation_only,
            policy=policy,
            seed=seed,
        )

        return run_recording

