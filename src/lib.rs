//! satisfice: value-based decision heuristics, compiled from TOML and run in-process.
//!
//! This facade re-exports the two crates a program that embeds satisfice needs: [`compiler`]
//! (manifests, checks, selection, lowering, the run-time [`compiler::Catalog`]) and [`engine`]
//! (the flat state machine that runs decisions, with no dependency on the compiler). The
//! `satisfice` command is the `satisfice-cli` crate.

pub use satisfice_compiler as compiler;
pub use satisfice_engine as engine;
