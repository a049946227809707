from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="SimulateReset")



@_attrs_define
class SimulateReset:
    """ `POST /v1/simulate/reset`.

        Attributes:
            domain (str): A built-in domain or one of the caller's own.
            seed (int): The world's seed: the same as a session's `world.seed` draws the same initial state.
            models (str | Unset): `"oracle"` (the default) or the id of one of your model sets. Default: 'oracle'.
            observe_with (Any | Unset): The action the initial observation is drawn as if it had led to the initial state
                (the
                models observe a state reached by an action); default: the domain's first action.
     """

    domain: str
    seed: int
    models: str | Unset = 'oracle'
    observe_with: Any | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        seed = self.seed

        models = self.models

        observe_with = self.observe_with


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "domain": domain,
            "seed": seed,
        })
        if models is not UNSET:
            field_dict["models"] = models
        if observe_with is not UNSET:
            field_dict["observe_with"] = observe_with

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        seed = d.pop("seed")

        models = d.pop("models", UNSET)

        observe_with = d.pop("observe_with", UNSET)

        simulate_reset = cls(
            domain=domain,
            seed=seed,
            models=models,
            observe_with=observe_with,
        )

        return simulate_reset

