from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="PlannerSettings")



@_attrs_define
class PlannerSettings:
    """ Planner settings (the paper's appendix; used by planning sessions).

        Attributes:
            action_cost (float):
            alpha (float):
            expansions (int):
            lambda_ (float):
            particles (int):
            rejuvenation_attempts (int):
            rollouts (int):
            risk (float | Unset): μ, the weight of the belief search's risk premium (ours, not the paper's; 0, the
                default, is the paper's planner).
     """

    action_cost: float
    alpha: float
    expansions: int
    lambda_: float
    particles: int
    rejuvenation_attempts: int
    rollouts: int
    risk: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        action_cost = self.action_cost

        alpha = self.alpha

        expansions = self.expansions

        lambda_ = self.lambda_

        particles = self.particles

        rejuvenation_attempts = self.rejuvenation_attempts

        rollouts = self.rollouts

        risk = self.risk


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "action_cost": action_cost,
            "alpha": alpha,
            "expansions": expansions,
            "lambda": lambda_,
            "particles": particles,
            "rejuvenation_attempts": rejuvenation_attempts,
            "rollouts": rollouts,
        })
        if risk is not UNSET:
            field_dict["risk"] = risk

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action_cost = d.pop("action_cost")

        alpha = d.pop("alpha")

        expansions = d.pop("expansions")

        lambda_ = d.pop("lambda")

        particles = d.pop("particles")

        rejuvenation_attempts = d.pop("rejuvenation_attempts")

        rollouts = d.pop("rollouts")

        risk = d.pop("risk", UNSET)

        planner_settings = cls(
            action_cost=action_cost,
            alpha=alpha,
            expansions=expansions,
            lambda_=lambda_,
            particles=particles,
            rejuvenation_attempts=rejuvenation_attempts,
            rollouts=rollouts,
            risk=risk,
        )


        planner_settings.additional_properties = d
        return planner_settings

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
