from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="Category")



@_attrs_define
class Category:
    """ `[[picture.categories]]`: a field whose value is one of a few named values.

        Attributes:
            field (str): The state's field: a number (`false` and `true` read as 0 and 1), or null for none.
            what (str): What it tells of ("tiger"): the line reads "tiger: left", the belief "P(tiger left)".
            elsewhere (None | str | Unset): What the other places show.
            here (None | str | Unset): What the place of the state's value shows.
            names (list[str] | Unset): The name of each value 0, 1, ...; without them the value is a code named in `codes`
                (and the belief shows the most likely state's).
            slot (None | str | Unset): With `here` and `elsewhere`: the values drawn side by side as places, e.g.
                `[ left door: TIGER ]  [ right door: treasure ]` for slot `door`.
     """

    field: str
    what: str
    elsewhere: None | str | Unset = UNSET
    here: None | str | Unset = UNSET
    names: list[str] | Unset = UNSET
    slot: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        field = self.field

        what = self.what

        elsewhere: None | str | Unset
        if isinstance(self.elsewhere, Unset):
            elsewhere = UNSET
        else:
            elsewhere = self.elsewhere

        here: None | str | Unset
        if isinstance(self.here, Unset):
            here = UNSET
        else:
            here = self.here

        names: list[str] | Unset = UNSET
        if not isinstance(self.names, Unset):
            names = self.names



        slot: None | str | Unset
        if isinstance(self.slot, Unset):
            slot = UNSET
        else:
            slot = self.slot


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "field": field,
            "what": what,
        })
        if elsewhere is not UNSET:
            field_dict["elsewhere"] = elsewhere
        if here is not UNSET:
            field_dict["here"] = here
        if names is not UNSET:
            field_dict["names"] = names
        if slot is not UNSET:
            field_dict["slot"] = slot

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        field = d.pop("field")

        what = d.pop("what")

        def _parse_elsewhere(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        elsewhere = _parse_elsewhere(d.pop("elsewhere", UNSET))


        def _parse_here(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        here = _parse_here(d.pop("here", UNSET))


        names = cast(list[str], d.pop("names", UNSET))


        def _parse_slot(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        slot = _parse_slot(d.pop("slot", UNSET))


        category = cls(
            field=field,
            what=what,
            elsewhere=elsewhere,
            here=here,
            names=names,
            slot=slot,
        )

        return category

