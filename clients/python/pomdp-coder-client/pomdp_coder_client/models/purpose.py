from enum import StrEnum

class Purpose(StrEnum):
    FIX = "fix"
    INITIAL = "initial"
    REASK = "reask"
    REFINE = "refine"

    def __str__(self) -> str:
        return str(self.value)
