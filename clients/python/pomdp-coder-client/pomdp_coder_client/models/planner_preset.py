from enum import StrEnum

class PlannerPreset(StrEnum):
    DOMAIN = "domain"
    PAPER = "paper"

    def __str__(self) -> str:
        return str(self.value)
