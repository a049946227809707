from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.exchange_view import ExchangeView





T = TypeVar("T", bound="ExchangeList")



@_attrs_define
class ExchangeList:
    """ `GET /v1/learning-runs/{id}/exchanges`.

        Attributes:
            exchanges (list[ExchangeView]): By kind, node and attempt.
     """

    exchanges: list[ExchangeView]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.exchange_view import ExchangeView # noqa: PLC0415
        exchanges = []
        for exchanges_item_data in self.exchanges:
            exchanges_item = exchanges_item_data.to_dict()
            exchanges.append(exchanges_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "exchanges": exchanges,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.exchange_view import ExchangeView # noqa: PLC0415
        d = dict(src_dict)
        exchanges = []
        _exchanges = d.pop("exchanges")
        for exchanges_item_data in (_exchanges):
            exchanges_item = ExchangeView.from_dict(exchanges_item_data)



            exchanges.append(exchanges_item)


        exchange_list = cls(
            exchanges=exchanges,
        )


        exchange_list.additional_properties = d
        return exchange_list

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
