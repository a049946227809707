//! The one seed mixer: every seeded draw in the service (an episode's steps, a stored session's
//! steps, a learning run's nodes) gets its own seed from [`derive()`]`(seed, index, draw)`, so
//! that a draw depends only on what it is for and where it happens, never on how many draws came
//! before it. That is what lets a stored session resume from its row and an episode be replayed
//! from any step.
//!
//! The few seeds that are not drawn by `derive` are made here too, each by a named function
//! whose value never changes: a series of episodes from one seed ([`nth`]), an experiment's
//! common worlds ([`experiment_world`]), a demonstrator's own draws ([`demonstrator`]) and a
//! guest instance's generations of sampled words ([`generation`]).
//!
//! The formula is the one stored planning sessions have always used (they resume on it): it
//! must not change. A learning run started before the learning loop used it (it had a weaker
//! mixer of its own) draws differently when it is resumed now.

/// What a draw is for; mixed into its seed, so draws for different purposes at the same index
/// are independent. The values are part of stored sessions' meaning: never renumber them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Draw {
    /// The model set's instance as it starts (the initial belief), and the world's start.
    Init = 1,
    /// The particle filter's update after step k (and a belief rebuilt after it emptied).
    Filter = 2,
    /// The planner's choice at step k (and a random action when the belief was lost).
    Plan = 3,
    /// The simulated world's step k.
    World = 4,
    /// A command-line episode's planner-and-filter seed, from its seed (which seeds the world).
    Episode = 5,
    /// A policy's own random draws at step k (random, behavior cloning, direct LLM).
    Policy = 6,
    /// A learning run's draws for one model kind (index: the kind's number).
    LearnKind = 7,
    /// A learning node's proposer draws (index: the node's sequence number).
    Propose = 8,
    /// The samples a learning node's first prompt shows.
    Shown = 9,
    /// The draws that score a learning node's program.
    Score = 10,
    /// The particle estimate of an episode's evidence (index: the episode's number).
    Evidence = 11,
}

/// A seed for the draws `draw` is for at `index` (a step, a node) of whatever `seed` seeds: the
/// inputs combined with odd constants, then the splitmix64 finalizer, so that neighbouring
/// indices and purposes give unrelated seeds.
pub fn derive(seed: u64, index: usize, draw: Draw) -> u64 {
    let mut z = seed
        ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (draw as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Episode `k` of a series seeded `seed` (the command line's episodes, `play`, demonstrations):
/// `seed + k`, so that `--seed 3` plays the worlds `--seed 0` plays from its fourth episode.
pub fn nth(seed: u64, k: usize) -> u64 {
    seed.wrapping_add(k as u64)
}

/// Episode `k` of learning seed `s` of an experiment plays the world seeded
/// `s · WORLD_STRIDE + k`, whatever the method: so every method meets the same worlds, seed 0's
/// worlds are those of `pomdp-coder episode --seed 0`, and a replay of fewer episodes meets the
/// same ones.
pub const WORLD_STRIDE: u64 = 10_000;

/// The world seed of episode `episode` of an experiment's learning seed `seed`.
pub fn experiment_world(seed: usize, episode: usize) -> u64 {
    seed as u64 * WORLD_STRIDE + episode as u64
}

/// Mixed into the seed of a demonstrator's own instance and its planner's draws, so that they
/// are apart from the world's.
const DEMONSTRATOR: u64 = 0x5851_F42D_4C95_7F2D;

/// The seed of a demonstrator's own draws, for a world seeded `seed`.
pub fn demonstrator(seed: u64) -> u64 {
    seed ^ DEMONSTRATOR
}

/// The seed of the `generation`-th instance a guest program's handle makes from `seed` (a
/// failed instance is replaced by the next generation, which draws other words).
pub fn generation(seed: u64, generation: u64) -> u64 {
    seed ^ generation.wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_formula_is_the_one_stored_sessions_resume_on() {
        // Values of the stored sessions' mixer before it moved here (computed apart from this code); a change breaks every
        // stored session's resumption.
        assert_eq!(derive(0, 0, Draw::Init), 0x8209_B480_FAED_1B10);
        assert_eq!(derive(7, 3, Draw::Plan), 0xE792_2A7A_BB3F_0322);
        assert_eq!(derive(u64::MAX, 12, Draw::World), 0xA4B7_F868_D3EA_5B32);
    }

    #[test]
    fn the_named_seeds_keep_their_values() {
        // What experiments, demonstrations and guest instances were seeded with before these
        // moved here: a change would make other worlds and other draws.
        assert_eq!(nth(5, 3), 8);
        assert_eq!(experiment_world(2, 7), 20_007);
        assert_eq!(demonstrator(1), 0x5851_F42D_4C95_7F2C);
        assert_eq!(generation(9, 0), 9);
        assert_eq!(generation(0, 1), 0x9E37_79B9_7F4A_7C15);
    }

    #[test]
    fn indices_and_purposes_give_different_seeds() {
        let mut seen = std::collections::HashSet::new();
        for index in 0..100 {
            for draw in [Draw::Init, Draw::Filter, Draw::Plan, Draw::World] {
                assert!(seen.insert(derive(42, index, draw)));
            }
        }
    }
}
