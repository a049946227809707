from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.model_kind import ModelKind
from ..models.proposer_spec_type_0 import ProposerSpecType0
from ..models.proposer_spec_type_1 import ProposerSpecType1
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.proposer_spec_type_2 import ProposerSpecType2
  from ..models.proposer_spec_type_3 import ProposerSpecType3
  from ..models.run_recording import RunRecording





T = TypeVar("T", bound="RunRequest")



@_attrs_define
class RunRequest:
    """ What starts a run. JSON:
    `{"dataset_id": "…", "kinds": ["observation"], "proposer": "openai", "budget": 25,
      "smoothing": 25.0, "seed": 0, "continue_from": null}`; everything but `dataset_id` is
    optional (a replay needs no dataset: it takes the replayed run's data, kinds, budget,
    smoothing and seed; a continuation defaults to the continued run's dataset and kinds).

        Attributes:
            budget (int | None | Unset): M, the most refinements per kind (default 25).
            continue_from (None | str | Unset): Online learning: an earlier run of the same user and domain whose trees this
                run starts
                from, every node re-scored on this run's data (typically the same dataset with more
                episodes). A kind whose best carried node still covers everything is not refined.
            dataset_id (None | str | Unset):
            fit (bool | None | Unset): Fit every candidate that compiles before it is scored: its probabilities set to the
                training data's maximum-likelihood values by EM over its enumerated choice paths (the
                node keeps the fitted source and the fit's record; the refinement prompt shows the fitted
                values beside the LLM's). Off by default, so the paper's method stays the paper's. On an
                observation-only dataset a candidate is fitted to the episodes' evidence (Baum–Welch over
                their exact beliefs). A continuation keeps the continued run's.
            floor (float | None | Unset): On an observation-only dataset: the probability a step the candidate cannot
                explain
                counts, in (0, 1) (default: none, so such a step makes the candidate's reward 0). A
                floor gives a candidate that is deterministic and wrong at one step partial credit.
            given (None | str | Unset): On an observation-only dataset: where the kinds the run does not learn come from, a
                model set of yours (its id) or `oracle` (the domain's). Each kind named in `kinds` (the
                domain's by default) then has its own tree, a candidate scored by the evidence of the
                model set it makes with the given kinds. Without it such a dataset's four kinds are
                learned jointly.
            kinds (list[ModelKind] | None | Unset): The kinds to learn; the domain's own list when absent.
            max_tokens (int | None | Unset): The most tokens (prompt and completion, every kind together) the run may spend.
                When the
                next request's estimate would pass it, the run stops in state `budget_exhausted`, with
                everything done kept; `POST /v1/learning-runs/{id}/resume` with a larger budget goes on.
            parallel (int | None | Unset): Candidates of a kind in flight at once (default 1, the paper's sequential loop;
                at most
                64): each chosen by Thompson sampling with the ones in flight accounted for, parents
                drawn without replacement within a batch. On a replay it is the replayed run's unless
                given.
            proposer (ProposerSpecType0 | ProposerSpecType1 | ProposerSpecType2 | ProposerSpecType3 | Unset): Who proposes
                the programs of a run, as a request names it.
                JSON: `"openai"`, `"tabular"`, `{"scripted": "<script text>"}`, `{"replay": "<run id>"}`.
            record (None | RunRecording | Unset):
            seed (int | None | Unset):
            smoothing (float | None | Unset): C, the Thompson smoothing constant (default 25).
     """

    budget: int | None | Unset = UNSET
    continue_from: None | str | Unset = UNSET
    dataset_id: None | str | Unset = UNSET
    fit: bool | None | Unset = UNSET
    floor: float | None | Unset = UNSET
    given: None | str | Unset = UNSET
    kinds: list[ModelKind] | None | Unset = UNSET
    max_tokens: int | None | Unset = UNSET
    parallel: int | None | Unset = UNSET
    proposer: ProposerSpecType0 | ProposerSpecType1 | ProposerSpecType2 | ProposerSpecType3 | Unset = UNSET
    record: None | RunRecording | Unset = UNSET
    seed: int | None | Unset = UNSET
    smoothing: float | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.proposer_spec_type_2 import ProposerSpecType2 # noqa: PLC0415
        from ..models.proposer_spec_type_3 import ProposerSpecType3 # noqa: PLC0415
        from ..models.run_recording import RunRecording # noqa: PLC0415
        budget: int | None | Unset
        if isinstance(self.budget, Unset):
            budget = UNSET
        else:
            budget = self.budget

        continue_from: None | str | Unset
        if isinstance(self.continue_from, Unset):
            continue_from = UNSET
        else:
            continue_from = self.continue_from

        dataset_id: None | str | Unset
        if isinstance(self.dataset_id, Unset):
            dataset_id = UNSET
        else:
            dataset_id = self.dataset_id

        fit: bool | None | Unset
        if isinstance(self.fit, Unset):
            fit = UNSET
        else:
            fit = self.fit

        floor: float | None | Unset
        if isinstance(self.floor, Unset):
            floor = UNSET
        else:
            floor = self.floor

        given: None | str | Unset
        if isinstance(self.given, Unset):
            given = UNSET
        else:
            given = self.given

        kinds: list[str] | None | Unset
        if isinstance(self.kinds, Unset):
            kinds = UNSET
        elif isinstance(self.kinds, list):
            kinds = []
            for kinds_type_0_item_data in self.kinds:
                kinds_type_0_item = kinds_type_0_item_data.value
                kinds.append(kinds_type_0_item)


        else:
            kinds = self.kinds

        max_tokens: int | None | Unset
        if isinstance(self.max_tokens, Unset):
            max_tokens = UNSET
        else:
            max_tokens = self.max_tokens

        parallel: int | None | Unset
        if isinstance(self.parallel, Unset):
            parallel = UNSET
        else:
            parallel = self.parallel

        proposer: dict[str, Any] | str | Unset
        if isinstance(self.proposer, Unset):
            proposer = UNSET
        elif isinstance(self.proposer, ProposerSpecType0):
            proposer = self.proposer.value
        elif isinstance(self.proposer, ProposerSpecType1):
            proposer = self.proposer.value
        elif isinstance(self.proposer, ProposerSpecType2):
            proposer = self.proposer.to_dict()
        else:
            proposer = self.proposer.to_dict()


        record: dict[str, Any] | None | Unset
        if isinstance(self.record, Unset):
            record = UNSET
        elif isinstance(self.record, RunRecording):
            record = self.record.to_dict()
        else:
            record = self.record

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed

        smoothing: float | None | Unset
        if isinstance(self.smoothing, Unset):
            smoothing = UNSET
        else:
            smoothing = self.smoothing


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if budget is not UNSET:
            field_dict["budget"] = budget
        if continue_from is not UNSET:
            field_dict["continue_from"] = continue_from
        if dataset_id is not UNSET:
            field_dict["dataset_id"] = dataset_id
        if fit is not UNSET:
            field_dict["fit"] = fit
        if floor is not UNSET:
            field_dict["floor"] = floor
        if given is not UNSET:
            field_dict["given"] = given
        if kinds is not UNSET:
            field_dict["kinds"] = kinds
        if max_tokens is not UNSET:
            field_dict["max_tokens"] = max_tokens
        if parallel is not UNSET:
            field_dict["parallel"] = parallel
        if proposer is not UNSET:
            field_dict["proposer"] = proposer
        if record is not UNSET:
            field_dict["record"] = record
        if seed is not UNSET:
            field_dict["seed"] = seed
        if smoothing is not UNSET:
            field_dict["smoothing"] = smoothing

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.proposer_spec_type_2 import ProposerSpecType2 # noqa: PLC0415
        from ..models.proposer_spec_type_3 import ProposerSpecType3 # noqa: PLC0415
        from ..models.run_recording import RunRecording # noqa: PLC0415
        d = dict(src_dict)
        def _parse_budget(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        budget = _parse_budget(d.pop("budget", UNSET))


        def _parse_continue_from(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        continue_from = _parse_continue_from(d.pop("continue_from", UNSET))


        def _parse_dataset_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        dataset_id = _parse_dataset_id(d.pop("dataset_id", UNSET))


        def _parse_fit(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        fit = _parse_fit(d.pop("fit", UNSET))


        def _parse_floor(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        floor = _parse_floor(d.pop("floor", UNSET))


        def _parse_given(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        given = _parse_given(d.pop("given", UNSET))


        def _parse_kinds(data: object) -> list[ModelKind] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                kinds_type_0 = []
                _kinds_type_0 = data
                for kinds_type_0_item_data in (_kinds_type_0):
                    kinds_type_0_item = ModelKind(kinds_type_0_item_data)



                    kinds_type_0.append(kinds_type_0_item)

                return kinds_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[ModelKind] | None | Unset, data)

        kinds = _parse_kinds(d.pop("kinds", UNSET))


        def _parse_max_tokens(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_tokens = _parse_max_tokens(d.pop("max_tokens", UNSET))


        def _parse_parallel(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        parallel = _parse_parallel(d.pop("parallel", UNSET))


        def _parse_proposer(data: object) -> ProposerSpecType0 | ProposerSpecType1 | ProposerSpecType2 | ProposerSpecType3 | Unset:
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                componentsschemas_proposer_spec_type_0 = ProposerSpecType0(data)



                return componentsschemas_proposer_spec_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, str):
                    raise TypeError()
                componentsschemas_proposer_spec_type_1 = ProposerSpecType1(data)



                return componentsschemas_proposer_spec_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_proposer_spec_type_2 = ProposerSpecType2.from_dict(data)



                return componentsschemas_proposer_spec_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_proposer_spec_type_3 = ProposerSpecType3.from_dict(data)



            return componentsschemas_proposer_spec_type_3

        proposer = _parse_proposer(d.pop("proposer", UNSET))


        def _parse_record(data: object) -> None | RunRecording | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                record_type_0 = RunRecording.from_dict(data)



                return record_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RunRecording | Unset, data)

        record = _parse_record(d.pop("record", UNSET))


        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))


        def _parse_smoothing(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        smoothing = _parse_smoothing(d.pop("smoothing", UNSET))


        run_request = cls(
            budget=budget,
            continue_from=continue_from,
            dataset_id=dataset_id,
            fit=fit,
            floor=floor,
            given=given,
            kinds=kinds,
            max_tokens=max_tokens,
            parallel=parallel,
            proposer=proposer,
            record=record,
            seed=seed,
            smoothing=smoothing,
        )

        return run_request

