//! The `pomdp-coder` binary: parse the command line and run it (see `cli`).

fn main() -> std::process::ExitCode {
    few_allocator_arenas();
    pomdp_coder::edge::cli::main()
}

/// Bounds glibc's malloc arenas by the number of cores (its default is eight per core), before
/// any thread starts. Each of the server's many blocking threads would otherwise take an arena
/// of its own, and a freed session's memory, scattered over them, stays resident: measured with
/// 20 clients playing Lava sessions for 20 s and every session deleted after, 85 MiB resident
/// against 42 MiB idle by default, 46 MiB with two arenas, at the same pairs per second.
fn few_allocator_arenas() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        let arenas = libc::c_int::try_from(cores.max(2)).unwrap_or(libc::c_int::MAX);
        // SAFETY: mallopt only changes the allocator's tuning; called before any thread starts.
        unsafe {
            libc::mallopt(libc::M_ARENA_MAX, arenas);
        }
    }
}
