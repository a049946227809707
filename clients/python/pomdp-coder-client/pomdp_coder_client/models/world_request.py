from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="WorldRequest")



@_attrs_define
class WorldRequest:
    """ The simulated world of a session: a model set run forward from a seed, step k drawn from
    (seed, k), so the same seed and actions give the same episode.

        Attributes:
            seed (int):
            models (str | Unset): The model set the world runs: `"oracle"` (the domain's ground truth, the default) or the
                id of one of your model sets (a learned simulator). Default: 'oracle'.
     """

    seed: int
    models: str | Unset = 'oracle'





    def to_dict(self) -> dict[str, Any]:
        seed = self.seed

        models = self.models


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "seed": seed,
        })
        if models is not UNSET:
            field_dict["models"] = models

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        seed = d.pop("seed")

        models = d.pop("models", UNSET)

        world_request = cls(
            seed=seed,
            models=models,
        )

        return world_request

