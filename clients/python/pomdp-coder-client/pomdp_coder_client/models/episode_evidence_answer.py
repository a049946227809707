from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.split import Split
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.unexplained import Unexplained





T = TypeVar("T", bound="EpisodeEvidenceAnswer")



@_attrs_define
class EpisodeEvidenceAnswer:
    """ One episode's evidence.

        Attributes:
            dropped_mass (float): The belief mass the beam dropped (0 when the figure is exact).
            episode (int):
            predictive (list[float]): Each step's predictive probability of what was seen, given the past.
            split (Split): The half of the demonstrations a sample is in (the first half is the test split).
            first_unexplained (None | Unexplained | Unset):
            log_evidence (float | None | Unset): log p(o, r, done | a, models); null when a step is unexplained and there is
                no floor
                (the evidence is −∞).
            standard_error (float | None | Unset): Set when the episode was estimated by particles (some kind does not
                enumerate where it
                goes): the standard error of `log_evidence`. None: computed exactly (or bounded).
     """

    dropped_mass: float
    episode: int
    predictive: list[float]
    split: Split
    first_unexplained: None | Unexplained | Unset = UNSET
    log_evidence: float | None | Unset = UNSET
    standard_error: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.unexplained import Unexplained # noqa: PLC0415
        dropped_mass = self.dropped_mass

        episode = self.episode

        predictive = self.predictive



        split = self.split.value

        first_unexplained: dict[str, Any] | None | Unset
        if isinstance(self.first_unexplained, Unset):
            first_unexplained = UNSET
        elif isinstance(self.first_unexplained, Unexplained):
            first_unexplained = self.first_unexplained.to_dict()
        else:
            first_unexplained = self.first_unexplained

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


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "dropped_mass": dropped_mass,
            "episode": episode,
            "predictive": predictive,
            "split": split,
        })
        if first_unexplained is not UNSET:
            field_dict["first_unexplained"] = first_unexplained
        if log_evidence is not UNSET:
            field_dict["log_evidence"] = log_evidence
        if standard_error is not UNSET:
            field_dict["standard_error"] = standard_error

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.unexplained import Unexplained # noqa: PLC0415
        d = dict(src_dict)
        dropped_mass = d.pop("dropped_mass")

        episode = d.pop("episode")

        predictive = cast(list[float], d.pop("predictive"))


        split = Split(d.pop("split"))




        def _parse_first_unexplained(data: object) -> None | Unexplained | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                first_unexplained_type_0 = Unexplained.from_dict(data)



                return first_unexplained_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Unexplained | Unset, data)

        first_unexplained = _parse_first_unexplained(d.pop("first_unexplained", UNSET))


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


        episode_evidence_answer = cls(
            dropped_mass=dropped_mass,
            episode=episode,
            predictive=predictive,
            split=split,
            first_unexplained=first_unexplained,
            log_evidence=log_evidence,
            standard_error=standard_error,
        )


        episode_evidence_answer.additional_properties = d
        return episode_evidence_answer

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
