from enum import StrEnum

class PlannerKind(StrEnum):
    BELIEF_SEARCH = "belief_search"
    LOOKAHEAD = "lookahead"
    POMCP = "pomcp"

    def __str__(self) -> str:
        return str(self.value)
