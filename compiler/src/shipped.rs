//! The shipped manifests, built into the binary.
//!
//! They are copies, inside this package, of the two libraries in `heuristics/library/`
//! (`paper.toml` and `literature.toml`) and the three decisions in `heuristics/decisions/`
//! (so the crate packages on its own);
//! `tests/shipped.rs` fails when a copy differs from its original. Their display names are the
//! originals' paths.
//!
//! The two shipped libraries are the default library: a check or compile that is given no
//! library of its own resolves components against both, so `satisfice check my_decision.toml`
//! works alone.
//! Likewise the paper's take-the-best decision fills in when a heuristic runs it (the
//! `take_the_best` component does by default) and no manifest declares it.

/// The shipped component libraries, as `(display name, text)` pairs: the paper's, then the
/// literature's.
pub const LIBRARY: &[(&str, &str)] = &[
    (
        "heuristics/library/paper.toml",
        include_str!("../shipped/paper.toml"),
    ),
    (
        "heuristics/library/literature.toml",
        include_str!("../shipped/literature.toml"),
    ),
];

/// The built-in decisions that fill in when a heuristic runs one and no manifest declares it:
/// the paper's take-the-best, which the `take_the_best` component runs by default.
pub const FALLBACK_DECISIONS: &[(&str, &str)] = &[(
    "heuristics/decisions/take_the_best.toml",
    include_str!("../shipped/take_the_best.toml"),
)];

/// The shipped decisions, as `(display name, text)` pairs: the meta-decisions that
/// components such as `take_the_best` run by default, and the paper's other two.
pub const DECISIONS: &[(&str, &str)] = &[
    (
        "heuristics/decisions/take_the_best.toml",
        include_str!("../shipped/take_the_best.toml"),
    ),
    (
        "heuristics/decisions/decide_on_objects.toml",
        include_str!("../shipped/decide_on_objects.toml"),
    ),
    (
        "heuristics/decisions/decide_on_room.toml",
        include_str!("../shipped/decide_on_room.toml"),
    ),
];
