from enum import StrEnum

class PomcpPlannerKind(StrEnum):
    POMCP = "pomcp"

    def __str__(self) -> str:
        return str(self.value)
