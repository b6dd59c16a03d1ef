//! The `satisfice` command; see [`satisfice_cli`]. It lives in the root package so that
//! `cargo install --path .` (what pre-commit runs for a Rust hook) installs it.

fn main() -> std::process::ExitCode {
    satisfice_cli::main()
}
