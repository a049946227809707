from enum import StrEnum

class BeliefSearchPlannerKind(StrEnum):
    BELIEF_SEARCH = "belief_search"

    def __str__(self) -> str:
        return str(self.value)
