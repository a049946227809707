//! OpenAPI schemas for types the server uses but does not define (the guest SDK builds for wasm
//! and knows nothing of utoipa): fields of those types name these with
//! `#[schema(value_type = ...)]`, so the document shows them as the enums they are.

use utoipa::ToSchema;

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
