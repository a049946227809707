from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.split_view import SplitView





T = TypeVar("T", bound="DatasetView")



@_attrs_define
class DatasetView:
    """ A dataset: its counts and the paper's train/test split.

        Attributes:
            created_at (str):
            domain (str):
            episodes (int):
            id (str):
            name (str):
            observation_only (bool): Its steps carry no states: it is scored by evidence and learned from jointly.
            split (SplitView): How a dataset's episodes are split (the paper's rule).
            steps (int):
     """

    created_at: str
    domain: str
    episodes: int
    id: str
    name: str
    observation_only: bool
    split: SplitView
    steps: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.split_view import SplitView # noqa: PLC0415
        created_at = self.created_at

        domain = self.domain

        episodes = self.episodes

        id = self.id

        name = self.name

        observation_only = self.observation_only

        split = self.split.to_dict()

        steps = self.steps


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "domain": domain,
            "episodes": episodes,
            "id": id,
            "name": name,
            "observation_only": observation_only,
            "split": split,
            "steps": steps,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.split_view import SplitView # noqa: PLC0415
        d = dict(src_dict)
        created_at = d.pop("created_at")

        domain = d.pop("domain")

        episodes = d.pop("episodes")

        id = d.pop("id")

        name = d.pop("name")

        observation_only = d.pop("observation_only")

        split = SplitView.from_dict(d.pop("split"))




        steps = d.pop("steps")

        dataset_view = cls(
            created_at=created_at,
            domain=domain,
            episodes=episodes,
            id=id,
            name=name,
            observation_only=observation_only,
            split=split,
            steps=steps,
        )


        dataset_view.additional_properties = d
        return dataset_view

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
