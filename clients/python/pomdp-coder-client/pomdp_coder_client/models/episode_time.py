from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.method import Method






T = TypeVar("T", bound="EpisodeTime")



@_attrs_define
class EpisodeTime:
    """ Where one (domain, method)'s episode time went.

        Attributes:
            domain (str):
            episodes (int):
            method (Method): The methods of the paper's comparison, by the names used everywhere they appear.
            planner_seconds (float): Of which in planner calls; the rest is the belief filter, the world and the store.
            seconds (float): Wall time of the episodes (each from its first step to being stored).
            steps (int):
     """

    domain: str
    episodes: int
    method: Method
    planner_seconds: float
    seconds: float
    steps: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        episodes = self.episodes

        method = self.method.value

        planner_seconds = self.planner_seconds

        seconds = self.seconds

        steps = self.steps


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "domain": domain,
            "episodes": episodes,
            "method": method,
            "planner_seconds": planner_seconds,
            "seconds": seconds,
            "steps": steps,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        episodes = d.pop("episodes")

        method = Method(d.pop("method"))




        planner_seconds = d.pop("planner_seconds")

        seconds = d.pop("seconds")

        steps = d.pop("steps")

        episode_time = cls(
            domain=domain,
            episodes=episodes,
            method=method,
            planner_seconds=planner_seconds,
            seconds=seconds,
            steps=steps,
        )


        episode_time.additional_properties = d
        return episode_time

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
