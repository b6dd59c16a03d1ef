//! The compiling commands, run in-process: `enumerate`, `compile`, `run` and `explain`. Their
//! text output is compared with snapshots in `tests/data/cli/` (rewrite them with
//! `SATISFICE_BLESS=1` after a deliberate change).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

mod common;

use common::{run, snapshot};

#[test]
fn enumerate_prints_the_library_and_decision_figures() {
    let (code, out, err) = run(&["enumerate"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("library: 15552 assemblies (3 x 3 x 1 x 9 x 8 x 3 x 8)"),
        "{out}"
    );
    assert!(out.contains("parameters: 18 declared, at most 13 active in one assembly"));
    snapshot("enumerate.out", &out);

    let (code, out, _) = run(&["enumerate", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["library"]["assemblies"], 15552);
    assert_eq!(v["library"]["declared_params"], 18);
    assert_eq!(v["library"]["max_active_params"], 13);
    let admissible: Vec<(String, u64)> = v["decisions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            (
                d["id"].as_str().unwrap().to_owned(),
                d["admissible"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        admissible,
        [
            ("decide_on_objects".to_owned(), 12312),
            ("decide_on_room".to_owned(), 5832),
            ("take_the_best".to_owned(), 648)
        ]
    );
}

#[test]
fn enumerate_lists_a_decisions_assemblies() {
    let (code, out, _) = run(&["enumerate", "decide_on_room", "--limit", "3"]);
    assert_eq!(code, 0);
    snapshot("enumerate_room.out", &out);
    let (_, json, _) = run(&[
        "enumerate",
        "decide_on_room",
        "--limit",
        "3",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["assemblies"]["listed"].as_array().unwrap().len(), 3);
    let total = v["assemblies"]["total"].as_u64().unwrap();
    assert_eq!(
        Some(total),
        v["decisions"][0]["admissible_with_pins"].as_u64()
    );
}

#[test]
fn run_and_explain_on_example_data() {
    let (code, out, err) = run(&[
        "run",
        "decide_on_objects",
        "--data",
        "examples/data/kitchen_objects.toml",
    ]);
    assert_eq!(code, 0, "{err}");
    snapshot("run_kitchen_objects.out", &out);

    let (code, out, _) = run(&[
        "run",
        "decide_on_room",
        "--data",
        "examples/data/rooms.toml",
        "--seed",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["choice"], serde_json::json!(["living_room"]));
    assert_eq!(v["accepted"], true);
    snapshot("run_rooms.json", &out);

    let (code, out, err) = run(&[
        "explain",
        "decide_on_room",
        "--data",
        "examples/data/rooms.toml",
        "--seed",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    snapshot("explain_rooms.out", &out);

    let (code, out, _) = run(&["explain", "decide_on_objects"]);
    assert_eq!(code, 0);
    snapshot("explain_objects.out", &out);
}

#[test]
fn run_with_data_for_another_decision_is_a_diagnostic() {
    let (code, _, err) = run(&[
        "run",
        "decide_on_room",
        "--data",
        "examples/data/kitchen_objects.toml",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::resolve::bad-cue-data"), "{err}");
    assert!(err.contains("is data for `decide_on_objects`"), "{err}");
}

#[test]
fn unknown_decisions_on_the_command_line_are_diagnostics() {
    for cmd in ["compile", "run", "explain", "enumerate"] {
        let mut args = vec![cmd, "decide_on_rooms"];
        if cmd == "compile" {
            args.extend(["-o", "/dev/null"]);
        }
        if cmd == "run" {
            args.extend(["--data", "examples/data/rooms.toml"]);
        }
        let (code, _, err) = run(&args);
        assert_eq!(code, 1, "{cmd}: {err}");
        assert!(
            err.contains("satisfice::cli::no-such-decision"),
            "{cmd}: {err}"
        );
        assert!(
            err.contains("did you mean `decide_on_room`?"),
            "{cmd}: {err}"
        );
    }
}

#[test]
fn compile_writes_an_artifact_the_engine_loads_and_keeps_other_files() {
    let dir = std::env::temp_dir().join(format!("satisfice-compile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("room.json");
    let out_s = out.display().to_string();
    let (code, _, err) = run(&["compile", "decide_on_room", "-o", &out_s]);
    assert_eq!(code, 0, "{err}");
    let program =
        satisfice::engine::Program::from_json(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(program.subprograms.len(), 2);
    // Compiling again over an artifact is fine.
    assert_eq!(run(&["compile", "decide_on_room", "-o", &out_s]).0, 0);

    // A file that is not an artifact is kept, unless --force.
    let notes = dir.join("notes.txt");
    std::fs::write(&notes, "my notes").unwrap();
    let notes_s = notes.display().to_string();
    let (code, _, err) = run(&["compile", "decide_on_room", "-o", &notes_s]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::cli::output-exists"), "{err}");
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes");
    assert_eq!(
        run(&["compile", "decide_on_room", "-o", &notes_s, "--force"]).0,
        0
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn components_without_an_engine_implementation_do_not_compile() {
    let (code, _, err) = run(&[
        "compile",
        "tiny_choice",
        "-o",
        "/dev/null",
        "--manifests",
        "tests/data/ok/custom_library",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::lower::no-implementation"), "{err}");
    assert!(err.contains("everything"), "{err}");
}

#[test]
fn manifests_with_errors_stop_the_commands() {
    let (code, _, err) = run(&[
        "enumerate",
        "--manifests",
        "tests/data/err/unknown_names.toml",
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("satisfice::resolve::unknown-component"),
        "{err}"
    );
}

#[test]
fn cue_data_may_be_json() {
    let (code, toml_out, err) = run(&[
        "run",
        "decide_on_objects",
        "--data",
        "examples/data/kitchen_objects.toml",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, json_out, err) = run(&[
        "run",
        "decide_on_objects",
        "--data",
        "examples/data/kitchen_objects.json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(json_out, toml_out);

    let bad = std::env::temp_dir().join(format!("satisfice-bad-{}.json", std::process::id()));
    std::fs::write(&bad, "{\"kind\": \"data\",").unwrap();
    let (code, _, err) = run(&[
        "run",
        "decide_on_objects",
        "--data",
        &bad.display().to_string(),
    ]);
    let _ = std::fs::remove_file(&bad);
    assert_eq!(code, 1);
    assert!(
        err.contains("satisfice::syntax::json") && err.contains("invalid JSON"),
        "{err}"
    );

    // A JSON manifest that parses but breaks the schema gets the same diagnostics as TOML.
    let wrong = std::env::temp_dir().join(format!("satisfice-wrong-{}.json", std::process::id()));
    std::fs::write(
        &wrong,
        r#"{"kind": "data", "decision": "decide_on_objects", "cues": [{"id": 3}]}"#,
    )
    .unwrap();
    let (code, _, err) = run(&[
        "run",
        "decide_on_objects",
        "--data",
        &wrong.display().to_string(),
    ]);
    let _ = std::fs::remove_file(&wrong);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::schema::wrong-type"), "{err}");
}
