//! Why a proposer is asked for a candidate: the one name of an exchange's purpose, used by the
//! proposers (`llm`), the stored exchanges (`store::learning`) and the API's views alike.

use serde::{Deserialize, Serialize};

/// Why a prompt is asked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Purpose {
    /// A fresh proposal (a root).
    Initial,
    /// Refining a node with its counterexamples.
    Refine,
    /// Fixing a program that did not compile or failed while running.
    Fix,
    /// Asking again after a reply with no usable code.
    Reask,
}

impl Purpose {
    pub const ALL: [Purpose; 4] = [
        Purpose::Initial,
        Purpose::Refine,
        Purpose::Fix,
        Purpose::Reask,
    ];

    /// The stable name (`initial`, `refine`, `fix`, `reask`), as stored and serialized.
    pub fn name(self) -> &'static str {
        match self {
            Purpose::Initial => "initial",
            Purpose::Refine => "refine",
            Purpose::Fix => "fix",
            Purpose::Reask => "reask",
        }
    }
}

impl std::fmt::Display for Purpose {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Reads a stored name back (the store's typed column: an unknown name is an error).
impl TryFrom<String> for Purpose {
    type Error = String;

    fn try_from(name: String) -> Result<Purpose, String> {
        Purpose::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| format!("`{name}` is not a purpose (initial, refine, fix, reask)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_purpose_reads_back_from_its_name_and_serializes_as_it() {
        for purpose in Purpose::ALL {
            assert_eq!(Purpose::try_from(purpose.name().to_string()), Ok(purpose));
            assert_eq!(
                serde_json::to_value(purpose).unwrap(),
                serde_json::Value::from(purpose.name())
            );
        }
        assert!(Purpose::try_from("retry".to_string()).is_err());
    }
}
