from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.split import Split
from typing import cast

if TYPE_CHECKING:
  from ..models.uncovered_sample_condition import UncoveredSampleCondition
  from ..models.weighted_outcome import WeightedOutcome





T = TypeVar("T", bound="UncoveredSample")



@_attrs_define
class UncoveredSample:
    """ One sample a program does not cover, shown in the dataset's own JSON.

        Attributes:
            condition (UncoveredSampleCondition): The condition, in the domain's JSON (`{}`, `{state, action}`,
                `{next_state, action}` or
                `{state, action, next_state}`).
            episode (int):
            model_outcomes (list[WeightedOutcome]): The program's own most likely outcomes for the condition.
            outcome (Any): The outcome the dataset has.
            split (Split): The half of the demonstrations a sample is in (the first half is the test split).
            step (int):
     """

    condition: UncoveredSampleCondition
    episode: int
    model_outcomes: list[WeightedOutcome]
    outcome: Any
    split: Split
    step: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.uncovered_sample_condition import UncoveredSampleCondition # noqa: PLC0415
        from ..models.weighted_outcome import WeightedOutcome # noqa: PLC0415
        condition = self.condition.to_dict()

        episode = self.episode

        model_outcomes = []
        for model_outcomes_item_data in self.model_outcomes:
            model_outcomes_item = model_outcomes_item_data.to_dict()
            model_outcomes.append(model_outcomes_item)



        outcome = self.outcome

        split = self.split.value

        step = self.step


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "condition": condition,
            "episode": episode,
            "model_outcomes": model_outcomes,
            "outcome": outcome,
            "split": split,
            "step": step,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.uncovered_sample_condition import UncoveredSampleCondition # noqa: PLC0415
        from ..models.weighted_outcome import WeightedOutcome # noqa: PLC0415
        d = dict(src_dict)
        condition = UncoveredSampleCondition.from_dict(d.pop("condition"))




        episode = d.pop("episode")

        model_outcomes = []
        _model_outcomes = d.pop("model_outcomes")
        for model_outcomes_item_data in (_model_outcomes):
            model_outcomes_item = WeightedOutcome.from_dict(model_outcomes_item_data)



            model_outcomes.append(model_outcomes_item)


        outcome = d.pop("outcome")

        split = Split(d.pop("split"))




        step = d.pop("step")

        uncovered_sample = cls(
            condition=condition,
            episode=episode,
            model_outcomes=model_outcomes,
            outcome=outcome,
            split=split,
            step=step,
        )


        uncovered_sample.additional_properties = d
        return uncovered_sample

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
