//! POMDP Coder: learns POMDP models as LLM-written probabilistic programs, runs them in a
//! wasmtime sandbox, scores them by coverage, and plans with them.
//!
//! The crate is a house in layers, one folder a layer, and a module imports only from its own
//! folder and from the layers below it (`tests/architecture.rs` checks every `crate::` path):
//!
//! | layer | folder | what lives there |
//! |---|---|---|
//! | 6 | `edge` | the HTTP service, the command line, configuration, telemetry |
//! | 5 | `app` | the use cases: episodes, evaluation, sessions, learning, experiments, jobs |
//! | 4 | `store`, `llm` | the database's typed rows; the LLM endpoint and the proposers |
//! | 3 | `domain` | domain folders, the registry, datasets, worlds, demonstrators, pictures |
//! | 2 | `guest` | untrusted source read and validated, compiled, sandboxed; model sets |
//! | 1 | `logic` | the pure core: planning, coverage, the learning tree, seeds, planner settings |
//!
//! Two folders of one layer (`store` and `llm`) do not import each other. See
//! `ARCHITECTURE.md` at the repository root for the map and the invariants.

pub mod app;
pub mod domain;
pub mod edge;
pub mod guest;
pub mod llm;
pub mod logic;
pub mod store;
