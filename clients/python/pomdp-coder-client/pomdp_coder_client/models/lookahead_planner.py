from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.lookahead_planner_kind import LookaheadPlannerKind
from ..types import UNSET, Unset






T = TypeVar("T", bound="LookaheadPlanner")



@_attrs_define
class LookaheadPlanner:
    """ 
        Attributes:
            kind (LookaheadPlannerKind):
            discount (float | Unset): γ. Default: 0.95.
            expansions (int | Unset): Belief nodes expanded per call, over every depth tried. Default: 2000.
            fallback_expansions (int | Unset): When no reward was within reach (the MDP's states past `mdp_states` hid it),
                the paper's
                belief search (at its defaults) with this many expansions is asked too, and its answer
                taken when it saw a reward; 0: never. Default: 1000.
            horizon (int | Unset): Steps the episode has left, the current one included (the caller lowers it as the
                episode goes). Default: 100.
            max_depth (int | Unset): The deepest search, in steps. Default: 12.
            mdp_states (int | Unset): Most states of the fully observable MDP valued for the leaves. Default: 2000.
            particles (int | Unset): Most distinct states a belief is expanded with (a larger one is resampled down).
                Default: 64.
            rollouts (int | Unset): Samples per stochastic model query (where a distribution cannot be enumerated). Default:
                10.
     """

    kind: LookaheadPlannerKind
    discount: float | Unset = 0.95
    expansions: int | Unset = 2000
    fallback_expansions: int | Unset = 1000
    horizon: int | Unset = 100
    max_depth: int | Unset = 12
    mdp_states: int | Unset = 2000
    particles: int | Unset = 64
    rollouts: int | Unset = 10
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        kind = self.kind.value

        discount = self.discount

        expansions = self.expansions

        fallback_expansions = self.fallback_expansions

        horizon = self.horizon

        max_depth = self.max_depth

        mdp_states = self.mdp_states

        particles = self.particles

        rollouts = self.rollouts


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "kind": kind,
        })
        if discount is not UNSET:
            field_dict["discount"] = discount
        if expansions is not UNSET:
            field_dict["expansions"] = expansions
        if fallback_expansions is not UNSET:
            field_dict["fallback_expansions"] = fallback_expansions
        if horizon is not UNSET:
            field_dict["horizon"] = horizon
        if max_depth is not UNSET:
            field_dict["max_depth"] = max_depth
        if mdp_states is not UNSET:
            field_dict["mdp_states"] = mdp_states
        if particles is not UNSET:
            field_dict["particles"] = particles
        if rollouts is not UNSET:
            field_dict["rollouts"] = rollouts

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = LookaheadPlannerKind(d.pop("kind"))




        discount = d.pop("discount", UNSET)

        expansions = d.pop("expansions", UNSET)

        fallback_expansions = d.pop("fallback_expansions", UNSET)

        horizon = d.pop("horizon", UNSET)

        max_depth = d.pop("max_depth", UNSET)

        mdp_states = d.pop("mdp_states", UNSET)

        particles = d.pop("particles", UNSET)

        rollouts = d.pop("rollouts", UNSET)

        lookahead_planner = cls(
            kind=kind,
            discount=discount,
            expansions=expansions,
            fallback_expansions=fallback_expansions,
            horizon=horizon,
            max_depth=max_depth,
            mdp_states=mdp_states,
            particles=particles,
            rollouts=rollouts,
        )


        lookahead_planner.additional_properties = d
        return lookahead_planner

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
