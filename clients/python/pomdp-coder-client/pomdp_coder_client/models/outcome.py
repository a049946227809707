from enum import StrEnum

class Outcome(StrEnum):
    BAD_INPUT = "bad_input"
    BAD_MODULE = "bad_module"
    BAD_OUTPUT = "bad_output"
    COMPILE_ERROR = "compile_error"
    COMPILE_LIMIT = "compile_limit"
    INTERRUPTED = "interrupted"
    NO_CODE = "no_code"
    OK = "ok"
    OUT_OF_FUEL = "out_of_fuel"
    OUT_OF_MEMORY = "out_of_memory"
    PANICKED = "panicked"
    REFUSAL = "refusal"
    REJECTED = "rejected"
    TIMED_OUT = "timed_out"
    TRAPPED = "trapped"
    UNSUPPORTED = "unsupported"
    WRONG_FUNCTION = "wrong_function"

    def __str__(self) -> str:
        return str(self.value)
