//! The domains users register, shared through the database: a registration is kept as a row
//! (`store::domains`) beside the registering server's folder, and on a shared database every
//! other process writes its own folder from that row: at start for every registered domain, and
//! then as registrations and deletions are relayed (`relay`). So a user's domain is found by
//! every server and worker, with no shared file system; each process builds its own compiled
//! libraries from the stored sources when it first needs them. On SQLite the row is kept too,
//! and the data folder's own copy is the one read.

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use tokio::sync::broadcast;

use crate::app::relay::Relay;
use crate::domain::registry::Registry;
use crate::store::domains::DomainFiles;
use crate::store::{Store, StoreError};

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
    relay: Relay,
}

impl SharedDomains {
    pub fn new(store: Store, registry: Arc<Registry>) -> SharedDomains {
        SharedDomains {
            relay: Relay::new(store.clone(), "pomdp_coder_domains"),
            store,
            registry,
        }
    }

    /// Keeps `user_id`'s new domain `name` as a row and tells the other processes; false when
    /// another server registered that name for the user meanwhile.
    pub async fn registered(
        &self,
        user_id: &str,
        name: &str,
        files: &DomainFiles,
    ) -> Result<bool, StoreError> {
        if !self.store.save_domain(user_id, name, files).await? {
            return Ok(false);
        }
        self.relay.publish(&DomainChange {
            user_id: user_id.to_string(),
            name: name.to_string(),
            registered: true,
        });
        Ok(true)
    }

    /// Forgets `user_id`'s deleted domain `name` and tells the other processes.
    pub async fn deleted(&self, user_id: &str, name: &str) -> Result<(), StoreError> {
        self.store.forget_domain(user_id, name).await?;
        self.relay.publish(&DomainChange {
            user_id: user_id.to_string(),
            name: name.to_string(),
            registered: false,
        });
        Ok(())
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
