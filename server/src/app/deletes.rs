//! Deleting a user's stored resources (datasets, learning runs, model sets, programs,
//! experiments): refused while other stored work refers to the resource, naming it, unless the
//! caller asks for the cascade, which deletes exactly that work too and reports it; refused
//! always while anything it would reach is live. The rules and the transaction are the store's
//! (`store::deletes`); this is the use case both doors call, with its typed answer.

use serde::Serialize;
use utoipa::ToSchema;

use crate::store::deletes::{Deletion, Dependents, ResourceKind, Target};
use crate::store::{Store, StoreError};

/// What a delete did: the resource, and the dependents deleted with it (empty without the
/// cascade).
#[derive(Clone, Debug, PartialEq, Serialize, ToSchema)]
pub struct Deleted {
    /// The deleted resource's id (a domain's name).
    pub id: String,
    pub dependents: Dependents,
}

/// Why a delete did not happen.
#[derive(Debug, thiserror::Error)]
pub enum DeleteError {
    /// No such resource of the user's (its kind, its id).
    #[error("no {0} `{1}`")]
    NotFound(&'static str, String),
    /// Other stored work refers to it; nothing was deleted.
    #[error("{0}")]
    Referenced(String, Box<Dependents>),
    /// Something the delete would reach is live; nothing was deleted.
    #[error("{0}")]
    Live(String, Box<Dependents>),
    #[error(transparent)]
    Store(#[from] StoreError),
}

/// Deletes `user_id`'s resource `id` of `kind` (with what refers to it when `cascade`).
pub async fn delete(
    store: &Store,
    user_id: &str,
    kind: ResourceKind,
    id: &str,
    cascade: bool,
) -> Result<Deleted, DeleteError> {
    let what = format!("the {} `{id}`", kind.label());
    let target = Target::Resource(kind, id.to_string());
    answer(
        store.delete_resource(user_id, &target, cascade).await?,
        &what,
        id,
    )
    .map_err(|e| match e {
        DeleteError::NotFound(..) => DeleteError::NotFound(kind.label(), id.to_string()),
        other => other,
    })
}

/// Deletes what `user_id` stored of the registered domain `name` when nothing does or when
/// `cascade` (the registration itself is the caller's to remove afterwards).
pub async fn delete_domain_work(
    store: &Store,
    user_id: &str,
    name: &str,
    cascade: bool,
) -> Result<Dependents, DeleteError> {
    let what = format!("the domain `{name}`");
    let target = Target::Domain(name.to_string());
    Ok(answer(
        store.delete_resource(user_id, &target, cascade).await?,
        &what,
        name,
    )?
    .dependents)
}

fn answer(deletion: Deletion, what: &str, id: &str) -> Result<Deleted, DeleteError> {
    match deletion {
        Deletion::NotFound => Err(DeleteError::NotFound("resource", id.to_string())),
        Deletion::Referenced(dependents) => Err(DeleteError::Referenced(
            format!(
                "{what} is referred to by {}; nothing was deleted. Delete with `?cascade=true` \
                 to delete these too",
                dependents.describe()
            ),
            Box::new(dependents),
        )),
        Deletion::Live(why, dependents) => Err(DeleteError::Live(
            format!("{what} cannot be deleted now: {why}; nothing was deleted"),
            Box::new(dependents),
        )),
        Deletion::Deleted(dependents) => Ok(Deleted {
            id: id.to_string(),
            dependents,
        }),
    }
}
