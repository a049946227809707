from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.outcome import Outcome
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="ModelSetProgram")



@_attrs_define
class ModelSetProgram:
    """ One kind's program in a model set, as stored.

        Attributes:
            coverage (float | None | Unset):
            outcome (None | Outcome | Unset):
            program_id (None | str | Unset): The submitted program it came from (an assembled set).
            sequence (int | None | Unset): The learned node it came from (a run's set).
            source (None | str | Unset): The source (not in the list).
            test_coverage (float | None | Unset):
            train_coverage (float | None | Unset):
     """

    coverage: float | None | Unset = UNSET
    outcome: None | Outcome | Unset = UNSET
    program_id: None | str | Unset = UNSET
    sequence: int | None | Unset = UNSET
    source: None | str | Unset = UNSET
    test_coverage: float | None | Unset = UNSET
    train_coverage: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        coverage: float | None | Unset
        if isinstance(self.coverage, Unset):
            coverage = UNSET
        else:
            coverage = self.coverage

        outcome: None | str | Unset
        if isinstance(self.outcome, Unset):
            outcome = UNSET
        elif isinstance(self.outcome, Outcome):
            outcome = self.outcome.value
        else:
            outcome = self.outcome

        program_id: None | str | Unset
        if isinstance(self.program_id, Unset):
            program_id = UNSET
        else:
            program_id = self.program_id

        sequence: int | None | Unset
        if isinstance(self.sequence, Unset):
            sequence = UNSET
        else:
            sequence = self.sequence

        source: None | str | Unset
        if isinstance(self.source, Unset):
            source = UNSET
        else:
            source = self.source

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
        })
        if coverage is not UNSET:
            field_dict["coverage"] = coverage
        if outcome is not UNSET:
            field_dict["outcome"] = outcome
        if program_id is not UNSET:
            field_dict["program_id"] = program_id
        if sequence is not UNSET:
            field_dict["sequence"] = sequence
        if source is not UNSET:
            field_dict["source"] = source
        if test_coverage is not UNSET:
            field_dict["test_coverage"] = test_coverage
        if train_coverage is not UNSET:
            field_dict["train_coverage"] = train_coverage

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        def _parse_coverage(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        coverage = _parse_coverage(d.pop("coverage", UNSET))


        def _parse_outcome(data: object) -> None | Outcome | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                outcome_type_0 = Outcome(data)



                return outcome_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Outcome | Unset, data)

        outcome = _parse_outcome(d.pop("outcome", UNSET))


        def _parse_program_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        program_id = _parse_program_id(d.pop("program_id", UNSET))


        def _parse_sequence(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        sequence = _parse_sequence(d.pop("sequence", UNSET))


        def _parse_source(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        source = _parse_source(d.pop("source", UNSET))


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


        model_set_program = cls(
            coverage=coverage,
            outcome=outcome,
            program_id=program_id,
            sequence=sequence,
            source=source,
            test_coverage=test_coverage,
            train_coverage=train_coverage,
        )


        model_set_program.additional_properties = d
        return model_set_program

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
