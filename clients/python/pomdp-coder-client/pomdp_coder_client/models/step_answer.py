from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.belief_summary import BeliefSummary
  from ..models.filter_report import FilterReport





T = TypeVar("T", bound="StepAnswer")



@_attrs_define
class StepAnswer:
    """ What a step answers.

        Attributes:
            belief (BeliefSummary): A belief, summarized.
            done (bool):
            ended (bool): Whether the session takes no more steps (done, or its step limit reached).
            filter_ (FilterReport): How the filter handled a step.
            observation (Any):
            step (int): The step's number (0 for the first).
            reward (float | None | Unset): The world's reward (null without a world unless the caller sent one).
     """

    belief: BeliefSummary
    done: bool
    ended: bool
    filter_: FilterReport
    observation: Any
    step: int
    reward: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.belief_summary import BeliefSummary # noqa: PLC0415
        from ..models.filter_report import FilterReport # noqa: PLC0415
        belief = self.belief.to_dict()

        done = self.done

        ended = self.ended

        filter_ = self.filter_.to_dict()

        observation = self.observation

        step = self.step

        reward: float | None | Unset
        if isinstance(self.reward, Unset):
            reward = UNSET
        else:
            reward = self.reward


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "belief": belief,
            "done": done,
            "ended": ended,
            "filter": filter_,
            "observation": observation,
            "step": step,
        })
        if reward is not UNSET:
            field_dict["reward"] = reward

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.belief_summary import BeliefSummary # noqa: PLC0415
        from ..models.filter_report import FilterReport # noqa: PLC0415
        d = dict(src_dict)
        belief = BeliefSummary.from_dict(d.pop("belief"))




        done = d.pop("done")

        ended = d.pop("ended")

        filter_ = FilterReport.from_dict(d.pop("filter"))




        observation = d.pop("observation")

        step = d.pop("step")

        def _parse_reward(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        reward = _parse_reward(d.pop("reward", UNSET))


        step_answer = cls(
            belief=belief,
            done=done,
            ended=ended,
            filter_=filter_,
            observation=observation,
            step=step,
            reward=reward,
        )


        step_answer.additional_properties = d
        return step_answer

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
