//! `check --format github|sarif|junit`: the GitHub lines parse as workflow commands (a regex
//! of the documented syntax), the SARIF log of the broken fixtures validates against the
//! official SARIF 2.1.0 schema (read from ../shared, never copied here; a clone does not have
//! it, so that test is ignored and `.ci/run` runs it), and the JUnit XML has a case per file.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::run;

#[test]
fn github_lines_are_workflow_commands() {
    let (code, errors, _) = run(&["check", "tests/data/err", "--format", "github"]);
    assert_eq!(code, 1);
    let (code, warnings, _) = run(&["check", "tests/data/lint", "--format", "github"]);
    assert_eq!(code, 0);
    let out = errors + &warnings;
    // ::error file={name},line={line},col={col},endLine={endLine},endColumn={endColumn},title={title}::{message}
    let command = regex::Regex::new(
        r"^::(error|warning) (file=[^,:]+,line=[1-9][0-9]*,col=[1-9][0-9]*,endLine=[1-9][0-9]*,endColumn=[1-9][0-9]*,)?title=satisfice%3A%3A[a-z0-9-]+(%3A%3A[a-z0-9-]+)?::[^\r\n]+$",
    )
    .unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines.len() > 40, "{} lines", lines.len());
    for line in &lines {
        assert!(command.is_match(line), "not a workflow command: {line}");
    }
    assert!(
        lines.iter().any(|l| l.starts_with("::warning ")),
        "the lints are warnings"
    );
    assert!(lines.iter().any(|l| l.starts_with("::error ")));
}

#[test]
fn the_sarif_log_names_its_rules_and_places() {
    let (code, out, _) = run(&["check", "tests/data/err", "--format", "sarif"]);
    assert_eq!(code, 1);
    let log: serde_json::Value = serde_json::from_str(&out).unwrap();
    let run0 = &log["runs"][0];
    assert_eq!(run0["tool"]["driver"]["name"], "satisfice");
    let rules = run0["tool"]["driver"]["rules"].as_array().unwrap();
    let results = run0["results"].as_array().unwrap();
    assert!(results.len() > 40);
    for r in results {
        let index = r["ruleIndex"].as_u64().unwrap() as usize;
        assert_eq!(rules[index]["id"], r["ruleId"]);
    }
    for rule in rules {
        // A link to ERRORS.md only when the crate names a real repository (tests/hygiene.rs).
        if let Some(uri) = rule.get("helpUri") {
            assert!(uri.as_str().unwrap().contains("ERRORS.md#satisfice"));
        }
        assert!(
            !rule["shortDescription"]["text"]
                .as_str()
                .unwrap()
                .is_empty()
        );
    }
    let located = results
        .iter()
        .filter(|r| r["locations"][0]["physicalLocation"]["region"]["startLine"].is_u64());
    assert!(located.count() > 40);
}

#[test]
#[ignore = "reads the official SARIF schema from ../shared/data, which a clone does not have; .ci/run runs it"]
fn the_sarif_log_is_valid_under_the_official_schema() {
    let (_, out, _) = run(&["check", "tests/data/err", "--format", "sarif"]);
    let log: serde_json::Value = serde_json::from_str(&out).unwrap();
    let path = std::path::Path::new("../shared/data/sarif/sarif-schema-2.1.0.json");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let schema: serde_json::Value = serde_json::from_str(&text).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    let errors: Vec<String> = validator
        .iter_errors(&log)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect();
    assert!(errors.is_empty(), "{errors:#?}");
    // A clean check is a valid log too, with no results.
    let (code, out, _) = run(&["check", "heuristics", "--format", "sarif"]);
    assert_eq!(code, 0);
    let clean: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(validator.is_valid(&clean));
    assert_eq!(
        clean["runs"][0]["results"].as_array().map(Vec::len),
        Some(0)
    );
}

#[test]
fn junit_has_a_failing_case_per_broken_file() {
    let (code, out, _) = run(&[
        "check",
        "tests/data/err/unknown_names.toml",
        "heuristics",
        "--format",
        "junit",
    ]);
    assert_eq!(code, 1);
    assert!(out.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites "));
    assert!(
        out.contains("name=\"tests/data/err/unknown_names.toml\""),
        "{out}"
    );
    assert!(
        out.contains("<failure message=") && out.contains("type=\"satisfice::resolve::"),
        "{out}"
    );
    let cases = out.matches("<testcase ").count();
    let failures = out.matches("<failure ").count();
    assert!(
        cases > failures && failures >= 1,
        "{cases} cases, {failures} failures"
    );
    assert!(out.trim_end().ends_with("</testsuites>"));
}
