//! The satisfice compiler: TOML manifests to checked, resolved decision heuristics.
//!
//! The pipeline, one module per step:
//!
//! - [`load`]: files to spanned documents, schema-checked (jsonschema) and deserialized into
//!   the [`manifest`] types;
//! - [`resolve`]: names, slots, domains and meta-decision cycles checked across files, into a
//!   [`resolve::Workspace`];
//! - [`check`]: both of the above for a set of paths, with the built-in paper library
//!   ([`builtin`]) as the fallback library.
//!
//! Every problem is a [`diagnostic::Diagnostic`] with a stable code, a span and a help line;
//! no stage stops at the first one. [`schema`] generates the JSON Schemas in `schemas/` from
//! the manifest types, and [`cli`] is the `satisfice` command.
//!
//! ```
//! let checked = satisfice_compiler::check::check_texts(&[(
//!     "decision.toml",
//!     r#"
//! kind = "decision"
//! id = "pick"
//! [gap]
//! alternatives = ["a", "b"]
//! cues = [{ id = "/score" }]
//! [heuristic]
//! update_alternatives = "keep"
//! update_cues = "fetch"
//! assess = "all_cues"
//! aggregate = "identity"
//! order = "lexicographic"
//! take = { component = "take_best", n = "one" }
//! accept = "always"
//! "#,
//! )]);
//! assert!(checked.diagnostics.is_empty());
//! assert_eq!(checked.workspace.decisions[0].item.id, "pick");
//! ```

// The book-search robot is an example program (`examples/book_search/`) that uses only the
// public API; `satisfice demo` runs the same file, so it names this crate by its own name.
extern crate self as satisfice_compiler;

#[path = "../../examples/book_search/robot.rs"]
pub mod robot;

pub mod builtin;
pub mod check;
pub mod cli;
pub mod compile;
pub mod data;
pub mod diagnostic;
pub mod lint;
pub mod load;
pub mod lower;
pub mod manifest;
pub mod model;
pub mod report;
pub mod resolve;
pub mod schema;
pub mod search;
pub mod select;
pub mod source;

pub use compile::{AssembleError, Catalog, Compiled};
