from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.belief_search_planner_kind import BeliefSearchPlannerKind
from ..types import UNSET, Unset






T = TypeVar("T", bound="BeliefSearchPlanner")



@_attrs_define
class BeliefSearchPlanner:
    """ 
        Attributes:
            kind (BeliefSearchPlannerKind):
            action_cost (float | Unset): cost(a), the same for every action. Default: 0.01.
            alpha (float | Unset): α: weight of the child belief's entropy (the heuristic). Default: 1.0.
            expansions (int | Unset): H: the budget of node expansions. Default: 1000.
            lambda_ (float | Unset): λ: weight of the negative log-probability of an observation branch. Default: 1.0.
            particles (int | Unset): Most distinct states a belief is expanded with (a larger one is resampled down).
                Default: 10.
            risk (float | Unset): μ: weight of the risk premium −μ·ln(1 − p_fail) on the branches that go on after an
                action that ends the episode without reward with probability p_fail (0, the default:
                none, the paper's planner). Default: 0.0.
            rollouts (int | Unset): Samples per stochastic model query (where a distribution cannot be enumerated). Default:
                1.
     """

    kind: BeliefSearchPlannerKind
    action_cost: float | Unset = 0.01
    alpha: float | Unset = 1.0
    expansions: int | Unset = 1000
    lambda_: float | Unset = 1.0
    particles: int | Unset = 10
    risk: float | Unset = 0.0
    rollouts: int | Unset = 1
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        kind = self.kind.value

        action_cost = self.action_cost

        alpha = self.alpha

        expansions = self.expansions

        lambda_ = self.lambda_

        particles = self.particles

        risk = self.risk

        rollouts = self.rollouts


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "kind": kind,
        })
        if action_cost is not UNSET:
            field_dict["action_cost"] = action_cost
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if expansions is not UNSET:
            field_dict["expansions"] = expansions
        if lambda_ is not UNSET:
            field_dict["lambda"] = lambda_
        if particles is not UNSET:
            field_dict["particles"] = particles
        if risk is not UNSET:
            field_dict["risk"] = risk
        if rollouts is not UNSET:
            field_dict["rollouts"] = rollouts

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = BeliefSearchPlannerKind(d.pop("kind"))




        action_cost = d.pop("action_cost", UNSET)

        alpha = d.pop("alpha", UNSET)

        expansions = d.pop("expansions", UNSET)

        lambda_ = d.pop("lambda", UNSET)

        particles = d.pop("particles", UNSET)

        risk = d.pop("risk", UNSET)

        rollouts = d.pop("rollouts", UNSET)

        belief_search_planner = cls(
            kind=kind,
            action_cost=action_cost,
            alpha=alpha,
            expansions=expansions,
            lambda_=lambda_,
            particles=particles,
            risk=risk,
            rollouts=rollouts,
        )


        belief_search_planner.additional_properties = d
        return belief_search_planner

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
