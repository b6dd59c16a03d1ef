//! `satisfice check`: load, validate and resolve manifests, returning every diagnostic.
//!
//! This is the front end every other command starts from: it runs [`crate::load`] on the given
//! paths, adds the built-in paper library when the paths hold no library of their own, and runs
//! [`crate::resolve`] over the result.

use std::path::PathBuf;

use crate::builtin;
use crate::diagnostic::{self, Code, Diagnostic, Severity};
use crate::load::{Loaded, Manifest, Validators};
use crate::resolve::{Input, Workspace, resolve};
use crate::source::Sources;

/// The outcome of checking a set of paths.
#[derive(Debug)]
pub struct Checked {
    /// Every file read (including the built-in library when it was used).
    pub sources: Sources,
    /// The resolved workspace: only items without errors.
    pub workspace: Workspace,
    /// Every diagnostic, sorted by file and position.
    pub diagnostics: Vec<Diagnostic>,
    /// How many of the files were the user's (the rest are built in).
    pub user_files: usize,
}

impl Checked {
    /// Whether any diagnostic is an error (or a warning, when `deny_warnings`).
    pub fn failed(&self, deny_warnings: bool) -> bool {
        self.diagnostics
            .iter()
            .any(|d| d.severity == Severity::Error || deny_warnings)
    }
}

/// The schema validators, compiled once per process (compiling them costs milliseconds).
fn validators() -> Result<&'static Validators, String> {
    static VALIDATORS: std::sync::OnceLock<Result<Validators, String>> = std::sync::OnceLock::new();
    VALIDATORS
        .get_or_init(Validators::new)
        .as_ref()
        .map_err(Clone::clone)
}

/// Checks manifest files and folders.
pub fn check_paths(paths: &[PathBuf]) -> Checked {
    let validators = match validators() {
        Ok(v) => v,
        Err(message) => return internal(message),
    };
    let loaded = Loaded::from_paths(paths, validators);
    finish(loaded, validators)
}

/// Checks manifests given as `(name, text)` pairs, as if they were files.
pub fn check_texts(texts: &[(&str, &str)]) -> Checked {
    let validators = match validators() {
        Ok(v) => v,
        Err(message) => return internal(message),
    };
    let mut loaded = Loaded::default();
    for (name, text) in texts {
        loaded.load_text(name, (*text).to_owned(), validators);
    }
    finish(loaded, validators)
}

fn finish(mut loaded: Loaded, validators: &Validators) -> Checked {
    let user_files = loaded.sources.iter().count();
    let has_library = loaded
        .manifests
        .iter()
        .any(|m| matches!(m, Manifest::Library(..)));
    // The built-in manifests are kept apart: the library only fills in when no library was
    // given, and the built-in decisions only when one is run but not declared.
    let before = loaded.manifests.len();
    if !has_library {
        for (name, text) in builtin::LIBRARY {
            loaded.load_text(name, (*text).to_owned(), validators);
        }
    }
    for (name, text) in builtin::FALLBACK_DECISIONS {
        loaded.load_text(name, (*text).to_owned(), validators);
    }
    let mut fallback_library = Vec::new();
    let mut fallback_decisions = Vec::new();
    for m in loaded.manifests.drain(before..) {
        match m {
            Manifest::Library(f, l) => fallback_library.push((f, l)),
            Manifest::Decision(f, d) => fallback_decisions.push((f, *d)),
            Manifest::Data(..) => {}
        }
    }
    let mut diagnostics = loaded.diagnostics;
    let input = Input {
        manifests: &loaded.manifests,
        fallback_library: &fallback_library,
        fallback_decisions: &fallback_decisions,
        unloaded_decisions: &loaded.unloaded_decisions,
    };
    let workspace = resolve(input, &loaded.sources, &mut diagnostics);
    crate::lint::lint_workspace(&workspace, &loaded.sources, &mut diagnostics);
    diagnostic::sort(&mut diagnostics);
    Checked {
        sources: loaded.sources,
        workspace,
        diagnostics,
        user_files,
    }
}

fn internal(message: String) -> Checked {
    Checked {
        sources: Sources::default(),
        workspace: Workspace::default(),
        user_files: 0,
        diagnostics: vec![
            Diagnostic::error(Code::Internal, message)
                .help("this is a bug in satisfice; please report it"),
        ],
    }
}
