from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="StepInput")



@_attrs_define
class StepInput:
    """ `POST /v1/sessions/{id}/step`.

        Attributes:
            action (Any): The action taken, in the JSON form `plan` answers.
            done (bool | None | Unset): Whether the caller's episode ended (without a world).
            observation (Any | Unset): The observation the caller saw (required without a world, refused with one).
            reward (float | None | Unset): The reward the caller received (without a world; recorded only).
     """

    action: Any
    done: bool | None | Unset = UNSET
    observation: Any | Unset = UNSET
    reward: float | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        action = self.action

        done: bool | None | Unset
        if isinstance(self.done, Unset):
            done = UNSET
        else:
            done = self.done

        observation = self.observation

        reward: float | None | Unset
        if isinstance(self.reward, Unset):
            reward = UNSET
        else:
            reward = self.reward


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "action": action,
        })
        if done is not UNSET:
            field_dict["done"] = done
        if observation is not UNSET:
            field_dict["observation"] = observation
        if reward is not UNSET:
            field_dict["reward"] = reward

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        def _parse_done(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        done = _parse_done(d.pop("done", UNSET))


        observation = d.pop("observation", UNSET)

        def _parse_reward(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        reward = _parse_reward(d.pop("reward", UNSET))


        step_input = cls(
            action=action,
            done=done,
            observation=observation,
            reward=reward,
        )

        return step_input

