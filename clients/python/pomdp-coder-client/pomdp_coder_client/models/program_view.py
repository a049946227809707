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
  from ..models.coverage_answer import CoverageAnswer





T = TypeVar("T", bound="ProgramView")



@_attrs_define
class ProgramView:
    """ A submitted program: its build outcome and its coverage report. The list leaves out
    `source` (show the program for it).

        Attributes:
            created_at (str):
            domain (str):
            id (str):
            kind (ModelKind): A model kind, in JSON (the guest SDK's `ModelKind`).
            outcome (Outcome): What became of a program (or of a learning node): `ok`, or the failure that stopped it, at
                reading the LLM's reply, validating, compiling or running. The names are the stable ones the
                API, the command line and the store use.
            report (CoverageAnswer): A program's coverage of a dataset, or why it has none: what `pomdp-coder coverage
                --json`
                prints and `POST /v1/programs` stores as the program's `report`.
            dataset_id (None | str | Unset): The dataset it was scored on (null: the domain's demonstrations).
            source (None | str | Unset): The source (not in the list).
     """

    created_at: str
    domain: str
    id: str
    kind: ModelKind
    outcome: Outcome
    report: CoverageAnswer
    dataset_id: None | str | Unset = UNSET
    source: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.coverage_answer import CoverageAnswer # noqa: PLC0415
        created_at = self.created_at

        domain = self.domain

        id = self.id

        kind = self.kind.value

        outcome = self.outcome.value

        report = self.report.to_dict()

        dataset_id: None | str | Unset
        if isinstance(self.dataset_id, Unset):
            dataset_id = UNSET
        else:
            dataset_id = self.dataset_id

        source: None | str | Unset
        if isinstance(self.source, Unset):
            source = UNSET
        else:
            source = self.source


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "domain": domain,
            "id": id,
            "kind": kind,
            "outcome": outcome,
            "report": report,
        })
        if dataset_id is not UNSET:
            field_dict["dataset_id"] = dataset_id
        if source is not UNSET:
            field_dict["source"] = source

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.coverage_answer import CoverageAnswer # noqa: PLC0415
        d = dict(src_dict)
        created_at = d.pop("created_at")

        domain = d.pop("domain")

        id = d.pop("id")

        kind = ModelKind(d.pop("kind"))




        outcome = Outcome(d.pop("outcome"))




        report = CoverageAnswer.from_dict(d.pop("report"))




        def _parse_dataset_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        dataset_id = _parse_dataset_id(d.pop("dataset_id", UNSET))


        def _parse_source(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        source = _parse_source(d.pop("source", UNSET))


        program_view = cls(
            created_at=created_at,
            domain=domain,
            id=id,
            kind=kind,
            outcome=outcome,
            report=report,
            dataset_id=dataset_id,
            source=source,
        )


        program_view.additional_properties = d
        return program_view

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
