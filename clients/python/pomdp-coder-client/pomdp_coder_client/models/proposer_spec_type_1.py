from enum import StrEnum

class ProposerSpecType1(StrEnum):
    TABULAR = "tabular"

    def __str__(self) -> str:
        return str(self.value)
