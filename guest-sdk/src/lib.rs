//! The guest SDK: everything a POMDP model program links against.
//!
//! A model program is Rust written against a domain's API types (`State`, `Action`,
//! `Observation`) that defines one or more of the four model functions. It draws all of its
//! randomness from [`Rng`], whose every discrete draw is a *choice point* with known weights:
//! the host either replays and records each one, to enumerate the program's choices exactly, or
//! samples the program, its draws then made in the guest from the host's seeded random words.
//!
//! - [`rng`]: the `Rng` model programs draw from.
//! - [`sampling`]: how a sampled draw turns the host's random words into a value.
//! - [`abi`]: the host/guest contract: import names, operation codes, status codes, size bounds
//!   (shared by the server, which imports these constants instead of copying them).
//! - [`wire`]: the canonical byte encoding of values (equal values give equal bytes).
//! - [`kind`]: the four model kinds and what each one conditions on, and the demonstrator a
//!   domain may ship ([`Export`]).
//! - [`glue`]: the macros the generated crate roots use to export a domain's codecs and a
//!   program's model functions.
//!
//! The crate builds for `wasm32-unknown-unknown` (the sandboxed guest) and natively (so that a
//! benchmark can run the same program source without the sandbox). Only the parts of [`abi`] that
//! touch wasm imports and exports are target-specific.

pub mod abi;
pub mod glue;
pub mod kind;
pub mod rng;
pub mod sampling;
pub mod wire;

pub use kind::{Export, ModelKind};
pub use rng::{ChoiceSource, Rng};

// The glue macros expand in other crates; they name these through `$crate`.
#[doc(hidden)]
pub use serde_json as __serde_json;
