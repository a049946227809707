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
  from ..models.fit_settings import FitSettings
  from ..models.likelihood_change import LikelihoodChange
  from ..models.site_report import SiteReport
  from ..models.unfittable import Unfittable





T = TypeVar("T", bound="FitReport")



@_attrs_define
class FitReport:
    """ What fitting a program's probabilities found.

        Attributes:
            converged (bool):
            fitted (bool): Some number of the program changed.
            iterations (int): EM's iterations, and whether it converged within the settings' bound.
            settings (FitSettings): How a fit runs. Bounds: ε in [1e-9, 0.1], tolerance in (0, 0.01], 1 to 100000
                iterations.
            sites (list[SiteReport]):
            test_samples (int):
            train_samples (int): Samples of each half (episodes, for data without states: each one's probability is its
                evidence).
            uncovered_test (int):
            uncovered_train (int): Samples (episodes) no path of the program produces (left out of the likelihoods;
                fitting never changes which).
            unfittable (list[Unfittable]): The draws whose probabilities are not numbers of the source (left as they are).
            from_program (None | str | Unset): The program it was fitted from (`POST /v1/programs/{id}/fit`).
            kind (ModelKind | None | Unset):
            reason (None | str | Unset): Why nothing was fitted, when nothing was.
            test_log_likelihood (LikelihoodChange | None | Unset):
            train_log_likelihood (LikelihoodChange | None | Unset):
     """

    converged: bool
    fitted: bool
    iterations: int
    settings: FitSettings
    sites: list[SiteReport]
    test_samples: int
    train_samples: int
    uncovered_test: int
    uncovered_train: int
    unfittable: list[Unfittable]
    from_program: None | str | Unset = UNSET
    kind: ModelKind | None | Unset = UNSET
    reason: None | str | Unset = UNSET
    test_log_likelihood: LikelihoodChange | None | Unset = UNSET
    train_log_likelihood: LikelihoodChange | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.fit_settings import FitSettings # noqa: PLC0415
        from ..models.likelihood_change import LikelihoodChange # noqa: PLC0415
        from ..models.site_report import SiteReport # noqa: PLC0415
        from ..models.unfittable import Unfittable # noqa: PLC0415
        converged = self.converged

        fitted = self.fitted

        iterations = self.iterations

        settings = self.settings.to_dict()

        sites = []
        for sites_item_data in self.sites:
            sites_item = sites_item_data.to_dict()
            sites.append(sites_item)



        test_samples = self.test_samples

        train_samples = self.train_samples

        uncovered_test = self.uncovered_test

        uncovered_train = self.uncovered_train

        unfittable = []
        for unfittable_item_data in self.unfittable:
            unfittable_item = unfittable_item_data.to_dict()
            unfittable.append(unfittable_item)



        from_program: None | str | Unset
        if isinstance(self.from_program, Unset):
            from_program = UNSET
        else:
            from_program = self.from_program

        kind: None | str | Unset
        if isinstance(self.kind, Unset):
            kind = UNSET
        elif isinstance(self.kind, ModelKind):
            kind = self.kind.value
        else:
            kind = self.kind

        reason: None | str | Unset
        if isinstance(self.reason, Unset):
            reason = UNSET
        else:
            reason = self.reason

        test_log_likelihood: dict[str, Any] | None | Unset
        if isinstance(self.test_log_likelihood, Unset):
            test_log_likelihood = UNSET
        elif isinstance(self.test_log_likelihood, LikelihoodChange):
            test_log_likelihood = self.test_log_likelihood.to_dict()
        else:
            test_log_likelihood = self.test_log_likelihood

        train_log_likelihood: dict[str, Any] | None | Unset
        if isinstance(self.train_log_likelihood, Unset):
            train_log_likelihood = UNSET
        elif isinstance(self.train_log_likelihood, LikelihoodChange):
            train_log_likelihood = self.train_log_likelihood.to_dict()
        else:
            train_log_likelihood = self.train_log_likelihood


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "converged": converged,
            "fitted": fitted,
            "iterations": iterations,
            "settings": settings,
            "sites": sites,
            "test_samples": test_samples,
            "train_samples": train_samples,
            "uncovered_test": uncovered_test,
            "uncovered_train": uncovered_train,
            "unfittable": unfittable,
        })
        if from_program is not UNSET:
            field_dict["from_program"] = from_program
        if kind is not UNSET:
            field_dict["kind"] = kind
        if reason is not UNSET:
            field_dict["reason"] = reason
        if test_log_likelihood is not UNSET:
            field_dict["test_log_likelihood"] = test_log_likelihood
        if train_log_likelihood is not UNSET:
            field_dict["train_log_likelihood"] = train_log_likelihood

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.fit_settings import FitSettings # noqa: PLC0415
        from ..models.likelihood_change import LikelihoodChange # noqa: PLC0415
        from ..models.site_report import SiteReport # noqa: PLC0415
        from ..models.unfittable import Unfittable # noqa: PLC0415
        d = dict(src_dict)
        converged = d.pop("converged")

        fitted = d.pop("fitted")

        iterations = d.pop("iterations")

        settings = FitSettings.from_dict(d.pop("settings"))




        sites = []
        _sites = d.pop("sites")
        for sites_item_data in (_sites):
            sites_item = SiteReport.from_dict(sites_item_data)



            sites.append(sites_item)


        test_samples = d.pop("test_samples")

        train_samples = d.pop("train_samples")

        uncovered_test = d.pop("uncovered_test")

        uncovered_train = d.pop("uncovered_train")

        unfittable = []
        _unfittable = d.pop("unfittable")
        for unfittable_item_data in (_unfittable):
            unfittable_item = Unfittable.from_dict(unfittable_item_data)



            unfittable.append(unfittable_item)


        def _parse_from_program(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        from_program = _parse_from_program(d.pop("from_program", UNSET))


        def _parse_kind(data: object) -> ModelKind | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                kind_type_0 = ModelKind(data)



                return kind_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(ModelKind | None | Unset, data)

        kind = _parse_kind(d.pop("kind", UNSET))


        def _parse_reason(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        reason = _parse_reason(d.pop("reason", UNSET))


        def _parse_test_log_likelihood(data: object) -> LikelihoodChange | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                test_log_likelihood_type_0 = LikelihoodChange.from_dict(data)



                return test_log_likelihood_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(LikelihoodChange | None | Unset, data)

        test_log_likelihood = _parse_test_log_likelihood(d.pop("test_log_likelihood", UNSET))


        def _parse_train_log_likelihood(data: object) -> LikelihoodChange | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                train_log_likelihood_type_0 = LikelihoodChange.from_dict(data)



                return train_log_likelihood_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(LikelihoodChange | None | Unset, data)

        train_log_likelihood = _parse_train_log_likelihood(d.pop("train_log_likelihood", UNSET))


        fit_report = cls(
            converged=converged,
            fitted=fitted,
            iterations=iterations,
            settings=settings,
            sites=sites,
            test_samples=test_samples,
            train_samples=train_samples,
            uncovered_test=uncovered_test,
            uncovered_train=uncovered_train,
            unfittable=unfittable,
            from_program=from_program,
            kind=kind,
            reason=reason,
            test_log_likelihood=test_log_likelihood,
            train_log_likelihood=train_log_likelihood,
        )


        fit_report.additional_properties = d
        return fit_report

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
