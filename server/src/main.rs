//! The `pomdp-coder` binary: parse the command line and run it (see `cli`).

fn main() -> std::process::ExitCode {
    pomdp_coder::cli::main()
}
