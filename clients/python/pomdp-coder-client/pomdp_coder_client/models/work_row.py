from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.run_state import RunState
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="WorkRow")



@_attrs_define
class WorkRow:
    """ A work item as stored.

        Attributes:
            attempt (int): Claims so far (0: never claimed).
            deaths (int): Attempts whose lease ran out: the worker died or stalled.
            domain (str):
            id (str):
            methods (str): Comma-separated method names: the cells it plays (empty for a learning run).
            position (int):
            refused (int): Writes of superseded attempts refused.
            renewals (int): Heartbeats that renewed a lease.
            seed (int):
            state (RunState): The state of a job (a learning run, one kind's loop in it, an experiment).
            updated_at (str):
            error (None | str | Unset):
            experiment_id (None | str | Unset): The experiment whose cells it plays, or `None` for a learning run's item.
            lease_until (None | str | Unset): When the lease runs out, on the database's clock.
            run_id (None | str | Unset): The learning run it drives, or `None` for an experiment's cells.
            worker (None | str | Unset): Who holds the lease (or held it last).
     """

    attempt: int
    deaths: int
    domain: str
    id: str
    methods: str
    position: int
    refused: int
    renewals: int
    seed: int
    state: RunState
    updated_at: str
    error: None | str | Unset = UNSET
    experiment_id: None | str | Unset = UNSET
    lease_until: None | str | Unset = UNSET
    run_id: None | str | Unset = UNSET
    worker: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        attempt = self.attempt

        deaths = self.deaths

        domain = self.domain

        id = self.id

        methods = self.methods

        position = self.position

        refused = self.refused

        renewals = self.renewals

        seed = self.seed

        state = self.state.value

        updated_at = self.updated_at

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

        experiment_id: None | str | Unset
        if isinstance(self.experiment_id, Unset):
            experiment_id = UNSET
        else:
            experiment_id = self.experiment_id

        lease_until: None | str | Unset
        if isinstance(self.lease_until, Unset):
            lease_until = UNSET
        else:
            lease_until = self.lease_until

        run_id: None | str | Unset
        if isinstance(self.run_id, Unset):
            run_id = UNSET
        else:
            run_id = self.run_id

        worker: None | str | Unset
        if isinstance(self.worker, Unset):
            worker = UNSET
        else:
            worker = self.worker


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "attempt": attempt,
            "deaths": deaths,
            "domain": domain,
            "id": id,
            "methods": methods,
            "position": position,
            "refused": refused,
            "renewals": renewals,
            "seed": seed,
            "state": state,
            "updated_at": updated_at,
        })
        if error is not UNSET:
            field_dict["error"] = error
        if experiment_id is not UNSET:
            field_dict["experiment_id"] = experiment_id
        if lease_until is not UNSET:
            field_dict["lease_until"] = lease_until
        if run_id is not UNSET:
            field_dict["run_id"] = run_id
        if worker is not UNSET:
            field_dict["worker"] = worker

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        attempt = d.pop("attempt")

        deaths = d.pop("deaths")

        domain = d.pop("domain")

        id = d.pop("id")

        methods = d.pop("methods")

        position = d.pop("position")

        refused = d.pop("refused")

        renewals = d.pop("renewals")

        seed = d.pop("seed")

        state = RunState(d.pop("state"))




        updated_at = d.pop("updated_at")

        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))


        def _parse_experiment_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        experiment_id = _parse_experiment_id(d.pop("experiment_id", UNSET))


        def _parse_lease_until(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        lease_until = _parse_lease_until(d.pop("lease_until", UNSET))


        def _parse_run_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        run_id = _parse_run_id(d.pop("run_id", UNSET))


        def _parse_worker(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        worker = _parse_worker(d.pop("worker", UNSET))


        work_row = cls(
            attempt=attempt,
            deaths=deaths,
            domain=domain,
            id=id,
            methods=methods,
            position=position,
            refused=refused,
            renewals=renewals,
            seed=seed,
            state=state,
            updated_at=updated_at,
            error=error,
            experiment_id=experiment_id,
            lease_until=lease_until,
            run_id=run_id,
            worker=worker,
        )


        work_row.additional_properties = d
        return work_row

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
