//! Registering a domain of a user's own and deleting one: the checks (its `domain.toml`, the
//! per-user cap, its sources read as untrusted source is and built as untrusted code), the
//! staging, and the steps around the row that is the change's commit point, each followed by
//! a crash point (`domain::crash`), so a test can kill the process there.

use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use guest_sdk::ModelKind;

use super::SharedDomains;
use crate::app::deletes::{delete_domain_work, DeleteError};
use crate::app::evaluate::read_submitted;
use crate::domain::registry::PublishError;
use crate::domain::{crash, Domain, DomainSpec};
use crate::guest::compile::CompileError;
use crate::guest::fair::as_user;
use crate::guest::modelset::ModelSetError;
use crate::guest::pool::Interrupted;
use crate::guest::source::reply::Change;
use crate::store::deletes::Dependents;
use crate::store::domains::DomainFiles;
use crate::store::StoreError;

/// The most bytes of `domain.toml` a registration takes (`api.rs` and `oracle.rs` have the
/// sandbox's source limit).
pub const MAX_TOML_BYTES: usize = 64 << 10;

/// A domain's files, as a registration sends them.
#[derive(Clone, Debug)]
pub struct Registration {
    pub domain_toml: String,
    pub api: String,
    pub oracle: Option<String>,
    pub expert: Option<String>,
}

/// A registered domain, with what reading its `oracle.rs` changed.
pub struct Registered {
    pub domain: Arc<Domain>,
    pub oracle_reading: Vec<Change>,
}

/// Why a registration or a deletion did not happen.
#[derive(Debug, thiserror::Error)]
pub enum RegistrationError {
    /// A file of the request cannot be accepted (the field, then why).
    #[error("{1}")]
    Invalid(&'static str, String),
    /// The name is taken (built in, or one of the user's).
    #[error("a domain named `{0}` already exists")]
    Exists(String),
    /// No such domain of the user's.
    #[error("no domain `{0}` of yours")]
    NotFound(String),
    /// A built-in domain cannot be deleted.
    #[error("`{0}` is a built-in domain; only your own can be deleted")]
    BuiltIn(String),
    /// The user has as many domains as the cap allows.
    #[error("{0}")]
    Limit(String),
    /// The domain's stored work stands in the way of its deletion.
    #[error(transparent)]
    Delete(#[from] DeleteError),
    #[error(transparent)]
    Interrupted(#[from] Interrupted),
    /// The service failed (the cause, for the log).
    #[error("{0}")]
    Service(String),
}

impl From<StoreError> for RegistrationError {
    fn from(e: StoreError) -> RegistrationError {
        match e {
            StoreError::LimitReached(m) => RegistrationError::Limit(m),
            other => RegistrationError::Service(other.to_string()),
        }
    }
}

fn service(e: impl std::fmt::Display) -> RegistrationError {
    RegistrationError::Service(e.to_string())
}

impl SharedDomains {
    /// Registers `registration` as `user_id`'s (with `cap`, refused past that many domains),
    /// its sources read and built within `budget`. See the module's comment for the steps.
    pub async fn register(
        &self,
        user_id: &str,
        registration: Registration,
        cap: Option<usize>,
        budget: Option<Duration>,
    ) -> Result<Registered, RegistrationError> {
        let name = self.checked_name(user_id, &registration.domain_toml)?;
        let (oracle, oracle_reading) = self.read_oracle(user_id, &registration, budget).await?;
        let files: DomainFiles = [
            ("domain.toml", Some(&registration.domain_toml)),
            ("api.rs", Some(&registration.api)),
            ("oracle.rs", oracle.as_ref()),
            ("expert.rs", registration.expert.as_ref()),
        ]
        .into_iter()
        .filter_map(|(file, text)| text.map(|t| (file.to_string(), t.clone())))
        .collect();
        let staged = self.registry.staging_dir();
        let kept = async {
            self.stage_and_check(user_id, &staged, &files, &registration)
                .await?;
            crash::point("register:checked");
            // The commit point: the row's key holds the name against another registration.
            if !self.store.save_domain(user_id, &name, &files, cap).await? {
                return Err(RegistrationError::Exists(name.clone()));
            }
            crash::point("register:row-saved");
            if let Err(e) = self.registry.publish(user_id, &name, &staged) {
                let _ = self.store.forget_domain(user_id, &name).await;
                return Err(match e {
                    PublishError::Exists(n) => RegistrationError::Exists(n),
                    PublishError::Io(e) => service(e),
                });
            }
            crash::point("register:published");
            Ok(())
        }
        .await;
        if kept.is_err() {
            let _ = tokio::fs::remove_dir_all(&staged).await;
        }
        kept?;
        self.announce(user_id, &name, true);
        let domain = self.registry.find(user_id, &name).map_err(service)?;
        Ok(Registered {
            domain,
            oracle_reading,
        })
    }

    /// The name `domain_toml` gives, once the file reads, checks, and names a domain the user
    /// does not have.
    fn checked_name(&self, user_id: &str, domain_toml: &str) -> Result<String, RegistrationError> {
        let invalid = |m: String| RegistrationError::Invalid("domain_toml", m);
        if domain_toml.len() > MAX_TOML_BYTES {
            return Err(invalid(format!(
                "domain.toml is longer than {MAX_TOML_BYTES} bytes"
            )));
        }
        let spec: DomainSpec = toml::from_str(domain_toml)
            .map_err(|e| invalid(format!("not a valid domain.toml: {e}")))?;
        spec.check().map_err(invalid)?;
        if self.registry.taken(user_id, &spec.name) {
            return Err(RegistrationError::Exists(spec.name));
        }
        Ok(spec.name)
    }

    /// The oracle, read as a reply is (untrusted source like any program), with what reading
    /// changed.
    async fn read_oracle(
        &self,
        user_id: &str,
        registration: &Registration,
        budget: Option<Duration>,
    ) -> Result<(Option<String>, Vec<Change>), RegistrationError> {
        let Some(text) = &registration.oracle else {
            return Ok((None, Vec::new()));
        };
        let (api, text) = (registration.api.clone(), text.clone());
        let read = self
            .programs
            .pool
            .run_for(user_id, budget, move || {
                read_submitted(&api, &text, &ModelKind::ALL)
            })
            .await?;
        let (source, changes) =
            read.map_err(|p| RegistrationError::Invalid("oracle", format!("oracle.rs: {p}")))?;
        Ok((Some(source), changes))
    }

    /// Writes `files` into `staged` and builds the domain there: its codec (proving `api.rs`
    /// compiles against the SDK), its oracle and its demonstrator, where it has them, in the
    /// user's fair share of the compile slots.
    async fn stage_and_check(
        &self,
        user_id: &str,
        staged: &Path,
        files: &DomainFiles,
        registration: &Registration,
    ) -> Result<(), RegistrationError> {
        tokio::fs::create_dir_all(staged).await.map_err(service)?;
        for (file, text) in files {
            tokio::fs::write(staged.join(file), text)
                .await
                .map_err(service)?;
        }
        let domain = Domain::load(staged).map_err(service)?;
        let checks = async {
            match self.programs.codec(&domain.api).await {
                Ok(_) => {}
                Err(CompileError::DomainApi(m)) => {
                    let m = format!("api.rs does not build: {m}");
                    return Err(RegistrationError::Invalid("api", m));
                }
                Err(e) => return Err(service(e)),
            }
            if registration.oracle.is_some() {
                match crate::domain::oracle::program(&self.programs, &domain).await {
                    Ok(_) => {}
                    Err(ModelSetError::Build(m)) => {
                        return Err(RegistrationError::Invalid("oracle", m))
                    }
                    Err(e) => return Err(service(e)),
                }
            }
            if let Some(source) = &registration.expert {
                let built = self
                    .programs
                    .build_expert(&domain.api, source)
                    .await
                    .map_err(service)?;
                if let Err(f) = built.program {
                    let m = format!(
                        "expert.rs does not build ({}): {}",
                        f.outcome(),
                        f.diagnostics()
                    );
                    return Err(RegistrationError::Invalid("expert", m));
                }
            }
            Ok(())
        };
        as_user(user_id, checks).await
    }

    /// Deletes `user_id`'s domain `name`: refused while stored work of it exists, unless
    /// `cascade`, which deletes that work too (reported); never while some of it is live. See
    /// the module's comment for the steps.
    pub async fn delete(
        &self,
        user_id: &str,
        name: &str,
        cascade: bool,
    ) -> Result<Dependents, RegistrationError> {
        if self.registry.is_builtin(name) {
            return Err(RegistrationError::BuiltIn(name.to_string()));
        }
        // Out of view first, in one rename: a crash before the row goes leaves the row, whose
        // folder the next start writes again.
        let withdrawn = self
            .registry
            .withdraw(user_id, name)
            .map_err(service)?
            .ok_or_else(|| RegistrationError::NotFound(name.to_string()))?;
        crash::point("delete:withdrawn");
        let deleted = delete_domain_work(&self.store, user_id, name, cascade).await;
        let dependents = match deleted {
            Ok(dependents) => dependents,
            Err(e) => {
                if let Err(back) = self.registry.put_back(user_id, name, &withdrawn) {
                    tracing::error!(domain = name, error = %back, "a refused delete's folder was not put back; the next start writes it from its row");
                }
                return Err(e.into());
            }
        };
        crash::point("delete:row-deleted");
        let _ = tokio::fs::remove_dir_all(&withdrawn).await;
        self.announce(user_id, name, false);
        Ok(dependents)
    }
}
