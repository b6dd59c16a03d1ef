//! Helpers shared by the integration tests that drive the command line in-process.

#![allow(dead_code, reason = "each test binary uses some of the helpers")]

use satisfice_cli as cli;

/// Runs `satisfice ARGS...` in-process: the exit code, stdout and stderr.
pub fn run(args: &[&str]) -> (u8, String, String) {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let mut argv = vec!["satisfice"];
    argv.extend_from_slice(args);
    let code = cli::run(argv, &mut out, &mut err, false);
    (
        code,
        String::from_utf8(out).expect("utf-8 stdout"),
        String::from_utf8(err).expect("utf-8 stderr"),
    )
}

/// Compares `actual` with the snapshot `tests/data/cli/NAME`, or writes it when
/// `SATISFICE_BLESS` is set.
pub fn snapshot(name: &str, actual: &str) {
    let path = std::path::Path::new("tests/data/cli").join(name);
    if std::env::var_os("SATISFICE_BLESS").is_some() {
        std::fs::write(&path, actual).expect("write snapshot");
        return;
    }
    let expected = std::fs::read_to_string(&path)
        .unwrap_or_else(|_| panic!("missing {}; run with SATISFICE_BLESS=1", path.display()));
    assert!(
        expected == actual,
        "{} differs (rerun with SATISFICE_BLESS=1 after checking):\n{actual}",
        path.display()
    );
}
