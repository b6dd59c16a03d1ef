//! The built `satisfice` binary's exit codes: 0 clean, 1 diagnostics, 2 usage.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::process::Command;

fn satisfice(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_satisfice"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .expect("run satisfice")
}

#[test]
fn exit_codes() {
    assert_eq!(satisfice(&["check", "heuristics/"]).status.code(), Some(0));
    let bad = satisfice(&["check", "tests/data/err/unknown_names.toml"]);
    assert_eq!(bad.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("satisfice::resolve::unknown-component"),
        "{stderr}"
    );
    assert_eq!(satisfice(&["check"]).status.code(), Some(2));
}
