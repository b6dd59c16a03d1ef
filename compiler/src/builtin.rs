//! The shipped manifests, built into the binary.
//!
//! The paper library is the default library: a check or compile that is given no library of
//! its own resolves components against it, so `satisfice check my_decision.toml` works alone.

/// The shipped component library, as `(display name, text)` pairs.
pub const LIBRARY: &[(&str, &str)] = &[(
    "heuristics/library/paper.toml",
    include_str!("../../heuristics/library/paper.toml"),
)];
