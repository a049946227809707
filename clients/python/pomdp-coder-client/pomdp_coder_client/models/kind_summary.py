from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.run_state import RunState
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="KindSummary")



@_attrs_define
class KindSummary:
    """ One kind of a run, summarized.

        Attributes:
            llm_calls (int):
            nodes (int):
            state (RunState): The state of a job (a learning run, one kind's loop in it, an experiment).
            tokens (int):
            best_node (int | None | Unset):
            coverage (float | None | Unset):
            error (None | str | Unset):
            test_coverage (float | None | Unset):
            train_coverage (float | None | Unset):
     """

    llm_calls: int
    nodes: int
    state: RunState
    tokens: int
    best_node: int | None | Unset = UNSET
    coverage: float | None | Unset = UNSET
    error: None | str | Unset = UNSET
    test_coverage: float | None | Unset = UNSET
    train_coverage: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        llm_calls = self.llm_calls

        nodes = self.nodes

        state = self.state.value

        tokens = self.tokens

        best_node: int | None | Unset
        if isinstance(self.best_node, Unset):
            best_node = UNSET
        else:
            best_node = self.best_node

        coverage: float | None | Unset
        if isinstance(self.coverage, Unset):
            coverage = UNSET
        else:
            coverage = self.coverage

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

        test_coverage: float | None | Unset
        if isinstance(self.test_coverage, Unset):
            test_coverage = UNSET
        else:
            test_coverage = self.test_coverage

        train_coverage: float | None | Unset
        if isinstance(self.train_coverage, Unset):
            train_coverage = UNSET
        else:
            train_coverage = self.train_coverage


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "llm_calls": llm_calls,
            "nodes": nodes,
            "state": state,
            "tokens": tokens,
        })
        if best_node is not UNSET:
            field_dict["best_node"] = best_node
        if coverage is not UNSET:
            field_dict["coverage"] = coverage
        if error is not UNSET:
            field_dict["error"] = error
        if test_coverage is not UNSET:
            field_dict["test_coverage"] = test_coverage
        if train_coverage is not UNSET:
            field_dict["train_coverage"] = train_coverage

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        llm_calls = d.pop("llm_calls")

        nodes = d.pop("nodes")

        state = RunState(d.pop("state"))




        tokens = d.pop("tokens")

        def _parse_best_node(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        best_node = _parse_best_node(d.pop("best_node", UNSET))


        def _parse_coverage(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        coverage = _parse_coverage(d.pop("coverage", UNSET))


        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))


        def _parse_test_coverage(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        test_coverage = _parse_test_coverage(d.pop("test_coverage", UNSET))


        def _parse_train_coverage(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        train_coverage = _parse_train_coverage(d.pop("train_coverage", UNSET))


        kind_summary = cls(
            llm_calls=llm_calls,
            nodes=nodes,
            state=state,
            tokens=tokens,
            best_node=best_node,
            coverage=coverage,
            error=error,
            test_coverage=test_coverage,
            train_coverage=train_coverage,
        )


        kind_summary.additional_properties = d
        return kind_summary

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
