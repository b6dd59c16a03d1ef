//! The satisfice compiler: TOML manifests to checked, resolved decision heuristics.
//!
//! The pipeline, one module per step:
//!
//! - [`load`]: files to spanned documents, schema-checked (jsonschema) and deserialized into
//!   the [`manifest`] types;
//! - [`resolve`]: names, slots, domains and meta-decision cycles checked across files, into a
//!   [`resolve::Workspace`];
//! - [`check`]: both of the above for a set of paths, with the built-in paper library
//!   ([`shipped`]) as the fallback library.
//!
//! Every problem is a [`diagnostic::Diagnostic`] with a stable code, a span and a help line;
//! no stage stops at the first one. [`schema`] generates the JSON Schemas in `schemas/` from
//! the manifest types. The `satisfice` command is the `satisfice-cli` crate.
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

pub mod builtins;
pub mod catalog;
pub mod check;
pub mod data;
pub mod diagnostic;
pub mod lint;
pub mod load;
pub mod lower;
pub mod manifest;
pub mod model;
pub mod resolve;
pub mod schema;
pub mod search;
pub mod select;
pub mod shipped;
pub mod source;

pub use catalog::{AssembleError, Catalog, Compiled};
