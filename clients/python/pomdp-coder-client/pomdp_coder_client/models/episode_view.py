from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.step_view import StepView





T = TypeVar("T", bound="EpisodeView")



@_attrs_define
class EpisodeView:
    """ One episode of a dataset, step by step, each step with the text pictures of its values.

        Attributes:
            episodes (int): Episodes in the dataset.
            index (int): Its position in the dataset (0 for the first).
            steps (list[StepView]):
     """

    episodes: int
    index: int
    steps: list[StepView]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.step_view import StepView # noqa: PLC0415
        episodes = self.episodes

        index = self.index

        steps = []
        for steps_item_data in self.steps:
            steps_item = steps_item_data.to_dict()
            steps.append(steps_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "episodes": episodes,
            "index": index,
            "steps": steps,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.step_view import StepView # noqa: PLC0415
        d = dict(src_dict)
        episodes = d.pop("episodes")

        index = d.pop("index")

        steps = []
        _steps = d.pop("steps")
        for steps_item_data in (_steps):
            steps_item = StepView.from_dict(steps_item_data)



            steps.append(steps_item)


        episode_view = cls(
            episodes=episodes,
            index=index,
            steps=steps,
        )


        episode_view.additional_properties = d
        return episode_view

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
