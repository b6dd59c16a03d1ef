//! `satisfice tournament` end to end: every bad input's diagnostic, the report formats, shards
//! merging into the unsharded report byte for byte, and an emitted decision that checks and
//! compiles. The environments are hand-written (tests/data/tournament) or synthetic; the 1999
//! study's are read from ../shared only by tests/environments.rs.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::run;

const CITIES: &str = "tests/data/tournament/cities.csv";

/// `satisfice tournament` on the hand-written cities, with `extra` arguments.
fn cities(extra: &[&str]) -> (u8, String, String) {
    let mut args = vec![
        "tournament",
        "--csv",
        CITIES,
        "--criterion",
        "population",
        "--object",
        "city",
    ];
    args.extend_from_slice(extra);
    run(&args)
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "satisfice-tournament-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// A run on a fixture that must fail with `code` (exit 1), its diagnostic pointing into the file.
fn fails_with(file: &str, code: &str, extra: &[&str]) -> String {
    let path = format!("tests/data/tournament/{file}");
    let mut args = vec![
        "tournament",
        "--csv",
        path.as_str(),
        "--criterion",
        "population",
        "--object",
        "city",
        "--named-only",
    ];
    args.extend_from_slice(extra);
    let (exit, out, err) = run(&args);
    assert_eq!(exit, 1, "{file}: exit {exit}\n{err}");
    assert!(
        out.is_empty(),
        "{file}: printed a report on failure:\n{out}"
    );
    assert!(err.contains(code), "{file}: no {code} in\n{err}");
    err
}

#[test]
fn every_bad_input_has_a_diagnostic() {
    let err = fails_with("empty.csv", "csv::empty", &[]);
    assert!(err.contains("empty"), "{err}");
    fails_with("header_only.csv", "csv::empty", &[]);
    let err = fails_with("ragged.csv", "csv::syntax", &[]);
    assert!(err.contains("line 3 has 2 cells, the header 3"), "{err}");
    fails_with("duplicate.csv", "csv::duplicate-column", &[]);
    let err = fails_with("not_a_number.csv", "csv::not-a-number", &[]);
    assert!(err.contains("`yes` in column `capital` (line 2)"), "{err}");
    assert!(
        err.contains("`n/a` in column `population` (line 4)"),
        "{err}"
    );
    let err = fails_with("numpy.csv", "csv::not-a-number", &[]);
    assert!(
        err.contains("sed -E"),
        "a NumPy repr gets the cleaning command: {err}"
    );
    let err = fails_with("one_object.csv", "csv::too-few-objects", &[]);
    assert!(
        err.contains("csv::missing-criterion"),
        "the row left out is a warning: {err}"
    );
    fails_with("constant.csv", "csv::constant-criterion", &[]);
    fails_with("no_cues.csv", "csv::no-cues", &[]);
    let err = fails_with(
        "cities.csv",
        "csv::unknown-column",
        &["--exclude", "rivers"],
    );
    assert!(err.contains("river"), "did you mean: {err}");
    let err = fails_with("cities.csv", "tournament::shard", &["--shard", "4/3"]);
    assert!(err.contains("1 <= I <= N"), "{err}");
    fails_with("cities.csv", "tournament::shard", &["--shard", "two"]);
    fails_with("missing.csv", "io::not-found", &[]);
    // A column of names not declared as the object column.
    let (exit, _, err) = run(&[
        "tournament",
        "--csv",
        CITIES,
        "--criterion",
        "population",
        "--named-only",
    ]);
    assert_eq!(exit, 1);
    assert!(err.contains("--object city"), "{err}");
    // The criterion column itself unknown.
    let (exit, _, err) = run(&[
        "tournament",
        "--csv",
        CITIES,
        "--criterion",
        "populaton",
        "--named-only",
    ]);
    assert_eq!(exit, 1);
    assert!(
        err.contains("csv::unknown-column") && err.contains("population"),
        "{err}"
    );
}

#[test]
fn a_csv_that_is_not_utf8_is_a_diagnostic_at_the_byte() {
    let dir = scratch("utf8");
    let path = dir.join("latin1.csv");
    std::fs::write(
        &path,
        b"city,population,capital\nM\xfcnchen,1500,0\nBonn,300,1\n",
    )
    .unwrap();
    let p = path.to_str().unwrap();
    let (exit, _, err) = run(&[
        "tournament",
        "--csv",
        p,
        "--criterion",
        "population",
        "--object",
        "city",
    ]);
    assert_eq!(exit, 1);
    assert!(
        err.contains("satisfice::io::not-utf8") && err.contains("latin1.csv:2:2"),
        "{err}"
    );
}

#[test]
fn a_row_without_a_criterion_is_left_out_with_a_warning() {
    let (exit, out, err) = run(&[
        "tournament",
        "--csv",
        "tests/data/tournament/missing_criterion.csv",
        "--criterion",
        "population",
        "--object",
        "city",
        "--named-only",
    ]);
    assert_eq!(exit, 0, "{err}");
    assert!(err.contains("csv::missing-criterion"), "{err}");
    assert!(out.contains("2 objects, 1 pairs"), "{out}");
}

#[test]
fn rows_in_criterion_order_are_flagged_and_shuffle_silences_it() {
    // cities.csv lists the cities by population.
    let base = [
        "tournament",
        "--csv",
        CITIES,
        "--criterion",
        "population",
        "--object",
        "city",
        "--named-only",
    ];
    let (exit, _, err) = run(&base);
    assert_eq!(exit, 0, "{err}");
    assert!(err.contains("tournament::sorted-rows"), "{err}");
    let mut shuffled = base.to_vec();
    shuffled.push("--shuffle");
    let (exit, out, err) = run(&shuffled);
    assert_eq!(exit, 0, "{err}");
    assert!(!err.contains("sorted-rows"), "{err}");
    assert!(out.contains("take_the_best"), "{out}");
}

#[test]
fn json_report_has_the_documented_fields_and_validates_against_its_schema() {
    let (exit, out, err) = cities(&["--shuffle", "--format", "json", "--top", "3"]);
    assert_eq!(exit, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let env = &v["environment"];
    assert_eq!(env["objects"], 10);
    assert_eq!(env["pairs"], 44);
    assert_eq!(env["excluded_pairs"], 1);
    assert_eq!(env["cues"].as_array().map(Vec::len), Some(5));
    for c in env["cues"].as_array().expect("cues") {
        assert!(c["name"].is_string() && c["validity"].is_number() && c["direction"].is_number());
    }
    assert_eq!(v["mode"], "fit");
    assert_eq!(v["assemblies"], 15552);
    assert!(v["seconds"].is_number());
    let named = v["named"].as_array().expect("named");
    let names: Vec<&str> = named.iter().filter_map(|n| n["name"].as_str()).collect();
    assert_eq!(
        names,
        [
            "take_the_best",
            "minimalist",
            "dawes",
            "franklin",
            "regression"
        ]
    );
    for n in named {
        for key in ["assembly", "accuracy", "frugality", "rank"] {
            assert!(n.get(key).is_some(), "{key} missing in {n}");
        }
    }
    assert_eq!(v["leaderboard"].as_array().map(Vec::len), Some(3));
    let schema: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string("schemas/tournament.schema.json").expect("schema"),
    )
    .expect("schema json");
    let validator = jsonschema::validator_for(&schema).expect("schema compiles");
    let errors: Vec<String> = validator.iter_errors(&v).map(|e| e.to_string()).collect();
    assert!(errors.is_empty(), "{errors:?}");
}

#[test]
fn csv_has_one_row_per_assembly() {
    let (exit, out, err) = cities(&["--shuffle", "--format", "csv"]);
    assert_eq!(exit, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "index,rank,accuracy,accuracy_sd,frugality,values_read,assembly"
    );
    assert_eq!(lines.len(), 15552 + 1);
    assert!(lines[1].starts_with("0,"), "{}", lines[1]);
}

#[test]
fn shards_merge_into_the_unsharded_report_byte_for_byte() {
    let dir = scratch("merge");
    let base = [
        "tournament",
        "--csv",
        CITIES,
        "--criterion",
        "population",
        "--object",
        "city",
        "--shuffle",
        "--cv",
        "--repeats",
        "3",
        "--seed",
        "9",
    ];
    let (exit, whole, err) = run(&[&base[..], &["--format", "json"]].concat());
    assert_eq!(exit, 0, "{err}");
    let mut files = Vec::new();
    // Given out of order, as an array job's outputs may arrive.
    for shard in ["3/3", "1/3", "2/3"] {
        let (exit, out, err) = run(&[&base[..], &["--shard", shard]].concat());
        assert_eq!(exit, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).expect("a shard writes json");
        assert!(
            v["field"].as_array().is_some_and(|f| f.len() == 5184),
            "a third of the field"
        );
        let path = dir.join(format!("shard-{}.json", shard.replace('/', "-of-")));
        std::fs::write(&path, out).expect("write shard");
        files.push(path.display().to_string());
    }
    let mut args = vec!["tournament", "merge"];
    args.extend(files.iter().map(String::as_str));
    let (exit, merged, err) = run(&args);
    assert_eq!(exit, 0, "{err}");
    let without_seconds = |text: &str| -> String {
        text.lines()
            .filter(|l| !l.trim_start().starts_with("\"seconds\""))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(without_seconds(&merged), without_seconds(&whole));
    assert_ne!(without_seconds(&merged), "", "compared something");
    // A missing shard or a shard of another run is refused.
    let (exit, _, err) = run(&["tournament", "merge", files[0].as_str(), files[1].as_str()]);
    assert_eq!(exit, 1);
    assert!(
        err.contains("tournament::merge") && err.contains("missing"),
        "{err}"
    );
    let (exit, other, _) = run(&[&base[..9], &["--seed", "10", "--shard", "2/3"]].concat());
    assert_eq!(exit, 0);
    let other_path = dir.join("other.json");
    std::fs::write(&other_path, other).expect("write");
    let (exit, _, err) = run(&[
        "tournament",
        "merge",
        files[0].as_str(),
        other_path.to_str().expect("utf-8"),
        files[2].as_str(),
    ]);
    assert_eq!(exit, 1);
    assert!(err.contains("tournament::merge"), "{err}");
    let (exit, _, err) = run(&["tournament", "merge", CITIES]);
    assert_eq!(exit, 1);
    assert!(err.contains("not a tournament's JSON output"), "{err}");
}

#[test]
fn the_emitted_decision_checks_compiles_and_runs_the_winner() {
    let dir = scratch("emit");
    let emitted = dir.join("cities.toml");
    let plot = dir.join("cities.svg");
    let (exit, out, err) = cities(&[
        "--shuffle",
        "--emit-decision",
        emitted.to_str().expect("utf-8"),
        "--plot",
        plot.to_str().expect("utf-8"),
    ]);
    assert_eq!(exit, 0, "{err}");
    assert!(out.contains("the field's top"), "{out}");
    let text = std::fs::read_to_string(&emitted).expect("emitted");
    assert!(
        text.contains("alternatives = { from = \"host\" }"),
        "{text}"
    );
    assert!(text.contains("validity = "), "{text}");
    let (exit, _, err) = run(&["check", emitted.to_str().expect("utf-8")]);
    assert_eq!(exit, 0, "check: {err}");
    let program = dir.join("cities.json");
    let (exit, _, err) = run(&[
        "compile",
        "cities",
        "--manifests",
        emitted.to_str().expect("utf-8"),
        "-o",
        program.to_str().expect("utf-8"),
    ]);
    assert_eq!(exit, 0, "compile: {err}");
    let svg = std::fs::read_to_string(&plot).expect("plot");
    assert!(svg.contains("<svg") && svg.contains("take_the_best") && svg.contains("regression"));
    // A second run replaces its own files, but never one it did not write.
    let again = [
        "tournament",
        "--csv",
        CITIES,
        "--criterion",
        "population",
        "--object",
        "city",
        "--shuffle",
        "--named-only",
        "--plot",
        plot.to_str().expect("utf-8"),
    ];
    let (exit, _, err) = run(&again);
    assert_eq!(exit, 0, "{err}");
    std::fs::write(&plot, "mine").expect("write");
    let (exit, _, err) = run(&again);
    assert_eq!(exit, 1);
    assert!(err.contains("cli::output-exists"), "{err}");
    assert_eq!(std::fs::read_to_string(&plot).expect("kept"), "mine");
    let (exit, _, err) = run(&[&again[..], &["--force"]].concat());
    assert_eq!(exit, 0, "{err}");
}

#[test]
fn a_field_of_libraries_that_fill_no_slot_is_a_diagnostic() {
    // The literature library alone fills no assess, order or accept slot.
    let (exit, _, err) = cities(&["--manifests", "heuristics/library/literature.toml"]);
    assert_eq!(exit, 1);
    assert!(err.contains("tournament::empty-field"), "{err}");
}

#[test]
fn a_regression_that_overflows_is_a_diagnostic_not_all_guesses() {
    // A criterion near ±f64::MAX overflows least squares: before, the tournament scored the
    // failed fit as all guesses (50%) without a word.
    let err = fails_with(
        "overflowing_regression.csv",
        "tournament::regression-failed",
        &[],
    );
    assert!(
        err.contains("multiple regression cannot be fitted"),
        "{err}"
    );
    assert!(err.contains("help"), "{err}");
}
