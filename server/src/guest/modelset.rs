//! A model set as one program: the four model functions, each from its own source (a learned
//! node, a submitted program, or the domain's oracle), combined so that one sandboxed instance
//! exports all four kinds, as planning sessions need.
//!
//! Each source goes into its own inline module (`use super::*;` gives it the domain's types and
//! the `Rng`), so helpers of different sources cannot clash; its model function is made visible
//! to the root, where a wrapper with the kind's exact signature calls it. The combined source is
//! validated and compiled like any other candidate. (The oracle's program is `domain::oracle`'s;
//! a stored model set's, `app::modelsets`'.)

use std::sync::Arc;

use guest_sdk::ModelKind;
use quote::ToTokens;

use crate::guest::builder::ProgramBuilder;
use crate::guest::sandbox::Program;
use crate::guest::setup::DomainApi;

/// Which models a session, a world, a simulation or a learning run's `given` uses: the domain's
/// oracle, or one of the user's model sets by id. In JSON and on the command line it is the
/// text `oracle` or the set's id.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(from = "String", into = "String")]
pub enum Models {
    #[default]
    Oracle,
    Set(String),
}

impl Models {
    /// The model set's id (None for the oracle).
    pub fn set_id(&self) -> Option<&str> {
        match self {
            Models::Oracle => None,
            Models::Set(id) => Some(id),
        }
    }

    /// The models a stored set id names (None for the oracle), as a session's world keeps it.
    pub fn of_set(id: Option<String>) -> Models {
        id.map_or(Models::Oracle, Models::Set)
    }

    /// `oracle`, or the set's id.
    pub fn name(&self) -> &str {
        self.set_id().unwrap_or("oracle")
    }
}

impl From<String> for Models {
    fn from(text: String) -> Models {
        match text.as_str() {
            "oracle" => Models::Oracle,
            _ => Models::Set(text),
        }
    }
}

impl From<Models> for String {
    fn from(models: Models) -> String {
        models.name().to_string()
    }
}

impl std::str::FromStr for Models {
    type Err = std::convert::Infallible;

    fn from_str(text: &str) -> Result<Models, Self::Err> {
        Ok(Models::from(text.to_string()))
    }
}

impl std::fmt::Display for Models {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a model set has no program.
#[derive(Debug, thiserror::Error)]
pub enum ModelSetError {
    /// The set cannot serve this domain (another domain's, or a kind missing with no oracle).
    #[error("{0}")]
    Unusable(String),
    /// Its sources do not combine, validate, build or compile.
    #[error("{0}")]
    Build(String),
    /// A source the set needs could not be read (the service's files, not the set's fault).
    #[error("{0}")]
    Unreadable(String),
    /// The service could not try (the toolchain or the artifact cache failed).
    #[error(transparent)]
    Service(#[from] crate::guest::compile::CompileError),
}

/// `source` built as a whole model set (all four kinds exported); `what` names it in errors.
pub async fn build(
    programs: &ProgramBuilder,
    domain: &DomainApi,
    source: &str,
    what: &str,
) -> Result<Arc<Program>, ModelSetError> {
    let built = programs.build(domain, source, &ModelKind::ALL).await?;
    built.program.map_err(|f| {
        ModelSetError::Build(format!(
            "{what} does not build ({}): {}",
            f.outcome(),
            f.diagnostics()
        ))
    })
}

/// The argument names of each kind's function, in order.
fn arguments(kind: ModelKind) -> &'static str {
    match kind {
        ModelKind::Initial => "empty_state, rng",
        ModelKind::Transition => "state, action, rng",
        ModelKind::Observation => "next_state, action, rng",
        ModelKind::Reward => "state, action, next_state, rng",
    }
}

/// One program exporting every kind in `parts` (kind, the source that defines its function).
pub fn combine(parts: &[(ModelKind, &str)]) -> Result<String, String> {
    let mut out = String::new();
    for (kind, source) in parts {
        let mut file = syn::parse_file(source)
            .map_err(|e| format!("the {kind} source does not parse: {e}"))?;
        let name = kind.function_name();
        let function = file
            .items
            .iter_mut()
            .find_map(|item| match item {
                syn::Item::Fn(f) if f.sig.ident == name => Some(f),
                _ => None,
            })
            .ok_or_else(|| format!("the {kind} source does not define `{name}`"))?;
        function.vis = syn::parse_quote!(pub(super));
        let module = format!("{}_model", kind.name());
        out.push_str(&format!(
            "mod {module} {{\nuse super::*;\n{}\n}}\n{} {{ {module}::{name}({}) }}\n",
            file.to_token_stream(),
            kind.signature(),
            arguments(*kind)
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_source_gets_its_module_and_the_root_a_wrapper() {
        let combined = combine(&[
            (ModelKind::Observation, "fn helper() -> u8 { 1 }\nfn observation_func(next_state: &State, action: Action, rng: &mut Rng) -> Observation { todo!() }"),
            (ModelKind::Reward, "fn helper() -> u8 { 2 }\nfn reward_func(state: &State, action: Action, next_state: &State, rng: &mut Rng) -> (f64, bool) { (0.0, false) }"),
        ])
        .unwrap();
        assert!(combined.contains("mod observation_model"));
        assert!(combined.contains("mod reward_model"));
        assert!(combined.contains("observation_model::observation_func(next_state, action, rng)"));
        assert!(
            combined.contains("pub (super) fn reward_func")
                || combined.contains("pub(super) fn reward_func")
        );
        assert!(combine(&[(ModelKind::Initial, "fn nothing() {}")]).is_err());
    }
}
