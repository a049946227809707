from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="RegisterDomain")



@_attrs_define
class RegisterDomain:
    """ `POST /v1/domains`: a domain of the caller's own, in the built-in domains' folder layout.

        Attributes:
            api (str): `api.rs`: the `State`, `Action` and `Observation` types and `empty_state()`.
            domain_toml (str): The text of `domain.toml`; its `name` names the domain.
            expert (None | str | Unset): `expert.rs` (optional): the domain's own demonstrator,
                `fn expert_func(state: &State, step: usize, rng: &mut Rng) -> Action`; without it,
                demonstrations are recorded by the domain's planner acting on the true state.
            oracle (None | str | Unset): `oracle.rs` (optional): a program defining all four model functions, the ground
                truth
                that simulated worlds and the `oracle` model set run.
     """

    api: str
    domain_toml: str
    expert: None | str | Unset = UNSET
    oracle: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        api = self.api

        domain_toml = self.domain_toml

        expert: None | str | Unset
        if isinstance(self.expert, Unset):
            expert = UNSET
        else:
            expert = self.expert

        oracle: None | str | Unset
        if isinstance(self.oracle, Unset):
            oracle = UNSET
        else:
            oracle = self.oracle


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "api": api,
            "domain_toml": domain_toml,
        })
        if expert is not UNSET:
            field_dict["expert"] = expert
        if oracle is not UNSET:
            field_dict["oracle"] = oracle

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        api = d.pop("api")

        domain_toml = d.pop("domain_toml")

        def _parse_expert(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        expert = _parse_expert(d.pop("expert", UNSET))


        def _parse_oracle(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        oracle = _parse_oracle(d.pop("oracle", UNSET))


        register_domain = cls(
            api=api,
            domain_toml=domain_toml,
            expert=expert,
            oracle=oracle,
        )

        return register_domain

