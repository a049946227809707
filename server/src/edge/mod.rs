//! The edges (layer 6): the HTTP service, the command line, the configuration they read and
//! the telemetry they start. They parse, call a use case of `app`, and render; nothing below
//! imports them.

pub mod cli;
pub mod config;
pub mod http;
pub mod telemetry;
