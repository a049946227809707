from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.distribution_method import DistributionMethod
from ..models.outcome import Outcome
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.outcome_share import OutcomeShare





T = TypeVar("T", bound="DistributionAnswer")



@_attrs_define
class DistributionAnswer:
    """ A program's outcome distribution for one condition, or why it has none: what
    `pomdp-coder sample --json` prints and `POST /v1/programs/{id}/distribution` answers.

        Attributes:
            diagnostics (str): The failure's diagnostics (empty when `ok`).
            exact (bool):
            outcome (Outcome): What became of a program (or of a learning node): `ok`, or the failure that stopped it, at
                reading the LLM's reply, validating, compiling or running. The names are the stable ones the
                API, the command line and the store use.
            outcomes (list[OutcomeShare]): Most likely first.
            method (DistributionMethod | None | Unset):
            paths (int | None | Unset): Choice paths enumerated (enumeration).
            reason (None | str | Unset): Why the program was sampled rather than enumerated.
            samples (int | None | Unset): Samples drawn (sampling).
     """

    diagnostics: str
    exact: bool
    outcome: Outcome
    outcomes: list[OutcomeShare]
    method: DistributionMethod | None | Unset = UNSET
    paths: int | None | Unset = UNSET
    reason: None | str | Unset = UNSET
    samples: int | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.outcome_share import OutcomeShare # noqa: PLC0415
        diagnostics = self.diagnostics

        exact = self.exact

        outcome = self.outcome.value

        outcomes = []
        for outcomes_item_data in self.outcomes:
            outcomes_item = outcomes_item_data.to_dict()
            outcomes.append(outcomes_item)



        method: None | str | Unset
        if isinstance(self.method, Unset):
            method = UNSET
        elif isinstance(self.method, DistributionMethod):
            method = self.method.value
        else:
            method = self.method

        paths: int | None | Unset
        if isinstance(self.paths, Unset):
            paths = UNSET
        else:
            paths = self.paths

        reason: None | str | Unset
        if isinstance(self.reason, Unset):
            reason = UNSET
        else:
            reason = self.reason

        samples: int | None | Unset
        if isinstance(self.samples, Unset):
            samples = UNSET
        else:
            samples = self.samples


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "diagnostics": diagnostics,
            "exact": exact,
            "outcome": outcome,
            "outcomes": outcomes,
        })
        if method is not UNSET:
            field_dict["method"] = method
        if paths is not UNSET:
            field_dict["paths"] = paths
        if reason is not UNSET:
            field_dict["reason"] = reason
        if samples is not UNSET:
            field_dict["samples"] = samples

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.outcome_share import OutcomeShare # noqa: PLC0415
        d = dict(src_dict)
        diagnostics = d.pop("diagnostics")

        exact = d.pop("exact")

        outcome = Outcome(d.pop("outcome"))




        outcomes = []
        _outcomes = d.pop("outcomes")
        for outcomes_item_data in (_outcomes):
            outcomes_item = OutcomeShare.from_dict(outcomes_item_data)



            outcomes.append(outcomes_item)


        def _parse_method(data: object) -> DistributionMethod | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                method_type_0 = DistributionMethod(data)



                return method_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(DistributionMethod | None | Unset, data)

        method = _parse_method(d.pop("method", UNSET))


        def _parse_paths(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        paths = _parse_paths(d.pop("paths", UNSET))


        def _parse_reason(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        reason = _parse_reason(d.pop("reason", UNSET))


        def _parse_samples(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        samples = _parse_samples(d.pop("samples", UNSET))


        distribution_answer = cls(
            diagnostics=diagnostics,
            exact=exact,
            outcome=outcome,
            outcomes=outcomes,
            method=method,
            paths=paths,
            reason=reason,
            samples=samples,
        )


        distribution_answer.additional_properties = d
        return distribution_answer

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
