from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="ObservedStep")



@_attrs_define
class ObservedStep:
    """ One step the agent saw, as JSON: a step of an observation-only dataset.

        Attributes:
            action (Any):
            done (bool):
            observation (Any): What the agent perceived after the action.
            reward (float):
     """

    action: Any
    done: bool
    observation: Any
    reward: float





    def to_dict(self) -> dict[str, Any]:
        action = self.action

        done = self.done

        observation = self.observation

        reward = self.reward


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "action": action,
            "done": done,
            "observation": observation,
            "reward": reward,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        done = d.pop("done")

        observation = d.pop("observation")

        reward = d.pop("reward")

        observed_step = cls(
            action=action,
            done=done,
            observation=observation,
            reward=reward,
        )

        return observed_step

