from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="NodeStat")



@_attrs_define
class NodeStat:
    """ Candidate programs of one kind in one phase (the paper's runtime-statistics table).

        Attributes:
            domain (str):
            kind (str):
            mean (float):
            phase (str): `offline` (the run from the demonstrations, per seed) or `online` (each run after an
                episode of `ours`).
            runs (int):
            std (float):
     """

    domain: str
    kind: str
    mean: float
    phase: str
    runs: int
    std: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        kind = self.kind

        mean = self.mean

        phase = self.phase

        runs = self.runs

        std = self.std


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "domain": domain,
            "kind": kind,
            "mean": mean,
            "phase": phase,
            "runs": runs,
            "std": std,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        kind = d.pop("kind")

        mean = d.pop("mean")

        phase = d.pop("phase")

        runs = d.pop("runs")

        std = d.pop("std")

        node_stat = cls(
            domain=domain,
            kind=kind,
            mean=mean,
            phase=phase,
            runs=runs,
            std=std,
        )


        node_stat.additional_properties = d
        return node_stat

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
