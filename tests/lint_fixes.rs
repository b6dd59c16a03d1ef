//! Every lint's suggested fix, applied as written, gives a decision that checks clean (issue
//! #24, item 7). Each lint fixture (and the selection fixtures that draw lints) is checked;
//! for each warning, its help is applied to the manifest mechanically:
//!
//! - "set `slot = FORM`" (and "... and `slot = FORM`"): the heuristic's slot becomes FORM;
//! - "drop the preference": preference N of the message is removed;
//! - "drop the cue from the gap": the cue the message names is removed from the gap.
//!
//! (`lint::size-unreachable` for thresholds the data cannot meet asks for another requirement
//! or other data, not a pin: its fixture is not here.)
//!
//! The edited manifest (beside any other files of the fixture) must then check with no
//! warning and no error.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::run;

/// The JSON diagnostics of `satisfice check` on `paths`.
fn check(paths: &[String]) -> Vec<serde_json::Value> {
    let mut args = vec!["check", "--format", "json"];
    args.extend(paths.iter().map(String::as_str));
    let (_, out, err) = run(&args);
    out.lines()
        .chain(err.lines())
        .filter(|l| l.starts_with('{'))
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// The text between the first two backticks after `after` in `text`.
fn quoted_after<'t>(text: &'t str, after: &str) -> Option<&'t str> {
    let rest = &text[text.find(after)? + after.len()..];
    let start = rest.find('`')? + 1;
    let end = start + rest[start..].find('`')?;
    Some(&rest[start..end])
}

/// Applies a diagnostic's help to the manifest `doc`; false when the help is no fix this test
/// knows how to apply.
fn apply(doc: &mut toml::Table, diagnostic: &serde_json::Value) -> bool {
    let help = diagnostic["help"].as_str().unwrap_or("");
    let message = diagnostic["message"].as_str().unwrap_or("");
    if let Some(sets) = help
        .strip_prefix("set ")
        .or_else(|| help.find("; set ").map(|at| &help[at + "; set ".len()..]))
    {
        let sets = sets.split("; then").next().unwrap();
        for part in sets.split(" and ") {
            let assignment = part.trim().trim_matches('`');
            let (slot, form) = assignment.split_once(" = ").unwrap();
            let value: toml::Table = toml::from_str(&format!("v = {form}")).unwrap();
            doc["heuristic"]
                .as_table_mut()
                .unwrap()
                .insert(slot.to_owned(), value["v"].clone());
        }
        return true;
    }
    if help.starts_with("drop the preference") {
        let n: usize = message
            .strip_prefix("preference ")
            .and_then(|m| m.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap();
        let prefer = doc["heuristic"]["prefer"].as_array_mut().unwrap();
        // Marked, and removed once every warning is applied, so that the numbers of the
        // other warnings still point at their preferences.
        prefer[n - 1] = toml::Value::String("__dropped__".into());
        return true;
    }
    if help.starts_with("drop the cue from the gap") {
        let cue = quoted_after(message, "cue ").unwrap().to_owned();
        let cues = doc["gap"]["cues"].as_array_mut().unwrap();
        cues.retain(|c| c["id"].as_str() != Some(cue.as_str()));
        return true;
    }
    false
}

#[test]
fn every_lint_fix_applied_as_written_checks_clean() {
    let fixtures: Vec<Vec<String>> = vec![
        vec!["tests/data/lint/no_progress.toml".into()],
        vec!["tests/data/lint/gives_up.toml".into()],
        vec!["tests/data/lint/unmatched_preference.toml".into()],
        vec!["tests/data/lint/unused_fetch.toml".into()],
        vec![
            "tests/data/lint/unused_cue/decision.toml".into(),
            "tests/data/lint/unused_cue/take_the_best.toml".into(),
        ],
        vec!["tests/data/selection/repeating.toml".into()],
        vec![
            "tests/data/lint/poor_choice/decision.toml".into(),
            "tests/data/lint/poor_choice/data.toml".into(),
        ],
        vec![
            "tests/data/lint/size_unreachable/decision.toml".into(),
            "tests/data/lint/size_unreachable/data.toml".into(),
        ],
    ];
    let dir = std::env::temp_dir().join(format!("satisfice-lint-fixes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut applied = 0;
    for (k, paths) in fixtures.iter().enumerate() {
        let diagnostics = check(paths);
        let warnings: Vec<&serde_json::Value> = diagnostics
            .iter()
            .filter(|d| d["severity"] == "warning")
            .collect();
        assert!(!warnings.is_empty(), "{paths:?} draws no lint");
        // Edit the file each warning points into.
        let mut edited: std::collections::BTreeMap<String, toml::Table> = Default::default();
        for w in &warnings {
            let file = w["file"].as_str().unwrap().to_owned();
            let doc = edited.entry(file.clone()).or_insert_with(|| {
                toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap()
            });
            assert!(
                apply(doc, w),
                "{file}: a help this test cannot apply: {}",
                w["help"]
            );
            applied += 1;
        }
        let mut new_paths = Vec::new();
        for (i, path) in paths.iter().enumerate() {
            let out = dir.join(format!("{k}_{i}.toml"));
            let text = match edited.get_mut(path) {
                Some(doc) => {
                    if let Some(prefer) = doc
                        .get_mut("heuristic")
                        .and_then(|h| h.get_mut("prefer"))
                        .and_then(|p| p.as_array_mut())
                    {
                        prefer.retain(|p| p.as_str() != Some("__dropped__"));
                    }
                    toml::to_string(doc).unwrap()
                }
                None => std::fs::read_to_string(path).unwrap(),
            };
            std::fs::write(&out, text).unwrap();
            new_paths.push(out.display().to_string());
        }
        let after = check(&new_paths);
        assert!(
            after.is_empty(),
            "{paths:?}: after applying every suggestion:\n{}",
            after
                .iter()
                .map(|d| format!("{} {}: {}", d["code"], d["message"], d["help"]))
                .collect::<Vec<_>>()
                .join("\n")
        );
    }
    assert!(applied >= 6, "only {applied} fixes applied");
}
