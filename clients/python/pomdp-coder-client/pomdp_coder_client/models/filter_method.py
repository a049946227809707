from enum import StrEnum

class FilterMethod(StrEnum):
    NONE = "none"
    REJECTION = "rejection"
    WEIGHTED = "weighted"

    def __str__(self) -> str:
        return str(self.value)
