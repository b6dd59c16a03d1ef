//! `satisfice check`: load, validate and resolve manifests, returning every diagnostic.
//!
//! This is the front end every other command starts from: it runs [`crate::load`] on the given
//! paths, adds the built-in paper library when the paths hold no library of their own, and runs
//! [`crate::resolve`] over the result.

use std::path::PathBuf;

use crate::builtin;
use crate::diagnostic::{self, Code, Diagnostic, Severity};
use crate::load::{Loaded, Manifest, Validators};
use crate::resolve::{Workspace, resolve};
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
    let mut fallback = Vec::new();
    if !has_library {
        let before = loaded.manifests.len();
        for (name, text) in builtin::LIBRARY {
            loaded.load_text(name, (*text).to_owned(), validators);
        }
        // The built-in library is kept apart so it only fills in when no library was given.
        for m in loaded.manifests.drain(before..) {
            if let Manifest::Library(f, l) = m {
                fallback.push((f, l));
            }
        }
    }
    let mut diagnostics = loaded.diagnostics;
    let workspace = resolve(
        &loaded.manifests,
        &fallback,
        &loaded.sources,
        &mut diagnostics,
    );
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
            Diagnostic::error(Code::ReadFailed, message)
                .help("this is a bug in satisfice; please report it"),
        ],
    }
}
