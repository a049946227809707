from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.model_kind import ModelKind
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="SubmitProgram")



@_attrs_define
class SubmitProgram:
    """ `POST /v1/programs`.

        Attributes:
            domain (str):
            kind (ModelKind): A model kind, in JSON (the guest SDK's `ModelKind`).
            source (str): Rust source defining the kind's function (and any helpers).
            dataset (None | str | Unset): A dataset of the caller's for this domain (default: the domain's demonstrations).
            seed (int | None | Unset): The seed of sampled coverage (default 0).
     """

    domain: str
    kind: ModelKind
    source: str
    dataset: None | str | Unset = UNSET
    seed: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        kind = self.kind.value

        source = self.source

        dataset: None | str | Unset
        if isinstance(self.dataset, Unset):
            dataset = UNSET
        else:
            dataset = self.dataset

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "domain": domain,
            "kind": kind,
            "source": source,
        })
        if dataset is not UNSET:
            field_dict["dataset"] = dataset
        if seed is not UNSET:
            field_dict["seed"] = seed

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        kind = ModelKind(d.pop("kind"))




        source = d.pop("source")

        def _parse_dataset(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        dataset = _parse_dataset(d.pop("dataset", UNSET))


        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))


        submit_program = cls(
            domain=domain,
            kind=kind,
            source=source,
            dataset=dataset,
            seed=seed,
        )

        return submit_program

