//! Native builds of built-in domain programs, so the sandbox benchmark can run the very same
//! source outside wasm and report the ratio. A benchmark's reference must be the very source
//! the sandbox runs, so this module includes the domain folders' files (Tiger, MiniGrid Lava):
//! the one place outside a domain's folder that names it, in the benchmarks' crate, never in
//! the product.

/// A domain folder's program file (no `//!` of its own), by its path under `domains/`.
macro_rules! domain_file {
    ($path:literal) => {
        include!(concat!(env!("CARGO_MANIFEST_DIR"), "/../domains/", $path));
    };
}

/// Tiger's API as the domain folder writes it (a module file of its own: it opens with `//!`).
#[path = "../../domains/tiger/api.rs"]
mod tiger_api;

/// Tiger's API and oracle, compiled into the server.
pub mod tiger {
    pub use super::tiger_api::*;
    guest_sdk::domain_codecs!();

    /// The oracle program, exported the way the generated crate root exports a guest's.
    /// (Model programs are written for the sandbox, not for the server's lints.)
    #[allow(clippy::all)]
    pub mod oracle {
        #![allow(dead_code)]
        use super::*;
        use guest_sdk::Rng;
        domain_file!("tiger/oracle.rs");
        guest_sdk::export_program!(super::__Domain;
            initial => initial_func, transition => transition_func,
            observation => observation_func, reward => reward_func);
    }
}

/// MiniGrid Lava's API as the domain folder writes it.
#[path = "../../domains/minigrid-lava/api.rs"]
#[allow(dead_code)]
mod minigrid_lava_api;

/// MiniGrid Lava's API and oracle (a grid-sized state), compiled into the server.
pub mod minigrid_lava {
    #![allow(dead_code)]
    pub use super::minigrid_lava_api::*;
    guest_sdk::domain_codecs!();

    /// The oracle program, exported the way the generated crate root exports a guest's.
    /// (Model programs are written for the sandbox, not for the server's lints.)
    #[allow(clippy::all)]
    pub mod oracle {
        use super::*;
        use guest_sdk::Rng;
        domain_file!("minigrid-lava/oracle.rs");
        guest_sdk::export_program!(super::__Domain;
            initial => initial_func, transition => transition_func,
            observation => observation_func, reward => reward_func);
    }
}

/// Draws for native runs, from a seeded ChaCha RNG (what the sandbox's sample mode does).
pub struct NativeDraws(pub rand_chacha::ChaCha8Rng);

impl guest_sdk::ChoiceSource for NativeDraws {
    fn choose(&mut self, weights: &[f64]) -> usize {
        use rand::Rng;
        let total: f64 = weights.iter().sum();
        let mut target = self.0.random::<f64>() * total;
        for (i, w) in weights.iter().enumerate() {
            if *w > 0.0 {
                if target < *w {
                    return i;
                }
                target -= w;
            }
        }
        weights.iter().rposition(|w| *w > 0.0).unwrap_or(0)
    }

    fn choose_uniform(&mut self, n: u32) -> u32 {
        use rand::Rng;
        self.0.random_range(0..n)
    }

    fn uniform01(&mut self) -> f64 {
        use rand::Rng;
        self.0.random::<f64>()
    }
}
