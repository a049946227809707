from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.model_kind import ModelKind
from ..models.outcome import Outcome
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.change import Change
  from ..models.fit_report import FitReport
  from ..models.uncovered_sample import UncoveredSample





T = TypeVar("T", bound="CoverageAnswer")



@_attrs_define
class CoverageAnswer:
    """ A program's coverage of a dataset, or why it has none: what `pomdp-coder coverage --json`
    prints and `POST /v1/programs` stores as the program's `report`.

        Attributes:
            conditions (int): Distinct conditions evaluated.
            diagnostics (str): The failure's diagnostics (empty when `ok`).
            exact (bool): Every condition's distribution was enumerated exactly.
            kind (ModelKind): A model kind, in JSON (the guest SDK's `ModelKind`).
            outcome (Outcome): What became of a program (or of a learning node): `ok`, or the failure that stopped it, at
                reading the LLM's reply, validating, compiling or running. The names are the stable ones the
                API, the command line and the store use.
            samples (int):
            test_samples (int):
            train_samples (int):
            uncovered (list[UncoveredSample]):
            coverage (float | None | Unset): Fraction of the samples covered (null when the program failed or there are
                none).
            fit (FitReport | None | Unset):
            log_likelihood (float | None | Unset): The log-likelihood of the covered samples, when exact.
            reading (list[Change] | Unset): What reading the submitted source changed before it was validated (as for an
                LLM's
                reply: restated API items dropped, an `impl` on an API type rewritten, ...); absent when
                nothing changed.
            test_coverage (float | None | Unset):
            train_coverage (float | None | Unset):
     """

    conditions: int
    diagnostics: str
    exact: bool
    kind: ModelKind
    outcome: Outcome
    samples: int
    test_samples: int
    train_samples: int
    uncovered: list[UncoveredSample]
    coverage: float | None | Unset = UNSET
    fit: FitReport | None | Unset = UNSET
    log_likelihood: float | None | Unset = UNSET
    reading: list[Change] | Unset = UNSET
    test_coverage: float | None | Unset = UNSET
    train_coverage: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.change import Change # noqa: PLC0415
        from ..models.fit_report import FitReport # noqa: PLC0415
        from ..models.uncovered_sample import UncoveredSample # noqa: PLC0415
        conditions = self.conditions

        diagnostics = self.diagnostics

        exact = self.exact

        kind = self.kind.value

        outcome = self.outcome.value

        samples = self.samples

        test_samples = self.test_samples

        train_samples = self.train_samples

        uncovered = []
        for uncovered_item_data in self.uncovered:
            uncovered_item = uncovered_item_data.to_dict()
            uncovered.append(uncovered_item)



        coverage: float | None | Unset
        if isinstance(self.coverage, Unset):
            coverage = UNSET
        else:
            coverage = self.coverage

        fit: dict[str, Any] | None | Unset
        if isinstance(self.fit, Unset):
            fit = UNSET
        elif isinstance(self.fit, FitReport):
            fit = self.fit.to_dict()
        else:
            fit = self.fit

        log_likelihood: float | None | Unset
        if isinstance(self.log_likelihood, Unset):
            log_likelihood = UNSET
        else:
            log_likelihood = self.log_likelihood

        reading: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.reading, Unset):
            reading = []
            for reading_item_data in self.reading:
                reading_item = reading_item_data.to_dict()
                reading.append(reading_item)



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
            "conditions": conditions,
            "diagnostics": diagnostics,
            "exact": exact,
            "kind": kind,
            "outcome": outcome,
            "samples": samples,
            "test_samples": test_samples,
            "train_samples": train_samples,
            "uncovered": uncovered,
        })
        if coverage is not UNSET:
            field_dict["coverage"] = coverage
        if fit is not UNSET:
            field_dict["fit"] = fit
        if log_likelihood is not UNSET:
            field_dict["log_likelihood"] = log_likelihood
        if reading is not UNSET:
            field_dict["reading"] = reading
        if test_coverage is not UNSET:
            field_dict["test_coverage"] = test_coverage
        if train_coverage is not UNSET:
            field_dict["train_coverage"] = train_coverage

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.change import Change # noqa: PLC0415
        from ..models.fit_report import FitReport # noqa: PLC0415
        from ..models.uncovered_sample import UncoveredSample # noqa: PLC0415
        d = dict(src_dict)
        conditions = d.pop("conditions")

        diagnostics = d.pop("diagnostics")

        exact = d.pop("exact")

        kind = ModelKind(d.pop("kind"))




        outcome = Outcome(d.pop("outcome"))




        samples = d.pop("samples")

        test_samples = d.pop("test_samples")

        train_samples = d.pop("train_samples")

        uncovered = []
        _uncovered = d.pop("uncovered")
        for uncovered_item_data in (_uncovered):
            uncovered_item = UncoveredSample.from_dict(uncovered_item_data)



            uncovered.append(uncovered_item)


        def _parse_coverage(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        coverage = _parse_coverage(d.pop("coverage", UNSET))


        def _parse_fit(data: object) -> FitReport | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                fit_type_0 = FitReport.from_dict(data)



                return fit_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(FitReport | None | Unset, data)

        fit = _parse_fit(d.pop("fit", UNSET))


        def _parse_log_likelihood(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        log_likelihood = _parse_log_likelihood(d.pop("log_likelihood", UNSET))


        _reading = d.pop("reading", UNSET)
        reading: list[Change] | Unset = UNSET
        if _reading is not UNSET:
            reading = []
            for reading_item_data in _reading:
                reading_item = Change.from_dict(reading_item_data)



                reading.append(reading_item)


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


        coverage_answer = cls(
            conditions=conditions,
            diagnostics=diagnostics,
            exact=exact,
            kind=kind,
            outcome=outcome,
            samples=samples,
            test_samples=test_samples,
            train_samples=train_samples,
            uncovered=uncovered,
            coverage=coverage,
            fit=fit,
            log_likelihood=log_likelihood,
            reading=reading,
            test_coverage=test_coverage,
            train_coverage=train_coverage,
        )


        coverage_answer.additional_properties = d
        return coverage_answer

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
