from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.observed_step import ObservedStep
  from ..models.step import Step





T = TypeVar("T", bound="AddEpisodes")



@_attrs_define
class AddEpisodes:
    """ `POST /v1/datasets/{id}/episodes`.

        Attributes:
            episodes (list[list[ObservedStep | Step]]): Steps of the dataset's kind: full, or without states in an
                observation-only dataset.
     """

    episodes: list[list[ObservedStep | Step]]





    def to_dict(self) -> dict[str, Any]:
        from ..models.observed_step import ObservedStep # noqa: PLC0415
        from ..models.step import Step # noqa: PLC0415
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




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "episodes": episodes,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.observed_step import ObservedStep # noqa: PLC0415
        from ..models.step import Step # noqa: PLC0415
        d = dict(src_dict)
        episodes = []
        _episodes = d.pop("episodes")
        for episodes_item_data in (_episodes):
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


        add_episodes = cls(
            episodes=episodes,
        )

        return add_episodes

