//! The host/guest ABI, shared by both sides (the server imports these constants).
//!
//! A guest module exports `memory` and two functions:
//! - `pc_input(len: u32) -> u32`: makes room for at least `len` input bytes and returns where to
//!   write them (the buffer stays put until a larger one is asked for, so the host asks only when
//!   an input is longer than any before);
//! - `pc_run(op: u32, len: u32, draws: u32) -> u64`: runs operation `op` on the first `len` input
//!   bytes, its draws answered as `draws` says ([`DRAWS_REPLAYED`], [`DRAWS_SAMPLED`],
//!   [`DRAWS_SAMPLED_FRESH`]), and returns where the result (or, on a bad status, an error
//!   message) lies and the status, packed by [`pack`]: one wasm call per model call.
//!
//! It may import only these functions of module [`IMPORT_MODULE`]:
//! - `choose(weights_ptr: u32, n: u32) -> u32` (weights are `n` little-endian `f64`s),
//! - `choose_uniform(n: u32) -> u32`,
//! - `uniform01() -> f64`: the three answer one draw each (every draw of a replayed call);
//! - `random_words(ptr: u32, n: u32)`: writes `n` little-endian 32-bit words of the host's
//!   generator at `ptr` (a sampled call's draws come from a pool of these, see
//!   [`crate::sampling`]);
//! - `panic(msg_ptr: u32, msg_len: u32)` (the panic hook's message, just before the trap);
//! - `site(k: u32)`: the next choice point is draw site `k` of the program's source (only a
//!   fitting build calls it, and only when its draws are replayed).
//!
//! Inputs and outputs are bounded by [`MAX_IO_BYTES`]; the host checks every pointer and length.

/// The import module name.
pub const IMPORT_MODULE: &str = "pomdp";
/// The imports a guest may have, with their parameter and result types (`i32`, `i64`, `f64`).
pub const IMPORTS: [(&str, &[&str], &[&str]); 6] = [
    ("choose", &["i32", "i32"], &["i32"]),
    ("choose_uniform", &["i32"], &["i32"]),
    ("uniform01", &[], &["f64"]),
    ("random_words", &["i32", "i32"], &[]),
    ("panic", &["i32", "i32"], &[]),
    ("site", &["i32"], &[]),
];

/// `pc_run`'s `draws`: every draw is a choice point answered by the host (`choose`,
/// `choose_uniform`, `uniform01`), which replays or records it.
pub const DRAWS_REPLAYED: u32 = 0;
/// `pc_run`'s `draws`: the guest samples each draw from the host's random words, asking for more
/// (`random_words`) when its pool runs out; words left over serve the next sampled call.
pub const DRAWS_SAMPLED: u32 = 1;
/// `pc_run`'s `draws`: as [`DRAWS_SAMPLED`], the words left over from earlier calls dropped
/// first (the host's generator was reseeded).
pub const DRAWS_SAMPLED_FRESH: u32 = 2;
/// The most words one `random_words` call may ask for.
pub const MAX_RANDOM_WORDS: u32 = 1024;

/// The exports a guest must have.
pub const EXPORT_INPUT: &str = "pc_input";
pub const EXPORT_RUN: &str = "pc_run";
pub const EXPORT_MEMORY: &str = "memory";

/// Operations 0..=3 run a model kind (see [`crate::ModelKind::op`]) on a condition.
/// [`OP_EXPERT`] runs a domain's demonstrator on a state and a step number.
/// `OP_JSON_TO_WIRE + t` converts JSON text to wire bytes of type `t`.
pub const OP_JSON_TO_WIRE: u32 = 16;
/// `OP_WIRE_TO_JSON + t` converts wire bytes of type `t` to JSON text.
pub const OP_WIRE_TO_JSON: u32 = 32;
/// A domain's demonstrator (`expert_func`, see [`crate::Export::Expert`]): a `State` and a
/// `usize` step number in, an `Action` out.
pub const OP_EXPERT: u32 = 8;
/// The domain's empty state, encoded (no input).
pub const OP_EMPTY_STATE: u32 = 48;

/// Value types for the conversion operations.
pub const TYPE_STATE: u32 = 0;
pub const TYPE_ACTION: u32 = 1;
pub const TYPE_OBSERVATION: u32 = 2;
/// `(f64, bool)`: a reward and whether the episode is done.
pub const TYPE_REWARD: u32 = 3;

/// `pc_run` statuses.
pub const STATUS_OK: u32 = 0;
/// The input did not decode (the output holds the reason).
pub const STATUS_BAD_INPUT: u32 = 1;
/// The program does not define this operation.
pub const STATUS_UNSUPPORTED: u32 = 2;
/// The output is longer than [`MAX_IO_BYTES`].
pub const STATUS_TOO_LARGE: u32 = 3;

/// Packs `pc_run`'s result: `ptr << 32 | status << 24 | len` (`len` < 2^24).
#[inline]
pub fn pack(ptr: u32, status: u32, len: u32) -> u64 {
    ((ptr as u64) << 32) | (((status & 0xFF) as u64) << 24) | (len & 0xFF_FFFF) as u64
}

/// Unpacks `pc_run`'s result into `(ptr, status, len)`.
pub fn unpack(packed: u64) -> (u32, u32, u32) {
    (
        (packed >> 32) as u32,
        ((packed >> 24) & 0xFF) as u32,
        (packed & 0xFF_FFFF) as u32,
    )
}

/// The most bytes an input or an output may have.
pub const MAX_IO_BYTES: u32 = 1 << 20;
/// The most alternatives one choice point may have.
pub const MAX_CHOICES: u32 = 1 << 16;

/// The guest side of the ABI: buffers, the export bodies, and the imports behind `Rng`.
#[cfg(target_arch = "wasm32")]
#[doc(hidden)]
pub mod guest {
    use std::cell::{Cell, RefCell};

    #[link(wasm_import_module = "pomdp")]
    unsafe extern "C" {
        #[link_name = "choose"]
        fn host_choose(weights_ptr: *const f64, n: u32) -> u32;
        #[link_name = "choose_uniform"]
        fn host_choose_uniform(n: u32) -> u32;
        #[link_name = "uniform01"]
        fn host_uniform01() -> f64;
        #[link_name = "random_words"]
        fn host_random_words(ptr: *mut u32, n: u32);
        #[link_name = "panic"]
        fn host_panic(ptr: *const u8, len: u32);
        #[link_name = "site"]
        fn host_site(site: u32);
    }

    /// Words in a pool: one `random_words` call per this many words drawn.
    const POOL_WORDS: usize = 64;

    /// The host's random words not yet drawn from.
    struct Pool {
        words: [u32; POOL_WORDS],
        next: usize,
    }

    thread_local! {
        static INPUT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
        static OUTPUT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
        static POOL: RefCell<Pool> = const {
            RefCell::new(Pool { words: [0; POOL_WORDS], next: POOL_WORDS })
        };
        /// Whether this call's draws are sampled here (else each one is asked of the host).
        static SAMPLED: Cell<bool> = const { Cell::new(false) };
    }

    /// Whether this call's draws are sampled here from the pool.
    #[inline]
    pub fn sampled() -> bool {
        SAMPLED.get()
    }

    /// The pool's words, refilled by the host as they run out.
    pub struct PoolWords;

    impl crate::sampling::Words for PoolWords {
        #[inline]
        fn next_u32(&mut self) -> u32 {
            POOL.with(|pool| {
                let mut pool = pool.borrow_mut();
                if pool.next == POOL_WORDS {
                    // SAFETY: the host writes exactly `POOL_WORDS` words into the live array.
                    unsafe { host_random_words(pool.words.as_mut_ptr(), POOL_WORDS as u32) };
                    pool.next = 0;
                }
                let word = pool.words[pool.next];
                pool.next += 1;
                word
            })
        }
    }

    #[inline]
    pub fn choose(weights: &[f64]) -> usize {
        // SAFETY: the pointer and length describe a live slice; the host only reads it.
        unsafe { host_choose(weights.as_ptr(), weights.len() as u32) as usize }
    }

    #[inline]
    pub fn choose_uniform(n: u32) -> u32 {
        // SAFETY: no memory is shared.
        unsafe { host_choose_uniform(n) }
    }

    #[inline]
    pub fn uniform01() -> f64 {
        // SAFETY: no memory is shared.
        unsafe { host_uniform01() }
    }

    #[inline]
    pub fn site(site: u32) {
        // SAFETY: no memory is shared.
        unsafe { host_site(site) }
    }

    fn install_panic_hook() {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| {
            std::panic::set_hook(Box::new(|info| {
                let message = info.to_string();
                // SAFETY: the pointer and length describe a live string; the host only reads it.
                unsafe { host_panic(message.as_ptr(), message.len() as u32) }
            }));
        });
    }

    /// Body of `pc_input`: grows the input buffer to at least `len` bytes, never shrinks it.
    pub fn input(len: u32) -> u32 {
        install_panic_hook();
        let len = len.min(super::MAX_IO_BYTES) as usize;
        INPUT.with(|buf| {
            let mut buf = buf.borrow_mut();
            if buf.len() < len {
                buf.resize(len, 0);
            }
            buf.as_mut_ptr() as u32
        })
    }

    /// Body of `pc_run`: runs `dispatch` on the first `len` input bytes, its output appended to
    /// the output buffer (kept from call to call, so a call allocates nothing once the buffer is
    /// large enough), and returns where the result lies, with the status, packed.
    #[inline]
    pub fn run(
        op: u32,
        len: u32,
        draws: u32,
        dispatch: impl FnOnce(u32, &[u8], &mut crate::Rng, &mut Vec<u8>) -> crate::glue::RunInto,
    ) -> u64 {
        install_panic_hook();
        SAMPLED.set(draws != super::DRAWS_REPLAYED);
        if draws == super::DRAWS_SAMPLED_FRESH {
            POOL.with_borrow_mut(|pool| pool.next = POOL_WORDS);
        }
        INPUT.with_borrow(|input| {
            OUTPUT.with_borrow_mut(|out| {
                out.clear();
                let used = &input[..(len as usize).min(input.len())];
                let mut status = match dispatch(op, used, &mut crate::Rng::__from_host(), out) {
                    Ok(()) => super::STATUS_OK,
                    // The failure's message is in `out`.
                    Err(status) => status,
                };
                if out.len() > super::MAX_IO_BYTES as usize {
                    status = super::STATUS_TOO_LARGE;
                }
                let len = out.len().min(super::MAX_IO_BYTES as usize) as u32;
                super::pack(out.as_ptr() as u32, status, len)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pack_and_unpack_round_trip_at_the_limits_of_each_field() {
        let lens = [0, 1, MAX_IO_BYTES, 0xFF_FFFF];
        let ptrs = [0, 1, 0x8000_0000, u32::MAX];
        for status in [
            STATUS_OK,
            STATUS_BAD_INPUT,
            STATUS_UNSUPPORTED,
            STATUS_TOO_LARGE,
            0xFF,
        ] {
            for ptr in ptrs {
                for len in lens {
                    assert_eq!(unpack(pack(ptr, status, len)), (ptr, status, len));
                }
            }
        }
    }

    #[test]
    fn an_oversized_status_or_length_is_masked_without_spilling_into_its_neighbours() {
        // A length of 2^24 has no room: it wraps to 0 and leaves the status alone.
        assert_eq!(unpack(pack(7, STATUS_OK, 1 << 24)), (7, STATUS_OK, 0));
        assert_eq!(
            unpack(pack(7, STATUS_BAD_INPUT, (1 << 24) | 5)),
            (7, STATUS_BAD_INPUT, 5)
        );
        // A status above 255 keeps its low byte and leaves the pointer alone.
        assert_eq!(
            unpack(pack(7, 0x100 | STATUS_TOO_LARGE, 9)),
            (7, STATUS_TOO_LARGE, 9)
        );
        assert_eq!(pack(u32::MAX, u32::MAX, u32::MAX), u64::MAX);
    }

    #[test]
    fn every_input_or_output_length_fits_the_packed_length_field() {
        // `pc_run` caps its output at MAX_IO_BYTES and packs that length in 24 bits.
        const { assert!(MAX_IO_BYTES <= 0xFF_FFFF) };
        let (_, _, len) = unpack(pack(0, STATUS_TOO_LARGE, MAX_IO_BYTES));
        assert_eq!(len, MAX_IO_BYTES);
    }

    #[test]
    fn operation_codes_do_not_collide() {
        let mut ops: Vec<u32> = crate::ModelKind::ALL.iter().map(|k| k.op()).collect();
        ops.push(OP_EXPERT);
        ops.push(OP_EMPTY_STATE);
        for ty in [TYPE_STATE, TYPE_ACTION, TYPE_OBSERVATION, TYPE_REWARD] {
            ops.push(OP_JSON_TO_WIRE + ty);
            ops.push(OP_WIRE_TO_JSON + ty);
        }
        let mut unique = ops.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), ops.len(), "{ops:?}");
        // The kinds are operations 0..=3, below every other operation.
        assert!(crate::ModelKind::ALL.iter().all(|k| k.op() < OP_EXPERT));
    }

    #[test]
    fn statuses_are_distinct_and_fit_one_byte() {
        let statuses = [
            STATUS_OK,
            STATUS_BAD_INPUT,
            STATUS_UNSUPPORTED,
            STATUS_TOO_LARGE,
        ];
        for (i, a) in statuses.iter().enumerate() {
            assert!(*a <= 0xFF);
            assert!(statuses[i + 1..].iter().all(|b| a != b));
        }
        let modes = [DRAWS_REPLAYED, DRAWS_SAMPLED, DRAWS_SAMPLED_FRESH];
        assert!(modes[0] != modes[1] && modes[1] != modes[2] && modes[0] != modes[2]);
    }

    /// The guest's import declarations are only compiled for wasm; their names are checked here
    /// against [`IMPORTS`], the list the host validates a module's imports by.
    #[test]
    fn the_guest_declares_exactly_the_imports_the_host_allows() {
        let source = include_str!("abi.rs");
        let module = format!("#[link(wasm_import_module = \"{IMPORT_MODULE}\")]");
        assert!(
            source.contains(&module),
            "the guest imports from another module"
        );
        let declared: Vec<&str> = source
            .lines()
            .filter_map(|line| line.trim().strip_prefix("#[link_name = \""))
            .filter_map(|rest| rest.strip_suffix("\"]"))
            .collect();
        let allowed: Vec<&str> = IMPORTS.iter().map(|(name, _, _)| *name).collect();
        assert_eq!(declared, allowed);
        for (name, params, results) in IMPORTS {
            let types = params.iter().chain(results);
            assert!(
                types.into_iter().all(|t| ["i32", "i64", "f64"].contains(t)),
                "{name}"
            );
        }
    }
}
