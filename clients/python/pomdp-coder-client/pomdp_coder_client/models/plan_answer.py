from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.fallback import Fallback
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="PlanAnswer")



@_attrs_define
class PlanAnswer:
    """ What plan answers.

        Attributes:
            action (Any): The action, in the JSON form step takes.
            index (int): Its index in the domain's action list.
            step (int):
            cost (float | None | Unset):
            depth (int | None | Unset):
            expansions (int | None | Unset):
            fallback (Fallback | None | Unset):
     """

    action: Any
    index: int
    step: int
    cost: float | None | Unset = UNSET
    depth: int | None | Unset = UNSET
    expansions: int | None | Unset = UNSET
    fallback: Fallback | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        action = self.action

        index = self.index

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


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "action": action,
            "index": index,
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

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        index = d.pop("index")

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


        plan_answer = cls(
            action=action,
            index=index,
            step=step,
            cost=cost,
            depth=depth,
            expansions=expansions,
            fallback=fallback,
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
