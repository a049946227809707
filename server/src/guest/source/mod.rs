//! Untrusted source as it arrives: `reply` reads an LLM's reply (or any submitted program) the
//! way a person would, `validate` checks what is kept against the allow-lists before rustc sees
//! it, `corpus` loads the corpus of recorded replies the tests and `bench replies` run, and `fit`
//! finds a program's draw sites, builds the source that names them, and writes fitted numbers
//! back.

pub mod corpus;
pub mod fit;
pub mod reply;
pub mod validate;
