//! A sample of the 1999 study's environments rerun with the record's arguments and seeds
//! reproduces every figure of `results/environments.json` exactly (RESULTS.md).

use std::process::Command;

#[test]
#[ignore = "reads ../shared/data/environments and runs python3, which a clone may lack; .ci/run runs it"]
fn a_sample_of_environments_reproduces_the_record() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new("python3")
        .args(["scripts/environments.py", "verify", "ATM", "manure"])
        .env("SATISFICE", env!("CARGO_BIN_EXE_satisfice"))
        .current_dir(root)
        .output()
        .expect("python3 runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(err.matches("reproduced exactly").count(), 6, "{err}");
}
