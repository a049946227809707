//! POMDP Coder: learns POMDP models as LLM-written probabilistic programs, runs them in a
//! wasmtime sandbox, scores them by coverage, and (in later parts) plans with them.
//!
//! Layers, with dependencies pointing down only:
//! - `cli`, `http`: the edges (command line, REST);
//! - `learn`, `experiments`, `episode`, `evaluate`, `demos`, `world`, `builder`: use cases
//!   over programs and datasets (`episode`: the one loop of plan, step, filter under the command
//!   line and the stored sessions);
//! - `compile`, `sandbox`, `sandbox_model`, `dataset`, `domain`, `store`, `llm`: adapters (rustc,
//!   wasmtime, the sandbox as a planning model, files, SQLite, the LLM);
//! - `coverage`, `plan`, `learn::tree`: pure logic (no IO, no async, randomness as a parameter).
//!
//! See `ARCHITECTURE.md` at the repository root for the map and the invariants.

pub mod builder;
pub mod cli;
pub mod compile;
pub mod config;
pub mod coverage;
pub mod dataset;
pub mod demos;
pub mod domain;
pub mod episode;
pub mod evaluate;
pub mod experiments;
pub mod http;
pub mod learn;
pub mod llm;
pub mod modelset;
pub mod native;
pub mod plan;
pub mod registry;
pub mod render;
pub mod sandbox;
pub mod sandbox_model;
pub mod schema;
pub mod seeds;
pub mod sessions;
pub mod store;
pub mod telemetry;
pub mod world;
