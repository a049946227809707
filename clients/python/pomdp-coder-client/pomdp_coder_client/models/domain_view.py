from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.model_kind import ModelKind
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.belief_search_planner import BeliefSearchPlanner
  from ..models.change import Change
  from ..models.demo_spec import DemoSpec
  from ..models.domain_view_samples_per_condition_type_0 import DomainViewSamplesPerConditionType0
  from ..models.lookahead_planner import LookaheadPlanner
  from ..models.picture import Picture
  from ..models.planner_settings import PlannerSettings
  from ..models.pomcp_planner import PomcpPlanner





T = TypeVar("T", bound="DomainView")



@_attrs_define
class DomainView:
    """ A domain as the API shows it. The list leaves out `api`, `planner_paper` and
    `samples_per_condition` (show the domain for them).

        Attributes:
            actions (list[Any]): The actions in their JSON form, in action-number order.
            builtin (bool): One of the project's own domains (else the caller's).
            default_planner (BeliefSearchPlanner | LookaheadPlanner | PomcpPlanner): Which planner proposes the next action,
                with its settings: `{"kind": "belief_search", ...}` (the paper's planner), `{"kind": "pomcp", ...}` or `{"kind":
                "lookahead", ...}` (the default planner); a missing setting takes its default.
            demos (DemoSpec): `[demos]` in `domain.toml`: how `pomdp-coder demos` records this domain by default.
            description (str): The environment description the prompts show.
            discount (float):
            goal (str): The goal description the prompts show.
            has_expert (bool): Whether it has its own demonstrator (`expert.rs`).
            has_oracle (bool): Whether it has an `oracle.rs` (a simulated world, the oracle model set).
            kinds (list[ModelKind]): The model kinds learned.
            max_steps (int):
            name (str):
            api (None | str | Unset): `api.rs`, as the LLM sees it (not in the list).
            oracle (None | str | Unset): `oracle.rs`, the ground truth's four functions (not in the list; absent without
                one):
                what a client scores its own episodes against by kind (`POST /v1/programs`), as
                `pomdp-coder-gym`'s checker does.
            oracle_reading (list[Change] | Unset): What reading the registered `oracle.rs` changed (as for an LLM's reply:
                restated API
                items dropped, an `impl` on an API type rewritten); only in the registration's answer,
                absent when nothing changed.
            picture (None | Picture | Unset):
            planner (None | PlannerSettings | Unset):
            planner_paper (None | PlannerSettings | Unset):
            samples_per_condition (DomainViewSamplesPerConditionType0 | None | Unset): Samples drawn per condition when
                coverage is sampled, by kind (not in the list).
     """

    actions: list[Any]
    builtin: bool
    default_planner: BeliefSearchPlanner | LookaheadPlanner | PomcpPlanner
    demos: DemoSpec
    description: str
    discount: float
    goal: str
    has_expert: bool
    has_oracle: bool
    kinds: list[ModelKind]
    max_steps: int
    name: str
    api: None | str | Unset = UNSET
    oracle: None | str | Unset = UNSET
    oracle_reading: list[Change] | Unset = UNSET
    picture: None | Picture | Unset = UNSET
    planner: None | PlannerSettings | Unset = UNSET
    planner_paper: None | PlannerSettings | Unset = UNSET
    samples_per_condition: DomainViewSamplesPerConditionType0 | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.belief_search_planner import BeliefSearchPlanner # noqa: PLC0415
        from ..models.change import Change # noqa: PLC0415
        from ..models.demo_spec import DemoSpec # noqa: PLC0415
        from ..models.domain_view_samples_per_condition_type_0 import DomainViewSamplesPerConditionType0 # noqa: PLC0415
        from ..models.lookahead_planner import LookaheadPlanner # noqa: PLC0415
        from ..models.picture import Picture # noqa: PLC0415
        from ..models.planner_settings import PlannerSettings # noqa: PLC0415
        from ..models.pomcp_planner import PomcpPlanner # noqa: PLC0415
        actions = self.actions



        builtin = self.builtin

        default_planner: dict[str, Any]
        if isinstance(self.default_planner, BeliefSearchPlanner):
            default_planner = self.default_planner.to_dict()
        elif isinstance(self.default_planner, PomcpPlanner):
            default_planner = self.default_planner.to_dict()
        else:
            default_planner = self.default_planner.to_dict()


        demos = self.demos.to_dict()

        description = self.description

        discount = self.discount

        goal = self.goal

        has_expert = self.has_expert

        has_oracle = self.has_oracle

        kinds = []
        for kinds_item_data in self.kinds:
            kinds_item = kinds_item_data.value
            kinds.append(kinds_item)



        max_steps = self.max_steps

        name = self.name

        api: None | str | Unset
        if isinstance(self.api, Unset):
            api = UNSET
        else:
            api = self.api

        oracle: None | str | Unset
        if isinstance(self.oracle, Unset):
            oracle = UNSET
        else:
            oracle = self.oracle

        oracle_reading: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.oracle_reading, Unset):
            oracle_reading = []
            for oracle_reading_item_data in self.oracle_reading:
                oracle_reading_item = oracle_reading_item_data.to_dict()
                oracle_reading.append(oracle_reading_item)



        picture: dict[str, Any] | None | Unset
        if isinstance(self.picture, Unset):
            picture = UNSET
        elif isinstance(self.picture, Picture):
            picture = self.picture.to_dict()
        else:
            picture = self.picture

        planner: dict[str, Any] | None | Unset
        if isinstance(self.planner, Unset):
            planner = UNSET
        elif isinstance(self.planner, PlannerSettings):
            planner = self.planner.to_dict()
        else:
            planner = self.planner

        planner_paper: dict[str, Any] | None | Unset
        if isinstance(self.planner_paper, Unset):
            planner_paper = UNSET
        elif isinstance(self.planner_paper, PlannerSettings):
            planner_paper = self.planner_paper.to_dict()
        else:
            planner_paper = self.planner_paper

        samples_per_condition: dict[str, Any] | None | Unset
        if isinstance(self.samples_per_condition, Unset):
            samples_per_condition = UNSET
        elif isinstance(self.samples_per_condition, DomainViewSamplesPerConditionType0):
            samples_per_condition = self.samples_per_condition.to_dict()
        else:
            samples_per_condition = self.samples_per_condition


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "actions": actions,
            "builtin": builtin,
            "default_planner": default_planner,
            "demos": demos,
            "description": description,
            "discount": discount,
            "goal": goal,
            "has_expert": has_expert,
            "has_oracle": has_oracle,
            "kinds": kinds,
            "max_steps": max_steps,
            "name": name,
        })
        if api is not UNSET:
            field_dict["api"] = api
        if oracle is not UNSET:
            field_dict["oracle"] = oracle
        if oracle_reading is not UNSET:
            field_dict["oracle_reading"] = oracle_reading
        if picture is not UNSET:
            field_dict["picture"] = picture
        if planner is not UNSET:
            field_dict["planner"] = planner
        if planner_paper is not UNSET:
            field_dict["planner_paper"] = planner_paper
        if samples_per_condition is not UNSET:
            field_dict["samples_per_condition"] = samples_per_condition

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.belief_search_planner import BeliefSearchPlanner # noqa: PLC0415
        from ..models.change import Change # noqa: PLC0415
        from ..models.demo_spec import DemoSpec # noqa: PLC0415
        from ..models.domain_view_samples_per_condition_type_0 import DomainViewSamplesPerConditionType0 # noqa: PLC0415
        from ..models.lookahead_planner import LookaheadPlanner # noqa: PLC0415
        from ..models.picture import Picture # noqa: PLC0415
        from ..models.planner_settings import PlannerSettings # noqa: PLC0415
        from ..models.pomcp_planner import PomcpPlanner # noqa: PLC0415
        d = dict(src_dict)
        actions = cast(list[Any], d.pop("actions"))


        builtin = d.pop("builtin")

        def _parse_default_planner(data: object) -> BeliefSearchPlanner | LookaheadPlanner | PomcpPlanner:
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

        default_planner = _parse_default_planner(d.pop("default_planner"))


        demos = DemoSpec.from_dict(d.pop("demos"))




        description = d.pop("description")

        discount = d.pop("discount")

        goal = d.pop("goal")

        has_expert = d.pop("has_expert")

        has_oracle = d.pop("has_oracle")

        kinds = []
        _kinds = d.pop("kinds")
        for kinds_item_data in (_kinds):
            kinds_item = ModelKind(kinds_item_data)



            kinds.append(kinds_item)


        max_steps = d.pop("max_steps")

        name = d.pop("name")

        def _parse_api(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        api = _parse_api(d.pop("api", UNSET))


        def _parse_oracle(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        oracle = _parse_oracle(d.pop("oracle", UNSET))


        _oracle_reading = d.pop("oracle_reading", UNSET)
        oracle_reading: list[Change] | Unset = UNSET
        if _oracle_reading is not UNSET:
            oracle_reading = []
            for oracle_reading_item_data in _oracle_reading:
                oracle_reading_item = Change.from_dict(oracle_reading_item_data)



                oracle_reading.append(oracle_reading_item)


        def _parse_picture(data: object) -> None | Picture | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                picture_type_0 = Picture.from_dict(data)



                return picture_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Picture | Unset, data)

        picture = _parse_picture(d.pop("picture", UNSET))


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


        def _parse_planner_paper(data: object) -> None | PlannerSettings | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                planner_paper_type_0 = PlannerSettings.from_dict(data)



                return planner_paper_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PlannerSettings | Unset, data)

        planner_paper = _parse_planner_paper(d.pop("planner_paper", UNSET))


        def _parse_samples_per_condition(data: object) -> DomainViewSamplesPerConditionType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                samples_per_condition_type_0 = DomainViewSamplesPerConditionType0.from_dict(data)



                return samples_per_condition_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(DomainViewSamplesPerConditionType0 | None | Unset, data)

        samples_per_condition = _parse_samples_per_condition(d.pop("samples_per_condition", UNSET))


        domain_view = cls(
            actions=actions,
            builtin=builtin,
            default_planner=default_planner,
            demos=demos,
            description=description,
            discount=discount,
            goal=goal,
            has_expert=has_expert,
            has_oracle=has_oracle,
            kinds=kinds,
            max_steps=max_steps,
            name=name,
            api=api,
            oracle=oracle,
            oracle_reading=oracle_reading,
            picture=picture,
            planner=planner,
            planner_paper=planner_paper,
            samples_per_condition=samples_per_condition,
        )


        domain_view.additional_properties = d
        return domain_view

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
