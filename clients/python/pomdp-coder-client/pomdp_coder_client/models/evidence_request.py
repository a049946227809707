from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.evidence_request_episodes_item_item import EvidenceRequestEpisodesItemItem
  from ..models.evidence_request_kinds import EvidenceRequestKinds





T = TypeVar("T", bound="EvidenceRequest")



@_attrs_define
class EvidenceRequest:
    """ `POST /v1/programs/evidence`.

        Attributes:
            domain (str):
            episodes (list[list[EvidenceRequestEpisodesItemItem]]): The episodes seen: lists of steps `{action, observation,
                reward, done}` in the domain's
                JSON (a step's `state` and `next_state`, if there, are not read).
            beam (int | None | Unset): The most states a belief keeps (default 100000); past it the figures are lower
                bounds.
            floor (float | None | Unset): The probability an unexplained step counts, in (0, 1) (default: none, −∞).
            kinds (EvidenceRequestKinds | Unset): Sources of single kinds, in place of `source`'s: `{"observation": "fn
                observation_func…"}`.
            particles (int | None | Unset): Particles of the estimate made where a kind does not enumerate (default 1000, at
                most
                100000).
            source (None | str | Unset): Source defining the four model functions (default: the domain's oracle).
     """

    domain: str
    episodes: list[list[EvidenceRequestEpisodesItemItem]]
    beam: int | None | Unset = UNSET
    floor: float | None | Unset = UNSET
    kinds: EvidenceRequestKinds | Unset = UNSET
    particles: int | None | Unset = UNSET
    source: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.evidence_request_episodes_item_item import EvidenceRequestEpisodesItemItem # noqa: PLC0415
        from ..models.evidence_request_kinds import EvidenceRequestKinds # noqa: PLC0415
        domain = self.domain

        episodes = []
        for episodes_item_data in self.episodes:
            episodes_item = []
            for episodes_item_item_data in episodes_item_data:
                episodes_item_item = episodes_item_item_data.to_dict()
                episodes_item.append(episodes_item_item)


            episodes.append(episodes_item)



        beam: int | None | Unset
        if isinstance(self.beam, Unset):
            beam = UNSET
        else:
            beam = self.beam

        floor: float | None | Unset
        if isinstance(self.floor, Unset):
            floor = UNSET
        else:
            floor = self.floor

        kinds: dict[str, Any] | Unset = UNSET
        if not isinstance(self.kinds, Unset):
            kinds = self.kinds.to_dict()

        particles: int | None | Unset
        if isinstance(self.particles, Unset):
            particles = UNSET
        else:
            particles = self.particles

        source: None | str | Unset
        if isinstance(self.source, Unset):
            source = UNSET
        else:
            source = self.source


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "domain": domain,
            "episodes": episodes,
        })
        if beam is not UNSET:
            field_dict["beam"] = beam
        if floor is not UNSET:
            field_dict["floor"] = floor
        if kinds is not UNSET:
            field_dict["kinds"] = kinds
        if particles is not UNSET:
            field_dict["particles"] = particles
        if source is not UNSET:
            field_dict["source"] = source

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.evidence_request_episodes_item_item import EvidenceRequestEpisodesItemItem # noqa: PLC0415
        from ..models.evidence_request_kinds import EvidenceRequestKinds # noqa: PLC0415
        d = dict(src_dict)
        domain = d.pop("domain")

        episodes = []
        _episodes = d.pop("episodes")
        for episodes_item_data in (_episodes):
            episodes_item = []
            _episodes_item = episodes_item_data
            for episodes_item_item_data in (_episodes_item):
                episodes_item_item = EvidenceRequestEpisodesItemItem.from_dict(episodes_item_item_data)



                episodes_item.append(episodes_item_item)

            episodes.append(episodes_item)


        def _parse_beam(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        beam = _parse_beam(d.pop("beam", UNSET))


        def _parse_floor(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        floor = _parse_floor(d.pop("floor", UNSET))


        _kinds = d.pop("kinds", UNSET)
        kinds: EvidenceRequestKinds | Unset
        if isinstance(_kinds,  Unset):
            kinds = UNSET
        else:
            kinds = EvidenceRequestKinds.from_dict(_kinds)




        def _parse_particles(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        particles = _parse_particles(d.pop("particles", UNSET))


        def _parse_source(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        source = _parse_source(d.pop("source", UNSET))


        evidence_request = cls(
            domain=domain,
            episodes=episodes,
            beam=beam,
            floor=floor,
            kinds=kinds,
            particles=particles,
            source=source,
        )

        return evidence_request

