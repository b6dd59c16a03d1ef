//! The satisfice engine: runs compiled decision heuristics as flat state machines.
//!
//! This crate depends on nothing of the compiler. It will hold the `Program` (the flat state
//! machine the compiler lowers a heuristic to), the components of the paper library, cues and
//! the `Machine` that runs programs; for now it holds the names every stage shares.

use serde::{Deserialize, Serialize};

/// The format version of compiled programs this engine reads and writes.
pub const PROGRAM_FORMAT_VERSION: u32 = 1;

/// Why a decision was rejected.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RejectReason {
    /// UPDATE_ALTERNATIVES left the choice set empty.
    NoAlternatives,
    /// UPDATE_CUES left the working set empty.
    NoCues,
    /// The iteration limit was reached without an accepted choice.
    IterationLimit,
    /// A cue failed or returned a non-finite or wrong-length answer.
    CueFailed {
        /// The cue's name.
        cue: String,
        /// What went wrong.
        message: String,
    },
}
