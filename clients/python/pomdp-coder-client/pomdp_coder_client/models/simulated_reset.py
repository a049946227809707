from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="SimulatedReset")



@_attrs_define
class SimulatedReset:
    """ What a reset answers.

        Attributes:
            observation (Any): An observation of it, drawn with `observed_with`.
            observed_with (Any):
            state (Any): The initial state, in the domain's JSON: send it back with the first step.
     """

    observation: Any
    observed_with: Any
    state: Any
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        observation = self.observation

        observed_with = self.observed_with

        state = self.state


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "observation": observation,
            "observed_with": observed_with,
            "state": state,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        observation = d.pop("observation")

        observed_with = d.pop("observed_with")

        state = d.pop("state")

        simulated_reset = cls(
            observation=observation,
            observed_with=observed_with,
            state=state,
        )


        simulated_reset.additional_properties = d
        return simulated_reset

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
