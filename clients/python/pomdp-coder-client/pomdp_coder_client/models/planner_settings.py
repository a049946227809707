from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.planner_kind import PlannerKind
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="PlannerSettings")



@_attrs_define
class PlannerSettings:
    """ `[planner]` (and `[planner_paper]`) in `domain.toml`: the planner a domain plans with by
    default, its settings, and the belief's. Every field may be left out, and so may the table:
    a domain without one plans with the default planner (`lookahead`) and default settings.

    `kind` left out means the belief search when the table sets one of the belief search's own
    weights (`lambda`, `alpha`, `action_cost`, `risk`), as every built-in domain's table does
    (they were written before there was a choice), and the default planner otherwise. A setting
    that does not belong to the planner chosen is ignored.

        Attributes:
            action_cost (float | None | Unset):
            alpha (float | None | Unset):
            depth (int | None | Unset):
            expansions (int | None | Unset): The belief search and the lookahead: belief nodes expanded per call.
            exploration (float | None | Unset):
            fallback_expansions (int | None | Unset):
            kind (None | PlannerKind | Unset):
            lambda_ (float | None | Unset): The belief search: λ, α, the action cost, and μ, the weight of its risk premium
                (ours,
                not the paper's; 0 is the paper's planner).
            max_depth (int | None | Unset): The lookahead: its deepest search, the most states of the fully observable MDP
                it
                values for its leaves, and the belief search's expansions when it sees no reward (0:
                never asks it).
            mdp_states (int | None | Unset):
            particles (int | None | Unset): Belief particles (default 1000); the belief search also expands up to this many
                states.
            rejuvenation_attempts (int | None | Unset): Rejuvenation attempts for a whole episode (default 100 000).
            risk (float | None | Unset):
            rollouts (int | None | Unset): The belief search and the lookahead: samples per stochastic model query.
            simulations (int | None | Unset): POMCP: simulations per call, UCB1's exploration constant, steps simulated.
     """

    action_cost: float | None | Unset = UNSET
    alpha: float | None | Unset = UNSET
    depth: int | None | Unset = UNSET
    expansions: int | None | Unset = UNSET
    exploration: float | None | Unset = UNSET
    fallback_expansions: int | None | Unset = UNSET
    kind: None | PlannerKind | Unset = UNSET
    lambda_: float | None | Unset = UNSET
    max_depth: int | None | Unset = UNSET
    mdp_states: int | None | Unset = UNSET
    particles: int | None | Unset = UNSET
    rejuvenation_attempts: int | None | Unset = UNSET
    risk: float | None | Unset = UNSET
    rollouts: int | None | Unset = UNSET
    simulations: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        action_cost: float | None | Unset
        if isinstance(self.action_cost, Unset):
            action_cost = UNSET
        else:
            action_cost = self.action_cost

        alpha: float | None | Unset
        if isinstance(self.alpha, Unset):
            alpha = UNSET
        else:
            alpha = self.alpha

        depth: int | None | Unset
        if isinstance(self.depth, Unset):
            depth = UNSET
        else:
            depth = self.depth

        expansions: int | None | Unset
        if isinstance(self.expansions, Unset):
            expansions = UNSET
        else:
            expansions = self.expansions

        exploration: float | None | Unset
        if isinstance(self.exploration, Unset):
            exploration = UNSET
        else:
            exploration = self.exploration

        fallback_expansions: int | None | Unset
        if isinstance(self.fallback_expansions, Unset):
            fallback_expansions = UNSET
        else:
            fallback_expansions = self.fallback_expansions

        kind: None | str | Unset
        if isinstance(self.kind, Unset):
            kind = UNSET
        elif isinstance(self.kind, PlannerKind):
            kind = self.kind.value
        else:
            kind = self.kind

        lambda_: float | None | Unset
        if isinstance(self.lambda_, Unset):
            lambda_ = UNSET
        else:
            lambda_ = self.lambda_

        max_depth: int | None | Unset
        if isinstance(self.max_depth, Unset):
            max_depth = UNSET
        else:
            max_depth = self.max_depth

        mdp_states: int | None | Unset
        if isinstance(self.mdp_states, Unset):
            mdp_states = UNSET
        else:
            mdp_states = self.mdp_states

        particles: int | None | Unset
        if isinstance(self.particles, Unset):
            particles = UNSET
        else:
            particles = self.particles

        rejuvenation_attempts: int | None | Unset
        if isinstance(self.rejuvenation_attempts, Unset):
            rejuvenation_attempts = UNSET
        else:
            rejuvenation_attempts = self.rejuvenation_attempts

        risk: float | None | Unset
        if isinstance(self.risk, Unset):
            risk = UNSET
        else:
            risk = self.risk

        rollouts: int | None | Unset
        if isinstance(self.rollouts, Unset):
            rollouts = UNSET
        else:
            rollouts = self.rollouts

        simulations: int | None | Unset
        if isinstance(self.simulations, Unset):
            simulations = UNSET
        else:
            simulations = self.simulations


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if action_cost is not UNSET:
            field_dict["action_cost"] = action_cost
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if depth is not UNSET:
            field_dict["depth"] = depth
        if expansions is not UNSET:
            field_dict["expansions"] = expansions
        if exploration is not UNSET:
            field_dict["exploration"] = exploration
        if fallback_expansions is not UNSET:
            field_dict["fallback_expansions"] = fallback_expansions
        if kind is not UNSET:
            field_dict["kind"] = kind
        if lambda_ is not UNSET:
            field_dict["lambda"] = lambda_
        if max_depth is not UNSET:
            field_dict["max_depth"] = max_depth
        if mdp_states is not UNSET:
            field_dict["mdp_states"] = mdp_states
        if particles is not UNSET:
            field_dict["particles"] = particles
        if rejuvenation_attempts is not UNSET:
            field_dict["rejuvenation_attempts"] = rejuvenation_attempts
        if risk is not UNSET:
            field_dict["risk"] = risk
        if rollouts is not UNSET:
            field_dict["rollouts"] = rollouts
        if simulations is not UNSET:
            field_dict["simulations"] = simulations

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        def _parse_action_cost(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        action_cost = _parse_action_cost(d.pop("action_cost", UNSET))


        def _parse_alpha(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        alpha = _parse_alpha(d.pop("alpha", UNSET))


        def _parse_depth(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        depth = _parse_depth(d.pop("depth", UNSET))


        def _parse_expansions(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        expansions = _parse_expansions(d.pop("expansions", UNSET))


        def _parse_exploration(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        exploration = _parse_exploration(d.pop("exploration", UNSET))


        def _parse_fallback_expansions(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        fallback_expansions = _parse_fallback_expansions(d.pop("fallback_expansions", UNSET))


        def _parse_kind(data: object) -> None | PlannerKind | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                kind_type_0 = PlannerKind(data)



                return kind_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PlannerKind | Unset, data)

        kind = _parse_kind(d.pop("kind", UNSET))


        def _parse_lambda_(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        lambda_ = _parse_lambda_(d.pop("lambda", UNSET))


        def _parse_max_depth(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_depth = _parse_max_depth(d.pop("max_depth", UNSET))


        def _parse_mdp_states(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        mdp_states = _parse_mdp_states(d.pop("mdp_states", UNSET))


        def _parse_particles(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        particles = _parse_particles(d.pop("particles", UNSET))


        def _parse_rejuvenation_attempts(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        rejuvenation_attempts = _parse_rejuvenation_attempts(d.pop("rejuvenation_attempts", UNSET))


        def _parse_risk(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        risk = _parse_risk(d.pop("risk", UNSET))


        def _parse_rollouts(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        rollouts = _parse_rollouts(d.pop("rollouts", UNSET))


        def _parse_simulations(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        simulations = _parse_simulations(d.pop("simulations", UNSET))


        planner_settings = cls(
            action_cost=action_cost,
            alpha=alpha,
            depth=depth,
            expansions=expansions,
            exploration=exploration,
            fallback_expansions=fallback_expansions,
            kind=kind,
            lambda_=lambda_,
            max_depth=max_depth,
            mdp_states=mdp_states,
            particles=particles,
            rejuvenation_attempts=rejuvenation_attempts,
            risk=risk,
            rollouts=rollouts,
            simulations=simulations,
        )

        return planner_settings

