from enum import StrEnum

class ModelKind(StrEnum):
    INITIAL = "initial"
    OBSERVATION = "observation"
    REWARD = "reward"
    TRANSITION = "transition"

    def __str__(self) -> str:
        return str(self.value)
