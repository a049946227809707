from enum import StrEnum

class DistributionMethod(StrEnum):
    ENUMERATION = "enumeration"
    SAMPLING = "sampling"

    def __str__(self) -> str:
        return str(self.value)
