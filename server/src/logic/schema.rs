//! OpenAPI schemas the derive cannot write: types the server uses but does not define (the
//! guest SDK builds for wasm and knows nothing of utoipa; fields of those types name these with
//! `#[schema(value_type = ...)]`, so the document shows them as the enums they are), and the
//! planner choice, a tagged union whose variants get named schemas so that client generators
//! see a plain `oneOf` of references with a discriminator.

use serde_json::json;
use utoipa::openapi::{RefOr, Schema};
use utoipa::{PartialSchema, ToSchema};

use crate::logic::plan::{BeliefSearchSettings, LookaheadSettings, PlannerChoice, PomcpSettings};

/// A schema written as JSON (utoipa's schema types read it).
fn from_json(value: serde_json::Value) -> RefOr<Schema> {
    serde_json::from_value(value).expect("a schema literal reads")
}

/// The planners of [`PlannerChoice`]: the variant's schema name, its settings' schema name and
/// its `kind`.
const PLANNERS: [(&str, &str, &str); 3] = [
    (
        "BeliefSearchPlanner",
        "BeliefSearchSettings",
        "belief_search",
    ),
    ("PomcpPlanner", "PomcpSettings", "pomcp"),
    ("LookaheadPlanner", "LookaheadSettings", "lookahead"),
];

impl PartialSchema for PlannerChoice {
    fn schema() -> RefOr<Schema> {
        let reference = |name: &str| json!({ "$ref": format!("#/components/schemas/{name}") });
        from_json(json!({
            "description": concat!(
                "Which planner proposes the next action, with its settings: ",
                "`{\"kind\": \"belief_search\", ...}` (the paper's planner), ",
                "`{\"kind\": \"pomcp\", ...}` or `{\"kind\": \"lookahead\", ...}` (the default ",
                "planner); a missing setting takes its default."
            ),
            "oneOf": PLANNERS.iter().map(|(name, _, _)| reference(name)).collect::<Vec<_>>(),
            "discriminator": {
                "propertyName": "kind",
                "mapping": PLANNERS
                    .iter()
                    .map(|(name, _, kind)| (kind.to_string(), json!(format!("#/components/schemas/{name}"))))
                    .collect::<serde_json::Map<_, _>>(),
            },
        }))
    }
}

impl ToSchema for PlannerChoice {
    fn schemas(schemas: &mut Vec<(String, RefOr<Schema>)>) {
        for (name, settings, kind) in PLANNERS {
            schemas.push((
                name.to_string(),
                from_json(json!({
                    "allOf": [
                        { "$ref": format!("#/components/schemas/{settings}") },
                        {
                            "type": "object",
                            "required": ["kind"],
                            "properties": { "kind": { "type": "string", "enum": [kind] } },
                        },
                    ],
                })),
            ));
        }
        schemas.push((
            BeliefSearchSettings::name().into(),
            BeliefSearchSettings::schema(),
        ));
        <BeliefSearchSettings as ToSchema>::schemas(schemas);
        schemas.push((PomcpSettings::name().into(), PomcpSettings::schema()));
        <PomcpSettings as ToSchema>::schemas(schemas);
        schemas.push((
            LookaheadSettings::name().into(),
            LookaheadSettings::schema(),
        ));
        <LookaheadSettings as ToSchema>::schemas(schemas);
    }
}

/// A model kind, in JSON (the guest SDK's `ModelKind`).
#[derive(ToSchema)]
#[schema(as = ModelKind)]
#[allow(dead_code)]
#[serde(rename_all = "lowercase")]
pub enum ModelKindSchema {
    Initial,
    Transition,
    Observation,
    Reward,
}

#[cfg(test)]
mod tests {
    use guest_sdk::ModelKind;

    use super::*;

    /// What the planner choice serializes to fits its schema's variants: each `kind` is one the
    /// discriminator maps.
    #[test]
    fn every_planner_kind_is_in_the_schema() {
        let schema = serde_json::to_value(PlannerChoice::schema()).unwrap();
        for choice in [
            PlannerChoice::BeliefSearch(BeliefSearchSettings::default()),
            PlannerChoice::Pomcp(PomcpSettings::default()),
            PlannerChoice::Lookahead(LookaheadSettings::default()),
        ] {
            let kind = serde_json::to_value(choice).unwrap()["kind"].clone();
            assert!(
                schema["discriminator"]["mapping"]
                    .get(kind.as_str().unwrap())
                    .is_some(),
                "{kind}"
            );
        }
    }

    /// The schema lists exactly the SDK's kinds, by the names serde gives them.
    #[test]
    fn the_kind_schema_matches_the_sdk() {
        let schema =
            serde_json::to_value(<super::ModelKindSchema as utoipa::PartialSchema>::schema())
                .unwrap();
        let listed: Vec<String> = schema["enum"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_string())
            .collect();
        let kinds: Vec<String> = ModelKind::ALL
            .iter()
            .map(|k| {
                serde_json::to_value(k)
                    .unwrap()
                    .as_str()
                    .unwrap()
                    .to_string()
            })
            .collect();
        assert_eq!(listed, kinds);
    }
}
