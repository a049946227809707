from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="TableStat")



@_attrs_define
class TableStat:
    """ The size of one (domain, kind)'s table of the tabular baseline.

        Attributes:
            bytes_ (int): Bytes of the conditions and outcomes kept (canonical wire bytes).
            conditions (int): Distinct conditions.
            domain (str):
            entries (int): Distinct (condition, outcome) pairs.
            kind (str):
            samples (int): Training samples counted.
     """

    bytes_: int
    conditions: int
    domain: str
    entries: int
    kind: str
    samples: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        bytes_ = self.bytes_

        conditions = self.conditions

        domain = self.domain

        entries = self.entries

        kind = self.kind

        samples = self.samples


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "bytes": bytes_,
            "conditions": conditions,
            "domain": domain,
            "entries": entries,
            "kind": kind,
            "samples": samples,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        bytes_ = d.pop("bytes")

        conditions = d.pop("conditions")

        domain = d.pop("domain")

        entries = d.pop("entries")

        kind = d.pop("kind")

        samples = d.pop("samples")

        table_stat = cls(
            bytes_=bytes_,
            conditions=conditions,
            domain=domain,
            entries=entries,
            kind=kind,
            samples=samples,
        )


        table_stat.additional_properties = d
        return table_stat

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
