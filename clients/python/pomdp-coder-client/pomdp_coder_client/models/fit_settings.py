from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="FitSettings")



@_attrs_define
class FitSettings:
    """ How a fit runs. Bounds: ε in [1e-9, 0.1], tolerance in (0, 0.01], 1 to 100000 iterations.

        Attributes:
            epsilon (float | Unset): A fitted probability stays inside [ε, 1 − ε] (default 0.001).
            max_iterations (int | Unset): EM stops after this many iterations at most (default 1000).
            tolerance (float | Unset): EM stops when no probability moves by more than this in an iteration (default 1e-7).
     """

    epsilon: float | Unset = UNSET
    max_iterations: int | Unset = UNSET
    tolerance: float | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        epsilon = self.epsilon

        max_iterations = self.max_iterations

        tolerance = self.tolerance


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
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
        epsilon = d.pop("epsilon", UNSET)

        max_iterations = d.pop("max_iterations", UNSET)

        tolerance = d.pop("tolerance", UNSET)

        fit_settings = cls(
            epsilon=epsilon,
            max_iterations=max_iterations,
            tolerance=tolerance,
        )

        return fit_settings

