from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="Place")



@_attrs_define
class Place:
    """ `[[picture.places]]`: fixed cells, each holding a code.

        Attributes:
            at (list[list[int]]): The cells, `[[x, y], ...]`.
            code (int | None | Unset): Or the one code they always hold.
            field (None | str | Unset): The state's field holding their contents: a list, one code per cell, in `at`'s
                order.
     """

    at: list[list[int]]
    code: int | None | Unset = UNSET
    field: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        at = []
        for at_item_data in self.at:
            at_item = at_item_data


            at.append(at_item)



        code: int | None | Unset
        if isinstance(self.code, Unset):
            code = UNSET
        else:
            code = self.code

        field: None | str | Unset
        if isinstance(self.field, Unset):
            field = UNSET
        else:
            field = self.field


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "at": at,
        })
        if code is not UNSET:
            field_dict["code"] = code
        if field is not UNSET:
            field_dict["field"] = field

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        at = []
        _at = d.pop("at")
        for at_item_data in (_at):
            at_item = cast(list[int], at_item_data)

            at.append(at_item)


        def _parse_code(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        code = _parse_code(d.pop("code", UNSET))


        def _parse_field(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        field = _parse_field(d.pop("field", UNSET))


        place = cls(
            at=at,
            code=code,
            field=field,
        )

        return place

