//! The four model kinds of a POMDP model program and what each one conditions on.
//!
//! A *condition* is the input of a model function and an *outcome* its result. Their wire
//! encodings are the concatenation of the canonical encodings of their parts, in this order:
//!
//! | kind        | function           | condition                        | outcome          |
//! |-------------|--------------------|----------------------------------|------------------|
//! | initial     | `initial_func`     | nothing (the domain's empty state) | `State`        |
//! | transition  | `transition_func`  | `State`, `Action`                | `State`          |
//! | observation | `observation_func` | next `State`, `Action`           | `Observation`    |
//! | reward      | `reward_func`      | `State`, `Action`, next `State`  | `(f64, bool)`    |

use serde::{Deserialize, Serialize};

/// One of the four model functions a program can define.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    Initial,
    Transition,
    Observation,
    Reward,
}

impl ModelKind {
    /// All kinds, in the order of their operation codes.
    pub const ALL: [ModelKind; 4] = [
        ModelKind::Initial,
        ModelKind::Transition,
        ModelKind::Observation,
        ModelKind::Reward,
    ];

    /// The lowercase name used on the command line, in JSON and in the database.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Initial => "initial",
            ModelKind::Transition => "transition",
            ModelKind::Observation => "observation",
            ModelKind::Reward => "reward",
        }
    }

    /// The name of the function a program defines for this kind.
    pub fn function_name(self) -> &'static str {
        match self {
            ModelKind::Initial => "initial_func",
            ModelKind::Transition => "transition_func",
            ModelKind::Observation => "observation_func",
            ModelKind::Reward => "reward_func",
        }
    }

    /// The signature the function must have, as shown to the LLM and in rejections.
    pub fn signature(self) -> &'static str {
        match self {
            ModelKind::Initial => "fn initial_func(empty_state: &State, rng: &mut Rng) -> State",
            ModelKind::Transition => {
                "fn transition_func(state: &State, action: Action, rng: &mut Rng) -> State"
            }
            ModelKind::Observation => {
                "fn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation"
            }
            ModelKind::Reward => {
                "fn reward_func(state: &State, action: Action, next_state: &State, rng: &mut Rng) -> (f64, bool)"
            }
        }
    }

    /// How many arguments the function takes, the `Rng` included.
    pub fn arity(self) -> usize {
        match self {
            ModelKind::Initial => 2,
            ModelKind::Transition | ModelKind::Observation => 3,
            ModelKind::Reward => 4,
        }
    }

    /// The operation code that runs this kind in a guest (see [`crate::abi`]).
    pub fn op(self) -> u32 {
        self as u32
    }

    /// Its place in [`ModelKind::ALL`] (for tables kept one a kind).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Parses the lowercase name.
    pub fn parse(name: &str) -> Option<ModelKind> {
        ModelKind::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// A function a program exports to the host: one of the four model kinds, or a domain's
/// demonstrator (`expert.rs`: a policy that sees the full state, as the paper's demonstrators
/// did, and is run in the sandbox to record demonstrations).
///
/// The demonstrator's condition is the `State` followed by the step number (a `usize`, from 0
/// at the start of the episode); its outcome is the `Action` to take.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Export {
    Model(ModelKind),
    Expert,
}

impl Export {
    /// The name used in cache keys and messages (`initial`, ..., `expert`).
    pub fn name(self) -> &'static str {
        match self {
            Export::Model(kind) => kind.name(),
            Export::Expert => "expert",
        }
    }

    /// The name of the function the source defines.
    pub fn function_name(self) -> &'static str {
        match self {
            Export::Model(kind) => kind.function_name(),
            Export::Expert => "expert_func",
        }
    }

    /// The signature the function must have, as shown in rejections.
    pub fn signature(self) -> &'static str {
        match self {
            Export::Model(kind) => kind.signature(),
            Export::Expert => "fn expert_func(state: &State, step: usize, rng: &mut Rng) -> Action",
        }
    }

    /// How many arguments the function takes, the `Rng` included.
    pub fn arity(self) -> usize {
        match self {
            Export::Model(kind) => kind.arity(),
            Export::Expert => 3,
        }
    }

    /// The operation code that runs it in a guest (see [`crate::abi`]).
    pub fn op(self) -> u32 {
        match self {
            Export::Model(kind) => kind.op(),
            Export::Expert => crate::abi::OP_EXPERT,
        }
    }
}

impl From<ModelKind> for Export {
    fn from(kind: ModelKind) -> Export {
        Export::Model(kind)
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_lists_the_kinds_in_the_order_of_their_operation_codes() {
        for (i, kind) in ModelKind::ALL.into_iter().enumerate() {
            assert_eq!(kind.op(), i as u32);
            assert_eq!(kind.index(), i);
            assert_eq!(Export::from(kind).op(), kind.op());
        }
        assert_eq!(Export::Expert.op(), crate::abi::OP_EXPERT);
    }

    #[test]
    fn names_parse_back_and_match_the_serde_and_display_forms() {
        for kind in ModelKind::ALL {
            assert_eq!(ModelKind::parse(kind.name()), Some(kind));
            assert_eq!(kind.to_string(), kind.name());
            let json = serde_json::to_string(&kind).unwrap();
            assert_eq!(json, format!("\"{}\"", kind.name()));
            assert_eq!(serde_json::from_str::<ModelKind>(&json).unwrap(), kind);
            assert_eq!(Export::Model(kind).name(), kind.name());
        }
        assert_eq!(ModelKind::parse("Initial"), None);
        assert_eq!(ModelKind::parse("expert"), None);
        assert_eq!(ModelKind::parse(""), None);
    }

    /// The parameters of a signature such as `fn f(a: &State, rng: &mut Rng) -> State`.
    fn parameters(signature: &str) -> Vec<&str> {
        let open = signature.find('(').unwrap();
        let close = signature.find(')').unwrap();
        signature[open + 1..close].split(", ").collect()
    }

    #[test]
    fn each_signature_names_its_function_and_takes_arity_arguments_the_rng_last() {
        let exports = ModelKind::ALL.map(Export::Model);
        for export in exports.into_iter().chain([Export::Expert]) {
            let signature = export.signature();
            let prefix = format!("fn {}(", export.function_name());
            assert!(signature.starts_with(&prefix), "{signature}");
            let parameters = parameters(signature);
            assert_eq!(parameters.len(), export.arity(), "{signature}");
            assert_eq!(parameters.last(), Some(&"rng: &mut Rng"), "{signature}");
        }
        assert!(ModelKind::Reward.signature().ends_with("-> (f64, bool)"));
        assert!(Export::Expert.signature().ends_with("-> Action"));
    }

    #[test]
    fn every_export_has_its_own_name_function_and_operation() {
        let exports: Vec<Export> = ModelKind::ALL
            .into_iter()
            .map(Export::Model)
            .chain([Export::Expert])
            .collect();
        for (i, a) in exports.iter().enumerate() {
            for b in &exports[i + 1..] {
                assert_ne!(a.name(), b.name());
                assert_ne!(a.function_name(), b.function_name());
                assert_ne!(a.op(), b.op());
            }
        }
    }
}
