from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="SplitView")



@_attrs_define
class SplitView:
    """ How a dataset's episodes are split (the paper's rule).

        Attributes:
            rule (str): The rule, in words.
            test_episodes (int):
            train_episodes (int):
     """

    rule: str
    test_episodes: int
    train_episodes: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        rule = self.rule

        test_episodes = self.test_episodes

        train_episodes = self.train_episodes


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "rule": rule,
            "test_episodes": test_episodes,
            "train_episodes": train_episodes,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        rule = d.pop("rule")

        test_episodes = d.pop("test_episodes")

        train_episodes = d.pop("train_episodes")

        split_view = cls(
            rule=rule,
            test_episodes=test_episodes,
            train_episodes=train_episodes,
        )


        split_view.additional_properties = d
        return split_view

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
