from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.weighted_state import WeightedState





T = TypeVar("T", bound="BeliefSummary")



@_attrs_define
class BeliefSummary:
    """ A belief, summarized.

        Attributes:
            distinct (int): Distinct states among them.
            effective_sample_size (float):
            entropy (float):
            particles (int): Particles the filter keeps.
            picture (str): A text picture of the belief.
            top (list[WeightedState]): The most likely states with their probabilities.
     """

    distinct: int
    effective_sample_size: float
    entropy: float
    particles: int
    picture: str
    top: list[WeightedState]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.weighted_state import WeightedState # noqa: PLC0415
        distinct = self.distinct

        effective_sample_size = self.effective_sample_size

        entropy = self.entropy

        particles = self.particles

        picture = self.picture

        top = []
        for top_item_data in self.top:
            top_item = top_item_data.to_dict()
            top.append(top_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "distinct": distinct,
            "effective_sample_size": effective_sample_size,
            "entropy": entropy,
            "particles": particles,
            "picture": picture,
            "top": top,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.weighted_state import WeightedState # noqa: PLC0415
        d = dict(src_dict)
        distinct = d.pop("distinct")

        effective_sample_size = d.pop("effective_sample_size")

        entropy = d.pop("entropy")

        particles = d.pop("particles")

        picture = d.pop("picture")

        top = []
        _top = d.pop("top")
        for top_item_data in (_top):
            top_item = WeightedState.from_dict(top_item_data)



            top.append(top_item)


        belief_summary = cls(
            distinct=distinct,
            effective_sample_size=effective_sample_size,
            entropy=entropy,
            particles=particles,
            picture=picture,
            top=top,
        )


        belief_summary.additional_properties = d
        return belief_summary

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
