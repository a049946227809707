from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.planner_kind import PlannerKind
from ..models.planner_preset import PlannerPreset
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="PlannerSettings")



@_attrs_define
class PlannerSettings:
    """ Planner settings as written, every one optional: a domain's `[planner]` table (the table too
    may be left out: the default planner, `lookahead`, at its defaults), a session's `planner`,
    the command line's `--planner-settings`. An edge's settings override the domain's.

    `kind` left out means the belief search when the settings set one of the belief search's
    own weights (`lambda`, `alpha`, `action_cost`, `risk`), as every built-in domain's table does
    (they were written before there was a choice), and the default planner otherwise. When an
    edge names another planner than the domain's, only the belief's settings (`particles`,
    `rejuvenation_attempts`) are kept from the domain's table. A setting that does not belong to
    the planner chosen is ignored.

        Attributes:
            action_cost (float | None | Unset):
            alpha (float | None | Unset):
            depth (int | None | Unset):
            expansion_particles (int | None | Unset): The belief search and the lookahead: the most states one expansion
                takes (default: the
                belief search the belief's particles, the lookahead 64).
            expansions (int | None | Unset): The belief search and the lookahead: belief nodes expanded per call.
            exploration (float | None | Unset):
            fallback_expansions (int | None | Unset):
            kind (None | PlannerKind | Unset):
            lambda_ (float | None | Unset): The belief search: λ, α, the action cost, and μ, the weight of its risk premium
                (ours,
                not the paper's; 0 is the paper's planner).
            max_depth (int | None | Unset): The lookahead: its deepest search (default 12), the most states of the fully
                observable
                MDP it values for its leaves (default 2000), and the belief search's expansions when it
                sees no reward (default 1000; 0 never asks it).
            mdp_states (int | None | Unset):
            particles (int | None | Unset): Belief particles (default 1000); the belief search also expands up to this many
                states.
            preset (None | PlannerPreset | Unset):
            rejuvenation_attempts (int | None | Unset): Rejuvenation attempts for a whole episode (default 100 000).
            risk (float | None | Unset):
            rollouts (int | None | Unset): The belief search and the lookahead: samples per stochastic model query.
            simulations (int | None | Unset): POMCP: simulations per call (default 1000), UCB1's exploration constant
                (default 1),
                steps simulated (default: the episode's max steps).
     """

    action_cost: float | None | Unset = UNSET
    alpha: float | None | Unset = UNSET
    depth: int | None | Unset = UNSET
    expansion_particles: int | None | Unset = UNSET
    expansions: int | None | Unset = UNSET
    exploration: float | None | Unset = UNSET
    fallback_expansions: int | None | Unset = UNSET
    kind: None | PlannerKind | Unset = UNSET
    lambda_: float | None | Unset = UNSET
    max_depth: int | None | Unset = UNSET
    mdp_states: int | None | Unset = UNSET
    particles: int | None | Unset = UNSET
    preset: None | PlannerPreset | Unset = UNSET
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

        expansion_particles: int | None | Unset
        if isinstance(self.expansion_particles, Unset):
            expansion_particles = UNSET
        else:
            expansion_particles = self.expansion_particles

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

        preset: None | str | Unset
        if isinstance(self.preset, Unset):
            preset = UNSET
        elif isinstance(self.preset, PlannerPreset):
            preset = self.preset.value
        else:
            preset = self.preset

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
        if expansion_particles is not UNSET:
            field_dict["expansion_particles"] = expansion_particles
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
        if preset is not UNSET:
            field_dict["preset"] = preset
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


        def _parse_expansion_particles(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        expansion_particles = _parse_expansion_particles(d.pop("expansion_particles", UNSET))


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


        def _parse_preset(data: object) -> None | PlannerPreset | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                preset_type_0 = PlannerPreset(data)



                return preset_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PlannerPreset | Unset, data)

        preset = _parse_preset(d.pop("preset", UNSET))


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
            expansion_particles=expansion_particles,
            expansions=expansions,
            exploration=exploration,
            fallback_expansions=fallback_expansions,
            kind=kind,
            lambda_=lambda_,
            max_depth=max_depth,
            mdp_states=mdp_states,
            particles=particles,
            preset=preset,
            rejuvenation_attempts=rejuvenation_attempts,
            risk=risk,
            rollouts=rollouts,
            simulations=simulations,
        )

        return planner_settings

