from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.observed_step import ObservedStep
  from ..models.step import Step





T = TypeVar("T", bound="StepView")



@_attrs_define
class StepView:
    """ A step of an episode with its pictures (drawn as the domain's `[picture]` says, else by the
    shape of the values' JSON).

        Attributes:
            observation_picture (str): The observation, as a text picture.
            step (ObservedStep | Step): A step of a dataset: a full one, or what the agent saw (an observation-only
                dataset's).
            state_picture (None | str | Unset): The state before the action, as a text picture (none in an observation-only
                dataset).
     """

    observation_picture: str
    step: ObservedStep | Step
    state_picture: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.observed_step import ObservedStep # noqa: PLC0415
        from ..models.step import Step # noqa: PLC0415
        observation_picture = self.observation_picture

        step: dict[str, Any]
        if isinstance(self.step, Step):
            step = self.step.to_dict()
        else:
            step = self.step.to_dict()


        state_picture: None | str | Unset
        if isinstance(self.state_picture, Unset):
            state_picture = UNSET
        else:
            state_picture = self.state_picture


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "observation_picture": observation_picture,
            "step": step,
        })
        if state_picture is not UNSET:
            field_dict["state_picture"] = state_picture

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.observed_step import ObservedStep # noqa: PLC0415
        from ..models.step import Step # noqa: PLC0415
        d = dict(src_dict)
        observation_picture = d.pop("observation_picture")

        def _parse_step(data: object) -> ObservedStep | Step:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_dataset_step_type_0 = Step.from_dict(data)



                return componentsschemas_dataset_step_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_dataset_step_type_1 = ObservedStep.from_dict(data)



            return componentsschemas_dataset_step_type_1

        step = _parse_step(d.pop("step"))


        def _parse_state_picture(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        state_picture = _parse_state_picture(d.pop("state_picture", UNSET))


        step_view = cls(
            observation_picture=observation_picture,
            step=step,
            state_picture=state_picture,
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
