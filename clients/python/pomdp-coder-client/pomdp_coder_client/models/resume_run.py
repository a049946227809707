from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="ResumeRun")



@_attrs_define
class ResumeRun:
    """ `POST /v1/learning-runs/{id}/resume`.

        Attributes:
            max_tokens (int | None | Unset): The run's new token budget (it must exceed what the run has spent); the run's
                own when
                absent.
     """

    max_tokens: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        max_tokens: int | None | Unset
        if isinstance(self.max_tokens, Unset):
            max_tokens = UNSET
        else:
            max_tokens = self.max_tokens


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if max_tokens is not UNSET:
            field_dict["max_tokens"] = max_tokens

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        def _parse_max_tokens(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_tokens = _parse_max_tokens(d.pop("max_tokens", UNSET))


        resume_run = cls(
            max_tokens=max_tokens,
        )

        return resume_run

