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
        .current_dir(env!("CARGO_MANIFEST_DIR"))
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

/// Issue #10, item 13: outside the repository the default `heuristics/` is missing, and the
/// error says so; a decision that runs take-the-best works without its file.
#[test]
fn outside_the_repository() {
    let dir = std::env::temp_dir().join(format!("satisfice-outside-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_satisfice"))
            .args(args)
            .current_dir(&dir)
            .output()
            .expect("run satisfice")
    };
    let out = run(&["compile", "decide_on_room", "-o", "x.json"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("satisfice::io::not-found"), "{stderr}");
    assert!(
        stderr.contains("the default folder `heuristics/`"),
        "{stderr}"
    );
    assert!(stderr.contains("--manifests"), "{stderr}");

    std::fs::write(
        dir.join("pick.toml"),
        r#"kind = "decision"
id = "pick"
[gap]
alternatives = ["a", "b", "c"]
cues = [
  { id = "/x", validity = 0.9 },
  { id = "/y", validity = 0.7 },
]
[gap.requirements]
size = { rel = "eq", n = 1 }
[heuristic]
update_alternatives = { component = "keep", policy = "taken" }
update_cues = "take_the_best"
assess = "all_cues"
aggregate = "identity"
order = "lexicographic"
take = "eliminate_worst"
accept = "size"
"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("data.toml"),
        r#"kind = "data"
decision = "pick"
[[cues]]
id = "/x"
values = { a = 1, b = 1, c = 0 }
[[cues]]
id = "/y"
values = { a = 0, b = 1, c = 1 }
"#,
    )
    .unwrap();
    let check = run(&["check", "pick.toml", "data.toml"]);
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    let out = run(&["run", "pick", "--manifests", ".", "--data", "data.toml"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("choice: b"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue #17: a file over the limit on what satisfice reads is refused with a diagnostic
/// before it is read whole; the limit is `SATISFICE_MAX_FILE_BYTES` (default 256 MiB), and a
/// file of exactly the limit is read.
#[test]
fn files_over_the_size_limit_are_refused() {
    let file = "heuristics/decisions/decide_on_objects.toml";
    let size = std::fs::metadata(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/heuristics/decisions/decide_on_objects.toml"
    ))
    .unwrap()
    .len();
    let with_limit = |limit: u64| {
        Command::new(env!("CARGO_BIN_EXE_satisfice"))
            .args(["check", file])
            .env("SATISFICE_MAX_FILE_BYTES", limit.to_string())
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run satisfice")
    };
    let at = with_limit(size);
    assert_eq!(
        at.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&at.stderr)
    );
    let over = with_limit(size - 1);
    let stderr = String::from_utf8_lossy(&over.stderr);
    assert_eq!(over.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("satisfice::io::too-large"), "{stderr}");
    assert!(stderr.contains("SATISFICE_MAX_FILE_BYTES"), "{stderr}");
}

/// Issue #17: the count limits are set by environment variables; at each the shipped
/// manifests check clean, one under it they are refused with the limit's code.
#[test]
fn count_limits_are_set_by_their_environment_variables() {
    // decide_on_objects: 6 alternatives and 4 cues; the kitchen data gives 4 x 4 values.
    let files = [
        "heuristics/decisions/decide_on_objects.toml",
        "examples/data/kitchen_objects.toml",
    ];
    let check = |var: &str, value: usize| {
        Command::new(env!("CARGO_BIN_EXE_satisfice"))
            .arg("check")
            .args(files)
            .env(var, value.to_string())
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run satisfice")
    };
    for (var, at, code) in [
        (
            "SATISFICE_MAX_ALTERNATIVES",
            6,
            "satisfice::limit::alternatives",
        ),
        ("SATISFICE_MAX_CUES", 4, "satisfice::limit::cues"),
        (
            "SATISFICE_MAX_CUE_VALUES",
            16,
            "satisfice::limit::cue-values",
        ),
        ("SATISFICE_MAX_DECISIONS", 1, "satisfice::limit::decisions"),
    ] {
        let ok = check(var, at);
        assert_eq!(
            ok.status.code(),
            Some(0),
            "{var}={at}: {}",
            String::from_utf8_lossy(&ok.stderr)
        );
        let over = check(var, at - 1);
        let stderr = String::from_utf8_lossy(&over.stderr);
        assert_eq!(over.status.code(), Some(1), "{var}={}: {stderr}", at - 1);
        assert!(stderr.contains(code), "{stderr}");
        assert!(stderr.contains(var), "{stderr}");
    }
}

/// Issue #17: a file reports as many diagnostics as `SATISFICE_MAX_DIAGNOSTICS` allows and
/// counts the rest in one. `several_mistakes.toml` has four errors.
#[test]
fn the_diagnostics_limit_is_set_by_its_environment_variable() {
    let check = |limit: usize| {
        let out = Command::new(env!("CARGO_BIN_EXE_satisfice"))
            .args(["check", "tests/data/err/several_mistakes.toml"])
            .env("SATISFICE_MAX_DIAGNOSTICS", limit.to_string())
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run satisfice");
        assert_eq!(out.status.code(), Some(1));
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let at = check(4);
    assert!(!at.contains("satisfice::limit::diagnostics"), "{at}");
    assert!(at.contains("4 errors"), "{at}");
    let under = check(3);
    assert!(under.contains("satisfice::limit::diagnostics"), "{under}");
    assert!(
        under.contains("1 more problem in `tests/data/err/several_mistakes.toml` is not shown"),
        "{under}"
    );
    assert!(under.contains("SATISFICE_MAX_DIAGNOSTICS"), "{under}");
}

/// Issue #17: a tournament environment is refused past the limit on pair values (pairs of
/// objects times cues); `SATISFICE_MAX_PAIR_VALUES` sets it. The cities are 10 objects and 5
/// cues: 45 pairs x 5 = 225 pair values.
#[test]
fn the_pair_value_limit_is_set_by_its_environment_variable() {
    let tournament = |limit: u64| {
        Command::new(env!("CARGO_BIN_EXE_satisfice"))
            .args([
                "tournament",
                "--csv",
                "tests/data/tournament/cities.csv",
                "--criterion",
                "population",
                "--object",
                "city",
                "--named-only",
            ])
            .env("SATISFICE_MAX_PAIR_VALUES", limit.to_string())
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run satisfice")
    };
    let at = tournament(225);
    assert_eq!(
        at.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&at.stderr)
    );
    let over = tournament(224);
    let stderr = String::from_utf8_lossy(&over.stderr);
    assert_eq!(over.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("satisfice::limit::pair-values"), "{stderr}");
    assert!(stderr.contains("225 pair values"), "{stderr}");
    assert!(stderr.contains("SATISFICE_MAX_PAIR_VALUES"), "{stderr}");
    assert!(over.stdout.is_empty(), "no report on failure");
}

/// A limit's variable set to something that is not a number stops the command with
/// `cli::bad-limit` before anything is read (it used to be ignored without a word), for every
/// variable the command line reads.
#[test]
fn a_malformed_limit_is_refused() {
    for var in [
        "SATISFICE_MAX_ALTERNATIVES",
        "SATISFICE_MAX_CUES",
        "SATISFICE_MAX_CUE_VALUES",
        "SATISFICE_MAX_DECISIONS",
        "SATISFICE_MAX_DIAGNOSTICS",
        "SATISFICE_MAX_FILE_BYTES",
        "SATISFICE_MAX_PAIR_VALUES",
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_satisfice"))
            .args(["check", "heuristics/"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env(var, "lots")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{var}: {stderr}");
        assert!(
            stderr.contains("satisfice::cli::bad-limit"),
            "{var}: {stderr}"
        );
        assert!(stderr.contains(var) && stderr.contains("lots"), "{stderr}");
        assert!(
            !stderr.contains("checked"),
            "{var}: the check ran: {stderr}"
        );
    }
    // Unset or a number: the check runs.
    let out = Command::new(env!("CARGO_BIN_EXE_satisfice"))
        .args(["check", "heuristics/"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SATISFICE_MAX_CUES", " 8192 ")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{out:?}");
}

/// A full disk on stdout is an `io::write` error and exit 1, never exit 0 with the output
/// lost; a reader that closed the pipe early is not an error.
#[test]
fn a_failed_write_is_an_error() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        panic!("/dev/full is missing: this test needs Linux's full device");
    };
    let out = Command::new(env!("CARGO_BIN_EXE_satisfice"))
        .args(["demo", "--trials", "10"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("satisfice::io::write"), "{stderr}");
    assert!(stderr.contains("No space left"), "{stderr}");
}
