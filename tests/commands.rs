//! The compiling commands, run in-process: `enumerate`, `compile`, `run` and `explain`. Their
//! text output is compared with snapshots in `tests/data/cli/` (rewrite them with
//! `SATISFICE_BLESS=1` after a deliberate change).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::{run, snapshot};

#[test]
fn enumerate_prints_the_library_and_decision_figures() {
    let (code, out, err) = run(&["enumerate"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("library paper: 15552 assemblies (3 x 3 x 1 x 9 x 8 x 3 x 8)"),
        "{out}"
    );
    assert!(out.contains("library literature: 0 assemblies"), "{out}");
    snapshot("enumerate.out", &out);

    let (code, out, _) = run(&["enumerate", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let paper = &v["libraries"][0];
    assert_eq!(paper["name"], "paper");
    assert_eq!(paper["assemblies"], 15552);
    assert_eq!(paper["declared_params"], 18);
    assert_eq!(paper["max_active_params"], 13);
    // All loaded libraries together: more than the paper's alone.
    assert!(v["library"]["assemblies"].as_u64().unwrap() > 15552);
    let admissible: Vec<(String, u64)> = v["decisions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            (
                d["id"].as_str().unwrap().to_owned(),
                d["admissible_by_library"][0]["count"].as_u64().unwrap(),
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
        satisfice::engine::ValidProgram::from_json(&std::fs::read_to_string(&out).unwrap())
            .unwrap();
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
        "tests/data/err/no_implementation",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::lower::no-implementation"), "{err}");
    assert!(err.contains("everything"), "{err}");
}

/// The host-component example's manifests with the shipped libraries.
const DOCKS: [&str; 4] = [
    "--manifests",
    "heuristics/library",
    "--manifests",
    "examples/host_component/heuristics",
];

#[test]
fn host_components_check_compile_and_explain_but_do_not_run_on_the_command_line() {
    let with = |args: &[&'static str]| -> Vec<&'static str> {
        args.iter().chain(DOCKS.iter()).copied().collect()
    };
    let (code, _, err) = run(&[
        "check",
        "heuristics/library",
        "examples/host_component/heuristics",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = run(&with(&["explain", "choose_dock"]));
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"minimax_regret\""), "{out}");
    // The artifact is data: it names the host component for the embedder to supply.
    let dir = std::env::temp_dir().join(format!("satisfice-docks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let artifact = dir.join("choose_dock.json");
    let artifact_arg = artifact.to_str().unwrap().to_owned();
    let mut args = with(&["compile", "choose_dock", "-o"]);
    args.insert(3, &artifact_arg);
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&artifact).unwrap()).unwrap();
    assert_eq!(json["components"][0]["id"], "minimax_regret");
    assert_eq!(json["components"][0]["slot"], "order");
    std::fs::remove_dir_all(&dir).unwrap();
    // Nor can it be compiled to Rust: the implementation is bound at run time.
    let (code, out, err) = run(&with(&["compile", "choose_dock", "--emit", "rust"]));
    assert_eq!(code, 1, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.contains("satisfice::aot::host-component"), "{err}");
    assert!(err.contains("minimax_regret"), "{err}");
    // Running needs the implementation, which only an embedding program has.
    for command in [
        &[
            "run",
            "choose_dock",
            "--data",
            "examples/host_component/data/docks.toml",
        ][..],
        &[
            "explain",
            "choose_dock",
            "--data",
            "examples/host_component/data/docks.toml",
        ],
    ] {
        let (code, out, err) = run(&with(command));
        assert_eq!(code, 1, "{out}");
        assert!(err.contains("satisfice::cli::host-component"), "{err}");
        assert!(err.contains("`minimax_regret`"), "{err}");
        assert!(err.contains("Catalog::register"), "{err}");
    }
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

/// A temporary folder with manifests; removed when dropped.
struct Folder(std::path::PathBuf);

impl Folder {
    fn new(name: &str, files: &[(&str, &str)]) -> Folder {
        let dir = std::env::temp_dir().join(format!("satisfice-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (file, text) in files {
            std::fs::write(dir.join(file), text).unwrap();
        }
        Folder(dir)
    }

    fn path(&self, file: &str) -> String {
        self.0.join(file).display().to_string()
    }
}

impl Drop for Folder {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A charging station must charge at least 3. The nearest one does not, and the loop ranks
/// by distance first every time, so the run ends at its iteration limit, rejected.
const STATIONS: &str = r#"kind = "decision"
id = "charging_station"
[gap]
alternatives = ["st_a", "st_b", "st_c"]
cues = [{ id = "/distance" }, { id = "/charge_rate" }]
[gap.requirements]
size = { rel = "eq", n = 1 }
quality = [{ cue = "/charge_rate", rel = "at_least", value = 3 }]
[heuristic]
update_alternatives = "keep"
update_cues = { component = "fetch", reuse = true, iter_add = 1 }
assess = "all_cues"
aggregate = "identity"
order = "lexicographic"
take = { component = "take_best", n = "one" }
accept = "satisficing"
max_iterations = 2
"#;

const STATION_DATA: &str = r#"kind = "data"
decision = "charging_station"
[[cues]]
id = "/charge_rate"
values = { st_a = 4, st_b = 3, st_c = 1 }
[[cues]]
id = "/distance"
values = { st_a = -1, st_b = 0, st_c = 1e308 }
"#;

/// Issue #10, item 11: a rejected run exits 3 and never reports a choice under `choice`.
#[test]
fn a_rejected_run_exits_3_with_a_reason_and_its_last_choice() {
    let dir = Folder::new(
        "rejected",
        &[("stations.toml", STATIONS), ("data.toml", STATION_DATA)],
    );
    let manifests = dir.path("stations.toml");
    let data = dir.path("data.toml");
    let (code, out, err) = run(&[
        "run",
        "charging_station",
        "--manifests",
        &manifests,
        "--data",
        &data,
        "--format",
        "json",
    ]);
    assert_eq!(code, 3, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["accepted"], false);
    assert!(v.get("choice").is_none(), "{v}");
    assert_eq!(v["last_choice"], serde_json::json!(["st_c"]));
    assert_eq!(v["reason"]["code"], "iteration_limit");
    assert_eq!(v["reason"]["message"], "iteration limit reached");

    let (code, out, _) = run(&[
        "run",
        "charging_station",
        "--manifests",
        &manifests,
        "--data",
        &data,
    ]);
    assert_eq!(code, 3);
    assert!(out.contains("rejected after 2 iterations"), "{out}");
    assert!(
        out.contains("reason: iteration limit reached (iteration_limit)"),
        "{out}"
    );
    assert!(out.contains("last choice, not accepted: st_c"), "{out}");
    assert!(!out.contains("\nchoice:"), "{out}");

    // explain runs the same decision: the same exit code.
    let (code, out, _) = run(&[
        "explain",
        "charging_station",
        "--manifests",
        &manifests,
        "--data",
        &data,
    ]);
    assert_eq!(code, 3);
    // Issue #10, item 15: numbers print as people write them.
    assert!(out.contains("1e308"), "{out}");
    assert!(!out.contains("100000000000"), "{out}");
}

/// Issue #10, item 12: with `--format json`, diagnostics are JSON too, with their spans'
/// ends and their further labels.
#[test]
fn json_diagnostics_on_every_command() {
    for args in [
        &[
            "run",
            "decide_on_room",
            "--manifests",
            "tests/data/err/duplicate_decision",
            "--data",
            "examples/data/rooms.toml",
            "--format",
            "json",
        ][..],
        &[
            "compile",
            "pick",
            "-o",
            "/dev/null",
            "--manifests",
            "tests/data/err/duplicate_decision",
            "--format",
            "json",
        ],
        &[
            "explain",
            "pick",
            "--manifests",
            "tests/data/err/duplicate_decision",
            "--format",
            "json",
        ],
        &[
            "enumerate",
            "--manifests",
            "tests/data/err/duplicate_decision",
            "--format",
            "json",
        ],
    ] {
        let (code, out, err) = run(args);
        assert_eq!(code, 1, "{args:?}");
        assert!(out.is_empty(), "{args:?}: {out}");
        let lines: Vec<serde_json::Value> = err
            .lines()
            .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{args:?}: {l}: {e}")))
            .collect();
        let dup = lines
            .iter()
            .find(|d| d["code"] == "satisfice::resolve::duplicate-id")
            .unwrap_or_else(|| panic!("{args:?}: {err}"));
        assert!(dup["end_line"].as_u64().is_some() && dup["end_column"].as_u64().is_some());
        assert_eq!(dup["label"], "declared again here");
        let first = &dup["labels"][0];
        assert!(first["file"].as_str().unwrap().ends_with(".toml"));
        assert!(first["line"].as_u64().is_some() && first["end_column"].as_u64().is_some());
        assert!(
            first["message"]
                .as_str()
                .unwrap()
                .contains("first declared here")
        );
    }
    // A failure with no place in a file is JSON as well.
    let (code, _, err) = run(&[
        "compile",
        "decide_on_rooms",
        "-o",
        "/dev/null",
        "--format",
        "json",
    ]);
    assert_eq!(code, 1);
    let d: serde_json::Value = serde_json::from_str(err.trim()).unwrap();
    assert_eq!(d["code"], "satisfice::cli::no-such-decision");
    // Each command's --format help describes that command's output.
    let (_, run_help, _) = run(&["run", "--help"]);
    let (_, check_help, _) = run(&["check", "--help"]);
    assert!(run_help.contains("last_choice"), "{run_help}");
    assert!(
        check_help.contains("one JSON object per") && !check_help.contains("last_choice"),
        "{check_help}"
    );
}

/// Issue #10, item 14: a command reports the lints of the decision it runs, not of others.
#[test]
fn commands_report_only_the_lints_of_their_decision() {
    let linted = STATIONS.replace("charging_station", "linted").replace(
        "cues = [{ id = \"/distance\" }, { id = \"/charge_rate\" }]",
        "cues = [{ id = \"/distance\" }, { id = \"/charge_rate\" }, { id = \"/x\" }]",
    );
    let dir = Folder::new(
        "lints",
        &[
            ("stations.toml", STATIONS),
            ("linted.toml", &linted),
            ("data.toml", STATION_DATA),
        ],
    );
    let folder = dir.0.display().to_string();
    let data = dir.path("data.toml");
    let (code, _, err) = run(&["check", &folder]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("satisfice::lint::unused-cue"), "{err}");
    let (code, _, err) = run(&[
        "run",
        "charging_station",
        "--manifests",
        &folder,
        "--data",
        &data,
    ]);
    assert_eq!(code, 3);
    assert!(err.is_empty(), "{err}");
    let (_, _, err) = run(&[
        "compile",
        "linted",
        "-o",
        "/dev/null",
        "--manifests",
        &folder,
    ]);
    assert_eq!(
        err.matches("satisfice::lint::unused-cue").count(),
        1,
        "{err}"
    );
}

#[test]
fn compile_emits_a_rust_module_and_keeps_files_it_did_not_write() {
    // To stdout: the module, and nothing else.
    let (code, out, err) = run(&["compile", "decide_on_room", "--emit", "rust"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("// @generated by `satisfice compile decide_on_room --emit rust`"));
    assert!(out.contains("pub fn decide<"), "{out}");
    assert!(out.contains("fn d1<"), "the meta-decision: {out}");
    let dir = std::env::temp_dir().join(format!("satisfice-emit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let module = dir.join("room.rs");
    let module_s = module.to_str().unwrap().to_owned();
    let (code, _, err) = run(&[
        "compile",
        "decide_on_room",
        "--emit",
        "rust",
        "--engine-path",
        "::satisfice::engine",
        "-o",
        &module_s,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("a Rust module"), "{err}");
    let text = std::fs::read_to_string(&module).unwrap();
    assert_eq!(
        text,
        out.replace(
            "::satisfice_engine as engine",
            "::satisfice::engine as engine"
        )
    );
    // A module satisfice wrote may be written again; a file of the user's may not.
    assert_eq!(
        run(&[
            "compile",
            "decide_on_objects",
            "--emit",
            "rust",
            "-o",
            &module_s
        ])
        .0,
        0
    );
    let mine = dir.join("mine.rs");
    std::fs::write(&mine, "fn main() {}\n").unwrap();
    let mine_s = mine.to_str().unwrap().to_owned();
    let (code, _, err) = run(&["compile", "decide_on_room", "--emit", "rust", "-o", &mine_s]);
    assert_eq!(code, 1);
    assert!(err.contains("satisfice::cli::output-exists"), "{err}");
    assert_eq!(std::fs::read_to_string(&mine).unwrap(), "fn main() {}\n");
    // Nor a program artifact over a module, or the other way round.
    let (code, _, err) = run(&["compile", "decide_on_room", "-o", &module_s]);
    assert_eq!(code, 1, "{err}");
    // Without -o, the program artifact goes to stdout too.
    let (code, out, err) = run(&["compile", "decide_on_room"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"format_version\""), "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}
