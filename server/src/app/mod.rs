//! The use cases (layer 5): running an episode, evaluating a program, planning sessions,
//! learning runs and experiments, and their events relayed between processes. Each lives once here, takes typed input and returns typed
//! output; the edges (HTTP and the command line) are thin doors onto it.
//! It imports the store, the LLM, domains, the guest side and the pure core, never an edge.

pub mod deletes;
pub mod domains;
pub mod episode;
pub mod evaluate;
pub mod evidence;
pub mod experiments;
pub mod fit;
pub mod jobs;
pub mod learn;
pub mod metrics;
pub mod modelsets;
pub mod relay;
pub mod sessions;
pub mod simulate;
