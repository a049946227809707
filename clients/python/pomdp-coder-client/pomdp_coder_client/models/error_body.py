from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.dependents import Dependents





T = TypeVar("T", bound="ErrorBody")



@_attrs_define
class ErrorBody:
    """ The body of every error answer.

        Attributes:
            code (str): Stable, snake_case: branch on this.
            message (str): For people.
            dependents (Dependents | None | Unset):
            field (None | str | Unset): The request field at fault, when there is one.
     """

    code: str
    message: str
    dependents: Dependents | None | Unset = UNSET
    field: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.dependents import Dependents # noqa: PLC0415
        code = self.code

        message = self.message

        dependents: dict[str, Any] | None | Unset
        if isinstance(self.dependents, Unset):
            dependents = UNSET
        elif isinstance(self.dependents, Dependents):
            dependents = self.dependents.to_dict()
        else:
            dependents = self.dependents

        field: None | str | Unset
        if isinstance(self.field, Unset):
            field = UNSET
        else:
            field = self.field


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "code": code,
            "message": message,
        })
        if dependents is not UNSET:
            field_dict["dependents"] = dependents
        if field is not UNSET:
            field_dict["field"] = field

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.dependents import Dependents # noqa: PLC0415
        d = dict(src_dict)
        code = d.pop("code")

        message = d.pop("message")

        def _parse_dependents(data: object) -> Dependents | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                dependents_type_0 = Dependents.from_dict(data)



                return dependents_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Dependents | None | Unset, data)

        dependents = _parse_dependents(d.pop("dependents", UNSET))


        def _parse_field(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        field = _parse_field(d.pop("field", UNSET))


        error_body = cls(
            code=code,
            message=message,
            dependents=dependents,
            field=field,
        )


        error_body.additional_properties = d
        return error_body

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
