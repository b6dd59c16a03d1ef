//! The `satisfice` command; see [`satisfice_compiler::cli`].

fn main() -> std::process::ExitCode {
    satisfice_compiler::cli::main()
}
