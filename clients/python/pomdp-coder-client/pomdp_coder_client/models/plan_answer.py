from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.fallback import Fallback
from ..models.planner_kind import PlannerKind
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="PlanAnswer")



@_attrs_define
class PlanAnswer:
    """ What plan answers.

        Attributes:
            action (Any): The action, in the JSON form step takes.
            blind_steps (int): Steps in a row, up to this one, whose plan saw no reward within reach.
            index (int): Its index in the domain's action list.
            planner (PlannerKind): Which planner, without its settings (`belief_search`, `pomcp`, `lookahead` in JSON and
                TOML).
            step (int):
            cost (float | None | Unset):
            depth (int | None | Unset): How deep the planner looked (the belief search: its best node's depth; POMCP: its
                deepest tree node; the lookahead: the depth it searched to).
            expansions (int | None | Unset):
            fallback (Fallback | None | Unset):
            reward_in_reach (bool | None | Unset): Whether some outcome within the planner's reach carried a reward
                different from the
                others; false means it chose blind, guided by observations alone.
            rewards_seen (list[float] | None | Unset): The least and greatest reward among the outcomes the planner looked
                at.
            value (float | None | Unset): The planner's value estimate of the action: the expected discounted return (POMCP,
                the
                lookahead) or the reward expected along its best path (the belief search).
            warning (None | str | Unset): Set once `blind_steps` reaches 3: what it means and what to try.
     """

    action: Any
    blind_steps: int
    index: int
    planner: PlannerKind
    step: int
    cost: float | None | Unset = UNSET
    depth: int | None | Unset = UNSET
    expansions: int | None | Unset = UNSET
    fallback: Fallback | None | Unset = UNSET
    reward_in_reach: bool | None | Unset = UNSET
    rewards_seen: list[float] | None | Unset = UNSET
    value: float | None | Unset = UNSET
    warning: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        action = self.action

        blind_steps = self.blind_steps

        index = self.index

        planner = self.planner.value

        step = self.step

        cost: float | None | Unset
        if isinstance(self.cost, Unset):
            cost = UNSET
        else:
            cost = self.cost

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

        fallback: None | str | Unset
        if isinstance(self.fallback, Unset):
            fallback = UNSET
        elif isinstance(self.fallback, Fallback):
            fallback = self.fallback.value
        else:
            fallback = self.fallback

        reward_in_reach: bool | None | Unset
        if isinstance(self.reward_in_reach, Unset):
            reward_in_reach = UNSET
        else:
            reward_in_reach = self.reward_in_reach

        rewards_seen: list[float] | None | Unset
        if isinstance(self.rewards_seen, Unset):
            rewards_seen = UNSET
        elif isinstance(self.rewards_seen, list):
            rewards_seen = self.rewards_seen


        else:
            rewards_seen = self.rewards_seen

        value: float | None | Unset
        if isinstance(self.value, Unset):
            value = UNSET
        else:
            value = self.value

        warning: None | str | Unset
        if isinstance(self.warning, Unset):
            warning = UNSET
        else:
            warning = self.warning


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "action": action,
            "blind_steps": blind_steps,
            "index": index,
            "planner": planner,
            "step": step,
        })
        if cost is not UNSET:
            field_dict["cost"] = cost
        if depth is not UNSET:
            field_dict["depth"] = depth
        if expansions is not UNSET:
            field_dict["expansions"] = expansions
        if fallback is not UNSET:
            field_dict["fallback"] = fallback
        if reward_in_reach is not UNSET:
            field_dict["reward_in_reach"] = reward_in_reach
        if rewards_seen is not UNSET:
            field_dict["rewards_seen"] = rewards_seen
        if value is not UNSET:
            field_dict["value"] = value
        if warning is not UNSET:
            field_dict["warning"] = warning

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        blind_steps = d.pop("blind_steps")

        index = d.pop("index")

        planner = PlannerKind(d.pop("planner"))




        step = d.pop("step")

        def _parse_cost(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        cost = _parse_cost(d.pop("cost", UNSET))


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


        def _parse_fallback(data: object) -> Fallback | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                fallback_type_0 = Fallback(data)



                return fallback_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Fallback | None | Unset, data)

        fallback = _parse_fallback(d.pop("fallback", UNSET))


        def _parse_reward_in_reach(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        reward_in_reach = _parse_reward_in_reach(d.pop("reward_in_reach", UNSET))


        def _parse_rewards_seen(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                rewards_seen_type_0 = cast(list[float], data)

                return rewards_seen_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        rewards_seen = _parse_rewards_seen(d.pop("rewards_seen", UNSET))


        def _parse_value(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        value = _parse_value(d.pop("value", UNSET))


        def _parse_warning(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        warning = _parse_warning(d.pop("warning", UNSET))


        plan_answer = cls(
            action=action,
            blind_steps=blind_steps,
            index=index,
            planner=planner,
            step=step,
            cost=cost,
            depth=depth,
            expansions=expansions,
            fallback=fallback,
            reward_in_reach=reward_in_reach,
            rewards_seen=rewards_seen,
            value=value,
            warning=warning,
        )


        plan_answer.additional_properties = d
        return plan_answer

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
