from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="Normalizer")



@_attrs_define
class Normalizer:
    """ The divisor of one domain's normalized returns.

        Attributes:
            domain (str):
            oracle_episodes (int):
            oracle_mean_discounted_return (float | None | Unset): The oracle's mean discounted return over its episodes of
                the domain.
     """

    domain: str
    oracle_episodes: int
    oracle_mean_discounted_return: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        oracle_episodes = self.oracle_episodes

        oracle_mean_discounted_return: float | None | Unset
        if isinstance(self.oracle_mean_discounted_return, Unset):
            oracle_mean_discounted_return = UNSET
        else:
            oracle_mean_discounted_return = self.oracle_mean_discounted_return


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "domain": domain,
            "oracle_episodes": oracle_episodes,
        })
        if oracle_mean_discounted_return is not UNSET:
            field_dict["oracle_mean_discounted_return"] = oracle_mean_discounted_return

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        oracle_episodes = d.pop("oracle_episodes")

        def _parse_oracle_mean_discounted_return(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        oracle_mean_discounted_return = _parse_oracle_mean_discounted_return(d.pop("oracle_mean_discounted_return", UNSET))


        normalizer = cls(
            domain=domain,
            oracle_episodes=oracle_episodes,
            oracle_mean_discounted_return=oracle_mean_discounted_return,
        )


        normalizer.additional_properties = d
        return normalizer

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
