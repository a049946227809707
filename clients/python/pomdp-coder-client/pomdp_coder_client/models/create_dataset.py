from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.observed_step import ObservedStep
  from ..models.record_request import RecordRequest
  from ..models.step import Step





T = TypeVar("T", bound="CreateDataset")



@_attrs_define
class CreateDataset:
    """ `POST /v1/datasets`.

        Attributes:
            domain (str):
            demos (bool | Unset): Start from the domain's ten demonstrations (their states left out in an
                observation-only dataset).
            episodes (list[list[ObservedStep | Step]] | Unset): Episodes, each a list of steps `{state, action, observation,
                reward, done, next_state}`;
                in an observation-only dataset `{action, observation, reward, done}`.
            name (None | str | Unset):
            observation_only (bool | None | Unset): The dataset holds what an agent saw, without states (default: false, or
                what `record`
                says). Its episodes are scored by their evidence and learned from jointly.
            record (None | RecordRequest | Unset):
     """

    domain: str
    demos: bool | Unset = UNSET
    episodes: list[list[ObservedStep | Step]] | Unset = UNSET
    name: None | str | Unset = UNSET
    observation_only: bool | None | Unset = UNSET
    record: None | RecordRequest | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.observed_step import ObservedStep # noqa: PLC0415
        from ..models.record_request import RecordRequest # noqa: PLC0415
        from ..models.step import Step # noqa: PLC0415
        domain = self.domain

        demos = self.demos

        episodes: list[list[dict[str, Any]]] | Unset = UNSET
        if not isinstance(self.episodes, Unset):
            episodes = []
            for episodes_item_data in self.episodes:
                episodes_item = []
                for episodes_item_item_data in episodes_item_data:
                    episodes_item_item: dict[str, Any]
                    if isinstance(episodes_item_item_data, Step):
                        episodes_item_item = episodes_item_item_data.to_dict()
                    else:
                        episodes_item_item = episodes_item_item_data.to_dict()

                    episodes_item.append(episodes_item_item)


                episodes.append(episodes_item)



        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name

        observation_only: bool | None | Unset
        if isinstance(self.observation_only, Unset):
            observation_only = UNSET
        else:
            observation_only = self.observation_only

        record: dict[str, Any] | None | Unset
        if isinstance(self.record, Unset):
            record = UNSET
        elif isinstance(self.record, RecordRequest):
            record = self.record.to_dict()
        else:
            record = self.record


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "domain": domain,
        })
        if demos is not UNSET:
            field_dict["demos"] = demos
        if episodes is not UNSET:
            field_dict["episodes"] = episodes
        if name is not UNSET:
            field_dict["name"] = name
        if observation_only is not UNSET:
            field_dict["observation_only"] = observation_only
        if record is not UNSET:
            field_dict["record"] = record

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.observed_step import ObservedStep # noqa: PLC0415
        from ..models.record_request import RecordRequest # noqa: PLC0415
        from ..models.step import Step # noqa: PLC0415
        d = dict(src_dict)
        domain = d.pop("domain")

        demos = d.pop("demos", UNSET)

        _episodes = d.pop("episodes", UNSET)
        episodes: list[list[ObservedStep | Step]] | Unset = UNSET
        if _episodes is not UNSET:
            episodes = []
            for episodes_item_data in _episodes:
                episodes_item = []
                _episodes_item = episodes_item_data
                for episodes_item_item_data in (_episodes_item):
                    def _parse_episodes_item_item(data: object) -> ObservedStep | Step:
                        try:
                            if not isinstance(data, dict):
                                raise TypeError()
                            componentsschemas_dataset_step_type_0 = Step.from_dict(data)



                            return componentsschemas_dataset_step_type_0
                        except (TypeError, ValueError, AttributeError, KeyError):
                            pass
                        if not isinstance(data, dict):
                            raise TypeError()
                        componentsschemas_dataset_step_type_1 = ObservedStep.from_dict(data)



                        return componentsschemas_dataset_step_type_1

                    episodes_item_item = _parse_episodes_item_item(episodes_item_item_data)

                    episodes_item.append(episodes_item_item)

                episodes.append(episodes_item)


        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))


        def _parse_observation_only(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        observation_only = _parse_observation_only(d.pop("observation_only", UNSET))


        def _parse_record(data: object) -> None | RecordRequest | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                record_type_0 = RecordRequest.from_dict(data)



                return record_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RecordRequest | Unset, data)

        record = _parse_record(d.pop("record", UNSET))


        create_dataset = cls(
            domain=domain,
            demos=demos,
            episodes=episodes,
            name=name,
            observation_only=observation_only,
            record=record,
        )

        return create_dataset

