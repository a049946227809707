from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="Mark")



@_attrs_define
class Mark:
    """ `[[picture.marks]]`: a thing at one position of the board.

        Attributes:
            char (str): Its character in text pictures.
            name (str): Its name, in legends and for `belief` ("agent", "apple").
            colour (None | str | Unset): Its colour in the console.
            facing (None | str | Unset): The state's field holding the direction it faces, a number indexing `directions`:
                it is
                drawn as an arrow, and the observation's `view` is seen from it.
            field (None | str | Unset): The state's field holding its cell as `[x, y]` (null: not on the board).
            x (None | str | Unset): Or the state's field holding its x ...
            y (None | str | Unset): ... and the one holding its y (none: the board's row 0).
     """

    char: str
    name: str
    colour: None | str | Unset = UNSET
    facing: None | str | Unset = UNSET
    field: None | str | Unset = UNSET
    x: None | str | Unset = UNSET
    y: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        char = self.char

        name = self.name

        colour: None | str | Unset
        if isinstance(self.colour, Unset):
            colour = UNSET
        else:
            colour = self.colour

        facing: None | str | Unset
        if isinstance(self.facing, Unset):
            facing = UNSET
        else:
            facing = self.facing

        field: None | str | Unset
        if isinstance(self.field, Unset):
            field = UNSET
        else:
            field = self.field

        x: None | str | Unset
        if isinstance(self.x, Unset):
            x = UNSET
        else:
            x = self.x

        y: None | str | Unset
        if isinstance(self.y, Unset):
            y = UNSET
        else:
            y = self.y


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "char": char,
            "name": name,
        })
        if colour is not UNSET:
            field_dict["colour"] = colour
        if facing is not UNSET:
            field_dict["facing"] = facing
        if field is not UNSET:
            field_dict["field"] = field
        if x is not UNSET:
            field_dict["x"] = x
        if y is not UNSET:
            field_dict["y"] = y

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        char = d.pop("char")

        name = d.pop("name")

        def _parse_colour(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        colour = _parse_colour(d.pop("colour", UNSET))


        def _parse_facing(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        facing = _parse_facing(d.pop("facing", UNSET))


        def _parse_field(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        field = _parse_field(d.pop("field", UNSET))


        def _parse_x(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        x = _parse_x(d.pop("x", UNSET))


        def _parse_y(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        y = _parse_y(d.pop("y", UNSET))


        mark = cls(
            char=char,
            name=name,
            colour=colour,
            facing=facing,
            field=field,
            x=x,
            y=y,
        )

        return mark

