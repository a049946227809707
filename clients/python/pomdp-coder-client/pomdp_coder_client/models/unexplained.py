from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="Unexplained")



@_attrs_define
class Unexplained:
    """ The step a model set first cannot explain, in the domain's JSON.

        Attributes:
            action (Any):
            done (bool):
            observation (Any):
            reward (float):
            step (int):
     """

    action: Any
    done: bool
    observation: Any
    reward: float
    step: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        action = self.action

        done = self.done

        observation = self.observation

        reward = self.reward

        step = self.step


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "action": action,
            "done": done,
            "observation": observation,
            "reward": reward,
            "step": step,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        done = d.pop("done")

        observation = d.pop("observation")

        reward = d.pop("reward")

        step = d.pop("step")

        unexplained = cls(
            action=action,
            done=done,
            observation=observation,
            reward=reward,
            step=step,
        )


        unexplained.additional_properties = d
        return unexplained

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
