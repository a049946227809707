from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="RunLink")



@_attrs_define
class RunLink:
    """ A learning run the experiment made, under its role.

        Attributes:
            after (int): The episode after which it was made; -1 before the first.
            domain (str):
            role (str): `offline` (ours and ours-offline), `tabular`, `ours` or `ours-online`.
            run_id (str):
            seed (int):
     """

    after: int
    domain: str
    role: str
    run_id: str
    seed: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        after = self.after

        domain = self.domain

        role = self.role

        run_id = self.run_id

        seed = self.seed


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "after": after,
            "domain": domain,
            "role": role,
            "run_id": run_id,
            "seed": seed,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        after = d.pop("after")

        domain = d.pop("domain")

        role = d.pop("role")

        run_id = d.pop("run_id")

        seed = d.pop("seed")

        run_link = cls(
            after=after,
            domain=domain,
            role=role,
            run_id=run_id,
            seed=seed,
        )


        run_link.additional_properties = d
        return run_link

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
