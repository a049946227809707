from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="WorldRequest")



@_attrs_define
class WorldRequest:
    """ The simulated world of a session.

        Attributes:
            seed (int):
     """

    seed: int





    def to_dict(self) -> dict[str, Any]:
        seed = self.seed


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "seed": seed,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        seed = d.pop("seed")

        world_request = cls(
            seed=seed,
        )

        return world_request

