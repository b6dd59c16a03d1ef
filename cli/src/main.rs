//! The `satisfice` command; see [`satisfice_cli`].

fn main() -> std::process::ExitCode {
    satisfice_cli::main()
}
