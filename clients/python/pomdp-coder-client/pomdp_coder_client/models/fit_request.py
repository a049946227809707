from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="FitRequest")



@_attrs_define
class FitRequest:
    """ `POST /v1/programs/{id}/fit`.

        Attributes:
            dataset (None | str | Unset): A dataset of the caller's for the program's domain, with states (default: the one
                the
                program was scored on, else the domain's demonstrations).
            epsilon (float | None | Unset): A fitted probability stays inside [ε, 1 − ε] (default 0.001, in [1e-9, 0.1]).
            max_iterations (int | None | Unset): EM's most iterations (default 1000).
            tolerance (float | None | Unset): EM stops when no probability moves by more than this (default 1e-7).
     """

    dataset: None | str | Unset = UNSET
    epsilon: float | None | Unset = UNSET
    max_iterations: int | None | Unset = UNSET
    tolerance: float | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        dataset: None | str | Unset
        if isinstance(self.dataset, Unset):
            dataset = UNSET
        else:
            dataset = self.dataset

        epsilon: float | None | Unset
        if isinstance(self.epsilon, Unset):
            epsilon = UNSET
        else:
            epsilon = self.epsilon

        max_iterations: int | None | Unset
        if isinstance(self.max_iterations, Unset):
            max_iterations = UNSET
        else:
            max_iterations = self.max_iterations

        tolerance: float | None | Unset
        if isinstance(self.tolerance, Unset):
            tolerance = UNSET
        else:
            tolerance = self.tolerance


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if dataset is not UNSET:
            field_dict["dataset"] = dataset
        if epsilon is not UNSET:
            field_dict["epsilon"] = epsilon
        if max_iterations is not UNSET:
            field_dict["max_iterations"] = max_iterations
        if tolerance is not UNSET:
            field_dict["tolerance"] = tolerance

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        def _parse_dataset(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        dataset = _parse_dataset(d.pop("dataset", UNSET))


        def _parse_epsilon(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        epsilon = _parse_epsilon(d.pop("epsilon", UNSET))


        def _parse_max_iterations(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_iterations = _parse_max_iterations(d.pop("max_iterations", UNSET))


        def _parse_tolerance(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        tolerance = _parse_tolerance(d.pop("tolerance", UNSET))


        fit_request = cls(
            dataset=dataset,
            epsilon=epsilon,
            max_iterations=max_iterations,
            tolerance=tolerance,
        )

        return fit_request

