from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.purpose import Purpose
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.change import Change
  from ..models.message import Message





T = TypeVar("T", bound="ExchangeView")



@_attrs_define
class ExchangeView:
    """ One exchange with the proposer: the prompt sent and the reply (or failure).

        Attributes:
            attempt (int): Its number among the node's exchanges.
            created_at (str):
            kind (str):
            latency_ms (int):
            model (str):
            prompt (list[Message]): The chat messages sent.
            proposer (str):
            purpose (Purpose): Why a prompt is asked.
            reading (list[Change]): What reading the reply changed (empty until it is read, and for failures).
            sequence (int): The node it is for.
            completion_tokens (int | None | Unset):
            error (None | str | Unset): Why the proposer failed.
            prompt_tokens (int | None | Unset):
            response (None | str | Unset): The reply (null when the proposer failed).
     """

    attempt: int
    created_at: str
    kind: str
    latency_ms: int
    model: str
    prompt: list[Message]
    proposer: str
    purpose: Purpose
    reading: list[Change]
    sequence: int
    completion_tokens: int | None | Unset = UNSET
    error: None | str | Unset = UNSET
    prompt_tokens: int | None | Unset = UNSET
    response: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.change import Change # noqa: PLC0415
        from ..models.message import Message # noqa: PLC0415
        attempt = self.attempt

        created_at = self.created_at

        kind = self.kind

        latency_ms = self.latency_ms

        model = self.model

        prompt = []
        for prompt_item_data in self.prompt:
            prompt_item = prompt_item_data.to_dict()
            prompt.append(prompt_item)



        proposer = self.proposer

        purpose = self.purpose.value

        reading = []
        for reading_item_data in self.reading:
            reading_item = reading_item_data.to_dict()
            reading.append(reading_item)



        sequence = self.sequence

        completion_tokens: int | None | Unset
        if isinstance(self.completion_tokens, Unset):
            completion_tokens = UNSET
        else:
            completion_tokens = self.completion_tokens

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

        prompt_tokens: int | None | Unset
        if isinstance(self.prompt_tokens, Unset):
            prompt_tokens = UNSET
        else:
            prompt_tokens = self.prompt_tokens

        response: None | str | Unset
        if isinstance(self.response, Unset):
            response = UNSET
        else:
            response = self.response


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "attempt": attempt,
            "created_at": created_at,
            "kind": kind,
            "latency_ms": latency_ms,
            "model": model,
            "prompt": prompt,
            "proposer": proposer,
            "purpose": purpose,
            "reading": reading,
            "sequence": sequence,
        })
        if completion_tokens is not UNSET:
            field_dict["completion_tokens"] = completion_tokens
        if error is not UNSET:
            field_dict["error"] = error
        if prompt_tokens is not UNSET:
            field_dict["prompt_tokens"] = prompt_tokens
        if response is not UNSET:
            field_dict["response"] = response

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.change import Change # noqa: PLC0415
        from ..models.message import Message # noqa: PLC0415
        d = dict(src_dict)
        attempt = d.pop("attempt")

        created_at = d.pop("created_at")

        kind = d.pop("kind")

        latency_ms = d.pop("latency_ms")

        model = d.pop("model")

        prompt = []
        _prompt = d.pop("prompt")
        for prompt_item_data in (_prompt):
            prompt_item = Message.from_dict(prompt_item_data)



            prompt.append(prompt_item)


        proposer = d.pop("proposer")

        purpose = Purpose(d.pop("purpose"))




        reading = []
        _reading = d.pop("reading")
        for reading_item_data in (_reading):
            reading_item = Change.from_dict(reading_item_data)



            reading.append(reading_item)


        sequence = d.pop("sequence")

        def _parse_completion_tokens(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        completion_tokens = _parse_completion_tokens(d.pop("completion_tokens", UNSET))


        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))


        def _parse_prompt_tokens(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        prompt_tokens = _parse_prompt_tokens(d.pop("prompt_tokens", UNSET))


        def _parse_response(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        response = _parse_response(d.pop("response", UNSET))


        exchange_view = cls(
            attempt=attempt,
            created_at=created_at,
            kind=kind,
            latency_ms=latency_ms,
            model=model,
            prompt=prompt,
            proposer=proposer,
            purpose=purpose,
            reading=reading,
            sequence=sequence,
            completion_tokens=completion_tokens,
            error=error,
            prompt_tokens=prompt_tokens,
            response=response,
        )


        exchange_view.additional_properties = d
        return exchange_view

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
