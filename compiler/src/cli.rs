//! The `satisfice` command line: a thin layer over the library crates.
//!
//! Exit codes: 0 when all is well, 1 when diagnostics (or a stale check) say otherwise,
//! 2 for usage errors (clap's own).

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use crate::check::check_paths;
use crate::compile::{AssembleError, Catalog};
use crate::diagnostic::{Code, Diagnostic, Severity, render_human, render_json, unknown_name_help};
use crate::model::Library;
use crate::{report, schema};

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
    /// Count and list assemblies: the library's, and those admissible for each decision.
    Enumerate(EnumerateArgs),
    /// Compile a decision to a program artifact (JSON) the engine loads.
    Compile(CompileArgs),
    /// Run a decision on cue values given as data.
    Run(RunArgs),
    /// Show why each slot got its component and, with data, each iteration of a run.
    Explain(ExplainArgs),
    /// The paper's book-search robot: its experiment (Table 2), then one search mission.
    Demo(DemoArgs),
}

/// Arguments of `satisfice demo`.
#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Runs of the paper's experiment.
    #[arg(long, default_value_t = 50)]
    pub trials: usize,
    /// The first seed; trial i uses seed + i, and the mission uses seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The room the book is in (office, bedroom, living_room, kitchen), or `none`.
    #[arg(long, default_value = "bedroom")]
    pub book: String,
}

/// Where manifests come from, for the commands that compile.
#[derive(Debug, clap::Args)]
pub struct ManifestArgs {
    /// Manifest files or folders to load (repeatable) [default: heuristics]
    #[arg(long = "manifests", value_name = "PATH")]
    pub manifests: Vec<PathBuf>,
}

/// The folder the compiling commands read when no `--manifests` is given.
pub const DEFAULT_MANIFESTS: &str = "heuristics";

impl ManifestArgs {
    /// The paths to load: the given ones, or the default folder. `Err` is the diagnostic for a
    /// default folder that does not exist here.
    fn paths(&self) -> Result<Vec<PathBuf>, Box<Diagnostic>> {
        if !self.manifests.is_empty() {
            return Ok(self.manifests.clone());
        }
        let default = PathBuf::from(DEFAULT_MANIFESTS);
        if default.exists() {
            return Ok(vec![default]);
        }
        Err(Box::new(
            Diagnostic::error(
                Code::NotFound,
                format!(
                    "no `--manifests` given, and the default folder `{DEFAULT_MANIFESTS}/` does not exist here"
                ),
            )
            .help(
                "pass `--manifests PATH` (a manifest file or a folder of them; repeatable), or run from the folder that holds `heuristics/`",
            ),
        ))
    }
}

/// Arguments of `satisfice enumerate`.
#[derive(Debug, clap::Args)]
pub struct EnumerateArgs {
    /// A decision whose admissible assemblies to list.
    pub decision: Option<String>,
    /// How to print.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// The most assemblies to list.
    #[arg(long, default_value_t = 10)]
    pub limit: usize,
    /// Where the manifests come from.
    #[command(flatten)]
    pub manifests: ManifestArgs,
}

/// Arguments of `satisfice compile`.
#[derive(Debug, clap::Args)]
pub struct CompileArgs {
    /// The decision to compile.
    pub decision: String,
    /// The program file to write.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// Overwrite the output even if it is not a program artifact.
    #[arg(long)]
    pub force: bool,
    /// Where the manifests come from.
    #[command(flatten)]
    pub manifests: ManifestArgs,
}

/// Arguments of `satisfice run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The decision to run.
    pub decision: String,
    /// Cue data (a `kind = "data"` manifest, TOML or JSON).
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
    /// The seed for random tie-breaking and stochastic cues.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// How to print.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Where the manifests come from.
    #[command(flatten)]
    pub manifests: ManifestArgs,
}

/// Arguments of `satisfice explain`.
#[derive(Debug, clap::Args)]
pub struct ExplainArgs {
    /// The decision to explain.
    pub decision: String,
    /// Cue data: when given, the run is shown iteration by iteration.
    #[arg(long, value_name = "FILE")]
    pub data: Option<PathBuf>,
    /// The seed for the run.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Where the manifests come from.
    #[command(flatten)]
    pub manifests: ManifestArgs,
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
    /// Machine-readable JSON (for `check`, one object per diagnostic and line).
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
        Command::Enumerate(args) => run_enumerate(&args, out, err, colour),
        Command::Compile(args) => run_compile(&args, err, colour),
        Command::Run(args) => run_run(&args, out, err, colour),
        Command::Explain(args) => run_explain(&args, out, err, colour),
        Command::Demo(args) => run_demo(&args, out, err, colour),
    }
}

/// Loads manifests (and a data file), printing any diagnostics. `Err` holds the exit code
/// when there were errors.
fn load(
    manifests: &ManifestArgs,
    data: Option<&std::path::Path>,
    err: &mut dyn Write,
    colour: bool,
) -> Result<crate::check::Checked, u8> {
    let mut paths = match manifests.paths() {
        Ok(p) => p,
        Err(diag) => return Err(report_error(err, colour, diag)),
    };
    if let Some(d) = data {
        paths.push(d.to_path_buf());
    }
    let checked = check_paths(&paths);
    if !checked.diagnostics.is_empty() {
        let _ = write!(
            err,
            "{}",
            render_human(&checked.diagnostics, &checked.sources, colour)
        );
    }
    if checked.failed(false) {
        return Err(1);
    }
    Ok(checked)
}

fn report_error(err: &mut dyn Write, colour: bool, diag: impl Into<Box<Diagnostic>>) -> u8 {
    let diag: Box<Diagnostic> = diag.into();
    let _ = write!(
        err,
        "{}",
        render_human(&[*diag], &crate::source::Sources::default(), colour)
    );
    1
}

/// What a data-driven run yields: the program, the alternatives' names, the outcome, the trace.
type DataRun = (
    crate::compile::Compiled,
    Vec<String>,
    satisfice_engine::OwnedDecision,
    satisfice_engine::Trace,
);

/// The decision named on the command line, or a diagnostic.
fn find_decision<'w>(
    checked: &'w crate::check::Checked,
    id: &str,
) -> Result<&'w crate::resolve::Located<crate::manifest::DecisionManifest>, Box<Diagnostic>> {
    checked.workspace.decision(id).ok_or_else(|| {
        Diagnostic::error(
            Code::NoSuchDecision,
            format!("no decision `{id}` is loaded"),
        )
        .help(unknown_name_help(
            "decision",
            id,
            checked
                .workspace
                .decisions
                .iter()
                .map(|d| d.item.id.as_str()),
        ))
        .into()
    })
}

fn assemble_diagnostic(e: &AssembleError) -> Diagnostic {
    let code = match e {
        AssembleError::Lower(_) => Code::NoImplementation,
        AssembleError::UnknownDecision(_) => Code::NoSuchDecision,
        _ => Code::NoAdmissible,
    };
    Diagnostic::error(code, e.to_string()).help(match e {
        AssembleError::Lower(_) => {
            "the engine runs the paper library's components; use them, or run the decision through a host that implements this one"
        }
        _ => "run `satisfice check` on the manifests for the full diagnosis",
    })
}

fn run_enumerate(
    args: &EnumerateArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
    colour: bool,
) -> u8 {
    let checked = match load(&args.manifests, None, err, colour) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let listing = match &args.decision {
        Some(id) => match find_decision(&checked, id) {
            Ok(d) => Some(&d.item),
            Err(diag) => return report_error(err, colour, diag),
        },
        None => None,
    };
    let lib = Library::new(&checked.workspace);
    let decisions: Vec<&crate::manifest::DecisionManifest> = match listing {
        Some(d) => vec![d],
        None => checked
            .workspace
            .decisions
            .iter()
            .map(|d| &d.item)
            .collect(),
    };
    match report::enumerate(&lib, &decisions, listing, args.limit) {
        Ok(r) => {
            let text = match args.format {
                Format::Human => report::render_enumerate(&r),
                Format::Json => {
                    format!("{}\n", serde_json::to_string_pretty(&r).unwrap_or_default())
                }
            };
            let _ = write!(out, "{text}");
            0
        }
        Err(message) => report_error(
            err,
            colour,
            Diagnostic::error(Code::SizeBound, message).help("run `satisfice check` for details"),
        ),
    }
}

fn run_compile(args: &CompileArgs, err: &mut dyn Write, colour: bool) -> u8 {
    let checked = match load(&args.manifests, None, err, colour) {
        Ok(c) => c,
        Err(code) => return code,
    };
    if let Err(diag) = find_decision(&checked, &args.decision) {
        return report_error(err, colour, diag);
    }
    let catalog = Catalog::new(&checked.workspace);
    let compiled = match catalog.compile(&args.decision) {
        Ok(c) => c,
        Err(e) => return report_error(err, colour, assemble_diagnostic(&e)),
    };
    // Never overwrite a file that is not a program artifact unless told to.
    if !args.force {
        if let Ok(existing) = std::fs::read_to_string(&args.output) {
            let artifact = serde_json::from_str::<serde_json::Value>(&existing)
                .ok()
                .is_some_and(|v| v.get("format_version").is_some());
            if !artifact {
                return report_error(
                    err,
                    colour,
                    Diagnostic::error(
                        Code::OutputExists,
                        format!(
                            "`{}` exists and is not a program artifact",
                            args.output.display()
                        ),
                    )
                    .help("choose another output file, or pass --force to overwrite it"),
                );
            }
        }
    }
    let text = compiled.program.to_json() + "\n";
    let tmp = args.output.with_extension("tmp-satisfice");
    let written = std::fs::write(&tmp, &text).and_then(|()| std::fs::rename(&tmp, &args.output));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return report_error(
            err,
            colour,
            Diagnostic::error(
                Code::ReadFailed,
                format!("cannot write `{}`: {e}", args.output.display()),
            )
            .help("check that the folder exists and is writable"),
        );
    }
    let _ = writeln!(
        err,
        "wrote {} ({} decision{}, format version {})",
        args.output.display(),
        compiled.program.subprograms.len(),
        plural(compiled.program.subprograms.len()),
        compiled.program.format_version
    );
    0
}

/// Compiles and runs a decision on a data file; returns what `run` and `explain` need.
fn run_on_data(
    checked: &crate::check::Checked,
    decision: &str,
    data_path: &std::path::Path,
    seed: u64,
) -> Result<DataRun, Box<Diagnostic>> {
    let d = find_decision(checked, decision)?;
    let name = data_path.display().to_string();
    // The data file was loaded with the manifests, perhaps under another spelling of its path.
    let file = checked.sources.find_path(data_path);
    let data = checked
        .workspace
        .data
        .iter()
        .find(|x| Some(x.file) == file)
        .ok_or_else(|| {
            Box::new(
                Diagnostic::error(Code::BadCueData, format!("`{name}` holds no cue data"))
                    .help("pass a `kind = \"data\"` manifest"),
            )
        })?;
    if data.item.decision != decision {
        return Err(Box::new(
            Diagnostic::error(
                Code::BadCueData,
                format!(
                    "`{name}` is data for `{}`, not `{decision}`",
                    data.item.decision
                ),
            )
            .help(format!(
                "run `{}` with it, or pass data for `{decision}`",
                data.item.decision
            )),
        ));
    }
    let catalog = Catalog::new(&checked.workspace);
    let compiled = match &data.item.alternatives {
        Some(list) => catalog.compile_with_alternatives(decision, list.clone()),
        None => catalog.compile(decision),
    }
    .map_err(|e| Box::new(assemble_diagnostic(&e)))?;
    let mut cues = crate::data::DataCues::new(&d.item.gap, &data.item);
    let alternatives = cues.alternatives.clone();
    let mut trace = satisfice_engine::Trace::new();
    let mut dyn_cues = cues.as_dyn();
    let outcome = satisfice_engine::Machine::new()
        .run_with(
            &compiled.program,
            satisfice_engine::Options::seed(seed),
            &mut dyn_cues,
            &mut trace,
        )
        .to_owned();
    Ok((compiled, alternatives, outcome, trace))
}

fn run_run(args: &RunArgs, out: &mut dyn Write, err: &mut dyn Write, colour: bool) -> u8 {
    let checked = match load(&args.manifests, Some(&args.data), err, colour) {
        Ok(c) => c,
        Err(code) => return code,
    };
    match run_on_data(&checked, &args.decision, &args.data, args.seed) {
        Ok((_, names, outcome, _)) => {
            let r = report::RunReport::new(&args.decision, args.seed, &names, &outcome);
            let text = match args.format {
                Format::Human => report::render_run(&r),
                Format::Json => format!("{}\n", serde_json::to_string(&r).unwrap_or_default()),
            };
            let _ = write!(out, "{text}");
            0
        }
        Err(diag) => report_error(err, colour, diag),
    }
}

fn run_explain(args: &ExplainArgs, out: &mut dyn Write, err: &mut dyn Write, colour: bool) -> u8 {
    let checked = match load(&args.manifests, args.data.as_deref(), err, colour) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let d = match find_decision(&checked, &args.decision) {
        Ok(d) => d,
        Err(diag) => return report_error(err, colour, diag),
    };
    let catalog = Catalog::new(&checked.workspace);
    let lib = catalog.library();
    let (compiled, run) = match &args.data {
        Some(path) => match run_on_data(&checked, &args.decision, path, args.seed) {
            Ok((compiled, names, outcome, trace)) => (compiled, Some((names, outcome, trace))),
            Err(diag) => return report_error(err, colour, diag),
        },
        None => match catalog.compile(&args.decision) {
            Ok(c) => (c, None),
            Err(e) => return report_error(err, colour, assemble_diagnostic(&e)),
        },
    };
    let mut text = String::new();
    if let Some((full, pinned)) = report::admissible_counts(lib, &d.item) {
        text.push_str(&format!(
            "{} admissible assemblies of the library meet the gap of `{}`; {} keep its pins\n\n",
            full, d.item.id, pinned
        ));
    }
    let decisions: Vec<(
        &crate::manifest::DecisionManifest,
        &crate::select::Selection,
    )> = compiled
        .selections
        .iter()
        .filter_map(|(id, s)| catalog.decision(id).map(|m| (m, s)))
        .collect();
    text.push_str(&report::render_selection(lib, &decisions));
    if let Some((names, outcome, trace)) = run {
        text.push_str(&format!("\nrun with seed {}\n", args.seed));
        text.push_str(&report::render_trace(&compiled, &names, &trace));
        text.push_str(&report::render_run(&report::RunReport::new(
            &args.decision,
            args.seed,
            &names,
            &outcome,
        )));
    }
    let _ = write!(out, "{text}");
    0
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

fn run_demo(args: &DemoArgs, out: &mut dyn Write, err: &mut dyn Write, colour: bool) -> u8 {
    use crate::robot::{ROOMS, Robot, World};
    let book = match args.book.as_str() {
        "none" => None,
        room if ROOMS.contains(&room) => Some(room),
        other => {
            return report_error(
                err,
                colour,
                Diagnostic::error(Code::NoSuchDecision, format!("no room `{other}`")).help(
                    unknown_name_help("room", other, ROOMS.iter().copied().chain(["none"])),
                ),
            );
        }
    };
    let mut robot = match Robot::new() {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            return 1;
        }
    };
    let _ = writeln!(
        out,
        "Started: Decide-On-Objects compiled, Decide-On-Room assembled at run time in {:.1} µs\n",
        robot.assembly_time.as_secs_f64() * 1e6
    );
    let step = (args.trials / 10).max(1);
    let show_progress = args.trials >= 1000;
    let experiment = robot.experiment(args.trials, args.seed, |done| {
        if show_progress && (done % step == 0 || done == args.trials) {
            let _ = writeln!(err, "  experiment: {done}/{} trials", args.trials);
        }
    });
    match experiment {
        Ok(e) => {
            let _ = write!(out, "{}", e.render());
        }
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            return 1;
        }
    }
    let world = World::paper(book);
    let where_ = book.map_or("nowhere".to_owned(), |r| format!("object_5 in the {r}"));
    let _ = writeln!(
        out,
        "\nOne mission (the book is {where_}, seed {}):",
        args.seed
    );
    let mission = robot.mission(world, args.seed);
    let _ = write!(out, "{}", mission.render());
    0
}
