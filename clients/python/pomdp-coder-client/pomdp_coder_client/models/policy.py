from enum import StrEnum

class Policy(StrEnum):
    EXPERT = "expert"
    PLANNER = "planner"
    RANDOM = "random"

    def __str__(self) -> str:
        return str(self.value)
