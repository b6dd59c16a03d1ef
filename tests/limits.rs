//! Limits at their edges (ERRORS.md, "Limits"): how deep TOML and JSON documents may nest
//! (the parsers' own bounds, reported as syntax errors with the place, never a stack
//! overflow). The file-size limit is tested on the binary (`cli/tests/binary.rs`), since an
//! environment variable sets it.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice::compiler::check::check_texts;

/// The codes a decision whose `extra` key nests arrays `depth` deep gets, as TOML or JSON.
fn codes(depth: usize, json: bool) -> Vec<String> {
    let nested = format!("{}{}", "[".repeat(depth), "]".repeat(depth));
    let (name, text) = if json {
        (
            "deep.json",
            format!("{{\"kind\": \"decision\", \"id\": \"x\", \"extra\": {nested}}}"),
        )
    } else {
        (
            "deep.toml",
            format!("kind = \"decision\"\nid = \"x\"\nextra = {nested}\n"),
        )
    };
    let checked = check_texts(&[(name, text.as_str())]);
    checked
        .diagnostics
        .iter()
        .map(|d| d.code.as_str().to_owned())
        .collect()
}

/// Whether the document nested `depth` deep gets a syntax error.
fn refused(depth: usize, json: bool) -> bool {
    let code = if json {
        "satisfice::syntax::json"
    } else {
        "satisfice::syntax::toml"
    };
    codes(depth, json).iter().any(|c| c == code)
}

#[test]
fn toml_nests_eighty_deep_and_no_deeper() {
    // At the limit the document parses (and then fails its schema, as it should).
    assert!(!refused(80, false));
    assert!(refused(81, false));
    // Far beyond it: the same diagnostic, no overflow.
    assert!(refused(100_000, false));
}

#[test]
fn json_nests_a_hundred_and_twenty_six_deep_and_no_deeper() {
    assert!(!refused(126, true));
    assert!(refused(127, true));
    assert!(refused(100_000, true));
}
