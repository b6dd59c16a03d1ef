//! Data-driven diagnostic tests over `tests/data/`.
//!
//! Each entry of `tests/data/err/` (a `.toml` file, or a folder of them checked together)
//! states what it must produce in comment lines `# expect: CODE "UNDERLINED TEXT"`. The test
//! checks that the diagnostics are exactly those (code and the text their main span
//! underlines), that each has a help line, and that the rendered, colourless output matches the
//! snapshot `<entry>.snap`. Run with `SATISFICE_BLESS=1` to rewrite the snapshots after a
//! deliberate change. Each entry of `tests/data/ok/` must check clean.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::path::{Path, PathBuf};

use satisfice::compiler::check::check_paths;
use satisfice_cli::render::render_human;

fn entries(dir: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {dir}: {e}"))
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_dir() || p.extension().is_some_and(|e| e == "toml"))
        .collect();
    out.sort();
    assert!(!out.is_empty(), "no fixtures in {dir}");
    out
}

fn files_of(entry: &Path) -> Vec<PathBuf> {
    if entry.is_dir() {
        let mut files: Vec<PathBuf> = std::fs::read_dir(entry)
            .expect("fixture folder")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        files
    } else {
        vec![entry.to_path_buf()]
    }
}

/// `(code, underlined text)` pairs from `# expect:` lines.
fn expectations(entry: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for file in files_of(entry) {
        let bytes = std::fs::read(&file).expect("fixture");
        let text = String::from_utf8_lossy(&bytes);
        for line in text.lines() {
            let Some(rest) = line.strip_prefix("# expect: ") else {
                continue;
            };
            let (code, quoted) = rest
                .split_once(' ')
                .unwrap_or_else(|| panic!("bad expect line in {}: {line}", file.display()));
            let underlined: String = serde_json::from_str(quoted)
                .unwrap_or_else(|e| panic!("bad quoted text in {}: {line}: {e}", file.display()));
            out.push((code.to_owned(), underlined));
        }
    }
    out.sort();
    out
}

fn snapshot_path(entry: &Path) -> PathBuf {
    entry.with_extension("snap")
}

#[test]
fn error_fixtures_report_exactly_what_they_expect() {
    fixtures_report_exactly_what_they_expect("tests/data/err", false);
}

#[test]
fn lint_fixtures_report_exactly_what_they_expect() {
    fixtures_report_exactly_what_they_expect("tests/data/lint", true);
}

/// Error fixtures must fail as they are; lint fixtures (warnings) under `--deny warnings`.
fn fixtures_report_exactly_what_they_expect(dir: &str, deny_warnings: bool) {
    let bless = std::env::var_os("SATISFICE_BLESS").is_some();
    let mut failures = Vec::new();
    for entry in entries(dir) {
        let checked = check_paths(std::slice::from_ref(&entry));
        let expected = expectations(&entry);
        assert!(
            !expected.is_empty(),
            "{} has no `# expect:` lines",
            entry.display()
        );
        let mut actual: Vec<(String, String)> = checked
            .diagnostics
            .iter()
            .map(|d| {
                let underlined = d
                    .primary
                    .as_ref()
                    .and_then(|l| {
                        let file = checked.sources.get(l.file)?;
                        file.text().get(l.span.clone()).map(str::to_owned)
                    })
                    .unwrap_or_default();
                (d.code.as_str().to_owned(), underlined)
            })
            .collect();
        actual.sort();
        if actual != expected {
            failures.push(format!(
                "{}:\n  expected {expected:?}\n  actual   {actual:?}",
                entry.display()
            ));
        }
        for d in &checked.diagnostics {
            assert!(
                d.help.as_deref().is_some_and(|h| !h.is_empty()),
                "{}: {} has no help line",
                entry.display(),
                d.code
            );
        }
        assert!(
            checked.failed(deny_warnings),
            "{} must fail",
            entry.display()
        );
        if deny_warnings {
            assert!(
                !checked.failed(false),
                "{}: a lint fixture holds only warnings",
                entry.display()
            );
        }

        let rendered = render_human(&checked.diagnostics, &checked.sources, false);
        let snap = snapshot_path(&entry);
        if bless {
            std::fs::write(&snap, &rendered).expect("write snapshot");
        } else {
            let want = std::fs::read_to_string(&snap).unwrap_or_else(|_| {
                panic!(
                    "missing snapshot {}; run with SATISFICE_BLESS=1 to create it",
                    snap.display()
                )
            });
            if want != rendered {
                failures.push(format!(
                    "{}: rendered output differs from {} (rerun with SATISFICE_BLESS=1 after checking it):\n{rendered}",
                    entry.display(),
                    snap.display()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_snapshot_belongs_to_a_fixture() {
    for e in std::fs::read_dir("tests/data/err")
        .expect("err dir")
        .chain(std::fs::read_dir("tests/data/lint").expect("lint dir"))
    {
        let path = e.expect("entry").path();
        if path.extension().is_some_and(|e| e == "snap") {
            let toml = path.with_extension("toml");
            let dir = path.with_extension("");
            assert!(
                toml.exists() || dir.is_dir(),
                "{} has no fixture",
                path.display()
            );
        }
    }
}

#[test]
fn ok_fixtures_check_clean() {
    for entry in entries("tests/data/ok") {
        let checked = check_paths(std::slice::from_ref(&entry));
        assert!(
            checked.diagnostics.is_empty(),
            "{}:\n{}",
            entry.display(),
            render_human(&checked.diagnostics, &checked.sources, false)
        );
        assert!(
            !checked.workspace.decisions.is_empty() || !checked.workspace.components.is_empty()
        );
    }
}

#[test]
fn shipped_manifests_check_clean() {
    let checked = check_paths(&[PathBuf::from("heuristics")]);
    assert!(
        checked.diagnostics.is_empty(),
        "{}",
        render_human(&checked.diagnostics, &checked.sources, false)
    );
    let ws = &checked.workspace;
    let mut decisions: Vec<&str> = ws.decisions.iter().map(|d| d.item.id.as_str()).collect();
    decisions.sort_unstable();
    assert_eq!(
        decisions,
        ["decide_on_objects", "decide_on_room", "take_the_best"]
    );
    assert_eq!(ws.data.len(), 2);
    // Every slot of the loop has at least one component in the shipped library.
    for slot in satisfice::compiler::manifest::Slot::ALL {
        assert!(
            ws.components.iter().any(|c| c.item.slot == slot),
            "no component for {slot}"
        );
    }
}

#[test]
fn several_mistakes_in_one_file_are_reported_together() {
    let checked = check_paths(&[PathBuf::from("tests/data/err/several_mistakes.toml")]);
    let mut codes: Vec<&str> = checked
        .diagnostics
        .iter()
        .map(|d| d.code.as_str())
        .collect();
    codes.sort_unstable();
    codes.dedup();
    assert!(codes.len() >= 4, "{codes:?}");
}

#[test]
fn every_code_has_a_test() {
    use satisfice::compiler::diagnostic::Code;
    // Evidence, found mechanically: a fixture's `# expect:` line, a committed output a test
    // compares exactly (`.snap`, `.out` under tests/data), or a string literal in a test
    // source that names the code (what a test asserts a diagnostic's code against).
    let mut covered: Vec<String> = Vec::new();
    for entry in entries("tests/data/err")
        .into_iter()
        .chain(entries("tests/data/lint"))
    {
        covered.extend(expectations(&entry).into_iter().map(|(code, _)| code));
    }
    let mut outputs = String::new();
    let mut literals: Vec<String> = Vec::new();
    let mut stack: Vec<PathBuf> = [
        "tests",
        "cli/tests",
        "capi/tests",
        "engine/tests",
        "tournament/tests",
        "python/tests",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    while let Some(path) = stack.pop() {
        if path.is_dir() {
            for entry in std::fs::read_dir(&path).unwrap() {
                stack.push(entry.unwrap().path());
            }
            continue;
        }
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        match extension {
            "snap" | "out" => outputs.push_str(&text),
            // This file names every code; it is no evidence of any.
            "rs" | "py" if !path.ends_with("tests/fixtures.rs") => {
                for line in text.lines() {
                    // The parts between quotes.
                    literals.extend(line.split('"').skip(1).step_by(2).map(str::to_owned));
                }
            }
            _ => {}
        }
    }
    // Bugs, not input: no manifest can produce them (a test would have to break satisfice).
    let bugs = [Code::InvalidProgram, Code::Internal];
    let mut missing = Vec::new();
    for code in Code::ALL {
        let name = code.as_str();
        // Tests often name a code without the `satisfice::` prefix.
        let short = name.strip_prefix("satisfice::").unwrap_or(name);
        let evidence = covered.iter().any(|c| c == name)
            || outputs.contains(name)
            || literals.iter().any(|l| l.contains(short));
        if !evidence && !bugs.contains(code) {
            missing.push(name);
        }
        // A bug code that a test produces would no longer be a bug.
        if bugs.contains(code) {
            assert!(
                !covered.iter().any(|c| c == name),
                "{name} is expected by a fixture: then it is no bug code"
            );
        }
    }
    assert!(
        missing.is_empty(),
        "no fixture, committed output or test names these codes: {missing:?}"
    );
}

#[test]
fn every_code_has_a_catalogue_entry() {
    use satisfice::compiler::diagnostic::Code;
    let catalogue = std::fs::read_to_string("ERRORS.md").expect("ERRORS.md");
    for code in Code::ALL {
        assert!(
            catalogue.contains(&format!("### `{}`", code.as_str())),
            "{code} has no entry in ERRORS.md"
        );
    }
}
