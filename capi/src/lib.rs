//! The C ABI of satisfice: open a catalog of manifests, compile or assemble a decision, save
//! and load program artifacts, bind cues by name to C callbacks, and run decisions in a
//! reusable machine. `include/satisfice.h` is generated from this file by cbindgen (a test
//! fails when it is stale); `include/satisfice.hpp` wraps it for C++17.
//!
//! Conventions, for every function:
//! - it returns a [`SatisficeStatus`]; `SATISFICE_STATUS_OK` is 0. Results come back through
//!   out-parameters, written only on success;
//! - `error` (nullable) receives a [`SatisficeError`] with the diagnostics when the status is
//!   `SATISFICE_STATUS_ERROR` (and a one-line diagnostic for the other failures); the caller
//!   frees it with [`satisfice_error_free`];
//! - nothing unwinds across the boundary: a panic inside is caught and reported as
//!   `SATISFICE_STATUS_INTERNAL`;
//! - a null handle is `SATISFICE_STATUS_NULL_ARGUMENT`; a handle of the wrong kind, or one
//!   already freed, is `SATISFICE_STATUS_INVALID_HANDLE` (freed handles stay recognisable for
//!   the next 4096 frees; older ones cannot be told from live memory);
//! - strings are UTF-8 and NUL-terminated; strings the library returns belong to the handle
//!   they came from.
//!
//! Threads: catalogs, programs and bindings are immutable once made and may be shared by any
//! number of threads; a machine is used by one thread at a time (a second concurrent run on
//! it returns `SATISFICE_STATUS_BUSY` instead of corrupting it); error handles belong to the
//! caller.

#![allow(
    unsafe_code,
    reason = "a C ABI reads raw pointers; every unsafe block states what makes it sound"
)]

use std::collections::VecDeque;
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use satisfice_compiler::Catalog;
use satisfice_compiler::check::{Checked, check_paths, check_texts};
use satisfice_compiler::diagnostic::{Code, Diagnostic, Severity, error_chain, render_plain};
use satisfice_compiler::manifest::DecisionManifest;
use satisfice_compiler::source::Sources;
use satisfice_engine::{Binding, Cue, CueError, Machine, Options, Rng, ValidProgram};

/// What a call did.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SatisficeStatus {
    /// It worked.
    Ok = 0,
    /// It failed with diagnostics (manifests, a decision, a file): see the error handle.
    Error = 1,
    /// A required pointer was null.
    NullArgument = 2,
    /// A handle of the wrong kind, or one already freed.
    InvalidHandle = 3,
    /// The machine is running a decision on another thread.
    Busy = 4,
    /// A bug in satisfice (a panic inside, caught at the boundary).
    Internal = 5,
    /// An argument is not valid: text that is not UTF-8, a count that does not match.
    InvalidArgument = 6,
}

/// One diagnostic, as [`satisfice_error_get`] reads it. The strings belong to the error
/// handle; `file` is empty and `line`/`column` are 0 when the diagnostic has no place.
#[repr(C)]
#[derive(Debug)]
pub struct SatisficeDiagnostic {
    /// The stable code, such as `satisfice::resolve::unknown-component` (ERRORS.md).
    pub code: *const c_char,
    /// `error` or `warning`.
    pub severity: *const c_char,
    /// What is wrong.
    pub message: *const c_char,
    /// How to fix it (empty when there is no help).
    pub help: *const c_char,
    /// The file, as it was named.
    pub file: *const c_char,
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub column: u32,
}

/// The outcome of a run, as [`satisfice_machine_run`] writes it. `choice`, `reason_code` and
/// `reason_message` belong to the machine and stay valid until its next run or its free.
#[repr(C)]
#[derive(Debug)]
pub struct SatisficeDecision {
    /// Whether the choice was accepted.
    pub accepted: bool,
    /// Iterations of the entry decision.
    pub iterations: u32,
    /// How many nested (meta-)decisions ran.
    pub nested_runs: u32,
    /// The choice, as indices into the program's alternatives
    /// ([`satisfice_program_alternative_name`] names them).
    pub choice: *const u32,
    /// How many alternatives were chosen.
    pub choice_len: usize,
    /// Why the decision was rejected (`cue_failed`, `iteration_limit`, ...), or empty.
    pub reason_code: *const c_char,
    /// The reason in words, or empty.
    pub reason_message: *const c_char,
    /// For a rejected decision with a last choice: the requirement that choice failed, in
    /// words ("a choice of 4 against the size requirement ≤ 3", "`amb_3` has /equipment = 1,
    /// against the threshold ≥ 3"), or empty.
    pub unmet: *const c_char,
}

/// A cue's implementation: write one value per chosen alternative into `values` (the
/// alternatives are `choice[0..n]`, indices into the program's alternatives) and return 0.
/// On failure return anything else and write a NUL-terminated message of at most
/// `message_capacity` bytes into `message`: the decision is then rejected with reason
/// `cue_failed`, naming the cue. `rng` is the run's seeded random stream
/// ([`satisfice_rng_next_f64`]), for stochastic cues that must replay with the seed.
pub type SatisficeCueFn = Option<
    unsafe extern "C" fn(
        user: *mut c_void,
        choice: *const u32,
        n: usize,
        rng: *mut SatisficeRng,
        values: *mut f64,
        message: *mut c_char,
        message_capacity: usize,
    ) -> i32,
>;

/// A cue: its function and the pointer passed to it.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SatisficeCue {
    /// The implementation.
    pub evaluate: SatisficeCueFn,
    /// Passed to `evaluate` as `user`.
    pub user: *mut c_void,
}

/// A catalog: the manifests' components and decisions, ready to compile and assemble.
pub struct SatisficeCatalog {
    magic: u64,
    inner: Option<Catalog>,
}

/// A program: a compiled decision, with the names of its alternatives and cues.
pub struct SatisficeProgram {
    magic: u64,
    inner: Option<ProgramData>,
}

/// A binding: which callback (by position) supplies which cue of a program.
pub struct SatisficeBinding {
    magic: u64,
    inner: Option<Binding>,
}

/// A machine: the reusable state of runs. One thread at a time.
pub struct SatisficeMachine {
    magic: u64,
    busy: AtomicBool,
    inner: Option<MachineData>,
}

/// Diagnostics from a failed call.
pub struct SatisficeError {
    magic: u64,
    inner: Option<ErrorData>,
}

/// The random stream of a run, lent to cue callbacks.
pub struct SatisficeRng {
    rng: *mut Rng,
}

struct ProgramData {
    program: ValidProgram,
    alternatives: Vec<CString>,
    cues: Vec<CString>,
}

/// An alternative or cue of a program by name, or by index when it has none (alternatives
/// the host supplies), for [`satisfice_engine::Unmet::display`].
struct Name<'a> {
    name: Option<&'a str>,
    what: &'static str,
    index: u32,
}

impl std::fmt::Display for Name<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.name {
            Some(n) => f.write_str(n),
            None => write!(f, "{} {}", self.what, self.index),
        }
    }
}

#[derive(Default)]
struct MachineData {
    machine: Machine,
    choice: Vec<u32>,
    reason_code: Vec<u8>,
    reason_message: Vec<u8>,
    unmet: Vec<u8>,
    messages: Vec<Vec<u8>>,
    // Empty between runs, typed as plain words of the same layout as the cue wrappers and
    // the `&mut dyn Cue` references: their allocations are reused, so a run allocates nothing
    // once the machine has seen its largest program.
    wrappers: Vec<[usize; 3]>,
    refs: Vec<[usize; 2]>,
}

/// An empty vector with `v`'s allocation, for elements of another type (the standard library
/// collects a `vec::IntoIter` in place when the element layouts agree, and allocates anew
/// otherwise).
fn recycle<T, U>(mut v: Vec<T>) -> Vec<U> {
    v.clear();
    v.into_iter().filter_map(|_| None).collect()
}

struct CDiagnostic {
    code: CString,
    severity: CString,
    message: CString,
    help: CString,
    file: CString,
    line: u32,
    column: u32,
}

struct ErrorData {
    diagnostics: Vec<CDiagnostic>,
    summary: CString,
}

const CATALOG: u64 = 0x5341_5443_4154_414C;
const PROGRAM: u64 = 0x5341_5450_524F_4752;
const BINDING: u64 = 0x5341_5442_494E_4447;
const MACHINE: u64 = 0x5341_544D_4143_484E;
const ERROR: u64 = 0x5341_5445_5252_4F52;
const DEAD: u64 = 0xDEAD_DEAD_DEAD_DEAD;

/// How many freed handles stay allocated (marked dead) so that a use after free is reported.
const QUARANTINE: usize = 4096;

static FREED: Mutex<VecDeque<Box<dyn Send>>> = Mutex::new(VecDeque::new());

trait Handle: Send + 'static {
    const MAGIC: u64;
    type Inner;
    fn magic(&self) -> u64;
    fn kill(&mut self);
    fn inner(&self) -> Option<&Self::Inner>;
}

macro_rules! handle {
    ($t:ty, $magic:expr, $inner:ty) => {
        impl Handle for $t {
            const MAGIC: u64 = $magic;
            type Inner = $inner;
            fn magic(&self) -> u64 {
                self.magic
            }
            fn kill(&mut self) {
                self.magic = DEAD;
                self.inner = None;
            }
            fn inner(&self) -> Option<&$inner> {
                self.inner.as_ref()
            }
        }
    };
}

handle!(SatisficeCatalog, CATALOG, Catalog);
handle!(SatisficeProgram, PROGRAM, ProgramData);
handle!(SatisficeBinding, BINDING, Binding);
handle!(SatisficeMachine, MACHINE, MachineData);
handle!(SatisficeError, ERROR, ErrorData);

/// A handle's contents, or the status that says why not.
///
/// # Safety
/// `ptr` is null or points to a handle this library made (live, or freed and still in
/// quarantine, which keeps the memory allocated).
unsafe fn get<'a, H: Handle>(ptr: *const H) -> Result<&'a H::Inner, SatisficeStatus> {
    if ptr.is_null() {
        return Err(SatisficeStatus::NullArgument);
    }
    // SAFETY: by the contract above the pointee is allocated and was written as an `H`.
    let handle = unsafe { &*ptr };
    if handle.magic() != H::MAGIC {
        return Err(SatisficeStatus::InvalidHandle);
    }
    handle.inner().ok_or(SatisficeStatus::InvalidHandle)
}

fn into_raw<H: Handle>(handle: H) -> *mut H {
    Box::into_raw(Box::new(handle))
}

/// Frees a handle's contents and keeps its shell, marked dead, in quarantine.
///
/// # Safety
/// As for [`get`]; `ptr` is not used by another thread.
unsafe fn free<H: Handle>(ptr: *mut H) -> SatisficeStatus {
    if ptr.is_null() {
        return SatisficeStatus::Ok;
    }
    // SAFETY: see the contract; the magic check rejects dead and foreign handles.
    let live = unsafe { (*ptr).magic() } == H::MAGIC;
    if !live {
        return SatisficeStatus::InvalidHandle;
    }
    // SAFETY: a live handle was made by `into_raw` and is owned by the caller, who gives it up.
    let mut shell = unsafe { Box::from_raw(ptr) };
    shell.kill();
    let mut freed = FREED.lock().unwrap_or_else(|e| e.into_inner());
    freed.push_back(shell);
    while freed.len() > QUARANTINE {
        freed.pop_front();
    }
    SatisficeStatus::Ok
}

/// Runs `f`, turning a panic into `SATISFICE_STATUS_INTERNAL` with a diagnostic.
fn guard(
    error: *mut *mut SatisficeError,
    f: impl FnOnce() -> Result<(), Failure>,
) -> SatisficeStatus {
    let outcome = catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".to_owned());
        Err(Failure::new(
            SatisficeStatus::Internal,
            Diagnostic::error(Code::Internal, format!("satisfice panicked: {what}"))
                .help("this is a bug in satisfice; please report it"),
        ))
    });
    match outcome {
        Ok(()) => SatisficeStatus::Ok,
        Err(failure) => {
            let status = failure.status;
            if !error.is_null() {
                let data = failure.into_error_data();
                // SAFETY: the caller passes a writable `SatisficeError*` slot or null.
                unsafe {
                    *error = into_raw(SatisficeError {
                        magic: ERROR,
                        inner: Some(data),
                    });
                }
            }
            status
        }
    }
}

/// A failed call: its status and what to tell the caller.
struct Failure {
    status: SatisficeStatus,
    diagnostics: Vec<Diagnostic>,
    sources: Sources,
}

impl Failure {
    fn new(status: SatisficeStatus, diagnostic: Diagnostic) -> Failure {
        Failure {
            status,
            diagnostics: vec![diagnostic],
            sources: Sources::default(),
        }
    }

    fn status(status: SatisficeStatus, what: &str) -> Failure {
        let message = match status {
            SatisficeStatus::NullArgument => format!("{what} is null"),
            SatisficeStatus::InvalidHandle => {
                format!("{what} is not a live handle of its kind (freed already, or another kind)")
            }
            SatisficeStatus::Busy => format!("{what} is running a decision on another thread"),
            _ => what.to_owned(),
        };
        let help = match status {
            SatisficeStatus::Busy => "give each thread a machine of its own",
            SatisficeStatus::NullArgument => "pass a valid pointer",
            _ => "pass a handle this library made and has not freed",
        };
        Failure::new(
            status,
            Diagnostic::error(Code::InvalidArgument, message).help(help),
        )
    }

    fn checked(checked: Checked) -> Failure {
        Failure {
            status: SatisficeStatus::Error,
            diagnostics: checked.diagnostics,
            sources: checked.sources,
        }
    }

    fn into_error_data(self) -> ErrorData {
        let text = |s: &str| CString::new(s.replace('\0', " ")).unwrap_or_default();
        let diagnostics: Vec<CDiagnostic> = self
            .diagnostics
            .iter()
            .map(|d| {
                let (file, line, column) = d
                    .place(&self.sources)
                    .map(|p| (p.file, p.line, p.column))
                    .unwrap_or_default();
                CDiagnostic {
                    code: text(d.code.as_str()),
                    severity: text(match d.severity {
                        Severity::Error => "error",
                        Severity::Warning => "warning",
                    }),
                    message: text(&d.message),
                    help: text(d.help.as_deref().unwrap_or("")),
                    file: text(&file),
                    line: u32::try_from(line).unwrap_or(u32::MAX),
                    column: u32::try_from(column).unwrap_or(u32::MAX),
                }
            })
            .collect();
        let summary = render_plain(&self.diagnostics, &self.sources);
        ErrorData {
            diagnostics,
            summary: text(summary.trim_end()),
        }
    }
}

/// A program as JSON text, or the failure a bug in serde_json's use would be.
fn program_json(program: &satisfice_engine::Program) -> Result<String, Failure> {
    program.to_json().map_err(|e| {
        Failure::new(
            SatisficeStatus::Error,
            Diagnostic::error(
                Code::Internal,
                format!("the program could not be written as JSON: {e}"),
            )
            .help("this is a bug in satisfice; please report it"),
        )
    })
}

fn handle_failure(what: &str) -> impl Fn(SatisficeStatus) -> Failure + '_ {
    move |status| Failure::status(status, what)
}

/// A C string argument as `&str`.
///
/// # Safety
/// `ptr` is null or a NUL-terminated string that outlives the call.
unsafe fn text<'a>(ptr: *const c_char, what: &str) -> Result<&'a str, Failure> {
    if ptr.is_null() {
        return Err(Failure::status(SatisficeStatus::NullArgument, what));
    }
    // SAFETY: per the contract.
    let s = unsafe { CStr::from_ptr(ptr) };
    s.to_str().map_err(|e| {
        Failure::new(
            SatisficeStatus::InvalidArgument,
            Diagnostic::error(
                Code::NotUtf8,
                format!("{what} is not UTF-8 (byte {} is not)", e.valid_up_to()),
            )
            .help("pass UTF-8 text"),
        )
    })
}

/// `n` C strings.
///
/// # Safety
/// `ptr` is null (with `n` = 0) or points to `n` pointers as [`text`] takes them.
unsafe fn texts<'a>(
    ptr: *const *const c_char,
    n: usize,
    what: &str,
) -> Result<Vec<&'a str>, Failure> {
    if n == 0 {
        return Ok(Vec::new());
    }
    if ptr.is_null() {
        return Err(Failure::status(SatisficeStatus::NullArgument, what));
    }
    // SAFETY: per the contract, `ptr` holds `n` pointers.
    let items = unsafe { std::slice::from_raw_parts(ptr, n) };
    items
        .iter()
        // SAFETY: each is a string as `text` takes it.
        .map(|&p| unsafe { text(p, what) })
        .collect()
}

/// Writes `value` through `out`.
///
/// # Safety
/// `out` is null or writable.
unsafe fn put<T>(out: *mut T, value: T, what: &str) -> Result<(), Failure> {
    if out.is_null() {
        return Err(Failure::status(SatisficeStatus::NullArgument, what));
    }
    // SAFETY: per the contract.
    unsafe { out.write(value) };
    Ok(())
}

fn program_handle(program: ValidProgram) -> *mut SatisficeProgram {
    let name = |s: &str| CString::new(s.replace('\0', " ")).unwrap_or_default();
    let alternatives = program
        .alternative_names()
        .map(|a| a.iter().map(|s| name(s)).collect())
        .unwrap_or_default();
    let cues = program.cue_names().map(name).collect();
    into_raw(SatisficeProgram {
        magic: PROGRAM,
        inner: Some(ProgramData {
            program,
            alternatives,
            cues,
        }),
    })
}

fn catalog_handle(catalog: Catalog) -> *mut SatisficeCatalog {
    into_raw(SatisficeCatalog {
        magic: CATALOG,
        inner: Some(catalog),
    })
}

fn assemble_failure(e: &satisfice_compiler::AssembleError) -> Failure {
    Failure::new(
        SatisficeStatus::Error,
        Diagnostic::error(e.code(), error_chain(e)).help(
            "run `satisfice check` on the manifests for the spans (ERRORS.md explains the code)",
        ),
    )
}

// ---- version and strings ------------------------------------------------------------------

/// The library's version, such as `0.1.0` (static).
#[unsafe(no_mangle)]
pub extern "C" fn satisfice_version() -> *const c_char {
    static VERSION: &CStr =
        match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
            Ok(v) => v,
            Err(_) => c"?",
        };
    VERSION.as_ptr()
}

/// Frees a string this library returned ([`satisfice_program_to_json`]). Null is ignored.
///
/// # Safety
/// `s` is null or a string from this library, not freed before.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_string_free(s: *mut c_char) {
    if !s.is_null() {
        // SAFETY: per the contract the string came from `CString::into_raw`.
        drop(unsafe { CString::from_raw(s) });
    }
}

// ---- errors -------------------------------------------------------------------------------

/// How many diagnostics an error holds (0 for null or an invalid handle).
///
/// # Safety
/// `error` is null or a handle from this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_error_count(error: *const SatisficeError) -> usize {
    // SAFETY: per the contract.
    unsafe { get(error) }.map_or(0, |e| e.diagnostics.len())
}

/// Reads diagnostic `index` of an error into `out`.
///
/// # Safety
/// `error` is null or a handle from this library; `out` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_error_get(
    error: *const SatisficeError,
    index: usize,
    out: *mut SatisficeDiagnostic,
) -> SatisficeStatus {
    // SAFETY: per the contract.
    let data = match unsafe { get(error) } {
        Ok(d) => d,
        Err(s) => return s,
    };
    let Some(d) = data.diagnostics.get(index) else {
        return SatisficeStatus::InvalidArgument;
    };
    if out.is_null() {
        return SatisficeStatus::NullArgument;
    }
    // SAFETY: `out` is writable per the contract.
    unsafe {
        out.write(SatisficeDiagnostic {
            code: d.code.as_ptr(),
            severity: d.severity.as_ptr(),
            message: d.message.as_ptr(),
            help: d.help.as_ptr(),
            file: d.file.as_ptr(),
            line: d.line,
            column: d.column,
        });
    }
    SatisficeStatus::Ok
}

/// Every diagnostic of an error as text, one per line (`file:line:column: severity[code]: message (help: ...)`);
/// empty for null or an invalid handle. The string belongs to the error.
///
/// # Safety
/// `error` is null or a handle from this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_error_message(error: *const SatisficeError) -> *const c_char {
    // SAFETY: per the contract.
    match unsafe { get(error) } {
        Ok(e) => e.summary.as_ptr(),
        Err(_) => c"".as_ptr(),
    }
}

/// Frees an error. Null is ignored.
///
/// # Safety
/// `error` is null or a handle from this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_error_free(error: *mut SatisficeError) -> SatisficeStatus {
    // SAFETY: per the contract.
    unsafe { free(error) }
}

// ---- catalogs -----------------------------------------------------------------------------

/// Opens a catalog from manifest files or folders (`n` paths). On diagnostics (any error in
/// the manifests) the status is `SATISFICE_STATUS_ERROR` and `error` holds them all.
///
/// # Safety
/// `paths` holds `n` strings; `out` is writable; `error` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_catalog_open(
    paths: *const *const c_char,
    n: usize,
    out: *mut *mut SatisficeCatalog,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let paths = unsafe { texts(paths, n, "a path") }?;
        let paths: Vec<std::path::PathBuf> = paths.iter().map(std::path::PathBuf::from).collect();
        let checked = check_paths(&paths);
        if checked.failed(false) {
            return Err(Failure::checked(checked));
        }
        let catalog = Catalog::new(&checked.workspace);
        // SAFETY: per the contract.
        unsafe { put(out, catalog_handle(catalog), "out") }
    })
}

/// Opens a catalog from manifest texts: `names[i]` (used in diagnostics) holds `texts[i]`.
/// The shipped libraries are loaded beside any library among them (README, "Which library a
/// check uses").
///
/// # Safety
/// `names` and `texts` hold `n` strings each; `out` is writable; `error` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_catalog_from_texts(
    names: *const *const c_char,
    texts_: *const *const c_char,
    n: usize,
    out: *mut *mut SatisficeCatalog,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let names = unsafe { texts(names, n, "a name") }?;
        // SAFETY: per the contract.
        let bodies = unsafe { texts(texts_, n, "a manifest text") }?;
        let pairs: Vec<(&str, &str)> = names.iter().copied().zip(bodies.iter().copied()).collect();
        let checked = check_texts(&pairs);
        if checked.failed(false) {
            return Err(Failure::checked(checked));
        }
        let catalog = Catalog::new(&checked.workspace);
        // SAFETY: per the contract.
        unsafe { put(out, catalog_handle(catalog), "out") }
    })
}

/// Opens the shipped catalog: both shipped libraries and the paper's decisions
/// (`decide_on_objects`, `decide_on_room`, `take_the_best`).
///
/// # Safety
/// `out` is writable; `error` is null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_catalog_shipped(
    out: *mut *mut SatisficeCatalog,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        let catalog = Catalog::shipped().map_err(|e| {
            Failure::new(
                SatisficeStatus::Internal,
                Diagnostic::error(Code::Internal, e.to_string()).help("this is a bug in satisfice"),
            )
        })?;
        // SAFETY: per the contract.
        unsafe { put(out, catalog_handle(catalog), "out") }
    })
}

/// Compiles decision `id` of a catalog (and its meta-decisions) into a program.
///
/// # Safety
/// `catalog` is a handle; `id` a string; `out` writable; `error` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_catalog_compile(
    catalog: *const SatisficeCatalog,
    id: *const c_char,
    out: *mut *mut SatisficeProgram,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let catalog = unsafe { get(catalog) }.map_err(handle_failure("the catalog"))?;
        // SAFETY: per the contract.
        let id = unsafe { text(id, "the decision id") }?;
        if catalog.decision(id).is_none() {
            return Err(Failure::new(
                SatisficeStatus::Error,
                Diagnostic::error(
                    Code::NoSuchDecision,
                    format!("no decision `{id}` is loaded"),
                )
                .help("open the catalog with the manifest that declares it"),
            ));
        }
        let compiled = catalog.compile(id).map_err(|e| assemble_failure(&e))?;
        // SAFETY: per the contract.
        unsafe { put(out, program_handle(compiled.program), "out") }
    })
}

/// A decision manifest's TOML text, loaded as `check` loads a file (syntax, schema, types),
/// or the diagnostics of what is wrong with it.
fn decision_from(body: &str) -> Result<DecisionManifest, Failure> {
    satisfice_compiler::check::decision_text("decision", body).map_err(|boxed| {
        let (diagnostics, sources) = *boxed;
        Failure {
            status: SatisficeStatus::Error,
            diagnostics,
            sources,
        }
    })
}

/// Assembles a decision at run time from a decision manifest's TOML text (`kind =
/// "decision"`, its gap and heuristic), against the catalog's components and meta-decisions.
///
/// # Safety
/// `catalog` is a handle; `decision_toml` a string; `out` writable; `error` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_catalog_assemble(
    catalog: *const SatisficeCatalog,
    decision_toml: *const c_char,
    out: *mut *mut SatisficeProgram,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let catalog = unsafe { get(catalog) }.map_err(handle_failure("the catalog"))?;
        // SAFETY: per the contract.
        let body = unsafe { text(decision_toml, "the decision's TOML") }?;
        let decision = decision_from(body)?;
        let program = catalog
            .assemble(&decision.id, &decision.gap, &decision.heuristic)
            .map_err(|e| assemble_failure(&e))?;
        // SAFETY: per the contract.
        unsafe { put(out, program_handle(program), "out") }
    })
}

/// [`satisfice_catalog_assemble`] with the open slots measured on cue values: `n_cues`
/// names (the gap's cues that are not meta cues, in any order) and, for cue `j`, the values of
/// the `n_alternatives` alternatives at `values[j * n_alternatives .. (j + 1) *
/// n_alternatives]`, in gap order. Selection picks the admissible assembly with the highest
/// relative accuracy against the weighted additive rule, then the least effort (README,
/// "How the compiler picks an assembly"). A missing cue, a count that does not match the
/// gap, or a value that is not a finite number is `INVALID_ARGUMENT`.
///
/// # Safety
/// `catalog` is a handle; `decision_toml` a string; `cue_names` `n_cues` strings; `values`
/// `n_cues * n_alternatives` doubles; `out` writable; `error` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_catalog_assemble_with_data(
    catalog: *const SatisficeCatalog,
    decision_toml: *const c_char,
    cue_names: *const *const c_char,
    values: *const f64,
    n_cues: usize,
    n_alternatives: usize,
    out: *mut *mut SatisficeProgram,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let catalog = unsafe { get(catalog) }.map_err(handle_failure("the catalog"))?;
        // SAFETY: per the contract.
        let body = unsafe { text(decision_toml, "the decision's TOML") }?;
        // SAFETY: per the contract.
        let names = unsafe { texts(cue_names, n_cues, "the cue names") }?;
        let count = n_cues.checked_mul(n_alternatives).ok_or_else(|| {
            Failure::status(
                SatisficeStatus::InvalidArgument,
                "the cue and alternative counts",
            )
        })?;
        let all: &[f64] = if count == 0 {
            &[]
        } else if values.is_null() {
            return Err(Failure::status(SatisficeStatus::NullArgument, "the values"));
        } else {
            // SAFETY: per the contract, `values` holds `n_cues * n_alternatives` doubles.
            unsafe { std::slice::from_raw_parts(values, count) }
        };
        let decision = decision_from(body)?;
        let columns: Vec<(&str, &[f64])> = names
            .iter()
            .zip(all.chunks(n_alternatives.max(1)))
            .map(|(n, c)| (*n, c))
            .collect();
        let sample =
            satisfice_compiler::measure::Sample::new(&decision.gap, &columns).map_err(|e| {
                Failure::new(
                    SatisficeStatus::InvalidArgument,
                    Diagnostic::error(Code::BadCueData, e.to_string()).help(
                        "give every cue of the gap one finite value per alternative, in gap order",
                    ),
                )
            })?;
        let (compiled, _) = catalog
            .assemble_measured(&decision.id, &decision.gap, &decision.heuristic, &sample)
            .map_err(|e| assemble_failure(&e))?;
        // SAFETY: per the contract.
        unsafe { put(out, program_handle(compiled.program), "out") }
    })
}

/// Frees a catalog. Programs made from it stay valid. Null is ignored.
///
/// # Safety
/// `catalog` is null or a handle from this library, used by no other thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_catalog_free(catalog: *mut SatisficeCatalog) -> SatisficeStatus {
    // SAFETY: per the contract.
    unsafe { free(catalog) }
}

// ---- programs -----------------------------------------------------------------------------

/// Loads a program artifact (the JSON `satisfice compile` writes) from a file.
///
/// # Safety
/// `path` is a string; `out` writable; `error` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_load(
    path: *const c_char,
    out: *mut *mut SatisficeProgram,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let path = unsafe { text(path, "the path") }?;
        let json = std::fs::read_to_string(path).map_err(|e| {
            let code = if e.kind() == std::io::ErrorKind::NotFound {
                Code::NotFound
            } else {
                Code::ReadFailed
            };
            Failure::new(
                SatisficeStatus::Error,
                Diagnostic::error(code, format!("cannot read `{path}`: {e}"))
                    .help("check the path"),
            )
        })?;
        let program = from_json(&json, path)?;
        // SAFETY: per the contract.
        unsafe { put(out, program_handle(program), "out") }
    })
}

fn from_json(json: &str, name: &str) -> Result<ValidProgram, Failure> {
    ValidProgram::from_json(json).map_err(|e| {
        Failure::new(
            SatisficeStatus::Error,
            Diagnostic::error(
                Code::BadArtifact,
                format!("`{name}` is not a valid program: {e}"),
            )
            .help("load a file written by `satisfice compile` or `satisfice_program_save`"),
        )
    })
}

/// Loads a program artifact from its JSON text.
///
/// # Safety
/// `json` is a string; `out` writable; `error` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_from_json(
    json: *const c_char,
    out: *mut *mut SatisficeProgram,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let json = unsafe { text(json, "the JSON") }?;
        let program = from_json(json, "the JSON")?;
        // SAFETY: per the contract.
        unsafe { put(out, program_handle(program), "out") }
    })
}

/// Saves a program as its artifact (JSON) to a file, through a temporary file in the same
/// folder, so that a failed write leaves any previous file intact.
///
/// # Safety
/// `program` is a handle; `path` a string; `error` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_save(
    program: *const SatisficeProgram,
    path: *const c_char,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let data = unsafe { get(program) }.map_err(handle_failure("the program"))?;
        // SAFETY: per the contract.
        let path = unsafe { text(path, "the path") }?;
        let body = program_json(data.program.program())? + "\n";
        satisfice_compiler::output::write_atomically(std::path::Path::new(path), &body).map_err(
            |e| {
                Failure::new(
                    SatisficeStatus::Error,
                    Diagnostic::error(Code::WriteFailed, format!("cannot write `{path}`: {e}"))
                        .help("check that the folder exists and is writable"),
                )
            },
        )
    })
}

/// A program's artifact as JSON text; free it with [`satisfice_string_free`].
///
/// # Safety
/// `program` is a handle; `out` writable; `error` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_to_json(
    program: *const SatisficeProgram,
    out: *mut *mut c_char,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let data = unsafe { get(program) }.map_err(handle_failure("the program"))?;
        let json = CString::new(program_json(data.program.program())?).map_err(|e| {
            Failure::new(
                SatisficeStatus::Error,
                Diagnostic::error(
                    Code::Internal,
                    format!("the program's JSON holds a NUL byte: {e}"),
                )
                .help("this is a bug in satisfice; please report it"),
            )
        })?;
        // SAFETY: per the contract.
        unsafe { put(out, json.into_raw(), "out") }
    })
}

/// How many named alternatives a program's entry decision has (0 when the host supplies
/// them at run time, or for an invalid handle).
///
/// # Safety
/// `program` is null or a handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_alternative_count(
    program: *const SatisficeProgram,
) -> usize {
    // SAFETY: per the contract.
    unsafe { get(program) }.map_or(0, |p| p.alternatives.len())
}

/// Alternative `index`'s name, or null when out of range. The string belongs to the program.
///
/// # Safety
/// `program` is null or a handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_alternative_name(
    program: *const SatisficeProgram,
    index: usize,
) -> *const c_char {
    // SAFETY: per the contract.
    unsafe { get(program) }
        .ok()
        .and_then(|p| p.alternatives.get(index))
        .map_or(std::ptr::null(), |s| s.as_ptr())
}

/// How many cues the host supplies to a program (0 for an invalid handle).
///
/// # Safety
/// `program` is null or a handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_cue_count(program: *const SatisficeProgram) -> usize {
    // SAFETY: per the contract.
    unsafe { get(program) }.map_or(0, |p| p.cues.len())
}

/// Cue `index`'s name (such as `/visited`), or null when out of range.
///
/// # Safety
/// `program` is null or a handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_cue_name(
    program: *const SatisficeProgram,
    index: usize,
) -> *const c_char {
    // SAFETY: per the contract.
    unsafe { get(program) }
        .ok()
        .and_then(|p| p.cues.get(index))
        .map_or(std::ptr::null(), |s| s.as_ptr())
}

/// Binds a program's cues by name: `names[i]` is the cue that callback `i` of
/// [`satisfice_machine_run`]'s `cues` will supply. Every cue of the program must be named
/// once.
///
/// # Safety
/// `program` is a handle; `names` holds `n` strings; `out` writable; `error` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_bind(
    program: *const SatisficeProgram,
    names: *const *const c_char,
    n: usize,
    out: *mut *mut SatisficeBinding,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        // SAFETY: per the contract.
        let data = unsafe { get(program) }.map_err(handle_failure("the program"))?;
        // SAFETY: per the contract.
        let names = unsafe { texts(names, n, "a cue name") }?;
        let binding = data.program.bind(names).map_err(|e| {
            Failure::new(
                SatisficeStatus::Error,
                Diagnostic::error(Code::UnknownCue, e.to_string()).help(
                    "name every cue of the program once (satisfice_program_cue_name lists them)",
                ),
            )
        })?;
        let handle = into_raw(SatisficeBinding {
            magic: BINDING,
            inner: Some(binding),
        });
        // SAFETY: per the contract.
        unsafe { put(out, handle, "out") }
    })
}

/// Frees a program. Null is ignored.
///
/// # Safety
/// `program` is null or a handle, used by no other thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_program_free(program: *mut SatisficeProgram) -> SatisficeStatus {
    // SAFETY: per the contract.
    unsafe { free(program) }
}

/// Frees a binding. Null is ignored.
///
/// # Safety
/// `binding` is null or a handle, used by no other thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_binding_free(binding: *mut SatisficeBinding) -> SatisficeStatus {
    // SAFETY: per the contract.
    unsafe { free(binding) }
}

// ---- machines -----------------------------------------------------------------------------

/// A new machine. Reuse it for every run: after the first runs it allocates nothing.
///
/// # Safety
/// `out` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_machine_new(out: *mut *mut SatisficeMachine) -> SatisficeStatus {
    guard(std::ptr::null_mut(), || {
        let handle = into_raw(SatisficeMachine {
            magic: MACHINE,
            busy: AtomicBool::new(false),
            inner: Some(MachineData::default()),
        });
        // SAFETY: per the contract.
        unsafe { put(out, handle, "out") }
    })
}

/// Frees a machine. Null is ignored.
///
/// # Safety
/// `machine` is null or a handle, not running.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_machine_free(machine: *mut SatisficeMachine) -> SatisficeStatus {
    // SAFETY: per the contract.
    unsafe { free(machine) }
}

/// The next number in [0, 1) of a run's random stream (for a stochastic cue).
///
/// # Safety
/// `rng` is the pointer a cue callback was given, during that call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satisfice_rng_next_f64(rng: *mut SatisficeRng) -> f64 {
    if rng.is_null() {
        return 0.0;
    }
    // SAFETY: during the callback `rng` points to a live `SatisficeRng` whose `rng` is the
    // run's stream, borrowed mutably for the call.
    unsafe { (*(*rng).rng).next_f64() }
}

/// A C callback as an engine cue.
struct CCue<'m> {
    cue: SatisficeCue,
    message: &'m mut Vec<u8>,
}

impl Cue for CCue<'_> {
    fn evaluate(
        &mut self,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        let Some(f) = self.cue.evaluate else {
            return Err(CueError::new("the cue's function is null"));
        };
        let start = out.len();
        out.resize(start + choice.len(), 0.0);
        // The buffer is sized once; only its first byte is reset per call.
        if self.message.len() < 256 {
            self.message.resize(256, 0);
        }
        if let Some(first) = self.message.first_mut() {
            *first = 0;
        }
        let mut lent = SatisficeRng { rng };
        let values = out
            .get_mut(start..)
            .map_or(std::ptr::null_mut(), <[f64]>::as_mut_ptr);
        // SAFETY: `choice` and `values` are valid for `choice.len()` elements, the message
        // buffer for 256 bytes and `lent` for the call; the callback's own contract is the
        // caller's.
        let status = unsafe {
            f(
                self.cue.user,
                choice.as_ptr(),
                choice.len(),
                &mut lent,
                values,
                self.message.as_mut_ptr().cast::<c_char>(),
                self.message.len(),
            )
        };
        if status == 0 {
            return Ok(());
        }
        out.truncate(start);
        let end = self
            .message
            .iter()
            .position(|&b| b == 0)
            .unwrap_or(self.message.len());
        let text = String::from_utf8_lossy(self.message.get(..end).unwrap_or(&[]));
        Err(CueError::new(if text.is_empty() {
            format!("the cue returned {status}")
        } else {
            text.into_owned()
        }))
    }
}

/// Formats into a byte buffer without allocating beyond its growth.
struct Bytes<'b>(&'b mut Vec<u8>);

impl std::fmt::Write for Bytes<'_> {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.0.extend_from_slice(s.as_bytes());
        Ok(())
    }
}

/// Resets the Vec and copies `s` into it, NUL-terminated.
fn set_text(buffer: &mut Vec<u8>, s: &str) {
    buffer.clear();
    buffer.extend(s.bytes().filter(|&b| b != 0));
    buffer.push(0);
}

/// Runs a program: `cues[i]` supplies the cue the binding gave position `i`; `seed` drives
/// random tie-breaking and the callbacks' random stream; `alternatives` is the number of
/// alternatives for a program whose alternatives the host supplies (0 for one with named
/// alternatives). A decision that is rejected (a cue failed, the iteration limit) is still
/// `SATISFICE_STATUS_OK`: read `accepted` and `reason_code`.
///
/// # Safety
/// `machine`, `program` and `binding` are handles; `cues` holds `n_cues` cues whose
/// callbacks are safe to call with the documented arguments; `out` writable; `error` null or
/// writable.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments, reason = "a flat C signature")]
pub unsafe extern "C" fn satisfice_machine_run(
    machine: *mut SatisficeMachine,
    program: *const SatisficeProgram,
    binding: *const SatisficeBinding,
    cues: *const SatisficeCue,
    n_cues: usize,
    seed: u64,
    alternatives: usize,
    out: *mut SatisficeDecision,
    error: *mut *mut SatisficeError,
) -> SatisficeStatus {
    guard(error, || {
        if machine.is_null() {
            return Err(Failure::status(
                SatisficeStatus::NullArgument,
                "the machine",
            ));
        }
        // SAFETY: checked non-null; the magic check below rejects dead and foreign handles.
        let shell = unsafe { &mut *machine };
        if shell.magic != MACHINE {
            return Err(Failure::status(
                SatisficeStatus::InvalidHandle,
                "the machine",
            ));
        }
        if shell.busy.swap(true, Ordering::Acquire) {
            return Err(Failure::status(SatisficeStatus::Busy, "the machine"));
        }
        let result = (|| {
            // SAFETY: per the contract.
            let data = unsafe { get(program) }.map_err(handle_failure("the program"))?;
            // SAFETY: per the contract.
            let binding = unsafe { get(binding) }.map_err(handle_failure("the binding"))?;
            if n_cues != binding.len() {
                return Err(Failure::new(
                    SatisficeStatus::InvalidArgument,
                    Diagnostic::error(
                        Code::InvalidArgument,
                        format!("{n_cues} cues given; the binding has {}", binding.len()),
                    )
                    .help("pass one cue per name given to satisfice_program_bind, in that order"),
                ));
            }
            let given: &[SatisficeCue] = if n_cues == 0 {
                &[]
            } else if cues.is_null() {
                return Err(Failure::status(SatisficeStatus::NullArgument, "the cues"));
            } else {
                // SAFETY: per the contract `cues` holds `n_cues` cues.
                unsafe { std::slice::from_raw_parts(cues, n_cues) }
            };
            let m = shell
                .inner
                .as_mut()
                .ok_or_else(|| Failure::status(SatisficeStatus::InvalidHandle, "the machine"))?;
            let MachineData {
                machine,
                choice,
                reason_code,
                reason_message,
                unmet,
                messages,
                wrappers,
                refs,
            } = m;
            // Each cue has a message buffer of its own, kept from run to run.
            if messages.len() < given.len() {
                messages.resize_with(given.len(), Vec::new);
            }
            let decision = {
                let mut wrapped: Vec<CCue<'_>> = recycle(std::mem::take(wrappers));
                wrapped.extend(
                    given
                        .iter()
                        .zip(messages.iter_mut())
                        .map(|(&cue, message)| CCue { cue, message }),
                );
                let mut dyn_cues: Vec<&mut dyn Cue> = recycle(std::mem::take(refs));
                dyn_cues.extend(wrapped.iter_mut().map(|c| c as &mut dyn Cue));
                let options = Options {
                    seed,
                    alternatives: (alternatives > 0).then_some(alternatives),
                };
                let d = machine.run_with(
                    &data.program,
                    binding,
                    options,
                    &mut dyn_cues,
                    &mut satisfice_engine::NoObserver,
                );
                choice.clear();
                choice.extend_from_slice(d.choice);
                match d.reason {
                    Some(r) => {
                        set_text(reason_code, r.code());
                        reason_message.clear();
                        let _ = std::fmt::Write::write_fmt(
                            &mut Bytes(reason_message),
                            format_args!("{r}"),
                        );
                        reason_message.retain(|&b| b != 0);
                        reason_message.push(0);
                    }
                    None => {
                        set_text(reason_code, "");
                        set_text(reason_message, "");
                    }
                }
                unmet.clear();
                if let Some(u) = d.unmet {
                    let alternative = |a: u32| Name {
                        name: data
                            .alternatives
                            .get(a as usize)
                            .and_then(|n| n.to_str().ok()),
                        what: "alternative",
                        index: a,
                    };
                    let cue = |j: u32| Name {
                        name: data.cues.get(j as usize).and_then(|n| n.to_str().ok()),
                        what: "cue",
                        index: j,
                    };
                    let _ = std::fmt::Write::write_fmt(
                        &mut Bytes(unmet),
                        format_args!("{}", u.display(alternative, cue)),
                    );
                    unmet.retain(|&b| b != 0);
                }
                unmet.push(0);
                let outcome = (d.accepted, d.iterations, d.nested_runs);
                *refs = recycle(dyn_cues);
                *wrappers = recycle(wrapped);
                outcome
            };
            let (accepted, iterations, nested_runs) = decision;
            // SAFETY: per the contract.
            unsafe {
                put(
                    out,
                    SatisficeDecision {
                        accepted,
                        iterations,
                        nested_runs,
                        choice: choice.as_ptr(),
                        choice_len: choice.len(),
                        reason_code: reason_code.as_ptr().cast::<c_char>(),
                        reason_message: reason_message.as_ptr().cast::<c_char>(),
                        unmet: unmet.as_ptr().cast::<c_char>(),
                    },
                    "out",
                )
            }
        })();
        shell.busy.store(false, Ordering::Release);
        result
    })
}
