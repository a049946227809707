from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="CoverageStat")



@_attrs_define
class CoverageStat:
    """ Coverage of one kind's best program after the offline phase (the paper's coverage table).

        Attributes:
            domain (str):
            kind (str):
            mean (float):
            method (str): `ours` (the offline run ours and ours-offline share) or `tabular`.
            runs (int):
            split (str): `train` or `test`.
            std (float):
     """

    domain: str
    kind: str
    mean: float
    method: str
    runs: int
    split: str
    std: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        kind = self.kind

        mean = self.mean

        method = self.method

        runs = self.runs

        split = self.split

        std = self.std


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "domain": domain,
            "kind": kind,
            "mean": mean,
            "method": method,
            "runs": runs,
            "split": split,
            "std": std,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        kind = d.pop("kind")

        mean = d.pop("mean")

        method = d.pop("method")

        runs = d.pop("runs")

        split = d.pop("split")

        std = d.pop("std")

        coverage_stat = cls(
            domain=domain,
            kind=kind,
            mean=mean,
            method=method,
            runs=runs,
            split=split,
            std=std,
        )


        coverage_stat.additional_properties = d
        return coverage_stat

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
