//! Bad data is named precisely: the line, the step and the field.

use pomdp_coder::domain::dataset::{self, DataError};

use crate::support::{programs, tiger};

async fn encode(text: &str) -> Result<(), DataError> {
    let episodes = dataset::parse_jsonl(text)?;
    let codec = programs().codec(&tiger().api).await.unwrap();
    let mut codec = codec.instantiate(0).unwrap();
    let lines: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, _)| i + 1)
        .collect();
    dataset::encode(&mut codec, &episodes, &lines).map(|_| ())
}

const GOOD_STEP: &str = r#"{"state": {"tiger_location": 0}, "action": "LISTEN", "observation": "HEAR_LEFT", "reward": 0.0, "done": false, "next_state": {"tiger_location": 0}}"#;

#[tokio::test]
async fn a_good_line_encodes() {
    encode(&format!("[{GOOD_STEP}]\n")).await.unwrap();
}

#[tokio::test]
async fn a_line_that_is_not_json_names_its_line() {
    let err = encode(&format!("[{GOOD_STEP}]\n\nthis is not json\n"))
        .await
        .unwrap_err();
    assert!(matches!(err, DataError::Line { line: 3, .. }), "{err}");
}

#[tokio::test]
async fn a_value_of_the_wrong_type_names_its_line_step_and_field() {
    let bad = GOOD_STEP.replace("\"HEAR_LEFT\"", "\"HEAR_UP\"");
    let err = encode(&format!("[{GOOD_STEP}]\n[{GOOD_STEP}, {bad}]\n"))
        .await
        .unwrap_err();
    match &err {
        DataError::Field {
            line,
            step,
            field,
            message,
        } => {
            assert_eq!((*line, *step, *field), (2, 1, "observation"));
            assert!(message.contains("HEAR_UP"), "{message}");
        }
        other => panic!("expected a field error, got {other}"),
    }
    let bad = GOOD_STEP.replace(
        "\"tiger_location\": 0}, \"action\"",
        "\"tiger_place\": 0}, \"action\"",
    );
    let err = encode(&format!("[{bad}]\n")).await.unwrap_err();
    assert!(err.to_string().contains("field `state`"), "{err}");
    assert!(err.to_string().contains("tiger_location"), "{err}");
}

#[tokio::test]
async fn an_empty_dataset_or_episode_is_one_clear_sentence() {
    assert_eq!(dataset::parse_jsonl("\n\n").unwrap_err(), DataError::Empty);
    let err = dataset::parse_jsonl("[]\n").unwrap_err();
    assert!(err.to_string().contains("no steps"), "{err}");
    let err = dataset::parse_jsonl("[{\"state\": 1}]\n").unwrap_err();
    assert!(matches!(err, DataError::Line { line: 1, .. }), "{err}");
}
