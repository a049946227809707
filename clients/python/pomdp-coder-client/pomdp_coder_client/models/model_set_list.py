from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.model_set_view import ModelSetView





T = TypeVar("T", bound="ModelSetList")



@_attrs_define
class ModelSetList:
    """ `GET /v1/model-sets`.

        Attributes:
            model_sets (list[ModelSetView]): Newest first, without the programs' sources.
     """

    model_sets: list[ModelSetView]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.model_set_view import ModelSetView # noqa: PLC0415
        model_sets = []
        for model_sets_item_data in self.model_sets:
            model_sets_item = model_sets_item_data.to_dict()
            model_sets.append(model_sets_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "model_sets": model_sets,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.model_set_view import ModelSetView # noqa: PLC0415
        d = dict(src_dict)
        model_sets = []
        _model_sets = d.pop("model_sets")
        for model_sets_item_data in (_model_sets):
            model_sets_item = ModelSetView.from_dict(model_sets_item_data)



            model_sets.append(model_sets_item)


        model_set_list = cls(
            model_sets=model_sets,
        )


        model_set_list.additional_properties = d
        return model_set_list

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
