from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="Area")



@_attrs_define
class Area:
    """ `[[picture.areas]]`: a list of items in the state, each covering cells.

        Attributes:
            cells (str): The item's field listing its cells, `[[x, y], ...]`.
            field (str): The state's field holding the list.
            name (str): What the items are, in legends ("furniture").
            char (None | str | Unset): Or the character every item is drawn with.
            colour (None | str | Unset): The items' colour in the console.
            label (None | str | Unset): The item's field naming it (a string): its cells are drawn by the name's first
                letter,
                upper case, and the console names them so.
     """

    cells: str
    field: str
    name: str
    char: None | str | Unset = UNSET
    colour: None | str | Unset = UNSET
    label: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        cells = self.cells

        field = self.field

        name = self.name

        char: None | str | Unset
        if isinstance(self.char, Unset):
            char = UNSET
        else:
            char = self.char

        colour: None | str | Unset
        if isinstance(self.colour, Unset):
            colour = UNSET
        else:
            colour = self.colour

        label: None | str | Unset
        if isinstance(self.label, Unset):
            label = UNSET
        else:
            label = self.label


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "cells": cells,
            "field": field,
            "name": name,
        })
        if char is not UNSET:
            field_dict["char"] = char
        if colour is not UNSET:
            field_dict["colour"] = colour
        if label is not UNSET:
            field_dict["label"] = label

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        cells = d.pop("cells")

        field = d.pop("field")

        name = d.pop("name")

        def _parse_char(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        char = _parse_char(d.pop("char", UNSET))


        def _parse_colour(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        colour = _parse_colour(d.pop("colour", UNSET))


        def _parse_label(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        label = _parse_label(d.pop("label", UNSET))


        area = cls(
            cells=cells,
            field=field,
            name=name,
            char=char,
            colour=colour,
            label=label,
        )

        return area

