from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.distribution_request_condition import DistributionRequestCondition





T = TypeVar("T", bound="DistributionRequest")



@_attrs_define
class DistributionRequest:
    """ `POST /v1/programs/{id}/distribution`.

        Attributes:
            condition (DistributionRequestCondition): `{}` for initial; `{state, action}`, `{next_state, action}` or
                `{state, action, next_state}`.
            samples (int | None | Unset): Samples when the program cannot be enumerated (default: the domain's, at most
                100000).
            seed (int | None | Unset):
     """

    condition: DistributionRequestCondition
    samples: int | None | Unset = UNSET
    seed: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.distribution_request_condition import DistributionRequestCondition # noqa: PLC0415
        condition = self.condition.to_dict()

        samples: int | None | Unset
        if isinstance(self.samples, Unset):
            samples = UNSET
        else:
            samples = self.samples

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "condition": condition,
        })
        if samples is not UNSET:
            field_dict["samples"] = samples
        if seed is not UNSET:
            field_dict["seed"] = seed

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.distribution_request_condition import DistributionRequestCondition # noqa: PLC0415
        d = dict(src_dict)
        condition = DistributionRequestCondition.from_dict(d.pop("condition"))




        def _parse_samples(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        samples = _parse_samples(d.pop("samples", UNSET))


        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))


        distribution_request = cls(
            condition=condition,
            samples=samples,
            seed=seed,
        )

        return distribution_request

