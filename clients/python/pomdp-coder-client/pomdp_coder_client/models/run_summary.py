from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.run_state import RunState
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.run_settings import RunSettings
  from ..models.run_summary_kinds import RunSummaryKinds
  from ..models.token_usage import TokenUsage





T = TypeVar("T", bound="RunSummary")



@_attrs_define
class RunSummary:
    """ A learning run as the API and the command line show it (the list and the show alike): what
    `drive` returns and `status` answers.

        Attributes:
            created_at (str):
            dataset_id (str):
            domain (str):
            episodes (int): The dataset's first `episodes` episodes, fixed when the run was created.
            id (str):
            kinds (RunSummaryKinds): Kind (or `all`, a joint run's one tree) → its loop's progress.
            proposer (str): `openai`, `tabular`, `scripted` or `replay`.
            proposer_label (str): Who proposed, in words (a scripted proposer says "hand-written (scripted)").
            settings (RunSettings): A run's settings as stored (`learning_runs.settings`).
            state (RunState): The state of a job (a learning run, one kind's loop in it, an experiment).
            updated_at (str):
            usage (TokenUsage): Tokens spent, and what they cost.
            error (None | str | Unset):
            model_set_id (None | str | Unset): Each kind's best program, once the run succeeded.
     """

    created_at: str
    dataset_id: str
    domain: str
    episodes: int
    id: str
    kinds: RunSummaryKinds
    proposer: str
    proposer_label: str
    settings: RunSettings
    state: RunState
    updated_at: str
    usage: TokenUsage
    error: None | str | Unset = UNSET
    model_set_id: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.run_settings import RunSettings # noqa: PLC0415
        from ..models.run_summary_kinds import RunSummaryKinds # noqa: PLC0415
        from ..models.token_usage import TokenUsage # noqa: PLC0415
        created_at = self.created_at

        dataset_id = self.dataset_id

        domain = self.domain

        episodes = self.episodes

        id = self.id

        kinds = self.kinds.to_dict()

        proposer = self.proposer

        proposer_label = self.proposer_label

        settings = self.settings.to_dict()

        state = self.state.value

        updated_at = self.updated_at

        usage = self.usage.to_dict()

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

        model_set_id: None | str | Unset
        if isinstance(self.model_set_id, Unset):
            model_set_id = UNSET
        else:
            model_set_id = self.model_set_id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "dataset_id": dataset_id,
            "domain": domain,
            "episodes": episodes,
            "id": id,
            "kinds": kinds,
            "proposer": proposer,
            "proposer_label": proposer_label,
            "settings": settings,
            "state": state,
            "updated_at": updated_at,
            "usage": usage,
        })
        if error is not UNSET:
            field_dict["error"] = error
        if model_set_id is not UNSET:
            field_dict["model_set_id"] = model_set_id

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.run_settings import RunSettings # noqa: PLC0415
        from ..models.run_summary_kinds import RunSummaryKinds # noqa: PLC0415
        from ..models.token_usage import TokenUsage # noqa: PLC0415
        d = dict(src_dict)
        created_at = d.pop("created_at")

        dataset_id = d.pop("dataset_id")

        domain = d.pop("domain")

        episodes = d.pop("episodes")

        id = d.pop("id")

        kinds = RunSummaryKinds.from_dict(d.pop("kinds"))




        proposer = d.pop("proposer")

        proposer_label = d.pop("proposer_label")

        settings = RunSettings.from_dict(d.pop("settings"))




        state = RunState(d.pop("state"))




        updated_at = d.pop("updated_at")

        usage = TokenUsage.from_dict(d.pop("usage"))




        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))


        def _parse_model_set_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        model_set_id = _parse_model_set_id(d.pop("model_set_id", UNSET))


        run_summary = cls(
            created_at=created_at,
            dataset_id=dataset_id,
            domain=domain,
            episodes=episodes,
            id=id,
            kinds=kinds,
            proposer=proposer,
            proposer_label=proposer_label,
            settings=settings,
            state=state,
            updated_at=updated_at,
            usage=usage,
            error=error,
            model_set_id=model_set_id,
        )


        run_summary.additional_properties = d
        return run_summary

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
