from enum import StrEnum

class RolloutPolicy(StrEnum):
    UNIFORM_RANDOM = "uniform_random"

    def __str__(self) -> str:
        return str(self.value)
