from enum import StrEnum

class Method(StrEnum):
    BEHAVIOR_CLONING = "behavior-cloning"
    DIRECT_LLM = "direct-llm"
    ORACLE = "oracle"
    OURS = "ours"
    OURS_FITTED = "ours-fitted"
    OURS_OBSERVATIONS = "ours-observations"
    OURS_OFFLINE = "ours-offline"
    OURS_ONLINE = "ours-online"
    RANDOM = "random"
    TABULAR = "tabular"
    UNIFORM_PRIOR = "uniform-prior"

    def __str__(self) -> str:
        return str(self.value)
