from enum import StrEnum

class PlannerKind(StrEnum):
    BELIEF_SEARCH = "belief_search"
    POMCP = "pomcp"

    def __str__(self) -> str:
        return str(self.value)
