from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.step import Step





T = TypeVar("T", bound="StepView")



@_attrs_define
class StepView:
    """ A step of an episode with its pictures (drawn as the domain's `[picture]` says, else by the
    shape of the values' JSON).

        Attributes:
            observation_picture (str): The observation, as a text picture.
            state_picture (str): The state before the action, as a text picture.
            step (Step): One step of an episode, as JSON (the demos format): the domain's values in their own JSON.
     """

    observation_picture: str
    state_picture: str
    step: Step
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.step import Step # noqa: PLC0415
        observation_picture = self.observation_picture

        state_picture = self.state_picture

        step = self.step.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "observation_picture": observation_picture,
            "state_picture": state_picture,
            "step": step,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.step import Step # noqa: PLC0415
        d = dict(src_dict)
        observation_picture = d.pop("observation_picture")

        state_picture = d.pop("state_picture")

        step = Step.from_dict(d.pop("step"))




        step_view = cls(
            observation_picture=observation_picture,
            state_picture=state_picture,
            step=step,
        )


        step_view.additional_properties = d
        return step_view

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
