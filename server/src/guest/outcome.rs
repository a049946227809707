//! What became of a program or a learning node: [`Outcome`], `ok` or the failure that stopped
//! it, with the stable names the API, the command line and the store use. Every failure type of
//! the guest side (a reply's problem, a build's, a run's) names its outcome as one of these.

use serde::Serialize;

/// What became of a program (or of a learning node): `ok`, or the failure that stopped it, at
/// reading the LLM's reply, validating, compiling or running. The names are the stable ones the
/// API, the command line and the store use.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, serde::Deserialize, utoipa::ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Ok,
    /// The reply had no fenced code block.
    NoCode,
    /// The reply's code did not define the asked-for function.
    WrongFunction,
    /// The reply declined the task.
    Refusal,
    /// The source broke an allow-list rule before compiling.
    Rejected,
    /// rustc reported errors.
    CompileError,
    /// rustc was stopped by a limit.
    CompileLimit,
    OutOfFuel,
    TimedOut,
    Panicked,
    Trapped,
    OutOfMemory,
    BadOutput,
    BadInput,
    BadModule,
    Unsupported,
    /// Never stored: work stopped by its budget or its caller (see `guest::pool`).
    Interrupted,
}

impl Outcome {
    /// Every outcome, in the order above.
    pub const ALL: [Outcome; 17] = [
        Outcome::Ok,
        Outcome::NoCode,
        Outcome::WrongFunction,
        Outcome::Refusal,
        Outcome::Rejected,
        Outcome::CompileError,
        Outcome::CompileLimit,
        Outcome::OutOfFuel,
        Outcome::TimedOut,
        Outcome::Panicked,
        Outcome::Trapped,
        Outcome::OutOfMemory,
        Outcome::BadOutput,
        Outcome::BadInput,
        Outcome::BadModule,
        Outcome::Unsupported,
        Outcome::Interrupted,
    ];

    /// The stable name (`ok`, `compile_error`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Ok => "ok",
            Outcome::NoCode => "no_code",
            Outcome::WrongFunction => "wrong_function",
            Outcome::Refusal => "refusal",
            Outcome::Rejected => "rejected",
            Outcome::CompileError => "compile_error",
            Outcome::CompileLimit => "compile_limit",
            Outcome::OutOfFuel => "out_of_fuel",
            Outcome::TimedOut => "timed_out",
            Outcome::Panicked => "panicked",
            Outcome::Trapped => "trapped",
            Outcome::OutOfMemory => "out_of_memory",
            Outcome::BadOutput => "bad_output",
            Outcome::BadInput => "bad_input",
            Outcome::BadModule => "bad_module",
            Outcome::Unsupported => "unsupported",
            Outcome::Interrupted => "interrupted",
        }
    }

    /// The outcome of a stable name.
    pub fn parse(name: &str) -> Option<Outcome> {
        Outcome::ALL.into_iter().find(|o| o.name() == name)
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_outcome_reads_back_from_its_name_and_serializes_as_it() {
        for outcome in Outcome::ALL {
            assert_eq!(Outcome::parse(outcome.name()), Some(outcome));
            assert_eq!(serde_json::to_value(outcome).unwrap(), outcome.name());
        }
        assert_eq!(Outcome::parse("fine"), None);
    }
}
