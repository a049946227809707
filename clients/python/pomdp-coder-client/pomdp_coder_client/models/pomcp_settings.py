from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.rollout_policy import RolloutPolicy
from ..types import UNSET, Unset






T = TypeVar("T", bound="PomcpSettings")



@_attrs_define
class PomcpSettings:
    """ POMCP's settings. A missing field takes the default.

        Attributes:
            depth (int | Unset): Steps simulated from the root, in the tree and the rollout together. Default: 50.
            discount (float | Unset): γ. Default: 0.98.
            exploration (float | Unset): c, UCB1's exploration constant (in units of return). Default: 1.0.
            rollout (RolloutPolicy | Unset): How actions are chosen below the tree.
            simulations (int | Unset): Simulations per call. Default: 1000.
     """

    depth: int | Unset = 50
    discount: float | Unset = 0.98
    exploration: float | Unset = 1.0
    rollout: RolloutPolicy | Unset = UNSET
    simulations: int | Unset = 1000
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        depth = self.depth

        discount = self.discount

        exploration = self.exploration

        rollout: str | Unset = UNSET
        if not isinstance(self.rollout, Unset):
            rollout = self.rollout.value


        simulations = self.simulations


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
        })
        if depth is not UNSET:
            field_dict["depth"] = depth
        if discount is not UNSET:
            field_dict["discount"] = discount
        if exploration is not UNSET:
            field_dict["exploration"] = exploration
        if rollout is not UNSET:
            field_dict["rollout"] = rollout
        if simulations is not UNSET:
            field_dict["simulations"] = simulations

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        depth = d.pop("depth", UNSET)

        discount = d.pop("discount", UNSET)

        exploration = d.pop("exploration", UNSET)

        _rollout = d.pop("rollout", UNSET)
        rollout: RolloutPolicy | Unset
        if isinstance(_rollout,  Unset):
            rollout = UNSET
        else:
            rollout = RolloutPolicy(_rollout)




        simulations = d.pop("simulations", UNSET)

        pomcp_settings = cls(
            depth=depth,
            discount=discount,
            exploration=exploration,
            rollout=rollout,
            simulations=simulations,
        )


        pomcp_settings.additional_properties = d
        return pomcp_settings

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
