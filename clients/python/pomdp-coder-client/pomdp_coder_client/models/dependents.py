from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="Dependents")



@_attrs_define
class Dependents:
    """ The resources a delete reaches besides its target, by kind, each list sorted.

        Attributes:
            datasets (list[str]):
            experiments (list[str]):
            learning_runs (list[str]):
            model_sets (list[str]):
            programs (list[str]):
            sessions (list[str]):
     """

    datasets: list[str]
    experiments: list[str]
    learning_runs: list[str]
    model_sets: list[str]
    programs: list[str]
    sessions: list[str]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        datasets = self.datasets



        experiments = self.experiments



        learning_runs = self.learning_runs



        model_sets = self.model_sets



        programs = self.programs



        sessions = self.sessions




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "datasets": datasets,
            "experiments": experiments,
            "learning_runs": learning_runs,
            "model_sets": model_sets,
            "programs": programs,
            "sessions": sessions,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        datasets = cast(list[str], d.pop("datasets"))


        experiments = cast(list[str], d.pop("experiments"))


        learning_runs = cast(list[str], d.pop("learning_runs"))


        model_sets = cast(list[str], d.pop("model_sets"))


        programs = cast(list[str], d.pop("programs"))


        sessions = cast(list[str], d.pop("sessions"))


        dependents = cls(
            datasets=datasets,
            experiments=experiments,
            learning_runs=learning_runs,
            model_sets=model_sets,
            programs=programs,
            sessions=sessions,
        )


        dependents.additional_properties = d
        return dependents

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
