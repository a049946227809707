from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.proposer_choice_type_0 import ProposerChoiceType0
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.proposer_choice_type_1 import ProposerChoiceType1
  from ..models.proposer_choice_type_2 import ProposerChoiceType2





T = TypeVar("T", bound="ExperimentRequest")



@_attrs_define
class ExperimentRequest:
    """ What starts an experiment. JSON: `{"domains": ["tiger"], "methods": ["all"], "seeds": 5,
    "episodes": 10, "proposer": "openai"}`; everything but `domains` is optional (a replay,
    `{"proposer": {"replay": ID}}`, needs nothing else: it takes the replayed experiment's grid).

        Attributes:
            budget (int | None | Unset): M, the most refinements per kind in each learning run (default 25).
            demos (int | None | Unset): Demonstrations recorded of a domain whose folder has none (default 10, the paper's).
            domains (list[str] | Unset): Domain names (built in, or the caller's own); a replay: the replayed experiment's
                when
                empty.
            episodes (int | None | Unset): Episodes per seed (default 10; a replay: the replayed experiment's).
            expansions (int | None | Unset): The planner's budget of expansions (each domain's by default).
            jobs (int | None | Unset): Cells working on the CPU at once (default: the number of cores); a cell waiting on
                the
                LLM holds none.
            max_tokens (int | None | Unset): The most tokens (prompt and completion) the experiment's learning runs and
                direct-LLM
                cells may spend together; when the next request's estimate would pass it, the
                experiment stops in state `budget_exhausted` with everything done kept, and
                `POST /v1/experiments/{id}/resume` with a larger budget goes on.
            methods (list[str] | None | Unset): Method names, or `all` (every method each domain supports) or `llm-free`
                (those that ask
                no proposer). Default: `all` (a replay: the replayed experiment's).
            parallel (int | None | Unset): Candidates of a kind in flight at once in each learning run (default 1).
            particles (int | None | Unset): Particles for the belief and each planner expansion (each domain's by default).
            proposer (None | ProposerChoiceType0 | ProposerChoiceType1 | ProposerChoiceType2 | Unset):
            seeds (int | None | Unset): Learning seeds 0 to `seeds` − 1 (default 5; a replay: the replayed experiment's).
            smoothing (float | None | Unset): C, the Thompson smoothing constant (default 25).
     """

    budget: int | None | Unset = UNSET
    demos: int | None | Unset = UNSET
    domains: list[str] | Unset = UNSET
    episodes: int | None | Unset = UNSET
    expansions: int | None | Unset = UNSET
    jobs: int | None | Unset = UNSET
    max_tokens: int | None | Unset = UNSET
    methods: list[str] | None | Unset = UNSET
    parallel: int | None | Unset = UNSET
    particles: int | None | Unset = UNSET
    proposer: None | ProposerChoiceType0 | ProposerChoiceType1 | ProposerChoiceType2 | Unset = UNSET
    seeds: int | None | Unset = UNSET
    smoothing: float | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.proposer_choice_type_1 import ProposerChoiceType1 # noqa: PLC0415
        from ..models.proposer_choice_type_2 import ProposerChoiceType2 # noqa: PLC0415
        budget: int | None | Unset
        if isinstance(self.budget, Unset):
            budget = UNSET
        else:
            budget = self.budget

        demos: int | None | Unset
        if isinstance(self.demos, Unset):
            demos = UNSET
        else:
            demos = self.demos

        domains: list[str] | Unset = UNSET
        if not isinstance(self.domains, Unset):
            domains = self.domains



        episodes: int | None | Unset
        if isinstance(self.episodes, Unset):
            episodes = UNSET
        else:
            episodes = self.episodes

        expansions: int | None | Unset
        if isinstance(self.expansions, Unset):
            expansions = UNSET
        else:
            expansions = self.expansions

        jobs: int | None | Unset
        if isinstance(self.jobs, Unset):
            jobs = UNSET
        else:
            jobs = self.jobs

        max_tokens: int | None | Unset
        if isinstance(self.max_tokens, Unset):
            max_tokens = UNSET
        else:
            max_tokens = self.max_tokens

        methods: list[str] | None | Unset
        if isinstance(self.methods, Unset):
            methods = UNSET
        elif isinstance(self.methods, list):
            methods = self.methods


        else:
            methods = self.methods

        parallel: int | None | Unset
        if isinstance(self.parallel, Unset):
            parallel = UNSET
        else:
            parallel = self.parallel

        particles: int | None | Unset
        if isinstance(self.particles, Unset):
            particles = UNSET
        else:
            particles = self.particles

        proposer: dict[str, Any] | None | str | Unset
        if isinstance(self.proposer, Unset):
            proposer = UNSET
        elif isinstance(self.proposer, ProposerChoiceType0):
            proposer = self.proposer.value
        elif isinstance(self.proposer, ProposerChoiceType1):
            proposer = self.proposer.to_dict()
        elif isinstance(self.proposer, ProposerChoiceType2):
            proposer = self.proposer.to_dict()
        else:
            proposer = self.proposer

        seeds: int | None | Unset
        if isinstance(self.seeds, Unset):
            seeds = UNSET
        else:
            seeds = self.seeds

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
        if demos is not UNSET:
            field_dict["demos"] = demos
        if domains is not UNSET:
            field_dict["domains"] = domains
        if episodes is not UNSET:
            field_dict["episodes"] = episodes
        if expansions is not UNSET:
            field_dict["expansions"] = expansions
        if jobs is not UNSET:
            field_dict["jobs"] = jobs
        if max_tokens is not UNSET:
            field_dict["max_tokens"] = max_tokens
        if methods is not UNSET:
            field_dict["methods"] = methods
        if parallel is not UNSET:
            field_dict["parallel"] = parallel
        if particles is not UNSET:
            field_dict["particles"] = particles
        if proposer is not UNSET:
            field_dict["proposer"] = proposer
        if seeds is not UNSET:
            field_dict["seeds"] = seeds
        if smoothing is not UNSET:
            field_dict["smoothing"] = smoothing

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.proposer_choice_type_1 import ProposerChoiceType1 # noqa: PLC0415
        from ..models.proposer_choice_type_2 import ProposerChoiceType2 # noqa: PLC0415
        d = dict(src_dict)
        def _parse_budget(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        budget = _parse_budget(d.pop("budget", UNSET))


        def _parse_demos(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        demos = _parse_demos(d.pop("demos", UNSET))


        domains = cast(list[str], d.pop("domains", UNSET))


        def _parse_episodes(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        episodes = _parse_episodes(d.pop("episodes", UNSET))


        def _parse_expansions(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        expansions = _parse_expansions(d.pop("expansions", UNSET))


        def _parse_jobs(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        jobs = _parse_jobs(d.pop("jobs", UNSET))


        def _parse_max_tokens(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_tokens = _parse_max_tokens(d.pop("max_tokens", UNSET))


        def _parse_methods(data: object) -> list[str] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                methods_type_0 = cast(list[str], data)

                return methods_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[str] | None | Unset, data)

        methods = _parse_methods(d.pop("methods", UNSET))


        def _parse_parallel(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        parallel = _parse_parallel(d.pop("parallel", UNSET))


        def _parse_particles(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        particles = _parse_particles(d.pop("particles", UNSET))


        def _parse_proposer(data: object) -> None | ProposerChoiceType0 | ProposerChoiceType1 | ProposerChoiceType2 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                componentsschemas_proposer_choice_type_0 = ProposerChoiceType0(data)



                return componentsschemas_proposer_choice_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_proposer_choice_type_1 = ProposerChoiceType1.from_dict(data)



                return componentsschemas_proposer_choice_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_proposer_choice_type_2 = ProposerChoiceType2.from_dict(data)



                return componentsschemas_proposer_choice_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | ProposerChoiceType0 | ProposerChoiceType1 | ProposerChoiceType2 | Unset, data)

        proposer = _parse_proposer(d.pop("proposer", UNSET))


        def _parse_seeds(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seeds = _parse_seeds(d.pop("seeds", UNSET))


        def _parse_smoothing(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        smoothing = _parse_smoothing(d.pop("smoothing", UNSET))


        experiment_request = cls(
            budget=budget,
            demos=demos,
            domains=domains,
            episodes=episodes,
            expansions=expansions,
            jobs=jobs,
            max_tokens=max_tokens,
            methods=methods,
            parallel=parallel,
            particles=particles,
            proposer=proposer,
            seeds=seeds,
            smoothing=smoothing,
        )

        return experiment_request

