//! The front of the compiler: text to typed manifests, every problem collected on the way.
//!
//! [`load`] reads files (each once) into [`crate::source::SourceFile`]s, builds each document
//! from TOML (recovering, so several syntax errors show at once) or JSON, checks it against
//! the schema of its `kind`, mapping each violation back to the key or value it is about, and
//! deserializes it into the [`crate::manifest`] types; [`limits`] refuses documents that
//! are too long before the schema check. Cue data in its plain generated shape skips all
//! that: [`data_reader`] reads it in one pass straight into its manifest type. Cross-file
//! checks come after, in [`crate::resolve`].

pub mod data_reader;
mod document;
pub mod limits;
pub mod load;
mod schema_check;
