from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.belief_summary import BeliefSummary
  from ..models.planning_report import PlanningReport
  from ..models.session_spec import SessionSpec
  from ..models.step_record import StepRecord
  from ..models.world_request import WorldRequest





T = TypeVar("T", bound="SessionView")



@_attrs_define
class SessionView:
    """ A session as the API shows it. The list leaves out `belief` and `history`.

        Attributes:
            created_at (str):
            domain (str):
            done (bool): Whether the world (or the caller) said the episode is done.
            ended (bool): Whether the session takes no more steps (done, or its step limit reached).
            id (str):
            models (str): `oracle` or the id of a model set.
            rejuvenations_left (int):
            seed (int): The seed of the filter and the planner.
            settings (SessionSpec): What one episode plans and filters with, resolved from a domain's table and what an edge
                asked, within bounds: a session stores it as its settings; the command line's episodes, the
                experiments' and the benchmarks' run with it.
            steps (int): Steps taken.
            updated_at (str):
            belief (BeliefSummary | None | Unset):
            history (list[StepRecord] | None | Unset): Every step taken (not in the list).
            planning (None | PlanningReport | Unset):
            world (None | Unset | WorldRequest):
     """

    created_at: str
    domain: str
    done: bool
    ended: bool
    id: str
    models: str
    rejuvenations_left: int
    seed: int
    settings: SessionSpec
    steps: int
    updated_at: str
    belief: BeliefSummary | None | Unset = UNSET
    history: list[StepRecord] | None | Unset = UNSET
    planning: None | PlanningReport | Unset = UNSET
    world: None | Unset | WorldRequest = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.belief_summary import BeliefSummary # noqa: PLC0415
        from ..models.planning_report import PlanningReport # noqa: PLC0415
        from ..models.session_spec import SessionSpec # noqa: PLC0415
        from ..models.step_record import StepRecord # noqa: PLC0415
        from ..models.world_request import WorldRequest # noqa: PLC0415
        created_at = self.created_at

        domain = self.domain

        done = self.done

        ended = self.ended

        id = self.id

        models = self.models

        rejuvenations_left = self.rejuvenations_left

        seed = self.seed

        settings = self.settings.to_dict()

        steps = self.steps

        updated_at = self.updated_at

        belief: dict[str, Any] | None | Unset
        if isinstance(self.belief, Unset):
            belief = UNSET
        elif isinstance(self.belief, BeliefSummary):
            belief = self.belief.to_dict()
        else:
            belief = self.belief

        history: list[dict[str, Any]] | None | Unset
        if isinstance(self.history, Unset):
            history = UNSET
        elif isinstance(self.history, list):
            history = []
            for history_type_0_item_data in self.history:
                history_type_0_item = history_type_0_item_data.to_dict()
                history.append(history_type_0_item)


        else:
            history = self.history

        planning: dict[str, Any] | None | Unset
        if isinstance(self.planning, Unset):
            planning = UNSET
        elif isinstance(self.planning, PlanningReport):
            planning = self.planning.to_dict()
        else:
            planning = self.planning

        world: dict[str, Any] | None | Unset
        if isinstance(self.world, Unset):
            world = UNSET
        elif isinstance(self.world, WorldRequest):
            world = self.world.to_dict()
        else:
            world = self.world


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "domain": domain,
            "done": done,
            "ended": ended,
            "id": id,
            "models": models,
            "rejuvenations_left": rejuvenations_left,
            "seed": seed,
            "settings": settings,
            "steps": steps,
            "updated_at": updated_at,
        })
        if belief is not UNSET:
            field_dict["belief"] = belief
        if history is not UNSET:
            field_dict["history"] = history
        if planning is not UNSET:
            field_dict["planning"] = planning
        if world is not UNSET:
            field_dict["world"] = world

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.belief_summary import BeliefSummary # noqa: PLC0415
        from ..models.planning_report import PlanningReport # noqa: PLC0415
        from ..models.session_spec import SessionSpec # noqa: PLC0415
        from ..models.step_record import StepRecord # noqa: PLC0415
        from ..models.world_request import WorldRequest # noqa: PLC0415
        d = dict(src_dict)
        created_at = d.pop("created_at")

        domain = d.pop("domain")

        done = d.pop("done")

        ended = d.pop("ended")

        id = d.pop("id")

        models = d.pop("models")

        rejuvenations_left = d.pop("rejuvenations_left")

        seed = d.pop("seed")

        settings = SessionSpec.from_dict(d.pop("settings"))




        steps = d.pop("steps")

        updated_at = d.pop("updated_at")

        def _parse_belief(data: object) -> BeliefSummary | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                belief_type_0 = BeliefSummary.from_dict(data)



                return belief_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BeliefSummary | None | Unset, data)

        belief = _parse_belief(d.pop("belief", UNSET))


        def _parse_history(data: object) -> list[StepRecord] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                history_type_0 = []
                _history_type_0 = data
                for history_type_0_item_data in (_history_type_0):
                    history_type_0_item = StepRecord.from_dict(history_type_0_item_data)



                    history_type_0.append(history_type_0_item)

                return history_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[StepRecord] | None | Unset, data)

        history = _parse_history(d.pop("history", UNSET))


        def _parse_planning(data: object) -> None | PlanningReport | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                planning_type_0 = PlanningReport.from_dict(data)



                return planning_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PlanningReport | Unset, data)

        planning = _parse_planning(d.pop("planning", UNSET))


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


        session_view = cls(
            created_at=created_at,
            domain=domain,
            done=done,
            ended=ended,
            id=id,
            models=models,
            rejuvenations_left=rejuvenations_left,
            seed=seed,
            settings=settings,
            steps=steps,
            updated_at=updated_at,
            belief=belief,
            history=history,
            planning=planning,
            world=world,
        )


        session_view.additional_properties = d
        return session_view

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
