from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.method import Method
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="SummaryRow")



@_attrs_define
class SummaryRow:
    """ One (domain, method): the figure's bar.

        Attributes:
            domain (str):
            episodes (int):
            failures (int):
            mean_discounted_return (float):
            method (Method): The methods of the paper's comparison, by the names used everywhere they appear.
            random_actions (int):
            success_rate (float):
            mean_normalized_return (float | None | Unset):
            standard_error (float | None | Unset): Of the normalized return, across all the method's episodes.
     """

    domain: str
    episodes: int
    failures: int
    mean_discounted_return: float
    method: Method
    random_actions: int
    success_rate: float
    mean_normalized_return: float | None | Unset = UNSET
    standard_error: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        episodes = self.episodes

        failures = self.failures

        mean_discounted_return = self.mean_discounted_return

        method = self.method.value

        random_actions = self.random_actions

        success_rate = self.success_rate

        mean_normalized_return: float | None | Unset
        if isinstance(self.mean_normalized_return, Unset):
            mean_normalized_return = UNSET
        else:
            mean_normalized_return = self.mean_normalized_return

        standard_error: float | None | Unset
        if isinstance(self.standard_error, Unset):
            standard_error = UNSET
        else:
            standard_error = self.standard_error


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "domain": domain,
            "episodes": episodes,
            "failures": failures,
            "mean_discounted_return": mean_discounted_return,
            "method": method,
            "random_actions": random_actions,
            "success_rate": success_rate,
        })
        if mean_normalized_return is not UNSET:
            field_dict["mean_normalized_return"] = mean_normalized_return
        if standard_error is not UNSET:
            field_dict["standard_error"] = standard_error

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        episodes = d.pop("episodes")

        failures = d.pop("failures")

        mean_discounted_return = d.pop("mean_discounted_return")

        method = Method(d.pop("method"))




        random_actions = d.pop("random_actions")

        success_rate = d.pop("success_rate")

        def _parse_mean_normalized_return(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        mean_normalized_return = _parse_mean_normalized_return(d.pop("mean_normalized_return", UNSET))


        def _parse_standard_error(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        standard_error = _parse_standard_error(d.pop("standard_error", UNSET))


        summary_row = cls(
            domain=domain,
            episodes=episodes,
            failures=failures,
            mean_discounted_return=mean_discounted_return,
            method=method,
            random_actions=random_actions,
            success_rate=success_rate,
            mean_normalized_return=mean_normalized_return,
            standard_error=standard_error,
        )


        summary_row.additional_properties = d
        return summary_row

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
