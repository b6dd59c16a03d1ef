//! Diagnostics a user can act on (issue #24, item 8), one test per promise: no terminal
//! control bytes echoed, a warning for hidden characters in names, JSON data diagnostics at
//! the exact value, an `alternatives` override that keeps the gap's tables, no false
//! "unknown decision" after a missing path, `--data` refusing a folder, denied warnings as
//! errors in the CI formats, SARIF without placeholder addresses, and several bad pins
//! explained (the last as an error fixture, `tests/data/err/no_admissible_several_pins`).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::run;

const DIR: &str = "tests/data/hygiene";

/// `satisfice run dispatch` (the ambulance fixture) on cue data `data`, with `extra` arguments.
fn dispatch(data: &str, extra: &[&str]) -> (u8, String, String) {
    let mut args = vec![
        "run",
        "dispatch",
        "--manifests",
        "tests/data/selection/ambulance.toml",
        "--data",
        data,
    ];
    args.extend_from_slice(extra);
    run(&args)
}

/// Whether `text` holds a character that would drive a terminal or reorder the text.
fn has_control(text: &str) -> bool {
    text.chars()
        .any(satisfice::compiler::diagnostic::is_control)
}

#[test]
fn control_characters_are_shown_escaped_never_echoed() {
    let decision = format!("{DIR}/controls.toml");
    let data = format!("{DIR}/controls_data.toml");
    for format in ["human", "json", "github", "sarif", "junit"] {
        let (_, out, err) = run(&["check", "--format", format, &decision]);
        assert!(
            !has_control(&out) && !has_control(&err),
            "{format}:\n{out}{err}"
        );
        if format == "human" {
            assert!(err.contains("\\u{1b}"), "{err}");
        }
    }
    let (exit, out, err) = run(&[
        "run",
        "pick\u{1b}]0;title\u{7}",
        "--manifests",
        &decision,
        "--data",
        &data,
    ]);
    assert_eq!(exit, 0, "{out}{err}");
    assert!(!has_control(&out) && !has_control(&err), "{out}{err}");
    assert!(out.contains("choice: a\\u{1b}[31m"), "{out}");
    // A raw ESC in a file (a syntax error: TOML allows none) is drawn as `?`, the span intact.
    let dir = std::env::temp_dir().join(format!("satisfice-hygiene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let raw = dir.join("raw.toml");
    std::fs::write(
        &raw,
        "kind = \"decision\"\n# \u{1b}[2J\u{1b}]0;x\u{7}\nid = 3\n",
    )
    .unwrap();
    let (exit, out, err) = run(&["check", raw.to_str().unwrap()]);
    assert_eq!(exit, 1);
    assert!(!has_control(&out) && !has_control(&err), "{err}");
    assert!(err.contains("# ?[2J?]0;x?"), "{err}");
}

#[test]
fn hidden_characters_in_names_draw_a_warning() {
    let (_, out, err) = run(&["check", "--format", "json", &format!("{DIR}/controls.toml")]);
    let found: Vec<serde_json::Value> = out
        .lines()
        .chain(err.lines())
        .filter_map(|l| serde_json::from_str(l).ok())
        .filter(|d: &serde_json::Value| d["code"] == "satisfice::lint::invisible-character")
        .collect();
    let messages: Vec<&str> = found
        .iter()
        .map(|d| d["message"].as_str().unwrap())
        .collect();
    // The decision id (OSC), `a` (ESC), `b` (a right-to-left override), `c` (a zero-width
    // space): each named, escaped, at its own place.
    assert_eq!(found.len(), 4, "{messages:?}");
    assert!(
        messages.iter().any(|m| m.contains("U+202E")),
        "{messages:?}"
    );
    assert!(
        messages
            .iter()
            .any(|m| m.contains("c\\u{200b}") && m.contains("invisible"))
    );
    assert!(
        found
            .iter()
            .all(|d| d["severity"] == "warning" && d["line"] != 1)
    );
}

#[test]
fn json_data_diagnostics_point_at_the_value() {
    let (exit, _, err) = dispatch(&format!("{DIR}/dispatch_data.json"), &["--format", "json"]);
    assert_eq!(exit, 1);
    let d: serde_json::Value = serde_json::from_str(err.lines().next().unwrap()).unwrap();
    assert_eq!(d["code"], "satisfice::schema::wrong-type", "{d}");
    let text = std::fs::read_to_string(format!("{DIR}/dispatch_data.json")).unwrap();
    let line = text.lines().position(|l| l.contains("\"fast\"")).unwrap() + 1;
    let column = text
        .lines()
        .nth(line - 1)
        .unwrap()
        .find("\"fast\"")
        .unwrap()
        + 1;
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(line as u64), Some(column as u64)),
        "{d}"
    );
    assert_eq!(d["end_column"].as_u64(), Some(column as u64 + 6), "{d}");
}

#[test]
fn an_alternatives_override_may_keep_the_gaps_tables() {
    let (exit, out, err) = dispatch(&format!("{DIR}/override_data.toml"), &[]);
    assert_eq!(exit, 0, "{err}");
    assert!(!err.contains("unknown-alternative"), "{err}");
    assert!(out.contains("choice: amb_1"), "{out}");
    // A name that is neither the override's nor the gap's is still an error.
    let dir = std::env::temp_dir().join(format!("satisfice-override-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    let text = std::fs::read_to_string(format!("{DIR}/override_data.toml"))
        .unwrap()
        .replace("amb_8 = -25", "amb_9 = -25");
    std::fs::write(&bad, text).unwrap();
    let (exit, _, err) = dispatch(bad.to_str().unwrap(), &[]);
    assert_eq!(exit, 1);
    assert!(err.contains("`amb_9` is not an alternative"), "{err}");
}

#[test]
fn a_missing_manifest_path_is_the_only_error() {
    let (exit, _, err) = run(&[
        "run",
        "dispatch",
        "--manifests",
        "tests/data/selection/no_such_file.toml",
        "--data",
        "tests/data/selection/ambulance_data.toml",
    ]);
    assert_eq!(exit, 1);
    assert!(err.contains("io::not-found"), "{err}");
    assert!(!err.contains("unknown-decision"), "{err}");
}

#[test]
fn data_must_be_a_file() {
    let (exit, _, err) = dispatch("tests/data/selection", &[]);
    assert_eq!(exit, 1);
    assert!(err.contains("cli::data-not-a-file"), "{err}");
    assert!(err.contains("takes one cue-data file"), "{err}");
}

#[test]
fn denied_warnings_are_errors_in_the_ci_formats() {
    let lint = "tests/data/lint/no_progress.toml";
    let (exit, out, _) = run(&["check", "--format", "github", "--deny", "warnings", lint]);
    assert_eq!(exit, 1);
    assert!(
        out.starts_with("::error ") && !out.contains("::warning"),
        "{out}"
    );
    assert!(out.contains("denied by `--deny warnings`"), "{out}");
    let (_, out, _) = run(&["check", "--format", "sarif", "--deny", "warnings", lint]);
    let log: serde_json::Value = serde_json::from_str(&out).unwrap();
    let results = log["runs"][0]["results"].as_array().unwrap();
    assert!(!results.is_empty() && results.iter().all(|r| r["level"] == "error"));
    let (_, out, _) = run(&["check", "--format", "junit", "--deny", "warnings", lint]);
    assert!(
        out.contains("failures=\"1\"") && out.contains("<failure "),
        "{out}"
    );
    // Without --deny the same lint stays a warning.
    let (exit, out, _) = run(&["check", "--format", "github", lint]);
    assert_eq!(exit, 0);
    assert!(out.starts_with("::warning "), "{out}");
}

#[test]
fn sarif_links_only_to_real_addresses() {
    let (_, out, _) = run(&["check", "--format", "sarif", "tests/data/err"]);
    let log: serde_json::Value = serde_json::from_str(&out).unwrap();
    let rules = log["runs"][0]["tool"]["driver"]["rules"]
        .as_array()
        .unwrap();
    assert!(!rules.is_empty());
    for rule in rules {
        if let Some(uri) = rule.get("helpUri") {
            let uri = uri.as_str().unwrap();
            assert!(
                satisfice::compiler::ci::is_real_address(uri),
                "a placeholder address: {uri}"
            );
        }
    }
    use satisfice::compiler::ci::is_real_address;
    assert!(is_real_address("https://github.com/owner/satisfice"));
    for fake in [
        "https://example.invalid/satisfice",
        "https://example.com/x",
        "https://docs.example.org/x",
        "https://satisfice.test/x",
        "https://localhost/x",
        "http://github.com/x",
        "",
    ] {
        assert!(!is_real_address(fake), "{fake}");
    }
}
