from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="Step")



@_attrs_define
class Step:
    """ One step of an episode, as JSON (the demos format): the domain's values in their own JSON.

        Attributes:
            action (Any):
            done (bool):
            next_state (Any):
            observation (Any): What the agent perceived after the action.
            reward (float):
            state (Any): The state before the action.
     """

    action: Any
    done: bool
    next_state: Any
    observation: Any
    reward: float
    state: Any





    def to_dict(self) -> dict[str, Any]:
        action = self.action

        done = self.done

        next_state = self.next_state

        observation = self.observation

        reward = self.reward

        state = self.state


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "action": action,
            "done": done,
            "next_state": next_state,
            "observation": observation,
            "reward": reward,
            "state": state,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        done = d.pop("done")

        next_state = d.pop("next_state")

        observation = d.pop("observation")

        reward = d.pop("reward")

        state = d.pop("state")

        step = cls(
            action=action,
            done=done,
            next_state=next_state,
            observation=observation,
            reward=reward,
            state=state,
        )

        return step

