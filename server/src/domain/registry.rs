//! The one place every command and route finds a domain: the built-in ones (`domains/` of the
//! project), the user's own, registered through the API and kept under
//! `DATA/domains/<user id>/<name>/` in the same folder layout, and folders named on the command
//! line (`--domain-dir`, attached for the process). Loaded domains are cached; a user's domain is
//! visible to that user only, and neither a user's domain nor an attached folder can shadow a
//! built-in name. An unknown name is the same [`DomainError::Unknown`] everywhere.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use parking_lot::Mutex;

use crate::domain::{self, Domain, DomainError};

/// Finds domains by name for a user.
pub struct Registry {
    builtin_dir: PathBuf,
    user_root: PathBuf,
    /// Folders named on the command line, by their domain's name.
    attached: Mutex<BTreeMap<String, Arc<Domain>>>,
    cache: Mutex<HashMap<PathBuf, Arc<Domain>>>,
    /// Held while a registration checks for its name and moves its folder into place.
    publishing: Mutex<()>,
}

/// Why a staged domain could not be published.
#[derive(Debug, thiserror::Error)]
pub enum PublishError {
    #[error("a domain named `{0}` already exists")]
    Exists(String),
    #[error("cannot move the domain into place: {0}")]
    Io(#[from] std::io::Error),
}

use domain::valid_name;

/// The files a registered domain is kept with (`POST /v1/domains`): what a process that lacks
/// its folder writes back.
pub const REGISTERED_FILES: [&str; 4] = ["domain.toml", "api.rs", "oracle.rs", "expert.rs"];

impl Registry {
    pub fn new(builtin_dir: PathBuf, user_root: PathBuf) -> Registry {
        Registry {
            builtin_dir,
            user_root,
            attached: Mutex::new(BTreeMap::new()),
            cache: Mutex::new(HashMap::new()),
            publishing: Mutex::new(()),
        }
    }

    /// The built-in domains of the checkout this binary was built from, and no user's: for unit
    /// tests.
    #[cfg(test)]
    pub fn of_checkout() -> Registry {
        let checkout = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        Registry::new(
            checkout.join("domains"),
            std::env::temp_dir().join("no-users"),
        )
    }

    /// Makes the domain folder `dir` (named on the command line) findable by its name for the
    /// rest of the process, and returns it. Its `domain.toml` is checked like any domain's; a
    /// built-in name is refused.
    pub fn attach(&self, dir: &Path) -> Result<Arc<Domain>, DomainError> {
        let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        let loaded = Arc::new(Domain::load(&dir)?);
        if self.is_builtin(loaded.name()) {
            return Err(DomainError::ShadowsBuiltin {
                path: dir,
                name: loaded.name().to_string(),
            });
        }
        self.attached
            .lock()
            .insert(loaded.name().to_string(), loaded.clone());
        Ok(loaded)
    }

    /// A built-in domain (benchmarks that compare against code compiled into the server).
    pub fn builtin(&self, name: &str) -> Result<Arc<Domain>, DomainError> {
        if !self.is_builtin(name) {
            return Err(DomainError::Unknown {
                name: name.to_string(),
                known: domain::list(&self.builtin_dir).join(", "),
            });
        }
        self.load_cached(self.builtin_dir.join(name))
    }

    /// Whether `name` is taken for `user_id`: built in, or already one of the user's.
    pub fn taken(&self, user_id: &str, name: &str) -> bool {
        self.is_builtin(name) || self.user_dir(user_id).join(name).exists()
    }

    /// A fresh folder to stage a registration in: beside the users' folders (so that moving it
    /// into place is a rename on the same file system), where no listing looks.
    pub fn staging_dir(&self) -> PathBuf {
        self.user_root
            .join(".staging")
            .join(uuid::Uuid::new_v4().simple().to_string())
    }

    /// Moves a staged, checked domain folder to `name` among the user's domains, unless the name
    /// was taken meanwhile (the staged folder is then left for the caller to remove).
    pub fn publish(&self, user_id: &str, name: &str, staged: &Path) -> Result<(), PublishError> {
        let _turn = self.publishing.lock();
        if self.taken(user_id, name) {
            return Err(PublishError::Exists(name.to_string()));
        }
        let dir = self.user_dir(user_id);
        std::fs::create_dir_all(&dir)?;
        std::fs::rename(staged, dir.join(name))?;
        Ok(())
    }

    /// Writes `user_id`'s domain `name` from its stored `files` (registered through another
    /// server on a shared database) and publishes it, unless the user has it already (false).
    /// Only the files a registration keeps are written, each by its own name; the folder is
    /// read as any domain's before it is published.
    pub fn restore(
        &self,
        user_id: &str,
        name: &str,
        files: &BTreeMap<String, String>,
    ) -> Result<bool, PublishError> {
        let refused = |why: String| {
            PublishError::Io(std::io::Error::new(std::io::ErrorKind::InvalidData, why))
        };
        if !valid_name(name) {
            return Err(refused(format!("`{name}` is not a domain name")));
        }
        if let Some(file) = files
            .keys()
            .find(|f| !REGISTERED_FILES.contains(&f.as_str()))
        {
            return Err(refused(format!(
                "`{file}` is not a file a domain is registered with"
            )));
        }
        if self.taken(user_id, name) {
            return Ok(false);
        }
        let staged = self.staging_dir();
        let written = (|| {
            std::fs::create_dir_all(&staged)?;
            for (file, text) in files {
                std::fs::write(staged.join(file), text)?;
            }
            match Domain::load(&staged) {
                Ok(domain) if domain.name() == name => Ok(()),
                Ok(domain) => Err(refused(format!(
                    "the stored `{name}` is named `{}`",
                    domain.name()
                ))),
                Err(e) => Err(refused(e.to_string())),
            }
        })()
        .and_then(|()| self.publish(user_id, name, &staged));
        match written {
            Ok(()) => Ok(true),
            Err(PublishError::Exists(_)) => {
                let _ = std::fs::remove_dir_all(&staged);
                Ok(false)
            }
            Err(e) => {
                let _ = std::fs::remove_dir_all(&staged);
                Err(e)
            }
        }
    }

    /// Takes `user_id`'s domain `name` out of view in one rename (into a staging folder, whose
    /// path it returns for the caller to remove) and forgets its cached copy. None when the user
    /// has no such domain.
    pub fn withdraw(&self, user_id: &str, name: &str) -> std::io::Result<Option<PathBuf>> {
        let _turn = self.publishing.lock();
        let dir = self.user_dir(user_id).join(name);
        if !valid_name(name) || !dir.join("domain.toml").is_file() {
            return Ok(None);
        }
        let staged = self.staging_dir();
        std::fs::create_dir_all(staged.parent().expect("a staging folder has a parent"))?;
        std::fs::rename(&dir, &staged)?;
        self.cache.lock().remove(&dir);
        Ok(Some(staged))
    }

    /// Puts a withdrawn domain folder back as `user_id`'s `name` (a delete that was refused
    /// after the folder was taken out of view).
    pub fn put_back(
        &self,
        user_id: &str,
        name: &str,
        withdrawn: &Path,
    ) -> Result<(), PublishError> {
        self.publish(user_id, name, withdrawn)
    }

    /// Every user's registered domain folder here: (user id, name).
    pub fn user_folders(&self) -> Vec<(String, String)> {
        let mut found = Vec::new();
        let Ok(users) = std::fs::read_dir(&self.user_root) else {
            return found;
        };
        for user in users.flatten() {
            let user_id = user.file_name().to_string_lossy().into_owned();
            if user_id.starts_with('.') || !user.path().is_dir() {
                continue;
            }
            for name in domain::list(&user.path()) {
                found.push((user_id.clone(), name));
            }
        }
        found.sort();
        found
    }

    /// The files of `user_id`'s registered domain `name` as a registration keeps them.
    pub fn files(&self, user_id: &str, name: &str) -> std::io::Result<BTreeMap<String, String>> {
        let dir = self.user_dir(user_id).join(name);
        let mut files = BTreeMap::new();
        for file in REGISTERED_FILES {
            match std::fs::read_to_string(dir.join(file)) {
                Ok(text) => {
                    files.insert(file.to_string(), text);
                }
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(e),
            }
        }
        Ok(files)
    }

    /// Removes what registrations and deletions a stopped process left half done in the
    /// staging folder (folders being checked, folders withdrawn and not yet removed).
    pub fn clear_staging(&self) -> std::io::Result<usize> {
        let staging = self.user_root.join(".staging");
        let Ok(entries) = std::fs::read_dir(&staging) else {
            return Ok(0);
        };
        let mut removed = 0;
        for entry in entries.flatten() {
            std::fs::remove_dir_all(entry.path())?;
            removed += 1;
        }
        Ok(removed)
    }

    /// Forgets `user_id`'s folder `name` here when the store has no registration for it (a
    /// copy of a domain another server deleted): taken out of view, then removed.
    pub fn discard(&self, user_id: &str, name: &str) -> std::io::Result<()> {
        if let Some(withdrawn) = self.withdraw(user_id, name)? {
            std::fs::remove_dir_all(withdrawn)?;
        }
        Ok(())
    }

    /// The folder of `user_id`'s own domains.
    pub fn user_dir(&self, user_id: &str) -> PathBuf {
        self.user_root.join(user_id)
    }

    /// The names of the built-in domains and of `user_id`'s own (registered, and the folders
    /// attached in this process).
    pub fn names(&self, user_id: &str) -> (Vec<String>, Vec<String>) {
        let mut own = domain::list(&self.user_dir(user_id));
        own.extend(self.attached.lock().keys().cloned());
        own.sort();
        own.dedup();
        (domain::list(&self.builtin_dir), own)
    }

    /// Whether `name` is built in.
    pub fn is_builtin(&self, name: &str) -> bool {
        valid_name(name) && self.builtin_dir.join(name).join("domain.toml").is_file()
    }

    /// The domain `name` as `user_id` sees it: a built-in one, else a folder attached in this
    /// process, else the user's own.
    pub fn find(&self, user_id: &str, name: &str) -> Result<Arc<Domain>, DomainError> {
        let unknown = || {
            let (builtin, own) = self.names(user_id);
            DomainError::Unknown {
                name: name.to_string(),
                known: builtin
                    .into_iter()
                    .chain(own)
                    .collect::<Vec<_>>()
                    .join(", "),
            }
        };
        if !valid_name(name) {
            return Err(unknown());
        }
        if !self.is_builtin(name) {
            if let Some(found) = self.attached.lock().get(name) {
                return Ok(found.clone());
            }
        }
        let dir = [
            self.builtin_dir.join(name),
            self.user_dir(user_id).join(name),
        ]
        .into_iter()
        .find(|d| d.join("domain.toml").is_file())
        .ok_or_else(unknown)?;
        self.load_cached(dir)
    }

    fn load_cached(&self, dir: PathBuf) -> Result<Arc<Domain>, DomainError> {
        if let Some(found) = self.cache.lock().get(&dir) {
            return Ok(found.clone());
        }
        let loaded = Arc::new(Domain::load(&dir)?);
        self.cache.lock().insert(dir, loaded.clone());
        Ok(loaded)
    }
}
