from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="SimulatedStep")



@_attrs_define
class SimulatedStep:
    """ What a step answers.

        Attributes:
            done (bool):
            next_state (Any):
            observation (Any):
            reward (float):
            step (int):
     """

    done: bool
    next_state: Any
    observation: Any
    reward: float
    step: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        done = self.done

        next_state = self.next_state

        observation = self.observation

        reward = self.reward

        step = self.step


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "done": done,
            "next_state": next_state,
            "observation": observation,
            "reward": reward,
            "step": step,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        done = d.pop("done")

        next_state = d.pop("next_state")

        observation = d.pop("observation")

        reward = d.pop("reward")

        step = d.pop("step")

        simulated_step = cls(
            done=done,
            next_state=next_state,
            observation=observation,
            reward=reward,
            step=step,
        )


        simulated_step.additional_properties = d
        return simulated_step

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
