from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="SimulateStep")



@_attrs_define
class SimulateStep:
    """ `POST /v1/simulate/step`.

        Attributes:
            action (Any): One of the domain's actions, in its JSON form.
            domain (str):
            seed (int): The world's seed, as at the reset.
            state (Any): The state the step starts from, in the domain's JSON (what the reset or the last step
                answered).
            step (int): The step's number in the episode (0 for the first): step k draws from (seed, k).
            models (str | Unset): `"oracle"` (the default) or the id of one of your model sets. Default: 'oracle'.
     """

    action: Any
    domain: str
    seed: int
    state: Any
    step: int
    models: str | Unset = 'oracle'





    def to_dict(self) -> dict[str, Any]:
        action = self.action

        domain = self.domain

        seed = self.seed

        state = self.state

        step = self.step

        models = self.models


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "action": action,
            "domain": domain,
            "seed": seed,
            "state": state,
            "step": step,
        })
        if models is not UNSET:
            field_dict["models"] = models

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        domain = d.pop("domain")

        seed = d.pop("seed")

        state = d.pop("state")

        step = d.pop("step")

        models = d.pop("models", UNSET)

        simulate_step = cls(
            action=action,
            domain=domain,
            seed=seed,
            state=state,
            step=step,
            models=models,
        )

        return simulate_step

