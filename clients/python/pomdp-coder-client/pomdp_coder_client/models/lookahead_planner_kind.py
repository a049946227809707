from enum import StrEnum

class LookaheadPlannerKind(StrEnum):
    LOOKAHEAD = "lookahead"

    def __str__(self) -> str:
        return str(self.value)
