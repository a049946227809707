from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.planner_settings import PlannerSettings
  from ..models.world_request import WorldRequest





T = TypeVar("T", bound="CreateSession")



@_attrs_define
class CreateSession:
    """ `POST /v1/sessions`.

        Attributes:
            domain (str): A built-in domain or one of the caller's own.
            max_steps (int | None | Unset): Steps before the session ends (default: the domain's max steps).
            models (str | Unset): The model set: `"oracle"` (the domain's ground truth) or the id of a model set. Default:
                'oracle'.
            particles (int | None | Unset): Belief particles (default: the domain's).
            planner (None | PlannerSettings | Unset):
            rejuvenations (int | None | Unset): Rejuvenation attempts for the whole session (default: the domain's).
            seed (int | None | Unset): The seed of the filter and the planner (random when absent).
            world (None | Unset | WorldRequest):
     """

    domain: str
    max_steps: int | None | Unset = UNSET
    models: str | Unset = 'oracle'
    particles: int | None | Unset = UNSET
    planner: None | PlannerSettings | Unset = UNSET
    rejuvenations: int | None | Unset = UNSET
    seed: int | None | Unset = UNSET
    world: None | Unset | WorldRequest = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.planner_settings import PlannerSettings # noqa: PLC0415
        from ..models.world_request import WorldRequest # noqa: PLC0415
        domain = self.domain

        max_steps: int | None | Unset
        if isinstance(self.max_steps, Unset):
            max_steps = UNSET
        else:
            max_steps = self.max_steps

        models = self.models

        particles: int | None | Unset
        if isinstance(self.particles, Unset):
            particles = UNSET
        else:
            particles = self.particles

        planner: dict[str, Any] | None | Unset
        if isinstance(self.planner, Unset):
            planner = UNSET
        elif isinstance(self.planner, PlannerSettings):
            planner = self.planner.to_dict()
        else:
            planner = self.planner

        rejuvenations: int | None | Unset
        if isinstance(self.rejuvenations, Unset):
            rejuvenations = UNSET
        else:
            rejuvenations = self.rejuvenations

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed

        world: dict[str, Any] | None | Unset
        if isinstance(self.world, Unset):
            world = UNSET
        elif isinstance(self.world, WorldRequest):
            world = self.world.to_dict()
        else:
            world = self.world


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "domain": domain,
        })
        if max_steps is not UNSET:
            field_dict["max_steps"] = max_steps
        if models is not UNSET:
            field_dict["models"] = models
        if particles is not UNSET:
            field_dict["particles"] = particles
        if planner is not UNSET:
            field_dict["planner"] = planner
        if rejuvenations is not UNSET:
            field_dict["rejuvenations"] = rejuvenations
        if seed is not UNSET:
            field_dict["seed"] = seed
        if world is not UNSET:
            field_dict["world"] = world

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.planner_settings import PlannerSettings # noqa: PLC0415
        from ..models.world_request import WorldRequest # noqa: PLC0415
        d = dict(src_dict)
        domain = d.pop("domain")

        def _parse_max_steps(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_steps = _parse_max_steps(d.pop("max_steps", UNSET))


        models = d.pop("models", UNSET)

        def _parse_particles(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        particles = _parse_particles(d.pop("particles", UNSET))


        def _parse_planner(data: object) -> None | PlannerSettings | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                planner_type_0 = PlannerSettings.from_dict(data)



                return planner_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PlannerSettings | Unset, data)

        planner = _parse_planner(d.pop("planner", UNSET))


        def _parse_rejuvenations(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        rejuvenations = _parse_rejuvenations(d.pop("rejuvenations", UNSET))


        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))


        def _parse_world(data: object) -> None | Unset | WorldRequest:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                world_type_0 = WorldRequest.from_dict(data)



                return world_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Unset | WorldRequest, data)

        world = _parse_world(d.pop("world", UNSET))


        create_session = cls(
            domain=domain,
            max_steps=max_steps,
            models=models,
            particles=particles,
            planner=planner,
            rejuvenations=rejuvenations,
            seed=seed,
            world=world,
        )

        return create_session

