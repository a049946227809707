from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="DemoSpec")



@_attrs_define
class DemoSpec:
    """ `[demos]` in `domain.toml`: how `pomdp-coder demos` records this domain by default.

        Attributes:
            epsilon (float | Unset): The share of steps on which the demonstrator takes a uniformly random action instead of
                its own, so that the data shows mistakes and their consequences (default 0.1).
     """

    epsilon: float | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        epsilon = self.epsilon


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if epsilon is not UNSET:
            field_dict["epsilon"] = epsilon

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        epsilon = d.pop("epsilon", UNSET)

        demo_spec = cls(
            epsilon=epsilon,
        )

        return demo_spec

