from enum import StrEnum

class DrawMethod(StrEnum):
    BERNOULLI = "bernoulli"
    CATEGORICAL = "categorical"

    def __str__(self) -> str:
        return str(self.value)
