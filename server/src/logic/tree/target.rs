//! What one tree of a learning run learns: one kind's function, scored by coverage against
//! the states a demonstration recorded, or the four functions jointly (`all`), scored by the
//! evidence of episodes seen without their states (no kind can be scored alone without them).
//! Named as the store, the API and a script's `=== NAME` lines name it.

use std::fmt;

use guest_sdk::ModelKind;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Target {
    Kind(ModelKind),
    /// One candidate holds the four functions.
    All,
}

impl Target {
    /// `initial`, `transition`, `observation`, `reward` or `all`.
    pub fn name(self) -> &'static str {
        match self {
            Target::Kind(kind) => kind.name(),
            Target::All => "all",
        }
    }

    pub fn parse(name: &str) -> Option<Target> {
        match name {
            "all" => Some(Target::All),
            other => ModelKind::parse(other).map(Target::Kind),
        }
    }

    /// The kinds a candidate of this tree defines.
    pub fn kinds(self) -> &'static [ModelKind] {
        match self {
            Target::Kind(kind) => std::slice::from_ref(&ModelKind::ALL[kind.index()]),
            Target::All => &ModelKind::ALL,
        }
    }

    /// Its number in seeds: a kind's own, then 4 for `all` (so a kind's seeds never change).
    pub fn index(self) -> usize {
        match self {
            Target::Kind(kind) => kind.index(),
            Target::All => ModelKind::ALL.len(),
        }
    }
}

impl fmt::Display for Target {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl From<Target> for String {
    fn from(t: Target) -> String {
        t.name().to_string()
    }
}

impl TryFrom<String> for Target {
    type Error = String;
    fn try_from(name: String) -> Result<Target, String> {
        Target::parse(&name).ok_or_else(|| {
            format!(
                "`{name}` is not a model kind (initial, transition, observation, reward) nor `all`"
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_are_named_as_kinds_or_all() {
        for t in ModelKind::ALL
            .into_iter()
            .map(Target::Kind)
            .chain([Target::All])
        {
            assert_eq!(Target::parse(t.name()), Some(t));
            let json = serde_json::to_string(&t).unwrap();
            assert_eq!(serde_json::from_str::<Target>(&json).unwrap(), t);
        }
        assert_eq!(
            Target::Kind(ModelKind::Reward).kinds(),
            &[ModelKind::Reward]
        );
        assert_eq!(Target::All.kinds().len(), 4);
        assert_eq!(Target::All.index(), 4);
        assert!(Target::parse("everything").is_none());
    }
}
