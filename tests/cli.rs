//! The `satisfice` command line, run in-process through `cli::run`.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::run;

#[test]
fn check_passes_on_the_shipped_manifests() {
    let (code, out, err) = run(&["check", "heuristics/", "--deny", "warnings"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.is_empty());
    assert!(err.contains("0 errors"), "{err}");
}

fn fixture_entries(dir: &str) -> Vec<std::path::PathBuf> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("fixture dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_dir() || p.extension().is_some_and(|e| e == "toml"))
        .collect();
    entries.sort();
    entries
}

#[test]
fn lint_fixtures_pass_unless_warnings_are_denied() {
    for entry in fixture_entries("tests/data/lint") {
        let path = entry.display().to_string();
        let (code, _, err) = run(&["check", &path]);
        assert_eq!(code, 0, "{path}: {err}");
        assert!(err.contains("satisfice::lint::"), "{path}: {err}");
        let (code, _, err) = run(&["check", "--deny", "warnings", &path]);
        assert_eq!(code, 1, "{path}: {err}");
    }
}

#[test]
fn check_fails_with_every_code_on_each_error_fixture() {
    for entry in fixture_entries("tests/data/err") {
        let path = entry.display().to_string();
        let (code, _, err) = run(&["check", &path]);
        assert_eq!(code, 1, "{path}: {err}");
        let (code, out, _) = run(&["check", "--format", "json", &path]);
        assert_eq!(code, 1);
        let lines: Vec<serde_json::Value> = out
            .lines()
            .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
            .collect();
        assert!(!lines.is_empty(), "{path}: no JSON diagnostics");
        for d in &lines {
            let code = d["code"].as_str().expect("code");
            assert!(code.starts_with("satisfice::"));
            assert!(err.contains(code), "{path}: human output lacks {code}");
            assert!(d["severity"] == "error" || d["severity"] == "warning");
            assert!(d["message"].is_string() && d["help"].is_string());
            if !d["file"].is_null() {
                assert!(d["line"].as_u64().is_some_and(|l| l >= 1));
                assert!(d["column"].as_u64().is_some_and(|c| c >= 1));
            }
        }
    }
}

#[test]
fn json_diagnostics_carry_file_line_and_column() {
    let (code, out, _) = run(&[
        "check",
        "--format",
        "json",
        "tests/data/err/unknown_key.toml",
    ]);
    assert_eq!(code, 1);
    let first: serde_json::Value =
        serde_json::from_str(out.lines().next().expect("a line")).expect("json");
    assert_eq!(first["file"], "tests/data/err/unknown_key.toml");
    assert_eq!(first["line"], 7);
    assert_eq!(first["column"], 1);
    assert_eq!(first["code"], "satisfice::schema::unknown-key");
    assert_eq!(first["help"], "did you mean `alternatives`?");
}

#[test]
fn a_missing_path_is_a_diagnostic() {
    let (code, _, err) = run(&["check", "tests/data/no_such_file.toml"]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::io::not-found"), "{err}");
    assert!(
        err.contains("`tests/data/no_such_file.toml` does not exist"),
        "{err}"
    );
}

#[test]
fn a_folder_without_manifests_is_a_diagnostic() {
    let (code, _, err) = run(&["check", "schemas"]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::io::no-manifests"), "{err}");
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(run(&["check"]).0, 2);
    assert_eq!(run(&["check", "--format", "yaml", "heuristics"]).0, 2);
    assert_eq!(run(&["frobnicate"]).0, 2);
    let (code, out, _) = run(&["--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("check"));
}

#[test]
fn schema_check_passes_on_committed_schemas() {
    let (code, _, err) = run(&["schema", "--check"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn schema_writes_byte_identical_files() {
    let dir = std::env::temp_dir().join(format!("satisfice-schema-{}", std::process::id()));
    let dir_s = dir.display().to_string();
    let (code, _, err) = run(&["schema", "--dir", &dir_s]);
    assert_eq!(code, 0, "{err}");
    for f in satisfice_cli::schema_files().unwrap() {
        let written = std::fs::read(dir.join(f.file_name)).expect("written schema");
        let committed = std::fs::read(std::path::Path::new("schemas").join(f.file_name))
            .expect("committed schema");
        assert_eq!(written, committed, "{} differs", f.file_name);
    }
    // A stale file is detected and named.
    std::fs::write(dir.join("library.schema.json"), "{}").expect("write");
    let (code, _, err) = run(&["schema", "--check", "--dir", &dir_s]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::cli::stale-schema"), "{err}");
    assert!(err.contains("library.schema.json") && err.contains("cargo run -- schema"));
    // A file of the same name that is not a schema satisfice wrote is kept without --force.
    let (code, _, err) = run(&["schema", "--dir", &dir_s]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("satisfice::cli::output-exists"), "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("library.schema.json")).expect("read"),
        "{}"
    );
    let (code, _, err) = run(&["schema", "--dir", &dir_s, "--force"]);
    assert_eq!(code, 0, "{err}");
    // An older schema of ours (same `$id`, other text) is replaced.
    let older = std::fs::read_to_string(dir.join("data.schema.json"))
        .expect("read")
        .replace("\"title\"", "\"x-old\": true,\n  \"title\"");
    std::fs::write(dir.join("data.schema.json"), older).expect("write");
    let (code, _, err) = run(&["schema", "--dir", &dir_s]);
    assert_eq!(code, 0, "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A device (here `/dev/null`, which every Unix has) is neither a file nor a folder.
#[cfg(unix)]
#[test]
fn a_path_that_is_neither_file_nor_folder_is_a_diagnostic() {
    let (code, _, err) = run(&["check", "/dev/null"]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::io::read"), "{err}");
    assert!(err.contains("neither a file nor a folder"), "{err}");
}

/// Issue #10, item 6: a file reached twice is loaded once.
#[test]
fn a_file_reached_twice_is_checked_once() {
    let (code, once_out, once) = run(&["check", "heuristics", "--format", "json"]);
    assert_eq!(code, 0, "{once}");
    for twice in [
        &["check", "heuristics", "heuristics", "--format", "json"][..],
        &[
            "check",
            "heuristics",
            "heuristics/decisions",
            "--format",
            "json",
        ],
        &[
            "check",
            "heuristics",
            "./heuristics/library/paper.toml",
            "--format",
            "json",
        ],
    ] {
        let (code, out, err) = run(twice);
        assert_eq!((code, &out, &err), (0, &once_out, &once), "{twice:?}");
    }
    // Human output too, file count included.
    let (_, _, once) = run(&["check", "heuristics"]);
    let (_, _, twice) = run(&["check", "heuristics", "heuristics/decisions"]);
    assert_eq!(once, twice);
    assert!(once.contains("checked 7 files"), "{once}");
    // A file with errors, named two ways, reports each error once.
    let (_, once, _) = run(&[
        "check",
        "--format",
        "json",
        "tests/data/err/unknown_key.toml",
    ]);
    let (_, twice, _) = run(&[
        "check",
        "--format",
        "json",
        "tests/data/err/unknown_key.toml",
        "./tests/data/err/unknown_key.toml",
    ]);
    assert_eq!(once, twice);
}

#[test]
fn data_inside_the_manifest_folder_is_loaded_once() {
    let (code, out, err) = run(&[
        "run",
        "decide_on_room",
        "--data",
        "./heuristics/scenarios/book_search_room.toml",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "{err}");
    assert!(out.contains("accepted"), "{out}");
    // A decision named again through another spelling is no duplicate of itself.
    let (code, out, err) = run(&[
        "run",
        "decide_on_room",
        "--manifests",
        "heuristics",
        "--manifests",
        "./heuristics/decisions/decide_on_room.toml",
        "--data",
        "heuristics/scenarios/book_search_room.toml",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "{err}");
    assert!(out.contains("accepted"), "{out}");
}

/// Issue #10, item 5: a decision with errors still exists by name.
#[test]
fn data_for_a_decision_with_errors_is_checked_against_it() {
    let dir = std::env::temp_dir().join(format!("satisfice-declared-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // `pick` is declared but fails to resolve (an unknown component).
    std::fs::write(
        dir.join("decision.toml"),
        r#"kind = "decision"
id = "pick"
[gap]
alternatives = ["a", "b"]
cues = [{ id = "/score" }]
[heuristic]
update_alternatives = "keep"
update_cues = "fetch"
assess = "all_cues"
aggregate = "identity"
order = "lexicographc"
take = "take_best"
accept = "always"
"#,
    )
    .unwrap();
    // Its data has a real mistake of its own: a cue the gap does not have.
    std::fs::write(
        dir.join("data.toml"),
        r#"kind = "data"
decision = "pick"
[[cues]]
id = "/score"
values = { a = 1, b = 2 }
[[cues]]
id = "/scroe"
values = { a = 1, b = 2 }
"#,
    )
    .unwrap();
    // And another decision's file fails its schema, yet data for it is not "unknown".
    std::fs::write(
        dir.join("broken.toml"),
        "kind = \"decision\"\nid = \"broken\"\nfrobnicate = 1\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("broken_data.toml"),
        "kind = \"data\"\ndecision = \"broken\"\n[[cues]]\nid = \"/x\"\nvalues = { a = 1 }\n",
    )
    .unwrap();
    let (code, _, err) = run(&["check", &dir.display().to_string()]);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(code, 1);
    assert!(err.contains("unknown component `lexicographc`"), "{err}");
    assert!(
        err.contains("cue `/scroe` is not a cue of decision `pick`"),
        "{err}"
    );
    assert!(!err.contains("unknown decision"), "{err}");
    assert!(!err.contains("no decision is declared"), "{err}");
}

/// Issue #10, item 10: each failure has a code that says what happened.
#[test]
fn command_line_failures_have_codes_of_their_own() {
    let (code, _, err) = run(&[
        "compile",
        "decide_on_room",
        "-o",
        "tests/data/no/such/folder/room.json",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::io::write"), "{err}");
    assert!(!std::path::Path::new("tests/data/no").exists());

    // A folder for schemas under a file cannot be created.
    let (code, _, err) = run(&["schema", "--dir", "README.md/schemas"]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::io::write"), "{err}");

    let (code, _, err) = run(&["compile", "take_the_best", "-o", "/dev/null"]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::cli::meta-decision"), "{err}");
    assert!(err.contains("chooses cues for the decision"), "{err}");

    let (code, _, err) = run(&["demo", "--book", "garage", "--trials", "1"]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::cli::unknown-room"), "{err}");
}

/// A writer that fails every write with `kind`.
struct Failing(std::io::ErrorKind);

impl std::io::Write for Failing {
    fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
        Err(std::io::Error::new(self.0, "refused"))
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Output that cannot be written is an `io::write` error and exit 1 (it was ignored, and the
/// command exited 0 with its output lost); a closed pipe (`| head`) keeps the command's code;
/// diagnostics that cannot be written still make the exit non-zero.
#[test]
fn write_failures_are_errors() {
    let run = |args: &[&str], out: &mut dyn std::io::Write, err: &mut dyn std::io::Write| {
        let mut argv = vec!["satisfice"];
        argv.extend_from_slice(args);
        satisfice_cli::run(argv, out, err, false)
    };
    let mut err = Vec::new();
    let code = run(
        &["enumerate"],
        &mut Failing(std::io::ErrorKind::StorageFull),
        &mut err,
    );
    let err = String::from_utf8(err).unwrap();
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("satisfice::io::write"), "{err}");
    let mut err = Vec::new();
    let code = run(
        &["enumerate"],
        &mut Failing(std::io::ErrorKind::BrokenPipe),
        &mut err,
    );
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&err));
    assert!(err.is_empty());
    // A check with errors whose diagnostics cannot be written exits 1 as before; one whose
    // summary line cannot be written exits non-zero though the check was clean.
    let code = run(
        &["check", "tests/data/err/unknown_names.toml"],
        &mut Vec::new(),
        &mut Failing(std::io::ErrorKind::StorageFull),
    );
    assert_eq!(code, 1);
    let code = run(
        &["check", "heuristics/"],
        &mut Vec::new(),
        &mut Failing(std::io::ErrorKind::StorageFull),
    );
    assert_eq!(code, 1);
}
