//! The guest side (layer 2): untrusted model source to a running, sandboxed program.
//!
//! `source` reads what an LLM or a user sent (code blocks, combined items, the `impl` rewrite)
//! and validates it against the allow-lists; `compile` turns it into wasm with rustc against the
//! prebuilt SDK and domain libraries; `sandbox` runs it under wasmtime; `builder` is the one way
//! to go from source to a loaded program through the artifact cache; `modelset` combines
//! per-kind sources into one program; `model` is a loaded program seen as the planner's model;
//! `pool` is the one bounded, fair pool every guest call for a request or a job runs on;
//! `priority` puts long guest work and compiles below requests and short guest work.
//! It imports only the pure core (`logic`).

pub mod builder;
pub mod compile;
pub mod fair;
pub mod model;
pub mod modelset;
pub mod outcome;
pub mod outcomes;
pub mod pool;
pub mod priority;
pub mod sandbox;
pub mod setup;
pub mod source;
pub mod table;
