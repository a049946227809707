//! The pure core (layer 1): planning, coverage, the learning tree, the seed mixer, planner
//! settings and their bounds, fitting a program's probabilities (EM over its enumerated paths),
//! and the OpenAPI schemas of these types.
//!
//! Nothing here does IO, is async or names an IO crate (a test greps for them), and every
//! random draw comes from a generator its caller passes in, so all of it is unit-tested and
//! deterministic under a seed. It imports nothing from the layers above.

pub mod coverage;
pub mod evidence;
pub mod fit;
pub mod plan;
pub mod schema;
pub mod seeds;
pub mod settings;
pub mod tree;
