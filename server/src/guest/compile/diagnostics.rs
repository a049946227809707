//! rustc's JSON diagnostics turned into the text a person or the LLM reads.
//!
//! The candidate is compiled as `candidate.rs` with its own lines first, so rustc's line numbers
//! are already the candidate's. Errors whose primary span falls in the generated export glue
//! after the candidate's last line are about the model functions' signatures: they get a note that
//! gives the signatures expected, since the glue's lines mean nothing to the author.

use guest_sdk::Export;

/// Renders rustc's `--error-format json` stderr, keeping errors, capped at `max_bytes`.
pub fn render(
    stderr: &str,
    candidate_lines: usize,
    exports: &[Export],
    max_bytes: usize,
) -> String {
    let mut text = String::new();
    let mut glue_errors = false;
    let mut errors = 0;
    for line in stderr.lines() {
        let Ok(diagnostic) = serde_json::from_str::<serde_json::Value>(line) else {
            // Not JSON: rustc itself failed (e.g. an ICE); keep the text.
            text.push_str(line);
            text.push('\n');
            continue;
        };
        if diagnostic["level"] != "error" {
            continue;
        }
        let in_glue = diagnostic["spans"]
            .as_array()
            .into_iter()
            .flatten()
            .filter(|s| s["is_primary"] == true)
            .any(|s| s["line_start"].as_u64().unwrap_or(0) as usize > candidate_lines);
        if diagnostic["spans"].as_array().is_some_and(|s| s.is_empty())
            && diagnostic["message"]
                .as_str()
                .is_some_and(|m| m.starts_with("aborting due to"))
        {
            continue;
        }
        glue_errors |= in_glue;
        errors += 1;
        if let Some(rendered) = diagnostic["rendered"].as_str() {
            text.push_str(rendered);
        }
    }
    if glue_errors {
        text.push_str(&format!(
            "note: lines after {candidate_lines} are the generated glue that exports the model \
             functions; the program must define them with exactly these signatures:\n"
        ));
        for export in exports {
            text.push_str(&format!("    {}\n", export.signature()));
        }
    }
    if errors == 0 && text.trim().is_empty() {
        text = "rustc failed without reporting an error".to_string();
    }
    cap(text, max_bytes)
}

/// Cuts `text` to at most `max_bytes`, on a character boundary, saying so.
pub fn cap(mut text: String, max_bytes: usize) -> String {
    if text.len() > max_bytes {
        let mut end = max_bytes;
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let cut = text.len() - end;
        text.truncate(end);
        text.push_str(&format!("\n[... {cut} more bytes of diagnostics cut]\n"));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use guest_sdk::ModelKind;

    #[test]
    fn keeps_errors_and_notes_glue_signatures() {
        let stderr = [
            r#"{"level":"warning","message":"w","spans":[],"rendered":"warning: w\n"}"#,
            r#"{"level":"error","message":"e","spans":[{"is_primary":true,"line_start":3}],"rendered":"error: in candidate\n"}"#,
            r#"{"level":"error","message":"g","spans":[{"is_primary":true,"line_start":40}],"rendered":"error: in glue\n"}"#,
            r#"{"level":"error","message":"aborting due to 2 previous errors","spans":[],"rendered":"error: aborting\n"}"#,
        ]
        .join("\n");
        let text = render(
            &stderr,
            10,
            &[Export::Model(ModelKind::Observation)],
            10_000,
        );
        assert!(text.contains("error: in candidate"));
        assert!(text.contains("error: in glue"));
        assert!(!text.contains("warning"));
        assert!(!text.contains("aborting"));
        assert!(text.contains(ModelKind::Observation.signature()));
    }

    #[test]
    fn caps_long_text_on_a_char_boundary() {
        let text = cap("é".repeat(100), 51);
        assert!(text.starts_with(&"é".repeat(25)));
        assert!(text.contains("more bytes of diagnostics cut"));
    }
}
