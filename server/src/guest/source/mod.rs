//! Untrusted source as it arrives: `reply` reads an LLM's reply (or any submitted program) the
//! way a person would, `validate` checks what is kept against the allow-lists before rustc sees
//! it, and `corpus` loads the corpus of recorded replies the tests and `bench replies` run.

pub mod corpus;
pub mod reply;
pub mod validate;
