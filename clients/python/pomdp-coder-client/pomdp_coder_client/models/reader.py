from enum import StrEnum

class Reader(StrEnum):
    BASELINE_LAST_BLOCK = "baseline_last_block"
    CURRENT = "current"

    def __str__(self) -> str:
        return str(self.value)
