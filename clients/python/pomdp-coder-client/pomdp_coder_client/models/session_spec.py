from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.belief_search_planner import BeliefSearchPlanner
  from ..models.lookahead_planner import LookaheadPlanner
  from ..models.pomcp_planner import PomcpPlanner





T = TypeVar("T", bound="SessionSpec")



@_attrs_define
class SessionSpec:
    """ What one episode plans and filters with, resolved from a domain's table and what an edge
    asked, within bounds: a session stores it as its settings; the command line's episodes, the
    experiments' and the benchmarks' run with it.

        Attributes:
            discount (float): γ, for the discounted return.
            max_steps (int): Steps before the episode is cut off.
            particles (int): Belief particles.
            planner (BeliefSearchPlanner | LookaheadPlanner | PomcpPlanner): Which planner proposes the next action, with
                its settings: `{"kind": "belief_search", ...}` (the paper's planner), `{"kind": "pomcp", ...}` or `{"kind":
                "lookahead", ...}` (the default planner); a missing setting takes its default.
            rejuvenations (int): Rejuvenation attempts for the whole episode (each update gets what is left).
     """

    discount: float
    max_steps: int
    particles: int
    planner: BeliefSearchPlanner | LookaheadPlanner | PomcpPlanner
    rejuvenations: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.belief_search_planner import BeliefSearchPlanner # noqa: PLC0415
        from ..models.lookahead_planner import LookaheadPlanner # noqa: PLC0415
        from ..models.pomcp_planner import PomcpPlanner # noqa: PLC0415
        discount = self.discount

        max_steps = self.max_steps

        particles = self.particles

        planner: dict[str, Any]
        if isinstance(self.planner, BeliefSearchPlanner):
            planner = self.planner.to_dict()
        elif isinstance(self.planner, PomcpPlanner):
            planner = self.planner.to_dict()
        else:
            planner = self.planner.to_dict()


        rejuvenations = self.rejuvenations


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "discount": discount,
            "max_steps": max_steps,
            "particles": particles,
            "planner": planner,
            "rejuvenations": rejuvenations,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.belief_search_planner import BeliefSearchPlanner # noqa: PLC0415
        from ..models.lookahead_planner import LookaheadPlanner # noqa: PLC0415
        from ..models.pomcp_planner import PomcpPlanner # noqa: PLC0415
        d = dict(src_dict)
        discount = d.pop("discount")

        max_steps = d.pop("max_steps")

        particles = d.pop("particles")

        def _parse_planner(data: object) -> BeliefSearchPlanner | LookaheadPlanner | PomcpPlanner:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_planner_choice_type_0 = BeliefSearchPlanner.from_dict(data)



                return componentsschemas_planner_choice_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_planner_choice_type_1 = PomcpPlanner.from_dict(data)



                return componentsschemas_planner_choice_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_planner_choice_type_2 = LookaheadPlanner.from_dict(data)



            return componentsschemas_planner_choice_type_2

        planner = _parse_planner(d.pop("planner"))


        rejuvenations = d.pop("rejuvenations")

        session_spec = cls(
            discount=discount,
            max_steps=max_steps,
            particles=particles,
            planner=planner,
            rejuvenations=rejuvenations,
        )


        session_spec.additional_properties = d
        return session_spec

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
