from enum import StrEnum

class ChangeAction(StrEnum):
    DROPPED = "dropped"
    IGNORED = "ignored"
    REWROTE = "rewrote"

    def __str__(self) -> str:
        return str(self.value)
