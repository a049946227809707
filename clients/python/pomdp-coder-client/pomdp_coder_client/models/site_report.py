from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.draw_method import DrawMethod
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="SiteReport")



@_attrs_define
class SiteReport:
    """ One draw site after the fit.

        Attributes:
            column (int):
            identified (bool): A training outcome's probability depends on it (else it keeps its value).
            line (int): Where its numbers are in the source (1-based).
            method (DrawMethod): The draw a site feeds.
            new (list[float]): Its values as written back (equal to `old` where it was not fitted).
            number (int): Its number: its place among the program's sites, in source order.
            old (list[float]): Its values before: a `bernoulli`'s probability of `true`, a `categorical`'s probabilities.
            constant (None | str | Unset): The `const` holding its numbers, when they are not written at the draw.
            note (None | str | Unset): Why it kept its value, when it did.
     """

    column: int
    identified: bool
    line: int
    method: DrawMethod
    new: list[float]
    number: int
    old: list[float]
    constant: None | str | Unset = UNSET
    note: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        column = self.column

        identified = self.identified

        line = self.line

        method = self.method.value

        new = self.new



        number = self.number

        old = self.old



        constant: None | str | Unset
        if isinstance(self.constant, Unset):
            constant = UNSET
        else:
            constant = self.constant

        note: None | str | Unset
        if isinstance(self.note, Unset):
            note = UNSET
        else:
            note = self.note


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "column": column,
            "identified": identified,
            "line": line,
            "method": method,
            "new": new,
            "number": number,
            "old": old,
        })
        if constant is not UNSET:
            field_dict["constant"] = constant
        if note is not UNSET:
            field_dict["note"] = note

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        column = d.pop("column")

        identified = d.pop("identified")

        line = d.pop("line")

        method = DrawMethod(d.pop("method"))




        new = cast(list[float], d.pop("new"))


        number = d.pop("number")

        old = cast(list[float], d.pop("old"))


        def _parse_constant(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        constant = _parse_constant(d.pop("constant", UNSET))


        def _parse_note(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        note = _parse_note(d.pop("note", UNSET))


        site_report = cls(
            column=column,
            identified=identified,
            line=line,
            method=method,
            new=new,
            number=number,
            old=old,
            constant=constant,
            note=note,
        )


        site_report.additional_properties = d
        return site_report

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
