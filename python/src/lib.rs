//! The Python extension module `satisfice._satisfice`, which the package `satisfice`
//! re-exports: catalogs, programs, machines, explain traces and the tournament, over the same
//! engine and compiler as the Rust API. Diagnostics become `satisfice.SatisficeError`.

use std::collections::HashMap;

use pyo3::buffer::PyBuffer;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use satisfice_compiler::Catalog as RustCatalog;
use satisfice_compiler::check::{Checked, check_paths, check_texts};
use satisfice_compiler::diagnostic::{Code, Diagnostic, Severity, error_chain, render_plain};
use satisfice_compiler::manifest::DecisionManifest;
use satisfice_compiler::source::Sources;
use satisfice_engine::{
    Binding, Cue, CueError, Machine as RustMachine, Options, Rng, Trace, ValidProgram,
};

create_exception!(
    _satisfice,
    SatisficeError,
    PyException,
    "A failure with diagnostics: `code`, `message`, `file`, `line` and `column` of the first, and `diagnostics`, a list of dicts with those keys (and `severity`, `help`)."
);

/// The exception for diagnostics (with their places in `sources`): the message lists them
/// one per line; `code`, `message`, `file`, `line` and `column` are the first one's, and
/// `diagnostics` holds a dict per diagnostic.
fn error(py: Python<'_>, diagnostics: &[Diagnostic], sources: &Sources) -> PyErr {
    let err = SatisficeError::new_err(render_plain(diagnostics, sources).trim_end().to_owned());
    let dicts: PyResult<Vec<Bound<'_, PyDict>>> = diagnostics
        .iter()
        .map(|d| {
            let (file, line, column) = d
                .place(sources)
                .map(|p| (p.file, p.line, p.column))
                .unwrap_or_default();
            let dict = PyDict::new(py);
            dict.set_item("code", d.code.as_str())?;
            dict.set_item(
                "severity",
                match d.severity {
                    Severity::Error => "error",
                    Severity::Warning => "warning",
                },
            )?;
            dict.set_item("message", &d.message)?;
            dict.set_item("help", d.help.as_deref().unwrap_or(""))?;
            dict.set_item("file", file)?;
            dict.set_item("line", line)?;
            dict.set_item("column", column)?;
            Ok(dict)
        })
        .collect();
    let value = err.value(py);
    let attached = dicts.and_then(|dicts| {
        if let Some(first) = dicts.first() {
            for key in ["code", "message", "file", "line", "column"] {
                value.setattr(key, first.get_item(key)?)?;
            }
        }
        value.setattr("diagnostics", PyList::new(py, dicts)?)
    });
    match attached {
        Ok(()) => err,
        Err(e) => e,
    }
}

fn one(py: Python<'_>, d: Diagnostic) -> PyErr {
    error(py, &[d], &Sources::default())
}

fn checked_error(py: Python<'_>, checked: &Checked) -> PyErr {
    error(py, &checked.diagnostics, &checked.sources)
}

/// Manifests (libraries and decisions), ready to compile and assemble decisions. Shareable
/// between threads.
#[pyclass(frozen, module = "satisfice")]
struct Catalog {
    inner: RustCatalog,
}

#[pymethods]
impl Catalog {
    /// Opens manifest files or folders. Raises SatisficeError with every diagnostic.
    #[staticmethod]
    fn open(py: Python<'_>, paths: Vec<String>) -> PyResult<Catalog> {
        let paths: Vec<std::path::PathBuf> = paths.iter().map(std::path::PathBuf::from).collect();
        let checked = py.detach(|| check_paths(&paths));
        if checked.failed(false) {
            return Err(checked_error(py, &checked));
        }
        Ok(Catalog {
            inner: RustCatalog::new(&checked.workspace),
        })
    }

    /// Opens manifests given as text: a dict from a name (used in diagnostics) to TOML. With
    /// no library among them, the shipped libraries are used.
    #[staticmethod]
    fn from_texts(py: Python<'_>, texts: HashMap<String, String>) -> PyResult<Catalog> {
        let mut items: Vec<(&str, &str)> = texts
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        items.sort();
        let checked = check_texts(&items);
        if checked.failed(false) {
            return Err(checked_error(py, &checked));
        }
        Ok(Catalog {
            inner: RustCatalog::new(&checked.workspace),
        })
    }

    /// The shipped libraries and the paper's decisions.
    #[staticmethod]
    fn shipped(py: Python<'_>) -> PyResult<Catalog> {
        RustCatalog::shipped()
            .map(|inner| Catalog { inner })
            .map_err(|e| one(py, Diagnostic::error(Code::Internal, e.to_string())))
    }

    /// Compiles decision `id` (and its meta-decisions) into a Program.
    fn compile(&self, py: Python<'_>, id: &str) -> PyResult<Program> {
        if self.inner.decision(id).is_none() {
            return Err(one(
                py,
                Diagnostic::error(
                    Code::NoSuchDecision,
                    format!("no decision `{id}` is loaded"),
                )
                .help("open the catalog with the manifest that declares it"),
            ));
        }
        self.inner
            .compile(id)
            .map(|c| Program::new(c.program))
            .map_err(|e| assemble_error(py, &e))
    }

    /// Assembles a decision manifest's TOML text at run time against the catalog. With
    /// `cues` (each cue of the gap by name, one value per alternative in gap order), the open
    /// slots are measured on those values: the most accurate admissible assembly against the
    /// weighted additive rule, then the least effort.
    #[pyo3(signature = (decision_toml, cues = None))]
    fn assemble(
        &self,
        py: Python<'_>,
        decision_toml: &str,
        cues: Option<std::collections::BTreeMap<String, Vec<f64>>>,
    ) -> PyResult<Program> {
        // Loaded as `check` loads a file: syntax, schema, types.
        let decision: DecisionManifest =
            satisfice_compiler::check::decision_text("decision", decision_toml).map_err(
                |boxed| {
                    let (diagnostics, sources) = *boxed;
                    error(py, &diagnostics, &sources)
                },
            )?;
        let Some(cues) = cues else {
            return self
                .inner
                .assemble(&decision.id, &decision.gap, &decision.heuristic)
                .map(Program::new)
                .map_err(|e| assemble_error(py, &e));
        };
        let columns: Vec<(&str, &[f64])> = cues
            .iter()
            .map(|(n, v)| (n.as_str(), v.as_slice()))
            .collect();
        let sample = satisfice_compiler::measure::Sample::new(&decision.gap, &columns)
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
        self.inner
            .assemble_measured(&decision.id, &decision.gap, &decision.heuristic, &sample)
            .map(|(c, _)| Program::new(c.program))
            .map_err(|e| assemble_error(py, &e))
    }
}

fn assemble_error(py: Python<'_>, e: &satisfice_compiler::AssembleError) -> PyErr {
    one(py, Diagnostic::error(e.code(), error_chain(e)))
}

/// A compiled decision: its alternatives and cues, saved and loaded as a JSON artifact.
#[pyclass(frozen, module = "satisfice")]
struct Program {
    inner: ValidProgram,
    // Bindings by the cue names' order, so that runs with the same dict bind once.
    bindings: std::sync::Mutex<Vec<(Vec<String>, Binding)>>,
}

/// How many orders of cue names a program keeps bindings for.
const BINDINGS_KEPT: usize = 16;

impl Program {
    fn new(inner: ValidProgram) -> Program {
        Program {
            inner,
            bindings: std::sync::Mutex::new(Vec::new()),
        }
    }

    /// The binding of the cues named in this order.
    fn binding(&self, py: Python<'_>, names: Vec<String>) -> PyResult<Binding> {
        let mut kept = self.bindings.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, b)) = kept.iter().find(|(n, _)| *n == names) {
            return Ok(b.clone());
        }
        let binding = self
            .inner
            .bind(names.iter().map(String::as_str))
            .map_err(|e| {
                one(
                    py,
                    Diagnostic::error(Code::BindFailed, e.to_string())
                        .help("give every cue of the program once (Program.cues lists them)"),
                )
            })?;
        if kept.len() >= BINDINGS_KEPT {
            kept.remove(0);
        }
        kept.push((names, binding.clone()));
        Ok(binding)
    }
}

#[pymethods]
impl Program {
    /// Loads a program artifact (the JSON `satisfice compile` writes) from a file.
    #[staticmethod]
    fn load(py: Python<'_>, path: &str) -> PyResult<Program> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            let code = if e.kind() == std::io::ErrorKind::NotFound {
                Code::NotFound
            } else {
                Code::ReadFailed
            };
            one(
                py,
                Diagnostic::error(code, format!("cannot read `{path}`: {e}")),
            )
        })?;
        Program::from_json(py, &text)
    }

    /// Loads a program artifact from its JSON text.
    #[staticmethod]
    fn from_json(py: Python<'_>, json: &str) -> PyResult<Program> {
        ValidProgram::from_json(json)
            .map(Program::new)
            .map_err(|e| {
                one(
                    py,
                    Diagnostic::error(Code::BadArtifact, format!("not a valid program: {e}"))
                        .help("load text written by `Program.to_json` or `satisfice compile`"),
                )
            })
    }

    /// The artifact as JSON text.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        self.inner.program().to_json().map_err(|e| {
            one(
                py,
                Diagnostic::error(
                    Code::Internal,
                    format!("the program could not be written as JSON: {e}"),
                ),
            )
        })
    }

    /// Saves the artifact, through a temporary file and a rename.
    fn save(&self, py: Python<'_>, path: &str) -> PyResult<()> {
        satisfice_compiler::output::write_atomically(
            std::path::Path::new(path),
            &(self.to_json(py)? + "\n"),
        )
        .map_err(|e| {
            one(
                py,
                Diagnostic::error(Code::WriteFailed, format!("cannot write `{path}`: {e}")),
            )
        })
    }

    /// The named alternatives of the entry decision (empty when the host supplies them).
    #[getter]
    fn alternatives(&self) -> Vec<String> {
        self.inner
            .alternative_names()
            .map(<[String]>::to_vec)
            .unwrap_or_default()
    }

    /// The cues the host supplies, by name.
    #[getter]
    fn cues(&self) -> Vec<String> {
        self.inner.cue_names().map(str::to_owned).collect()
    }
}

/// What a run decided.
#[pyclass(frozen, get_all, module = "satisfice")]
struct Decision {
    /// Whether the choice was accepted.
    accepted: bool,
    /// The chosen alternatives' names (their indices for host-supplied alternatives).
    choice: Vec<String>,
    /// The chosen alternatives' indices.
    indices: Vec<u32>,
    /// Iterations of the entry decision.
    iterations: u32,
    /// How many nested decisions ran.
    nested_runs: u32,
    /// Why the decision was rejected (`cue_failed`, `iteration_limit`, ...), or None.
    reason: Option<String>,
    /// The reason in words, or None.
    reason_message: Option<String>,
    /// What the last choice of a rejected decision failed, in words ("a choice of 4 against
    /// the size requirement ≤ 3", "`amb_3` has /equipment = 1, against the threshold ≥ 3"),
    /// or None.
    unmet: Option<String>,
    /// The exception a cue callable raised, which rejected the decision, or None.
    cue_error: Option<Py<PyAny>>,
}

#[pymethods]
impl Decision {
    fn __repr__(&self) -> String {
        format!(
            "Decision(accepted={}, choice={:?}, iterations={}, reason={:?})",
            if self.accepted { "True" } else { "False" },
            self.choice,
            self.iterations,
            self.reason
        )
    }
}

/// The run's seeded random stream, lent to a cue callable: `stream()` or `stream.random()`
/// is the next number in [0, 1).
#[pyclass(frozen, module = "satisfice")]
struct Stream {
    rng: std::sync::Mutex<Rng>,
}

#[pymethods]
impl Stream {
    /// The next number in [0, 1).
    fn random(&self) -> f64 {
        self.rng.lock().map_or(0.0, |mut r| r.next_f64())
    }

    fn __call__(&self) -> f64 {
        self.random()
    }
}

/// A cue given from Python: a callable, or values (a buffer such as a NumPy array, read in
/// place, or a list).
enum PyCue<'py> {
    Callable(Bound<'py, PyAny>, Option<PyErr>),
    Buffer(PyBuffer<f64>, Python<'py>),
    Values(Vec<f64>),
}

impl PyCue<'_> {
    fn value(values: &[f64], a: u32) -> Result<f64, CueError> {
        values
            .get(a as usize)
            .copied()
            .ok_or_else(|| CueError::new(format!("no value for alternative {a}")))
    }
}

impl Cue for PyCue<'_> {
    fn evaluate(
        &mut self,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        match self {
            PyCue::Values(values) => {
                for &a in choice {
                    out.push(PyCue::value(values, a)?);
                }
                Ok(())
            }
            PyCue::Buffer(buffer, py) => {
                let Some(cells) = buffer.as_slice(*py) else {
                    return Err(CueError::new("the array is not contiguous"));
                };
                for &a in choice {
                    let v = cells
                        .get(a as usize)
                        .map(pyo3::buffer::ReadOnlyCell::get)
                        .ok_or_else(|| CueError::new(format!("no value for alternative {a}")))?;
                    out.push(v);
                }
                Ok(())
            }
            PyCue::Callable(f, pending) => {
                let py = f.py();
                // The callable draws from a copy of the run's stream, which then replaces it:
                // the draws are the run's, in order, as many as the cue makes.
                let stream = match Py::new(
                    py,
                    Stream {
                        rng: std::sync::Mutex::new(rng.clone()),
                    },
                ) {
                    Ok(s) => s,
                    Err(e) => return Err(CueError::new(e.to_string())),
                };
                let result = f
                    .call1((choice.to_vec(), stream.clone_ref(py)))
                    .and_then(|r| r.extract::<Vec<f64>>());
                if let Ok(state) = stream.get().rng.lock() {
                    *rng = state.clone();
                }
                match result {
                    Ok(values) if values.len() == choice.len() => {
                        out.extend(values);
                        Ok(())
                    }
                    Ok(values) => Err(CueError::new(format!(
                        "returned {} values for {} alternatives",
                        values.len(),
                        choice.len()
                    ))),
                    Err(e) => {
                        let message = e.to_string();
                        *pending = Some(e);
                        Err(CueError::new(message))
                    }
                }
            }
        }
    }

    // A list's values are a table: the same for the same choice set, so a loop that comes
    // back to where it started is rejected at once (`repeats`), as with `TableCue`. A buffer
    // or a callable may change under the run, so neither promises it.
    fn repeatable(&self) -> bool {
        matches!(self, PyCue::Values(_))
    }
}

/// The reusable state of runs: reuse one Machine for every decision (it allocates no engine
/// state per run once warm). One thread at a time.
#[pyclass(module = "satisfice")]
struct Machine {
    inner: RustMachine,
}

impl Machine {
    fn cues<'py>(cues: &Bound<'py, PyDict>) -> PyResult<(Vec<String>, Vec<PyCue<'py>>)> {
        let mut names = Vec::new();
        let mut given = Vec::new();
        for (k, v) in cues.iter() {
            names.push(k.extract::<String>()?);
            let cue = if v.is_callable() {
                PyCue::Callable(v, None)
            } else if let Ok(buffer) = PyBuffer::<f64>::get(&v) {
                PyCue::Buffer(buffer, cues.py())
            } else if let Ok(values) = v.extract::<Vec<f64>>() {
                PyCue::Values(values)
            } else {
                return Err(PyTypeError::new_err(format!(
                    "cue `{}`: give a callable, a list of numbers or a float64 array",
                    names.last().map_or("", String::as_str)
                )));
            };
            given.push(cue);
        }
        Ok((names, given))
    }

    #[allow(clippy::too_many_arguments, reason = "the run's inputs")]
    fn go(
        &mut self,
        py: Python<'_>,
        program: &Program,
        cues: &Bound<'_, PyDict>,
        seed: u64,
        alternatives: Option<usize>,
        trace: Option<&mut Trace>,
    ) -> PyResult<Decision> {
        let (names, mut given) = Machine::cues(cues)?;
        let binding = program.binding(py, names)?;
        let mut dyn_cues: Vec<&mut dyn Cue> = given.iter_mut().map(|c| c as &mut dyn Cue).collect();
        let options = Options { seed, alternatives };
        // A run that is not well formed (a number of alternatives the gap does not have) is a
        // mistake of the caller's: a ValueError, not a rejected decision.
        program
            .inner
            .check_run(&binding, dyn_cues.len(), options)
            .map_err(|e| PyValueError::new_err(format!("{e} (satisfice::run::invalid)")))?;
        let d = match trace {
            Some(t) => self
                .inner
                .run_with(&program.inner, &binding, options, &mut dyn_cues, t),
            None => self.inner.run_with(
                &program.inner,
                &binding,
                options,
                &mut dyn_cues,
                &mut satisfice_engine::NoObserver,
            ),
        };
        let names = program.inner.alternative_names();
        let decision = Decision {
            accepted: d.accepted,
            choice: d
                .choice
                .iter()
                .map(|&i| {
                    names
                        .and_then(|n| n.get(i as usize))
                        .cloned()
                        .unwrap_or_else(|| i.to_string())
                })
                .collect(),
            indices: d.choice.to_vec(),
            iterations: d.iterations,
            nested_runs: d.nested_runs,
            reason: d.reason.map(|r| r.code().to_owned()),
            reason_message: d.reason.map(ToString::to_string),
            unmet: d.unmet.map(|u| {
                let cues: Vec<&str> = program.inner.cue_names().collect();
                u.describe(
                    |a| {
                        names
                            .and_then(|n| n.get(a as usize))
                            .cloned()
                            .unwrap_or_else(|| format!("alternative {a}"))
                    },
                    |j| {
                        cues.get(j as usize)
                            .map_or_else(|| format!("cue {j}"), |c| (*c).to_owned())
                    },
                )
            }),
            cue_error: None,
        };
        drop(dyn_cues);
        // A cue's exception is not lost: the decision keeps the one that rejected it.
        let cue_error = given.iter().find_map(|cue| match cue {
            PyCue::Callable(_, Some(e)) => Some(e.value(py).clone().into_any().unbind()),
            _ => None,
        });
        Ok(Decision {
            cue_error,
            ..decision
        })
    }
}

#[pymethods]
impl Machine {
    #[new]
    fn new() -> Machine {
        Machine {
            inner: RustMachine::new(),
        }
    }

    /// Runs `program`. `cues` maps each cue name to a callable `f(choice, stream) -> values`
    /// (the chosen alternatives' indices, and the run's seeded random stream: `stream()` is
    /// the next number in [0, 1), so stochastic cues replay with the seed), a list
    /// of numbers or a float64 array with one value per alternative. `alternatives` is the
    /// number of alternatives for a program whose alternatives the host supplies. A cue that
    /// raises rejects the decision (reason `cue_failed`, naming the cue); the exception is
    /// kept as the decision's `cue_error`.
    #[pyo3(signature = (program, cues, seed = 0, alternatives = None))]
    fn run(
        &mut self,
        py: Python<'_>,
        program: &Program,
        cues: &Bound<'_, PyDict>,
        seed: u64,
        alternatives: Option<usize>,
    ) -> PyResult<Decision> {
        self.go(py, program, cues, seed, alternatives, None)
    }

    /// As `run`, and returns `(decision, trace)`: the trace as a dict (every step of the
    /// first 1000 iterations, the rest counted in `omitted_iterations`; the JSON of
    /// `satisfice explain --format json`'s `trace`).
    #[pyo3(signature = (program, cues, seed = 0, alternatives = None))]
    fn explain<'py>(
        &mut self,
        py: Python<'py>,
        program: &Program,
        cues: &Bound<'py, PyDict>,
        seed: u64,
        alternatives: Option<usize>,
    ) -> PyResult<(Decision, Bound<'py, PyAny>)> {
        let mut trace = Trace::bounded(1000);
        let decision = self.go(py, program, cues, seed, alternatives, Some(&mut trace))?;
        let json = py.import("json")?;
        let text = trace.to_json().map_err(|e| {
            one(
                py,
                Diagnostic::error(
                    Code::Internal,
                    format!("the trace could not be written as JSON: {e}"),
                ),
            )
        })?;
        let dict = json.call_method1("loads", (text,))?;
        Ok((decision, dict))
    }

    /// For benchmarks (`python/benches/overhead.py`): the mean seconds per decision of `runs`
    /// runs of `run(program, cues, seed + i)` made from Rust, without crossing into Python:
    /// the cues are converted once and read as `run` reads them. Lists and buffers only; a
    /// callable cue is a `ValueError`, since calling it is the boundary being measured.
    #[pyo3(signature = (program, cues, runs, seed = 0))]
    fn _time_native(
        &mut self,
        py: Python<'_>,
        program: &Program,
        cues: &Bound<'_, PyDict>,
        runs: u32,
        seed: u64,
    ) -> PyResult<f64> {
        let (names, mut given) = Machine::cues(cues)?;
        if given.iter().any(|c| matches!(c, PyCue::Callable(..))) {
            return Err(PyValueError::new_err(
                "_time_native times lists and buffers; a callable cue calls into Python",
            ));
        }
        let binding = program.binding(py, names)?;
        let mut dyn_cues: Vec<&mut dyn Cue> = given.iter_mut().map(|c| c as &mut dyn Cue).collect();
        let start = std::time::Instant::now();
        for i in 0..runs {
            let options = Options {
                seed: seed.wrapping_add(u64::from(i)),
                alternatives: None,
            };
            let d = self.inner.run_with(
                &program.inner,
                &binding,
                options,
                &mut dyn_cues,
                &mut satisfice_engine::NoObserver,
            );
            std::hint::black_box(d.accepted);
        }
        Ok(start.elapsed().as_secs_f64() / f64::from(runs.max(1)))
    }
}

/// Runs the tournament on an environment given as columns and returns the report as JSON
/// text (the package's `tournament` wraps it for data frames and CSV paths).
#[pyfunction]
#[pyo3(signature = (name, objects, criterion, cues, options))]
fn tournament_columns(
    py: Python<'_>,
    name: String,
    objects: Vec<String>,
    criterion: Vec<f64>,
    cues: Vec<(String, Vec<Option<f64>>)>,
    options: &Bound<'_, PyDict>,
) -> PyResult<String> {
    let columns = cues
        .into_iter()
        .map(|(name, values)| satisfice_tournament::CueColumn { name, values })
        .collect();
    let env = satisfice_tournament::Environment::new(name, objects, criterion, columns)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    run_tournament(py, &env, options)
}

/// Runs the tournament on a CSV file; raises SatisficeError with the cell for bad input.
#[pyfunction]
#[pyo3(signature = (path, criterion, object, exclude, options))]
fn tournament_csv(
    py: Python<'_>,
    path: &str,
    criterion: String,
    object: Option<String>,
    exclude: Vec<String>,
    options: &Bound<'_, PyDict>,
) -> PyResult<String> {
    let mut sources = Sources::default();
    let (file, text) = satisfice_compiler::syntax::load::read_text(
        &mut sources,
        std::path::Path::new(path),
        &satisfice_compiler::syntax::limits::Limits::DEFAULT,
    )
    .map_err(|d| error(py, &[*d], &sources))?;
    let name = std::path::Path::new(path).file_stem().map_or_else(
        || "environment".to_owned(),
        |s| s.to_string_lossy().into_owned(),
    );
    let columns = satisfice_tournament::CsvColumns {
        criterion,
        object,
        exclude,
    };
    let (env, _) = satisfice_tournament::Environment::from_csv(name, &text, file, &columns)
        .map_err(|d| error(py, &d, &sources))?;
    run_tournament(py, &env, options)
}

fn run_tournament(
    py: Python<'_>,
    env: &satisfice_tournament::Environment,
    options: &Bound<'_, PyDict>,
) -> PyResult<String> {
    use satisfice_tournament::{Coding, Mode, Options as T};
    let get = |k: &str| options.get_item(k).ok().flatten();
    let mut o = T::default();
    if let Some(v) = get("binarize") {
        o.coding = match v.extract::<String>()?.as_str() {
            "median" => Coding::Median,
            "none" => Coding::None,
            other => {
                return Err(PyValueError::new_err(format!(
                    "binarize: `{other}` is not none or median"
                )));
            }
        };
    }
    if let Some(v) = get("cv") {
        o.mode = if v.extract::<bool>()? {
            Mode::Cv
        } else {
            Mode::Fit
        };
    }
    if let Some(v) = get("repeats") {
        o.repeats = v.extract()?;
    }
    if let Some(v) = get("seed") {
        o.seed = v.extract()?;
    }
    if let Some(v) = get("top") {
        o.top = v.extract()?;
    }
    if let Some(v) = get("jobs") {
        o.jobs = v.extract()?;
    }
    if let Some(v) = get("named_only") {
        o.field = !v.extract::<bool>()?;
    }
    if let Some(v) = get("shuffle") {
        o.shuffle = v.extract()?;
    }
    let outcome = py.detach(|| {
        let t = satisfice_tournament::Tournament::paper()?;
        t.run(env, &o, &|_, _| {})
    });
    let outcome = outcome.map_err(|e| one(py, Diagnostic::error(Code::Internal, e.to_string())))?;
    satisfice_tournament::report::to_json(&outcome.report).map_err(|e| {
        one(
            py,
            Diagnostic::error(
                Code::Internal,
                format!("the report could not be written as JSON: {e}"),
            ),
        )
    })
}

/// The extension module.
#[pymodule]
fn _satisfice(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SatisficeError", m.py().get_type::<SatisficeError>())?;
    m.add_class::<Catalog>()?;
    m.add_class::<Program>()?;
    m.add_class::<Machine>()?;
    m.add_class::<Decision>()?;
    m.add_class::<Stream>()?;
    m.add_function(wrap_pyfunction!(tournament_columns, m)?)?;
    m.add_function(wrap_pyfunction!(tournament_csv, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
