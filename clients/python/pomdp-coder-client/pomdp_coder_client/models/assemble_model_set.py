from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.assemble_model_set_programs import AssembleModelSetPrograms





T = TypeVar("T", bound="AssembleModelSet")



@_attrs_define
class AssembleModelSet:
    """ `POST /v1/model-sets`: a model set from submitted programs, one per kind (a kind left out is
    the domain's oracle's when a session uses the set).

        Attributes:
            domain (str):
            programs (AssembleModelSetPrograms): Kind → the id of one of the caller's programs of that kind (outcome `ok`).
     """

    domain: str
    programs: AssembleModelSetPrograms





    def to_dict(self) -> dict[str, Any]:
        from ..models.assemble_model_set_programs import AssembleModelSetPrograms # noqa: PLC0415
        domain = self.domain

        programs = self.programs.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "domain": domain,
            "programs": programs,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.assemble_model_set_programs import AssembleModelSetPrograms # noqa: PLC0415
        d = dict(src_dict)
        domain = d.pop("domain")

        programs = AssembleModelSetPrograms.from_dict(d.pop("programs"))




        assemble_model_set = cls(
            domain=domain,
            programs=programs,
        )

        return assemble_model_set

