from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="LearningTime")



@_attrs_define
class LearningTime:
    """ Where one (domain, role)'s learning time went.

        Attributes:
            domain (str):
            role (str): `offline` (shared by ours and ours-offline), `tabular`, `ours`, `ours-online`.
            runs (int):
            seconds (float): Wall time driving the runs and building their model sets (LLM latency included).
     """

    domain: str
    role: str
    runs: int
    seconds: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        role = self.role

        runs = self.runs

        seconds = self.seconds


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "domain": domain,
            "role": role,
            "runs": runs,
            "seconds": seconds,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        role = d.pop("role")

        runs = d.pop("runs")

        seconds = d.pop("seconds")

        learning_time = cls(
            domain=domain,
            role=role,
            runs=runs,
            seconds=seconds,
        )


        learning_time.additional_properties = d
        return learning_time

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
