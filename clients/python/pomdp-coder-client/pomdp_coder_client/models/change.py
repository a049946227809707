from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.change_action import ChangeAction






T = TypeVar("T", bound="Change")



@_attrs_define
class Change:
    """ One change made while reading a reply, e.g. "dropped `struct State` (line 2): the API
    defines it".

        Attributes:
            action (ChangeAction): What reading a reply did to its code.
            item (str): The item as a person names it (`struct State`, `fn flip`, `use guest_sdk::Rng`,
                `impl State`), or what was ignored (`a code block`).
            line (int): The reply's line (1-based) where it starts.
            reason (str):
     """

    action: ChangeAction
    item: str
    line: int
    reason: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        action = self.action.value

        item = self.item

        line = self.line

        reason = self.reason


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "action": action,
            "item": item,
            "line": line,
            "reason": reason,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = ChangeAction(d.pop("action"))




        item = d.pop("item")

        line = d.pop("line")

        reason = d.pop("reason")

        change = cls(
            action=action,
            item=item,
            line=line,
            reason=reason,
        )


        change.additional_properties = d
        return change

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
