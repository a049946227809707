from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.counterexample_condition import CounterexampleCondition
  from ..models.model_outcome import ModelOutcome





T = TypeVar("T", bound="Counterexample")



@_attrs_define
class Counterexample:
    """ A condition the model fails on, as the refinement prompt shows it (and a node stores it).

        Attributes:
            condition (CounterexampleCondition): The condition in the dataset's JSON (`{}` for the initial model).
            model (list[ModelOutcome]): The model's own most likely outcomes for the condition, at most 5.
            real (list[Any]): Outcomes the world produced that the model gives no support, distinct, at most 5.
     """

    condition: CounterexampleCondition
    model: list[ModelOutcome]
    real: list[Any]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.counterexample_condition import CounterexampleCondition # noqa: PLC0415
        from ..models.model_outcome import ModelOutcome # noqa: PLC0415
        condition = self.condition.to_dict()

        model = []
        for model_item_data in self.model:
            model_item = model_item_data.to_dict()
            model.append(model_item)



        real = self.real




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "condition": condition,
            "model": model,
            "real": real,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.counterexample_condition import CounterexampleCondition # noqa: PLC0415
        from ..models.model_outcome import ModelOutcome # noqa: PLC0415
        d = dict(src_dict)
        condition = CounterexampleCondition.from_dict(d.pop("condition"))




        model = []
        _model = d.pop("model")
        for model_item_data in (_model):
            model_item = ModelOutcome.from_dict(model_item_data)



            model.append(model_item)


        real = cast(list[Any], d.pop("real"))


        counterexample = cls(
            condition=condition,
            model=model,
            real=real,
        )


        counterexample.additional_properties = d
        return counterexample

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
