from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.filter_method import FilterMethod






T = TypeVar("T", bound="FilterReport")



@_attrs_define
class FilterReport:
    """ How the filter handled a step.

        Attributes:
            belief_lost (bool): No particle fitted the history: the belief was rebuilt from the initial model and the
                next plan is a random action (the paper's released code does the same).
            kept (int):
            method (FilterMethod): How the filter updated the belief.
            rejuvenated (int):
            rejuvenation_attempts (int):
            rejuvenations_left (int):
     """

    belief_lost: bool
    kept: int
    method: FilterMethod
    rejuvenated: int
    rejuvenation_attempts: int
    rejuvenations_left: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        belief_lost = self.belief_lost

        kept = self.kept

        method = self.method.value

        rejuvenated = self.rejuvenated

        rejuvenation_attempts = self.rejuvenation_attempts

        rejuvenations_left = self.rejuvenations_left


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "belief_lost": belief_lost,
            "kept": kept,
            "method": method,
            "rejuvenated": rejuvenated,
            "rejuvenation_attempts": rejuvenation_attempts,
            "rejuvenations_left": rejuvenations_left,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        belief_lost = d.pop("belief_lost")

        kept = d.pop("kept")

        method = FilterMethod(d.pop("method"))




        rejuvenated = d.pop("rejuvenated")

        rejuvenation_attempts = d.pop("rejuvenation_attempts")

        rejuvenations_left = d.pop("rejuvenations_left")

        filter_report = cls(
            belief_lost=belief_lost,
            kept=kept,
            method=method,
            rejuvenated=rejuvenated,
            rejuvenation_attempts=rejuvenation_attempts,
            rejuvenations_left=rejuvenations_left,
        )


        filter_report.additional_properties = d
        return filter_report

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
