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
  from ..models.cell_status import CellStatus
  from ..models.domain_methods import DomainMethods
  from ..models.run_link import RunLink
  from ..models.work_row import WorkRow





T = TypeVar("T", bound="ExperimentStatus")



@_attrs_define
class ExperimentStatus:
    """ An experiment's state and progress.

        Attributes:
            cells (list[CellStatus]): Every cell (left empty in listings).
            cells_done (int):
            cells_total (int):
            command (str):
            created_at (str):
            episodes (int):
            episodes_done (int):
            episodes_total (int):
            grid (list[DomainMethods]):
            id (str):
            jobs (int):
            llm_calls (int):
            proposer (str): `openai`, `scripted`, `replay` or `none`.
            proposer_label (str): Who answered, as every output names it (e.g. `hand-written (scripted)`).
            runs (list[RunLink]): Every learning run made so far (left empty in listings).
            seeds (int):
            state (RunState): The state of a job (a learning run, one kind's loop in it, an experiment).
            tokens (int):
            updated_at (str):
            wall_seconds (float):
            work (list[WorkRow]): On a shared database, the work items its cells are claimed as: who holds each, its
                attempts, lease renewals, lapsed leases and refused writes (left empty in listings, and
                on SQLite, where one process drives the experiment).
            error (None | str | Unset):
     """

    cells: list[CellStatus]
    cells_done: int
    cells_total: int
    command: str
    created_at: str
    episodes: int
    episodes_done: int
    episodes_total: int
    grid: list[DomainMethods]
    id: str
    jobs: int
    llm_calls: int
    proposer: str
    proposer_label: str
    runs: list[RunLink]
    seeds: int
    state: RunState
    tokens: int
    updated_at: str
    wall_seconds: float
    work: list[WorkRow]
    error: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.cell_status import CellStatus # noqa: PLC0415
        from ..models.domain_methods import DomainMethods # noqa: PLC0415
        from ..models.run_link import RunLink # noqa: PLC0415
        from ..models.work_row import WorkRow # noqa: PLC0415
        cells = []
        for cells_item_data in self.cells:
            cells_item = cells_item_data.to_dict()
            cells.append(cells_item)



        cells_done = self.cells_done

        cells_total = self.cells_total

        command = self.command

        created_at = self.created_at

        episodes = self.episodes

        episodes_done = self.episodes_done

        episodes_total = self.episodes_total

        grid = []
        for grid_item_data in self.grid:
            grid_item = grid_item_data.to_dict()
            grid.append(grid_item)



        id = self.id

        jobs = self.jobs

        llm_calls = self.llm_calls

        proposer = self.proposer

        proposer_label = self.proposer_label

        runs = []
        for runs_item_data in self.runs:
            runs_item = runs_item_data.to_dict()
            runs.append(runs_item)



        seeds = self.seeds

        state = self.state.value

        tokens = self.tokens

        updated_at = self.updated_at

        wall_seconds = self.wall_seconds

        work = []
        for work_item_data in self.work:
            work_item = work_item_data.to_dict()
            work.append(work_item)



        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "cells": cells,
            "cells_done": cells_done,
            "cells_total": cells_total,
            "command": command,
            "created_at": created_at,
            "episodes": episodes,
            "episodes_done": episodes_done,
            "episodes_total": episodes_total,
            "grid": grid,
            "id": id,
            "jobs": jobs,
            "llm_calls": llm_calls,
            "proposer": proposer,
            "proposer_label": proposer_label,
            "runs": runs,
            "seeds": seeds,
            "state": state,
            "tokens": tokens,
            "updated_at": updated_at,
            "wall_seconds": wall_seconds,
            "work": work,
        })
        if error is not UNSET:
            field_dict["error"] = error

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cell_status import CellStatus # noqa: PLC0415
        from ..models.domain_methods import DomainMethods # noqa: PLC0415
        from ..models.run_link import RunLink # noqa: PLC0415
        from ..models.work_row import WorkRow # noqa: PLC0415
        d = dict(src_dict)
        cells = []
        _cells = d.pop("cells")
        for cells_item_data in (_cells):
            cells_item = CellStatus.from_dict(cells_item_data)



            cells.append(cells_item)


        cells_done = d.pop("cells_done")

        cells_total = d.pop("cells_total")

        command = d.pop("command")

        created_at = d.pop("created_at")

        episodes = d.pop("episodes")

        episodes_done = d.pop("episodes_done")

        episodes_total = d.pop("episodes_total")

        grid = []
        _grid = d.pop("grid")
        for grid_item_data in (_grid):
            grid_item = DomainMethods.from_dict(grid_item_data)



            grid.append(grid_item)


        id = d.pop("id")

        jobs = d.pop("jobs")

        llm_calls = d.pop("llm_calls")

        proposer = d.pop("proposer")

        proposer_label = d.pop("proposer_label")

        runs = []
        _runs = d.pop("runs")
        for runs_item_data in (_runs):
            runs_item = RunLink.from_dict(runs_item_data)



            runs.append(runs_item)


        seeds = d.pop("seeds")

        state = RunState(d.pop("state"))




        tokens = d.pop("tokens")

        updated_at = d.pop("updated_at")

        wall_seconds = d.pop("wall_seconds")

        work = []
        _work = d.pop("work")
        for work_item_data in (_work):
            work_item = WorkRow.from_dict(work_item_data)



            work.append(work_item)


        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))


        experiment_status = cls(
            cells=cells,
            cells_done=cells_done,
            cells_total=cells_total,
            command=command,
            created_at=created_at,
            episodes=episodes,
            episodes_done=episodes_done,
            episodes_total=episodes_total,
            grid=grid,
            id=id,
            jobs=jobs,
            llm_calls=llm_calls,
            proposer=proposer,
            proposer_label=proposer_label,
            runs=runs,
            seeds=seeds,
            state=state,
            tokens=tokens,
            updated_at=updated_at,
            wall_seconds=wall_seconds,
            work=work,
            error=error,
        )


        experiment_status.additional_properties = d
        return experiment_status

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
