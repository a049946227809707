//! The evidence use case both doors ask (`pomdp-coder evidence`, `POST /v1/programs/evidence`):
//! the sources read as submitted programs are (one reading of untrusted source), a kind's own
//! source in place of the whole program's, the domain's oracle where none is sent; the set
//! combined, built in the user's fair share of the compile slots, the episodes encoded and the
//! evidence computed on the sandbox pool within the caller's budget.

use std::time::Duration;

use guest_sdk::ModelKind;

use super::EvidenceAnswer;
use crate::app::evaluate::{read_submitted, unreadable};
use crate::domain::dataset::DataError;
use crate::domain::observed::{self, ObservedStep};
use crate::domain::Domain;
use crate::guest::builder::{Outcome, ProgramBuilder};
use crate::guest::fair::as_user;
use crate::guest::pool::Interrupted;
use crate::guest::sandbox::RunFailure;
use crate::guest::source::reply::Change;
use crate::logic::evidence::{EvidenceError, EvidenceSettings};

/// A source as sent, with the name the door gives it in messages (a request's field, a file).
pub struct Sent {
    pub text: String,
    pub label: String,
}

/// An evidence question as both doors ask it.
pub struct EvidenceQuestion {
    /// The four model functions (None: the domain's oracle).
    pub source: Option<Sent>,
    /// Single kinds in place of `source`'s.
    pub kinds: Vec<(ModelKind, Sent)>,
    /// The episodes seen, with each one's line (a file's line, a request's index) for messages.
    pub episodes: Vec<Vec<ObservedStep>>,
    pub lines: Vec<usize>,
    pub settings: EvidenceSettings,
}

/// The evidence, with what reading each source changed (by its label).
pub struct Asked {
    pub answer: EvidenceAnswer,
    pub reading: Vec<(String, Change)>,
}

/// Why a question has no answer.
#[derive(Debug, thiserror::Error)]
pub enum AskError {
    /// A part of the question cannot be accepted (its label, then why).
    #[error("{0}: {1}")]
    Invalid(String, String),
    /// An episode has a value the domain does not have.
    #[error(transparent)]
    Episodes(DataError),
    #[error("the model set does not build ({0}): {1}")]
    DoesNotBuild(Outcome, String),
    #[error("the model set failed while running: {0}")]
    ModelFailed(RunFailure),
    /// The evidence cannot be computed (a kind that neither enumerates nor samples there).
    #[error("{0}")]
    NotEnumerable(String),
    #[error(transparent)]
    Interrupted(#[from] Interrupted),
    /// The service failed (the cause, for the log).
    #[error("{0}")]
    Service(String),
}

/// Answers `question` on `domain` for `user_id`, within `budget` of wall-clock time (a
/// request's; none for the command line).
pub async fn ask(
    programs: &ProgramBuilder,
    domain: &Domain,
    user_id: &str,
    question: EvidenceQuestion,
    budget: Option<Duration>,
) -> Result<Asked, AskError> {
    let EvidenceQuestion {
        source,
        kinds,
        episodes,
        lines,
        settings,
    } = question;
    if episodes.is_empty() || episodes.iter().any(Vec::is_empty) {
        return Err(AskError::Invalid(
            "episodes".into(),
            "every episode needs a step, and there must be one".into(),
        ));
    }
    let oracle = match &source {
        Some(_) => None,
        None => Some(domain.oracle_source().ok().flatten().ok_or_else(|| {
            AskError::Invalid(
                "source".into(),
                format!(
                    "the domain `{}` has no oracle; send a source",
                    domain.name()
                ),
            )
        })?),
    };
    let api = domain.api.source.clone();
    let (combined, reading) = programs
        .pool
        .run_for(user_id, budget, move || {
            read_and_combine(&api, source, oracle, kinds)
        })
        .await??;
    let (codec, built) = as_user(user_id, async {
        let codec = programs.codec(&domain.api).await?;
        let built = programs
            .build(&domain.api, &combined, &ModelKind::ALL)
            .await?;
        Ok::<_, crate::guest::compile::CompileError>((codec, built))
    })
    .await
    .map_err(|e| AskError::Service(e.to_string()))?;
    let program = built
        .program
        .map_err(|f| AskError::DoesNotBuild(f.outcome(), f.diagnostics()))?;
    let paths = programs.sandbox.limits().enumeration_paths;
    let answer = programs
        .pool
        .run_for(
            user_id,
            budget,
            move || -> Result<EvidenceAnswer, AskError> {
                let mut codec = codec
                    .instantiate(0)
                    .map_err(|e| AskError::Service(e.to_string()))?;
                let seen =
                    observed::encode(&mut codec, &episodes, &lines).map_err(|e| match e {
                        DataError::Field { .. } => AskError::Episodes(e),
                        other => AskError::Service(other.to_string()),
                    })?;
                super::evidence(&program, &mut codec, &seen, settings, paths).map_err(|e| match e {
                    EvidenceError::Model(f) => AskError::ModelFailed(f),
                    other => AskError::NotEnumerable(other.to_string()),
                })
            },
        )
        .await??;
    Ok(Asked { answer, reading })
}

/// Reads each source as a submitted program is and combines them into one model set's source:
/// each kind's own, else the whole program's (`source`, else the oracle's).
fn read_and_combine(
    api_source: &str,
    source: Option<Sent>,
    oracle: Option<String>,
    kinds: Vec<(ModelKind, Sent)>,
) -> Result<(String, Vec<(String, Change)>), AskError> {
    let mut reading = Vec::new();
    let mut read = |sent: Sent, wanted: &[ModelKind]| -> Result<String, AskError> {
        let (text, changes) =
            read_submitted(api_source, &sent.text, wanted).map_err(|problem| {
                AskError::Invalid(sent.label.clone(), unreadable(wanted, &problem))
            })?;
        reading.extend(changes.into_iter().map(|c| (sent.label.clone(), c)));
        Ok(text)
    };
    let whole = match source {
        Some(sent) => read(sent, &ModelKind::ALL)?,
        None => oracle.unwrap_or_default(),
    };
    let mut own = Vec::new();
    for (kind, sent) in kinds {
        own.push((kind, read(sent, &[kind])?));
    }
    let combined =
        super::model_set_source(&whole, &own).map_err(|e| AskError::Invalid("source".into(), e))?;
    Ok((combined, reading))
}
