//! The OpenAPI document as the contract of the REST API: every response body the integration
//! tests receive (through `TestApp` and [`checked`]) is validated against the schema its route
//! declares for its status, so the document cannot drift from what the server answers. Error
//! bodies of statuses a route does not list (401, 413, 415, ...) are validated against
//! `ErrorBody`; a 2xx a route does not declare fails the test.
//!
//! Also here: the document is valid OpenAPI 3.1 (checked with `openapi-spec-validator` in the
//! tests' Python environment), and the committed copy the Python client is generated from is the
//! server's own.

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

use serde_json::{json, Value};

/// The server's OpenAPI document, as JSON.
pub fn document() -> &'static Value {
    static DOC: OnceLock<Value> = OnceLock::new();
    DOC.get_or_init(|| {
        serde_json::to_value(pomdp_coder::edge::http::openapi()).expect("the document")
    })
}

/// The document's path template that `path` (query dropped) matches: `{param}` segments match
/// any one segment.
fn template(path: &str) -> Option<&'static str> {
    let path = path.split('?').next().unwrap_or(path);
    let wanted: Vec<&str> = path.trim_end_matches('/').split('/').collect();
    document()["paths"]
        .as_object()?
        .keys()
        .find(|t| {
            let parts: Vec<&str> = t.split('/').collect();
            parts.len() == wanted.len()
                && parts
                    .iter()
                    .zip(&wanted)
                    .all(|(p, w)| (p.starts_with('{') && p.ends_with('}')) || p == w)
        })
        .map(String::as_str)
}

type Validators = Mutex<HashMap<String, std::sync::Arc<jsonschema::Validator>>>;

/// A validator of `schema`, resolving `#/components/...` references in the document.
fn validator(key: String, schema: &Value) -> std::sync::Arc<jsonschema::Validator> {
    static CACHE: OnceLock<Validators> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    if let Some(v) = cache.lock().unwrap().get(&key) {
        return v.clone();
    }
    let mut root = schema.clone();
    root.as_object_mut()
        .expect("a schema object")
        .insert("components".into(), document()["components"].clone());
    let built = std::sync::Arc::new(
        jsonschema::draft202012::options()
            .build(&root)
            .unwrap_or_else(|e| panic!("the schema of {key} does not compile: {e}")),
    );
    cache.lock().unwrap().insert(key, built.clone());
    built
}

/// Checks one response against the document (routes outside `/v1` are not in it).
pub fn check(method: &str, path: &str, status: u16, body: &Value) {
    if !path.starts_with("/v1/") || path.starts_with("/v1/openapi.json") {
        return;
    }
    let method = method.to_ascii_lowercase();
    let Some(route) = template(path) else {
        if status == 404 || status == 405 {
            return check_error(path, status, body);
        }
        panic!("{method} {path} answered {status} but the document has no such route");
    };
    let Some(operation) = document()["paths"][route].get(&method) else {
        return check_error(path, status, body);
    };
    let response = &operation["responses"][status.to_string()];
    if response.is_null() {
        assert!(
            status >= 400,
            "{method} {route} answered {status}, which its document does not declare: {body}"
        );
        return check_error(path, status, body);
    }
    let schema = &response["content"]["application/json"]["schema"];
    if schema.is_null() {
        assert!(
            body.is_null(),
            "{method} {route} {status} has no body in the document, but answered {body}"
        );
        return;
    }
    let v = validator(format!("{method} {route} {status}"), schema);
    let errors: Vec<String> = v
        .iter_errors(body)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .take(5)
        .collect();
    assert!(
        errors.is_empty(),
        "{method} {route} {status}: the body does not fit its schema:\n{}\nbody: {body}",
        errors.join("\n")
    );
}

fn check_error(path: &str, status: u16, body: &Value) {
    assert!(status >= 400, "{path} answered {status}");
    let v = validator(
        "ErrorBody".into(),
        &json!({"$ref": "#/components/schemas/ErrorBody"}),
    );
    assert!(
        v.is_valid(body),
        "{path} {status}: the error body does not fit ErrorBody: {body}"
    );
}

/// Reads a JSON answer of `response` (to `method path`), checked against the document.
pub async fn checked(method: &str, path: &str, response: reqwest::Response) -> (u16, Value) {
    let status = response.status().as_u16();
    let text = response.text().await.expect("a body");
    let body = if text.is_empty() {
        Value::Null
    } else {
        serde_json::from_str(&text).unwrap_or_else(|_| panic!("JSON from {method} {path}: {text}"))
    };
    check(method, path, status, &body);
    (status, body)
}

/// The document is valid OpenAPI 3.1, declares a named schema for every request body and every
/// 2xx JSON answer, and each schema it names exists.
#[test]
fn the_document_declares_a_named_schema_for_every_body() {
    let doc = document();
    assert!(doc["openapi"].as_str().unwrap().starts_with("3.1"));
    let schemas = doc["components"]["schemas"].as_object().unwrap();
    let mut missing = Vec::new();
    for (path, item) in doc["paths"].as_object().unwrap() {
        for (method, op) in item.as_object().unwrap() {
            let body = &op["requestBody"]["content"]["application/json"]["schema"];
            if op.get("requestBody").is_some() && body["$ref"].as_str().is_none() {
                missing.push(format!("{method} {path}: request body"));
            }
            for (status, response) in op["responses"].as_object().unwrap() {
                assert!(
                    response["description"].is_string(),
                    "{method} {path} {status}: a response needs a description"
                );
                if !status.starts_with('2') || status == "204" {
                    continue;
                }
                let content = &response["content"];
                // Text bodies (server-sent events, CSV, SVG, Markdown files) are not resources.
                if content.get("application/json").is_none()
                    && content.as_object().is_some_and(|c| !c.is_empty())
                {
                    continue;
                }
                let schema = &content["application/json"]["schema"];
                match schema["$ref"].as_str() {
                    Some(r) => {
                        let name = r.trim_start_matches("#/components/schemas/");
                        assert!(
                            schemas.contains_key(name),
                            "{method} {path}: {r} is not defined"
                        );
                    }
                    None => missing.push(format!("{method} {path} {status}")),
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "bodies without a named schema:\n{}",
        missing.join("\n")
    );
}

/// `openapi-spec-validator` (in the tests' Python environment) finds the document valid
/// OpenAPI 3.1.
#[test]
fn the_document_is_valid_openapi_3_1() {
    let python = crate::support::python();
    let file = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(
        file.path(),
        serde_json::to_string_pretty(document()).unwrap(),
    )
    .unwrap();
    let out = std::process::Command::new(python)
        .args(["-m", "openapi_spec_validator"])
        .arg(file.path())
        .output()
        .expect("the validator runs");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The copy of the document the Python client is generated from (`clients/openapi.json`) is the
/// server's own: regenerate the client (`clients/python/regenerate.sh`) when this fails.
#[test]
fn the_python_client_is_generated_from_the_current_document() {
    let path = crate::support::project_dir().join("clients/openapi.json");
    let committed: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        committed == *document(),
        "clients/openapi.json is not the server's document: run clients/python/regenerate.sh"
    );
}

/// The generated Python client, installed in the tests' virtual environment, plays the README's
/// Tiger walkthrough (`examples/tiger_walkthrough.py`) against a real server: it listens, opens a
/// door, and the episode ends with the treasure.
#[tokio::test]
async fn the_python_client_plays_the_readme_walkthrough() {
    let python = crate::support::python_with_clients();
    let project = crate::support::project_dir();
    let app = crate::http::TestApp::start().await;
    let token = app.user("python-walker").await;
    let out = tokio::process::Command::new(&python)
        .arg(project.join("examples/tiger_walkthrough.py"))
        .env("POMDP_CODER_URL", &app.base)
        .env("POMDP_CODER_TOKEN", &token)
        .output()
        .await
        .expect("the walkthrough runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let last: Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(last["done"], true, "{stdout}");
    assert_eq!(last["last_reward"], 1.0, "{stdout}");
    let history = last["history"].as_array().unwrap();
    assert_eq!(history.len() as u64, last["steps"].as_u64().unwrap());
    assert_eq!(history[0], "LISTEN", "{stdout}");
    assert!(
        history
            .last()
            .unwrap()
            .as_str()
            .unwrap()
            .starts_with("OPEN_"),
        "{stdout}"
    );
}
