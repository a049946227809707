from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="Code")



@_attrs_define
class Code:
    """ `[[picture.codes]]`: what a cell code means and how it looks.

        Attributes:
            char (str): Its character in text pictures.
            code (int): The number in the state's JSON (`false` and `true` read as 0 and 1).
            name (str): Its name, in legends and lines ("wall", "goal").
            colour (None | str | Unset): Its colour in the console, `#rgb` or `#rrggbb` (none: a colour of the console's).
     """

    char: str
    code: int
    name: str
    colour: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        char = self.char

        code = self.code

        name = self.name

        colour: None | str | Unset
        if isinstance(self.colour, Unset):
            colour = UNSET
        else:
            colour = self.colour


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "char": char,
            "code": code,
            "name": name,
        })
        if colour is not UNSET:
            field_dict["colour"] = colour

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        char = d.pop("char")

        code = d.pop("code")

        name = d.pop("name")

        def _parse_colour(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        colour = _parse_colour(d.pop("colour", UNSET))


        code = cls(
            char=char,
            code=code,
            name=name,
            colour=colour,
        )

        return code

