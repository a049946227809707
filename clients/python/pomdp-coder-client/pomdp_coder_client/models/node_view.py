from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.outcome import Outcome
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.change import Change
  from ..models.counterexample import Counterexample
  from ..models.fit_report import FitReport





T = TypeVar("T", bound="NodeView")



@_attrs_define
class NodeView:
    """ A node of a run's candidate tree.

        Attributes:
            alpha (float): Its Beta(α, β) for Thompson sampling.
            attempts (int): Exchanges it took (asks, re-asks, fixes).
            beta (float):
            carried (bool): Copied from the run this one continues, re-scored on this run's data.
            counterexamples (list[Counterexample]): The training conditions it fails on, as its refinement prompt shows
                them.
            created_at (str):
            diagnostics (str): The failure's diagnostics (empty when `ok`).
            exact (bool): Every condition was enumerated exactly.
            explanation (str): The LLM's explanation around its code.
            kind (str): The model kind whose tree it is in.
            outcome (Outcome): What became of a program (or of a learning node): `ok`, or the failure that stopped it, at
                reading the LLM's reply, validating, compiling or running. The names are the stable ones the
                API, the command line and the store use.
            reading (list[Change]): What reading the reply that gave its source changed (dropped restatements, rewritten
                impls, ...).
            sequence (int): Its number in the kind's tree (0 is the first root).
            coverage (float | None | Unset):
            fit (FitReport | None | Unset):
            parent (int | None | Unset): The node it refines (null for a fresh proposal).
            source (None | str | Unset): The program (null when the reply had none).
            test_coverage (float | None | Unset):
            test_log_likelihood (float | None | Unset): The log-likelihood of the covered test samples, when exact.
            train_coverage (float | None | Unset):
     """

    alpha: float
    attempts: int
    beta: float
    carried: bool
    counterexamples: list[Counterexample]
    created_at: str
    diagnostics: str
    exact: bool
    explanation: str
    kind: str
    outcome: Outcome
    reading: list[Change]
    sequence: int
    coverage: float | None | Unset = UNSET
    fit: FitReport | None | Unset = UNSET
    parent: int | None | Unset = UNSET
    source: None | str | Unset = UNSET
    test_coverage: float | None | Unset = UNSET
    test_log_likelihood: float | None | Unset = UNSET
    train_coverage: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.change import Change # noqa: PLC0415
        from ..models.counterexample import Counterexample # noqa: PLC0415
        from ..models.fit_report import FitReport # noqa: PLC0415
        alpha = self.alpha

        attempts = self.attempts

        beta = self.beta

        carried = self.carried

        counterexamples = []
        for counterexamples_item_data in self.counterexamples:
            counterexamples_item = counterexamples_item_data.to_dict()
            counterexamples.append(counterexamples_item)



        created_at = self.created_at

        diagnostics = self.diagnostics

        exact = self.exact

        explanation = self.explanation

        kind = self.kind

        outcome = self.outcome.value

        reading = []
        for reading_item_data in self.reading:
            reading_item = reading_item_data.to_dict()
            reading.append(reading_item)



        sequence = self.sequence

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

        parent: int | None | Unset
        if isinstance(self.parent, Unset):
            parent = UNSET
        else:
            parent = self.parent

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

        test_log_likelihood: float | None | Unset
        if isinstance(self.test_log_likelihood, Unset):
            test_log_likelihood = UNSET
        else:
            test_log_likelihood = self.test_log_likelihood

        train_coverage: float | None | Unset
        if isinstance(self.train_coverage, Unset):
            train_coverage = UNSET
        else:
            train_coverage = self.train_coverage


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "alpha": alpha,
            "attempts": attempts,
            "beta": beta,
            "carried": carried,
            "counterexamples": counterexamples,
            "created_at": created_at,
            "diagnostics": diagnostics,
            "exact": exact,
            "explanation": explanation,
            "kind": kind,
            "outcome": outcome,
            "reading": reading,
            "sequence": sequence,
        })
        if coverage is not UNSET:
            field_dict["coverage"] = coverage
        if fit is not UNSET:
            field_dict["fit"] = fit
        if parent is not UNSET:
            field_dict["parent"] = parent
        if source is not UNSET:
            field_dict["source"] = source
        if test_coverage is not UNSET:
            field_dict["test_coverage"] = test_coverage
        if test_log_likelihood is not UNSET:
            field_dict["test_log_likelihood"] = test_log_likelihood
        if train_coverage is not UNSET:
            field_dict["train_coverage"] = train_coverage

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.change import Change # noqa: PLC0415
        from ..models.counterexample import Counterexample # noqa: PLC0415
        from ..models.fit_report import FitReport # noqa: PLC0415
        d = dict(src_dict)
        alpha = d.pop("alpha")

        attempts = d.pop("attempts")

        beta = d.pop("beta")

        carried = d.pop("carried")

        counterexamples = []
        _counterexamples = d.pop("counterexamples")
        for counterexamples_item_data in (_counterexamples):
            counterexamples_item = Counterexample.from_dict(counterexamples_item_data)



            counterexamples.append(counterexamples_item)


        created_at = d.pop("created_at")

        diagnostics = d.pop("diagnostics")

        exact = d.pop("exact")

        explanation = d.pop("explanation")

        kind = d.pop("kind")

        outcome = Outcome(d.pop("outcome"))




        reading = []
        _reading = d.pop("reading")
        for reading_item_data in (_reading):
            reading_item = Change.from_dict(reading_item_data)



            reading.append(reading_item)


        sequence = d.pop("sequence")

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


        def _parse_parent(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        parent = _parse_parent(d.pop("parent", UNSET))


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


        def _parse_test_log_likelihood(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        test_log_likelihood = _parse_test_log_likelihood(d.pop("test_log_likelihood", UNSET))


        def _parse_train_coverage(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        train_coverage = _parse_train_coverage(d.pop("train_coverage", UNSET))


        node_view = cls(
            alpha=alpha,
            attempts=attempts,
            beta=beta,
            carried=carried,
            counterexamples=counterexamples,
            created_at=created_at,
            diagnostics=diagnostics,
            exact=exact,
            explanation=explanation,
            kind=kind,
            outcome=outcome,
            reading=reading,
            sequence=sequence,
            coverage=coverage,
            fit=fit,
            parent=parent,
            source=source,
            test_coverage=test_coverage,
            test_log_likelihood=test_log_likelihood,
            train_coverage=train_coverage,
        )


        node_view.additional_properties = d
        return node_view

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
