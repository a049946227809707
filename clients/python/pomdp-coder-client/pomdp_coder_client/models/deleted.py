from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.dependents import Dependents





T = TypeVar("T", bound="Deleted")



@_attrs_define
class Deleted:
    """ What a delete did: the resource, and the dependents deleted with it (empty without the
    cascade).

        Attributes:
            dependents (Dependents): The resources a delete reaches besides its target, by kind, each list sorted.
            id (str): The deleted resource's id (a domain's name).
     """

    dependents: Dependents
    id: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.dependents import Dependents # noqa: PLC0415
        dependents = self.dependents.to_dict()

        id = self.id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "dependents": dependents,
            "id": id,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.dependents import Dependents # noqa: PLC0415
        d = dict(src_dict)
        dependents = Dependents.from_dict(d.pop("dependents"))




        id = d.pop("id")

        deleted = cls(
            dependents=dependents,
            id=id,
        )


        deleted.additional_properties = d
        return deleted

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
