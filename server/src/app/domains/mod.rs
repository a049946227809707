//! The domains users register: registering and deleting one (the use case both doors call),
//! and keeping the folders of this process in step with the database.
//!
//! A registration is kept as a row (`store::domains`) beside the registering server's folder.
//! The row is the registration's commit point, and every step around it leaves either the old
//! state or the new one after a crash at any point (`domain::crash` kills the process at each
//! in the tests): a registration is staged in a folder of its own and checked, then its row is
//! saved, then its folder moved into place in one rename; a deletion first takes the folder out
//! of view in one rename, then deletes the row (with the domain's stored work, when asked, in
//! the same transaction), then removes the folder. At start, [`SharedDomains::repair`] finishes
//! or undoes what a stopped process left: a row without its folder gets its folder written from
//! the row, a folder without a row is adopted (SQLite: a registration older than the rows) or
//! dropped (a shared database, where another server deleted it), and the staging folder is
//! emptied.
//!
//! On a shared database every other process writes its own folder from the row: at start for
//! every registered domain, and then as registrations and deletions are relayed (`relay`). So a
//! user's domain is found by every server and worker, with no shared file system; each process
//! builds its own compiled libraries from the stored sources when it first needs them.

mod registration;

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use tokio::sync::broadcast;

use crate::app::relay::Relay;
use crate::domain::registry::Registry;
use crate::guest::builder::ProgramBuilder;
use crate::store::domains::DomainFiles;
use crate::store::{Store, StoreError};

pub use registration::{Registered, Registration, RegistrationError, MAX_TOML_BYTES};

/// A registration or deletion, as relayed to the other processes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DomainChange {
    pub user_id: String,
    pub name: String,
    /// True when registered, false when deleted.
    pub registered: bool,
}

/// The users' domains of one process, kept in step with the database.
pub struct SharedDomains {
    store: Store,
    registry: Arc<Registry>,
    programs: Arc<ProgramBuilder>,
    relay: Relay,
}

impl SharedDomains {
    pub fn new(
        store: Store,
        registry: Arc<Registry>,
        programs: Arc<ProgramBuilder>,
    ) -> SharedDomains {
        SharedDomains {
            relay: Relay::new(store.clone(), "pomdp_coder_domains"),
            store,
            registry,
            programs,
        }
    }

    /// Tells the other processes that `user_id`'s domain `name` was registered or deleted.
    fn announce(&self, user_id: &str, name: &str, registered: bool) {
        self.relay.publish(&DomainChange {
            user_id: user_id.to_string(),
            name: name.to_string(),
            registered,
        });
    }

    /// Finishes or undoes what a stopped process left half done (see the module's comment):
    /// returns how many folders it wrote, adopted or dropped.
    pub async fn repair(&self) -> Result<usize, StoreError> {
        let mut repaired = self.registry.clear_staging().unwrap_or_else(|e| {
            tracing::warn!(error = %e, "the domains' staging folder was not emptied");
            0
        });
        let rows = self.store.registered_domains().await?;
        for (user_id, name, files) in &rows {
            repaired += usize::from(self.restore(user_id, name, files));
        }
        let shared = self.store.postgres_url().is_some();
        for (user_id, name) in self.registry.user_folders() {
            if rows.iter().any(|(u, n, _)| *u == user_id && *n == name) {
                continue;
            }
            let fixed = if shared {
                self.registry.discard(&user_id, &name).map(|_| true)
            } else {
                match self.registry.files(&user_id, &name) {
                    Ok(files) => self
                        .store
                        .save_domain(&user_id, &name, &files, None)
                        .await
                        .map_err(|e| std::io::Error::other(e.to_string())),
                    Err(e) => Err(e),
                }
            };
            match fixed {
                Ok(done) => repaired += usize::from(done),
                Err(e) => {
                    tracing::warn!(user_id, domain = %name, error = %e, "a domain folder without its row stays")
                }
            }
        }
        if repaired > 0 {
            tracing::info!(repaired, "domain folders brought in step with the store");
        }
        Ok(repaired)
    }

    /// On a shared database: writes the folder of every registered domain this process lacks,
    /// then follows the registrations and deletions other processes make, for as long as the
    /// process lives. Returns how many folders it wrote at start.
    pub async fn follow(self: &Arc<SharedDomains>) -> Result<usize, StoreError> {
        if self.store.postgres_url().is_none() {
            return Ok(0);
        }
        let (changes, mut received) = broadcast::channel::<DomainChange>(256);
        // Listening before the first read: a registration between the two is not missed.
        self.relay.listen(changes);
        let mut restored = 0;
        for (user_id, name, files) in self.store.registered_domains().await? {
            restored += usize::from(self.restore(&user_id, &name, &files));
        }
        let this = self.clone();
        tokio::spawn(async move {
            loop {
                match received.recv().await {
                    Ok(change) => this.apply(&change).await,
                    Err(broadcast::error::RecvError::Lagged(_)) => {
                        // Missed some: read them all again.
                        if let Ok(all) = this.store.registered_domains().await {
                            for (user_id, name, files) in all {
                                this.restore(&user_id, &name, &files);
                            }
                        }
                    }
                    Err(broadcast::error::RecvError::Closed) => break,
                }
            }
        });
        Ok(restored)
    }

    async fn apply(&self, change: &DomainChange) {
        if change.registered {
            match self.store.domain_files(&change.user_id, &change.name).await {
                Ok(Some(files)) => {
                    self.restore(&change.user_id, &change.name, &files);
                }
                Ok(None) => {}
                Err(e) => {
                    tracing::warn!(domain = %change.name, error = %e, "a registered domain was not read")
                }
            }
        } else {
            match self.registry.withdraw(&change.user_id, &change.name) {
                Ok(Some(staged)) => {
                    let _ = std::fs::remove_dir_all(staged);
                }
                Ok(None) => {}
                Err(e) => {
                    tracing::warn!(domain = %change.name, error = %e, "a deleted domain stays here")
                }
            }
        }
    }

    /// Writes one registered domain's folder here when it is missing; whether it wrote it.
    fn restore(&self, user_id: &str, name: &str, files: &DomainFiles) -> bool {
        match self.registry.restore(user_id, name, files) {
            Ok(wrote) => wrote,
            Err(e) => {
                tracing::warn!(domain = name, error = %e, "a registered domain was not written here");
                false
            }
        }
    }
}
