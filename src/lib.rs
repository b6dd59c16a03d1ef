//! satisfice: value-based decision heuristics, compiled from TOML and run in-process.
//!
//! This facade re-exports the two crates users need: [`compiler`] (manifests, checks, the
//! `satisfice` command) and [`engine`] (the flat state machine that runs decisions).

pub use satisfice_compiler as compiler;
pub use satisfice_engine as engine;
