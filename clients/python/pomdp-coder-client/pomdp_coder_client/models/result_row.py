from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.method import Method
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.result_row_initial_state import ResultRowInitialState





T = TypeVar("T", bound="ResultRow")



@_attrs_define
class ResultRow:
    """ One finished episode.

        Attributes:
            discounted_return (float):
            domain (str):
            episode (int):
            initial_state (ResultRowInitialState): The world's first state.
            llm_calls (int): The LLM exchanges this episode cost: its own (direct-llm), or those of the learning run
                that made its model set, counted on the first episode that used it.
            method (Method): The methods of the paper's comparison, by the names used everywhere they appear.
            model_set (str): What it acted with: `oracle`, `uniform-prior`, `random`, `behavior-cloning`, `direct-llm`,
                or a learned model set named by the digest of its programs (`sha256:…`).
            random_actions (int): Actions taken at random: every action of `random`, unseen histories of behavior cloning,
                unparsable direct-LLM answers, steps after a planner's belief emptied.
            return_ (float):
            seed (int):
            steps (int):
            success (bool):
            tokens (int):
            world_seed (int): The world it played: the same for every method at (domain, seed, episode).
            failure (None | str | Unset): Why the episode ended early: a learned model that failed while running (return 0).
            normalized_return (float | None | Unset): The discounted return divided by the oracle's mean on the domain's
                worlds (null while the
                oracle has no positive mean).
     """

    discounted_return: float
    domain: str
    episode: int
    initial_state: ResultRowInitialState
    llm_calls: int
    method: Method
    model_set: str
    random_actions: int
    return_: float
    seed: int
    steps: int
    success: bool
    tokens: int
    world_seed: int
    failure: None | str | Unset = UNSET
    normalized_return: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.result_row_initial_state import ResultRowInitialState # noqa: PLC0415
        discounted_return = self.discounted_return

        domain = self.domain

        episode = self.episode

        initial_state = self.initial_state.to_dict()

        llm_calls = self.llm_calls

        method = self.method.value

        model_set = self.model_set

        random_actions = self.random_actions

        return_ = self.return_

        seed = self.seed

        steps = self.steps

        success = self.success

        tokens = self.tokens

        world_seed = self.world_seed

        failure: None | str | Unset
        if isinstance(self.failure, Unset):
            failure = UNSET
        else:
            failure = self.failure

        normalized_return: float | None | Unset
        if isinstance(self.normalized_return, Unset):
            normalized_return = UNSET
        else:
            normalized_return = self.normalized_return


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "discounted_return": discounted_return,
            "domain": domain,
            "episode": episode,
            "initial_state": initial_state,
            "llm_calls": llm_calls,
            "method": method,
            "model_set": model_set,
            "random_actions": random_actions,
            "return": return_,
            "seed": seed,
            "steps": steps,
            "success": success,
            "tokens": tokens,
            "world_seed": world_seed,
        })
        if failure is not UNSET:
            field_dict["failure"] = failure
        if normalized_return is not UNSET:
            field_dict["normalized_return"] = normalized_return

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.result_row_initial_state import ResultRowInitialState # noqa: PLC0415
        d = dict(src_dict)
        discounted_return = d.pop("discounted_return")

        domain = d.pop("domain")

        episode = d.pop("episode")

        initial_state = ResultRowInitialState.from_dict(d.pop("initial_state"))




        llm_calls = d.pop("llm_calls")

        method = Method(d.pop("method"))




        model_set = d.pop("model_set")

        random_actions = d.pop("random_actions")

        return_ = d.pop("return")

        seed = d.pop("seed")

        steps = d.pop("steps")

        success = d.pop("success")

        tokens = d.pop("tokens")

        world_seed = d.pop("world_seed")

        def _parse_failure(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        failure = _parse_failure(d.pop("failure", UNSET))


        def _parse_normalized_return(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        normalized_return = _parse_normalized_return(d.pop("normalized_return", UNSET))


        result_row = cls(
            discounted_return=discounted_return,
            domain=domain,
            episode=episode,
            initial_state=initial_state,
            llm_calls=llm_calls,
            method=method,
            model_set=model_set,
            random_actions=random_actions,
            return_=return_,
            seed=seed,
            steps=steps,
            success=success,
            tokens=tokens,
            world_seed=world_seed,
            failure=failure,
            normalized_return=normalized_return,
        )


        result_row.additional_properties = d
        return result_row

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
