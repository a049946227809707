//! The integration tests: one binary, real rustc, real wasmtime, real HTTP on loopback.
//!
//! `support` holds what every test shares: a data folder per test process (with the guest SDK's
//! wasm build shared across runs, so only the first run pays for it) and the programs.

mod api_models;
mod architecture;
mod cli;
mod console;
mod contract;
mod data;
mod domains;
mod episodes;
mod evidence;
mod experiments;
mod fake_llm;
mod fit;
mod gym;
mod hostile;
mod http;
mod lab_load;
mod learning;
mod own_domain;
mod planning;
mod reply_corpus;
mod sandbox;
mod speed;
mod store;
mod support;
mod tenants;
mod workers;
