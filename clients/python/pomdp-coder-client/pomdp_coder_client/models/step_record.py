from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.filter_report import FilterReport





T = TypeVar("T", bound="StepRecord")



@_attrs_define
class StepRecord:
    """ A step of a session's history, as the API shows it.

        Attributes:
            action (Any):
            done (bool):
            observation (Any):
            step (int): The step's number (0 for the first).
            filter_ (FilterReport | None | Unset):
            reward (float | None | Unset): The reward (null without a world unless the caller sent one).
     """

    action: Any
    done: bool
    observation: Any
    step: int
    filter_: FilterReport | None | Unset = UNSET
    reward: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.filter_report import FilterReport # noqa: PLC0415
        action = self.action

        done = self.done

        observation = self.observation

        step = self.step

        filter_: dict[str, Any] | None | Unset
        if isinstance(self.filter_, Unset):
            filter_ = UNSET
        elif isinstance(self.filter_, FilterReport):
            filter_ = self.filter_.to_dict()
        else:
            filter_ = self.filter_

        reward: float | None | Unset
        if isinstance(self.reward, Unset):
            reward = UNSET
        else:
            reward = self.reward


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "action": action,
            "done": done,
            "observation": observation,
            "step": step,
        })
        if filter_ is not UNSET:
            field_dict["filter"] = filter_
        if reward is not UNSET:
            field_dict["reward"] = reward

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.filter_report import FilterReport # noqa: PLC0415
        d = dict(src_dict)
        action = d.pop("action")

        done = d.pop("done")

        observation = d.pop("observation")

        step = d.pop("step")

        def _parse_filter_(data: object) -> FilterReport | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                filter_type_0 = FilterReport.from_dict(data)



                return filter_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(FilterReport | None | Unset, data)

        filter_ = _parse_filter_(d.pop("filter", UNSET))


        def _parse_reward(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        reward = _parse_reward(d.pop("reward", UNSET))


        step_record = cls(
            action=action,
            done=done,
            observation=observation,
            step=step,
            filter_=filter_,
            reward=reward,
        )


        step_record.additional_properties = d
        return step_record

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
