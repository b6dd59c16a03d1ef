//! The committed schemas must be what the manifest types generate, and every shipped manifest
//! must point its editor at the right one with a `#:schema` line.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::path::{Path, PathBuf};

#[test]
fn committed_schemas_are_fresh() {
    for file in satisfice_cli::schema_files().unwrap() {
        let path = Path::new("schemas").join(file.file_name);
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == file.text,
            "{} is stale: the manifest types changed. Run `cargo run -- schema` to regenerate it.",
            path.display()
        );
    }
}

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("folder") {
        let path = e.expect("entry").path();
        if path.is_dir() {
            toml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") {
            out.push(path);
        }
    }
}

#[test]
fn shipped_manifests_start_with_a_schema_line_for_their_kind() {
    let mut files = Vec::new();
    toml_files(Path::new("heuristics"), &mut files);
    assert!(!files.is_empty());
    for file in files {
        let text = std::fs::read_to_string(&file).expect("manifest");
        let first = text.lines().next().unwrap_or_default();
        let target = first
            .strip_prefix("#:schema ")
            .unwrap_or_else(|| panic!("{} does not start with `#:schema`", file.display()));
        let resolved = file.parent().expect("parent").join(target);
        assert!(
            resolved.exists(),
            "{}: `{target}` does not exist",
            file.display()
        );
        let kind = text
            .lines()
            .find_map(|l| l.strip_prefix("kind = "))
            .map(|k| k.trim_matches('"'))
            .unwrap_or_else(|| panic!("{} has no kind", file.display()));
        assert!(
            target.ends_with(&format!("/{kind}.schema.json")),
            "{}: kind `{kind}` but schema `{target}`",
            file.display()
        );
    }
}

#[test]
fn every_schema_has_an_id() {
    for file in satisfice_cli::schema_files().unwrap() {
        let v: serde_json::Value = serde_json::from_str(&file.text).unwrap();
        let id = v["$id"].as_str().unwrap_or_default();
        assert!(
            id.ends_with(&format!("/schemas/{}", file.file_name)),
            "{}: {id}",
            file.file_name
        );
    }
}

/// Every shipped component id is in the committed decision schema's enum for its slot, and
/// every symbol of its parameters' domains in the pinned form's enum: the schema is generated
/// from the libraries (read here independently, through the checked workspace).
#[test]
fn the_decision_schema_completes_every_shipped_component() {
    use satisfice::compiler::check::check_texts;
    use satisfice::compiler::manifest::DomainItem;
    use satisfice::compiler::shipped::LIBRARY;
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("schemas/decision.schema.json").unwrap())
            .unwrap();
    let checked = check_texts(LIBRARY);
    assert!(checked.diagnostics.is_empty());
    let mut seen = 0;
    {
        for c in checked
            .workspace
            .components
            .iter()
            .map(|c| &c.item)
            .filter(|c| !c.host)
        {
            let choice = &schema["$defs"][format!("Choice_{}", c.slot.as_str())];
            let ids: Vec<&str> = choice["anyOf"][0]["enum"]
                .as_array()
                .unwrap()
                .iter()
                .filter_map(|v| v.as_str())
                .collect();
            assert!(
                ids.contains(&c.id.as_str()),
                "{} missing from {}",
                c.id,
                c.slot.as_str()
            );
            let pinned = choice["anyOf"][2]["anyOf"]
                .as_array()
                .unwrap()
                .iter()
                .find(|p| p["properties"]["component"]["const"] == c.id.as_str())
                .unwrap();
            for p in c.params.iter().filter(|p| p.bind.is_none()) {
                let text = pinned["properties"][&p.name].to_string();
                for item in &p.domain {
                    if let DomainItem::Symbol(sym) = item {
                        assert!(
                            text.contains(&format!("\"{sym}\"")),
                            "{}.{} lacks {sym}",
                            c.id,
                            p.name
                        );
                    }
                }
            }
            seen += 1;
        }
    }
    assert!(seen > 20, "{seen} components");
    // Completion only adds choices: a component of another library still validates.
    let validator = jsonschema::validator_for(&schema).unwrap();
    let doc = serde_json::json!({
        "kind": "decision", "id": "d", "name": "D", "summary": "s",
        "gap": { "alternatives": ["a", "b"], "cues": [{ "id": "/c" }] },
        "heuristic": {
            "update_alternatives": "my_own_component", "update_cues": "fetch", "assess": "all_cues",
            "aggregate": { "component": "sum", "policy": "weighted" }, "order": "?",
            "take": { "component": "my_take", "n": 3 }, "accept": "always"
        }
    });
    let errors: Vec<String> = validator.iter_errors(&doc).map(|e| e.to_string()).collect();
    assert!(errors.is_empty(), "{errors:?}");
}

/// `run --format json` and `explain --format json` (with and without data) validate against
/// the one schema that documents both.
#[test]
fn run_and_explain_json_share_the_run_schema() {
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("schemas/run.schema.json").unwrap()).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    let run = |args: &[&str]| {
        let mut out = Vec::new();
        let mut err = Vec::new();
        let mut argv = vec!["satisfice"];
        argv.extend_from_slice(args);
        satisfice_cli::run(argv, &mut out, &mut err, false);
        serde_json::from_slice::<serde_json::Value>(&out).unwrap()
    };
    let outputs = [
        run(&[
            "run",
            "decide_on_room",
            "--data",
            "examples/data/rooms.toml",
            "--format",
            "json",
        ]),
        run(&[
            "run",
            "decide_on_objects",
            "--data",
            "examples/data/kitchen_objects.toml",
            "--format",
            "json",
        ]),
        run(&["explain", "decide_on_room", "--format", "json"]),
        run(&[
            "explain",
            "decide_on_room",
            "--data",
            "examples/data/rooms.toml",
            "--seed",
            "3",
            "--format",
            "json",
        ]),
    ];
    for v in &outputs {
        let errors: Vec<String> = validator
            .iter_errors(v)
            .map(|e| format!("{e} at {}", e.instance_path()))
            .collect();
        assert!(errors.is_empty(), "{errors:?}\n{v}");
    }
    assert!(
        outputs[3]["run"]["trace"]["events"]
            .as_array()
            .is_some_and(|e| !e.is_empty())
    );
}
