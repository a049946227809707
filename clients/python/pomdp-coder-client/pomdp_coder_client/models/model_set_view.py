from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.model_set_view_programs import ModelSetViewPrograms





T = TypeVar("T", bound="ModelSetView")



@_attrs_define
class ModelSetView:
    """ A model set: a program per kind (a kind it lacks is the domain's oracle's when a session
    plans with it). The list leaves out the programs' `source`.

        Attributes:
            created_at (str):
            domain (str):
            id (str):
            programs (ModelSetViewPrograms): Kind → its program.
            run_id (None | str | Unset): The run that learned it (null when assembled from programs).
     """

    created_at: str
    domain: str
    id: str
    programs: ModelSetViewPrograms
    run_id: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.model_set_view_programs import ModelSetViewPrograms # noqa: PLC0415
        created_at = self.created_at

        domain = self.domain

        id = self.id

        programs = self.programs.to_dict()

        run_id: None | str | Unset
        if isinstance(self.run_id, Unset):
            run_id = UNSET
        else:
            run_id = self.run_id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "domain": domain,
            "id": id,
            "programs": programs,
        })
        if run_id is not UNSET:
            field_dict["run_id"] = run_id

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.model_set_view_programs import ModelSetViewPrograms # noqa: PLC0415
        d = dict(src_dict)
        created_at = d.pop("created_at")

        domain = d.pop("domain")

        id = d.pop("id")

        programs = ModelSetViewPrograms.from_dict(d.pop("programs"))




        def _parse_run_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        run_id = _parse_run_id(d.pop("run_id", UNSET))


        model_set_view = cls(
            created_at=created_at,
            domain=domain,
            id=id,
            programs=programs,
            run_id=run_id,
        )


        model_set_view.additional_properties = d
        return model_set_view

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
