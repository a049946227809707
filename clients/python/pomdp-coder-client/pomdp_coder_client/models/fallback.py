from enum import StrEnum

class Fallback(StrEnum):
    RANDOM = "random"

    def __str__(self) -> str:
        return str(self.value)
