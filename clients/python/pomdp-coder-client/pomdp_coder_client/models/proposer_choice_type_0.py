from enum import StrEnum

class ProposerChoiceType0(StrEnum):
    OPENAI = "openai"

    def __str__(self) -> str:
        return str(self.value)
