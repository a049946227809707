from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.episode_evidence_answer import EpisodeEvidenceAnswer





T = TypeVar("T", bound="EvidenceAnswer")



@_attrs_define
class EvidenceAnswer:
    """ The evidence of a model set over a dataset, with the paper's train/test halves.

        Attributes:
            beam (int):
            dropped_mass (float):
            episodes (list[EpisodeEvidenceAnswer]):
            estimated_episodes (int): Episodes estimated by particles, and the particles each.
            exact (bool): No belief passed the beam and no episode was estimated: the figures are exact.
            mean_predictive (float): exp(log-evidence / steps): the geometric mean of the steps' predictive probabilities,
                in [0, 1].
            particles (int):
            seconds (float):
            steps (int):
            floor (float | None | Unset):
            log_evidence (float | None | Unset): Null when some step is unexplained and there is no floor.
            standard_error (float | None | Unset): Set when some episode was estimated by particles: the standard error of
                `log_evidence` (the episodes' combined).
            test_log_evidence (float | None | Unset):
            train_log_evidence (float | None | Unset):
     """

    beam: int
    dropped_mass: float
    episodes: list[EpisodeEvidenceAnswer]
    estimated_episodes: int
    exact: bool
    mean_predictive: float
    particles: int
    seconds: float
    steps: int
    floor: float | None | Unset = UNSET
    log_evidence: float | None | Unset = UNSET
    standard_error: float | None | Unset = UNSET
    test_log_evidence: float | None | Unset = UNSET
    train_log_evidence: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.episode_evidence_answer import EpisodeEvidenceAnswer # noqa: PLC0415
        beam = self.beam

        dropped_mass = self.dropped_mass

        episodes = []
        for episodes_item_data in self.episodes:
            episodes_item = episodes_item_data.to_dict()
            episodes.append(episodes_item)



        estimated_episodes = self.estimated_episodes

        exact = self.exact

        mean_predictive = self.mean_predictive

        particles = self.particles

        seconds = self.seconds

        steps = self.steps

        floor: float | None | Unset
        if isinstance(self.floor, Unset):
            floor = UNSET
        else:
            floor = self.floor

        log_evidence: float | None | Unset
        if isinstance(self.log_evidence, Unset):
            log_evidence = UNSET
        else:
            log_evidence = self.log_evidence

        standard_error: float | None | Unset
        if isinstance(self.standard_error, Unset):
            standard_error = UNSET
        else:
            standard_error = self.standard_error

        test_log_evidence: float | None | Unset
        if isinstance(self.test_log_evidence, Unset):
            test_log_evidence = UNSET
        else:
            test_log_evidence = self.test_log_evidence

        train_log_evidence: float | None | Unset
        if isinstance(self.train_log_evidence, Unset):
            train_log_evidence = UNSET
        else:
            train_log_evidence = self.train_log_evidence


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "beam": beam,
            "dropped_mass": dropped_mass,
            "episodes": episodes,
            "estimated_episodes": estimated_episodes,
            "exact": exact,
            "mean_predictive": mean_predictive,
            "particles": particles,
            "seconds": seconds,
            "steps": steps,
        })
        if floor is not UNSET:
            field_dict["floor"] = floor
        if log_evidence is not UNSET:
            field_dict["log_evidence"] = log_evidence
        if standard_error is not UNSET:
            field_dict["standard_error"] = standard_error
        if test_log_evidence is not UNSET:
            field_dict["test_log_evidence"] = test_log_evidence
        if train_log_evidence is not UNSET:
            field_dict["train_log_evidence"] = train_log_evidence

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.episode_evidence_answer import EpisodeEvidenceAnswer # noqa: PLC0415
        d = dict(src_dict)
        beam = d.pop("beam")

        dropped_mass = d.pop("dropped_mass")

        episodes = []
        _episodes = d.pop("episodes")
        for episodes_item_data in (_episodes):
            episodes_item = EpisodeEvidenceAnswer.from_dict(episodes_item_data)



            episodes.append(episodes_item)


        estimated_episodes = d.pop("estimated_episodes")

        exact = d.pop("exact")

        mean_predictive = d.pop("mean_predictive")

        particles = d.pop("particles")

        seconds = d.pop("seconds")

        steps = d.pop("steps")

        def _parse_floor(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        floor = _parse_floor(d.pop("floor", UNSET))


        def _parse_log_evidence(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        log_evidence = _parse_log_evidence(d.pop("log_evidence", UNSET))


        def _parse_standard_error(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        standard_error = _parse_standard_error(d.pop("standard_error", UNSET))


        def _parse_test_log_evidence(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        test_log_evidence = _parse_test_log_evidence(d.pop("test_log_evidence", UNSET))


        def _parse_train_log_evidence(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        train_log_evidence = _parse_train_log_evidence(d.pop("train_log_evidence", UNSET))


        evidence_answer = cls(
            beam=beam,
            dropped_mass=dropped_mass,
            episodes=episodes,
            estimated_episodes=estimated_episodes,
            exact=exact,
            mean_predictive=mean_predictive,
            particles=particles,
            seconds=seconds,
            steps=steps,
            floor=floor,
            log_evidence=log_evidence,
            standard_error=standard_error,
            test_log_evidence=test_log_evidence,
            train_log_evidence=train_log_evidence,
        )


        evidence_answer.additional_properties = d
        return evidence_answer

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
