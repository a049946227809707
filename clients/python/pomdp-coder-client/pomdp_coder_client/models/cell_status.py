from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.cell_state import CellState
from ..models.method import Method
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="CellStatus")



@_attrs_define
class CellStatus:
    """ One cell's progress.

        Attributes:
            domain (str):
            episodes (int):
            episodes_done (int):
            method (Method): The methods of the paper's comparison, by the names used everywhere they appear.
            seed (int):
            state (CellState): Where one cell (domain, method, seed) of an experiment is.
            error (None | str | Unset):
     """

    domain: str
    episodes: int
    episodes_done: int
    method: Method
    seed: int
    state: CellState
    error: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        domain = self.domain

        episodes = self.episodes

        episodes_done = self.episodes_done

        method = self.method.value

        seed = self.seed

        state = self.state.value

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "domain": domain,
            "episodes": episodes,
            "episodes_done": episodes_done,
            "method": method,
            "seed": seed,
            "state": state,
        })
        if error is not UNSET:
            field_dict["error"] = error

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        domain = d.pop("domain")

        episodes = d.pop("episodes")

        episodes_done = d.pop("episodes_done")

        method = Method(d.pop("method"))




        seed = d.pop("seed")

        state = CellState(d.pop("state"))




        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))


        cell_status = cls(
            domain=domain,
            episodes=episodes,
            episodes_done=episodes_done,
            method=method,
            seed=seed,
            state=state,
            error=error,
        )


        cell_status.additional_properties = d
        return cell_status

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
