from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.run_state import RunState
from typing import cast

if TYPE_CHECKING:
  from ..models.coverage_stat import CoverageStat
  from ..models.domain_methods import DomainMethods
  from ..models.episode_time import EpisodeTime
  from ..models.learning_time import LearningTime
  from ..models.node_stat import NodeStat
  from ..models.normalizer import Normalizer
  from ..models.result_row import ResultRow
  from ..models.results_document_model_sets import ResultsDocumentModelSets
  from ..models.summary_row import SummaryRow
  from ..models.table_stat import TableStat





T = TypeVar("T", bound="ResultsDocument")



@_attrs_define
class ResultsDocument:
    """ Everything an experiment produced, as data.

        Attributes:
            coverage (list[CoverageStat]):
            episode_time (list[EpisodeTime]):
            episodes (list[ResultRow]): One row per finished episode, in (domain, method, seed, episode) order.
            episodes_per_seed (int):
            experiment_id (str):
            grid (list[DomainMethods]):
            learning_time (list[LearningTime]):
            model_sets (ResultsDocumentModelSets): Model set digest → the stored model sets with those programs.
            nodes (list[NodeStat]):
            normalizers (list[Normalizer]):
            proposer (str): `openai`, `scripted`, `replay` or `none`.
            proposer_label (str): Who answered the prompts, e.g. `hand-written (scripted)`.
            seeds (int):
            state (RunState): The state of a job (a learning run, one kind's loop in it, an experiment).
            summary (list[SummaryRow]):
            tables (list[TableStat]): The tabular baseline's tables, evaluated natively.
     """

    coverage: list[CoverageStat]
    episode_time: list[EpisodeTime]
    episodes: list[ResultRow]
    episodes_per_seed: int
    experiment_id: str
    grid: list[DomainMethods]
    learning_time: list[LearningTime]
    model_sets: ResultsDocumentModelSets
    nodes: list[NodeStat]
    normalizers: list[Normalizer]
    proposer: str
    proposer_label: str
    seeds: int
    state: RunState
    summary: list[SummaryRow]
    tables: list[TableStat]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.coverage_stat import CoverageStat # noqa: PLC0415
        from ..models.domain_methods import DomainMethods # noqa: PLC0415
        from ..models.episode_time import EpisodeTime # noqa: PLC0415
        from ..models.learning_time import LearningTime # noqa: PLC0415
        from ..models.node_stat import NodeStat # noqa: PLC0415
        from ..models.normalizer import Normalizer # noqa: PLC0415
        from ..models.result_row import ResultRow # noqa: PLC0415
        from ..models.results_document_model_sets import ResultsDocumentModelSets # noqa: PLC0415
        from ..models.summary_row import SummaryRow # noqa: PLC0415
        from ..models.table_stat import TableStat # noqa: PLC0415
        coverage = []
        for coverage_item_data in self.coverage:
            coverage_item = coverage_item_data.to_dict()
            coverage.append(coverage_item)



        episode_time = []
        for episode_time_item_data in self.episode_time:
            episode_time_item = episode_time_item_data.to_dict()
            episode_time.append(episode_time_item)



        episodes = []
        for episodes_item_data in self.episodes:
            episodes_item = episodes_item_data.to_dict()
            episodes.append(episodes_item)



        episodes_per_seed = self.episodes_per_seed

        experiment_id = self.experiment_id

        grid = []
        for grid_item_data in self.grid:
            grid_item = grid_item_data.to_dict()
            grid.append(grid_item)



        learning_time = []
        for learning_time_item_data in self.learning_time:
            learning_time_item = learning_time_item_data.to_dict()
            learning_time.append(learning_time_item)



        model_sets = self.model_sets.to_dict()

        nodes = []
        for nodes_item_data in self.nodes:
            nodes_item = nodes_item_data.to_dict()
            nodes.append(nodes_item)



        normalizers = []
        for normalizers_item_data in self.normalizers:
            normalizers_item = normalizers_item_data.to_dict()
            normalizers.append(normalizers_item)



        proposer = self.proposer

        proposer_label = self.proposer_label

        seeds = self.seeds

        state = self.state.value

        summary = []
        for summary_item_data in self.summary:
            summary_item = summary_item_data.to_dict()
            summary.append(summary_item)



        tables = []
        for tables_item_data in self.tables:
            tables_item = tables_item_data.to_dict()
            tables.append(tables_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "coverage": coverage,
            "episode_time": episode_time,
            "episodes": episodes,
            "episodes_per_seed": episodes_per_seed,
            "experiment_id": experiment_id,
            "grid": grid,
            "learning_time": learning_time,
            "model_sets": model_sets,
            "nodes": nodes,
            "normalizers": normalizers,
            "proposer": proposer,
            "proposer_label": proposer_label,
            "seeds": seeds,
            "state": state,
            "summary": summary,
            "tables": tables,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.coverage_stat import CoverageStat # noqa: PLC0415
        from ..models.domain_methods import DomainMethods # noqa: PLC0415
        from ..models.episode_time import EpisodeTime # noqa: PLC0415
        from ..models.learning_time import LearningTime # noqa: PLC0415
        from ..models.node_stat import NodeStat # noqa: PLC0415
        from ..models.normalizer import Normalizer # noqa: PLC0415
        from ..models.result_row import ResultRow # noqa: PLC0415
        from ..models.results_document_model_sets import ResultsDocumentModelSets # noqa: PLC0415
        from ..models.summary_row import SummaryRow # noqa: PLC0415
        from ..models.table_stat import TableStat # noqa: PLC0415
        d = dict(src_dict)
        coverage = []
        _coverage = d.pop("coverage")
        for coverage_item_data in (_coverage):
            coverage_item = CoverageStat.from_dict(coverage_item_data)



            coverage.append(coverage_item)


        episode_time = []
        _episode_time = d.pop("episode_time")
        for episode_time_item_data in (_episode_time):
            episode_time_item = EpisodeTime.from_dict(episode_time_item_data)



            episode_time.append(episode_time_item)


        episodes = []
        _episodes = d.pop("episodes")
        for episodes_item_data in (_episodes):
            episodes_item = ResultRow.from_dict(episodes_item_data)



            episodes.append(episodes_item)


        episodes_per_seed = d.pop("episodes_per_seed")

        experiment_id = d.pop("experiment_id")

        grid = []
        _grid = d.pop("grid")
        for grid_item_data in (_grid):
            grid_item = DomainMethods.from_dict(grid_item_data)



            grid.append(grid_item)


        learning_time = []
        _learning_time = d.pop("learning_time")
        for learning_time_item_data in (_learning_time):
            learning_time_item = LearningTime.from_dict(learning_time_item_data)



            learning_time.append(learning_time_item)


        model_sets = ResultsDocumentModelSets.from_dict(d.pop("model_sets"))




        nodes = []
        _nodes = d.pop("nodes")
        for nodes_item_data in (_nodes):
            nodes_item = NodeStat.from_dict(nodes_item_data)



            nodes.append(nodes_item)


        normalizers = []
        _normalizers = d.pop("normalizers")
        for normalizers_item_data in (_normalizers):
            normalizers_item = Normalizer.from_dict(normalizers_item_data)



            normalizers.append(normalizers_item)


        proposer = d.pop("proposer")

        proposer_label = d.pop("proposer_label")

        seeds = d.pop("seeds")

        state = RunState(d.pop("state"))




        summary = []
        _summary = d.pop("summary")
        for summary_item_data in (_summary):
            summary_item = SummaryRow.from_dict(summary_item_data)



            summary.append(summary_item)


        tables = []
        _tables = d.pop("tables")
        for tables_item_data in (_tables):
            tables_item = TableStat.from_dict(tables_item_data)



            tables.append(tables_item)


        results_document = cls(
            coverage=coverage,
            episode_time=episode_time,
            episodes=episodes,
            episodes_per_seed=episodes_per_seed,
            experiment_id=experiment_id,
            grid=grid,
            learning_time=learning_time,
            model_sets=model_sets,
            nodes=nodes,
            normalizers=normalizers,
            proposer=proposer,
            proposer_label=proposer_label,
            seeds=seeds,
            state=state,
            summary=summary,
            tables=tables,
        )


        results_document.additional_properties = d
        return results_document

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
