from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.proposer_spec_type_0 import ProposerSpecType0
from ..models.proposer_spec_type_1 import ProposerSpecType1
from ..models.reader import Reader
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.proposer_spec_type_2 import ProposerSpecType2
  from ..models.proposer_spec_type_3 import ProposerSpecType3





T = TypeVar("T", bound="RunSettings")



@_attrs_define
class RunSettings:
    """ A run's settings as stored (`learning_runs.settings`).

        Attributes:
            budget (int):
            proposer (ProposerSpecType0 | ProposerSpecType1 | ProposerSpecType2 | ProposerSpecType3): Who proposes the
                programs of a run, as a request names it.
                JSON: `"openai"`, `"tabular"`, `{"scripted": "<script text>"}`, `{"replay": "<run id>"}`.
            seed (int):
            smoothing (float):
            continue_from (None | str | Unset): The run whose trees this one starts from.
            fit (bool | Unset): Candidates are fitted before they are scored (see `RunRequest::fit`).
            floor (float | None | Unset): The evidence floor of a run on an observation-only dataset (see
                `RunRequest::floor`).
            given (None | str | Unset): Where the kinds a run on an observation-only dataset does not learn come from (see
                `RunRequest::given`).
            joint (bool | Unset): The run learns from an observation-only dataset: one joint tree (`all`) whose
                candidates hold the four functions, scored by their evidence.
            max_tokens (int | None | Unset): The run's token budget (see `RunRequest::max_tokens`).
            parallel (int | Unset): Candidates of a kind in flight at once (see `RunRequest::parallel`).
            reading (Reader | Unset): Which reading a learning run uses.
            refines (bool | Unset): Whether nodes are refined after the first working one (not for the tabular baseline,
                nor for a replay of it).
     """

    budget: int
    proposer: ProposerSpecType0 | ProposerSpecType1 | ProposerSpecType2 | ProposerSpecType3
    seed: int
    smoothing: float
    continue_from: None | str | Unset = UNSET
    fit: bool | Unset = UNSET
    floor: float | None | Unset = UNSET
    given: None | str | Unset = UNSET
    joint: bool | Unset = UNSET
    max_tokens: int | None | Unset = UNSET
    parallel: int | Unset = UNSET
    reading: Reader | Unset = UNSET
    refines: bool | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.proposer_spec_type_2 import ProposerSpecType2 # noqa: PLC0415
        from ..models.proposer_spec_type_3 import ProposerSpecType3 # noqa: PLC0415
        budget = self.budget

        proposer: dict[str, Any] | str
        if isinstance(self.proposer, ProposerSpecType0):
            proposer = self.proposer.value
        elif isinstance(self.proposer, ProposerSpecType1):
            proposer = self.proposer.value
        elif isinstance(self.proposer, ProposerSpecType2):
            proposer = self.proposer.to_dict()
        else:
            proposer = self.proposer.to_dict()


        seed = self.seed

        smoothing = self.smoothing

        continue_from: None | str | Unset
        if isinstance(self.continue_from, Unset):
            continue_from = UNSET
        else:
            continue_from = self.continue_from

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

        joint = self.joint

        max_tokens: int | None | Unset
        if isinstance(self.max_tokens, Unset):
            max_tokens = UNSET
        else:
            max_tokens = self.max_tokens

        parallel = self.parallel

        reading: str | Unset = UNSET
        if not isinstance(self.reading, Unset):
            reading = self.reading.value


        refines = self.refines


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "budget": budget,
            "proposer": proposer,
            "seed": seed,
            "smoothing": smoothing,
        })
        if continue_from is not UNSET:
            field_dict["continue_from"] = continue_from
        if fit is not UNSET:
            field_dict["fit"] = fit
        if floor is not UNSET:
            field_dict["floor"] = floor
        if given is not UNSET:
            field_dict["given"] = given
        if joint is not UNSET:
            field_dict["joint"] = joint
        if max_tokens is not UNSET:
            field_dict["max_tokens"] = max_tokens
        if parallel is not UNSET:
            field_dict["parallel"] = parallel
        if reading is not UNSET:
            field_dict["reading"] = reading
        if refines is not UNSET:
            field_dict["refines"] = refines

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.proposer_spec_type_2 import ProposerSpecType2 # noqa: PLC0415
        from ..models.proposer_spec_type_3 import ProposerSpecType3 # noqa: PLC0415
        d = dict(src_dict)
        budget = d.pop("budget")

        def _parse_proposer(data: object) -> ProposerSpecType0 | ProposerSpecType1 | ProposerSpecType2 | ProposerSpecType3:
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

        proposer = _parse_proposer(d.pop("proposer"))


        seed = d.pop("seed")

        smoothing = d.pop("smoothing")

        def _parse_continue_from(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        continue_from = _parse_continue_from(d.pop("continue_from", UNSET))


        fit = d.pop("fit", UNSET)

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


        joint = d.pop("joint", UNSET)

        def _parse_max_tokens(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_tokens = _parse_max_tokens(d.pop("max_tokens", UNSET))


        parallel = d.pop("parallel", UNSET)

        _reading = d.pop("reading", UNSET)
        reading: Reader | Unset
        if isinstance(_reading,  Unset):
            reading = UNSET
        else:
            reading = Reader(_reading)




        refines = d.pop("refines", UNSET)

        run_settings = cls(
            budget=budget,
            proposer=proposer,
            seed=seed,
            smoothing=smoothing,
            continue_from=continue_from,
            fit=fit,
            floor=floor,
            given=given,
            joint=joint,
            max_tokens=max_tokens,
            parallel=parallel,
            reading=reading,
            refines=refines,
        )


        run_settings.additional_properties = d
        return run_settings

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
