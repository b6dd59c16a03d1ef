//! The `satisfice` command line: a thin layer over the library crates.
//!
//! Exit codes: 0 when all is well, 1 when diagnostics (or a stale check) say otherwise,
//! 2 for usage errors (clap's own).

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use crate::check::check_paths;
use crate::diagnostic::{Severity, render_human, render_json};
use crate::schema;

/// Value-based decision heuristics: check, compile and run TOML heuristics.
#[derive(Debug, Parser)]
#[command(name = "satisfice", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check manifests: TOML syntax, schema, names, domains and cycles.
    Check(CheckArgs),
    /// Write the JSON Schemas of the manifest formats.
    Schema(SchemaArgs),
}

/// Arguments of `satisfice check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Manifest files, or folders searched for `.toml` files.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Treat warnings as errors (`--deny warnings`).
    #[arg(long, value_enum)]
    pub deny: Option<Deny>,
}

/// Arguments of `satisfice schema`.
#[derive(Debug, clap::Args)]
pub struct SchemaArgs {
    /// The folder to write into.
    #[arg(long, default_value = "schemas")]
    pub dir: PathBuf,
    /// Write nothing; exit 1 if any file differs from what would be written.
    #[arg(long)]
    pub check: bool,
}

/// Output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Rendered reports with the source underlined.
    Human,
    /// One JSON object per line.
    Json,
}

/// What `--deny` may turn into errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Deny {
    /// Every warning.
    Warnings,
}

/// Runs the command line with the process's arguments and streams.
pub fn main() -> ExitCode {
    let mut out = std::io::stdout().lock();
    let mut err = std::io::stderr().lock();
    let colour = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    ExitCode::from(run(std::env::args_os(), &mut out, &mut err, colour))
}

/// Runs the command line on `args` (the first is the program name), writing to `out` and
/// `err`, and returns the exit code. `main` is this with the process's streams; tests call it
/// directly.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write, colour: bool) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = e.exit_code();
            let text = if colour {
                e.render().ansi().to_string()
            } else {
                e.render().to_string()
            };
            // Help and version go to stdout with exit 0; usage errors to stderr with exit 2.
            let _ = if code == 0 {
                write!(out, "{text}")
            } else {
                write!(err, "{text}")
            };
            return u8::try_from(code).unwrap_or(2);
        }
    };
    match cli.command {
        Command::Check(args) => run_check(&args, out, err, colour),
        Command::Schema(args) => run_schema(&args, err),
    }
}

fn run_check(args: &CheckArgs, out: &mut dyn Write, err: &mut dyn Write, colour: bool) -> u8 {
    let checked = check_paths(&args.paths);
    let deny = args.deny == Some(Deny::Warnings);
    match args.format {
        Format::Json => {
            let _ = write!(
                out,
                "{}",
                render_json(&checked.diagnostics, &checked.sources)
            );
        }
        Format::Human => {
            let _ = write!(
                err,
                "{}",
                render_human(&checked.diagnostics, &checked.sources, colour)
            );
            let errors = checked
                .diagnostics
                .iter()
                .filter(|d| d.severity == Severity::Error)
                .count();
            let warnings = checked.diagnostics.len() - errors;
            let files = checked.user_files;
            let _ = writeln!(
                err,
                "checked {files} file{}: {errors} error{}, {warnings} warning{}",
                plural(files),
                plural(errors),
                plural(warnings)
            );
        }
    }
    u8::from(checked.failed(deny))
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

fn run_schema(args: &SchemaArgs, err: &mut dyn Write) -> u8 {
    let files = schema::all();
    if args.check {
        let mut stale = Vec::new();
        for f in &files {
            let path = args.dir.join(f.file_name);
            if std::fs::read_to_string(&path).ok().as_deref() != Some(f.text.as_str()) {
                stale.push(path.display().to_string());
            }
        }
        if stale.is_empty() {
            return 0;
        }
        let _ = writeln!(
            err,
            "error: stale schemas: {}\n  help: run `cargo run -- schema` to regenerate them",
            stale.join(", ")
        );
        return 1;
    }
    if let Err(e) = std::fs::create_dir_all(&args.dir) {
        let _ = writeln!(err, "error: cannot create `{}`: {e}", args.dir.display());
        return 1;
    }
    for f in &files {
        let path = args.dir.join(f.file_name);
        if std::fs::read_to_string(&path).ok().as_deref() == Some(f.text.as_str()) {
            continue;
        }
        // Write beside the target, then rename, so a failed write never leaves half a schema.
        let tmp = args.dir.join(format!(".{}.tmp", f.file_name));
        let written = std::fs::write(&tmp, &f.text).and_then(|()| std::fs::rename(&tmp, &path));
        if let Err(e) = written {
            let _ = std::fs::remove_file(&tmp);
            let _ = writeln!(err, "error: cannot write `{}`: {e}", path.display());
            return 1;
        }
        let _ = writeln!(err, "wrote {}", path.display());
    }
    0
}
