//! The twelve environments of the 1999 study, read from `../shared/data/environments/` (data to
//! measure on, not part of the repository): every one loads with the diagnostics a user would
//! get, runs fitted and cross-validated, and gives sane accuracies. A clone does not have
//! `../shared`, so the test is ignored by `cargo test`; `.ci/run` runs it with `--ignored`.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::run;

const DATA: &str = "../shared/data/environments";

#[test]
#[ignore = "reads ../shared/data/environments, which a clone does not have; .ci/run runs it"]
fn every_environment_of_the_1999_study_runs_fitted_and_cross_validated() {
    let index = std::path::Path::new(DATA).join("environments.toml");
    let text =
        std::fs::read_to_string(&index).unwrap_or_else(|e| panic!("{}: {e}", index.display()));
    let doc: toml::Table = toml::from_str(&text).unwrap();
    let envs = doc["environment"].as_array().unwrap();
    assert_eq!(envs.len(), 12);
    let dir = std::env::temp_dir().join(format!("satisfice-environments-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for env in envs {
        let name = env["name"].as_str().unwrap();
        let file = std::path::Path::new(DATA).join(env["file"].as_str().unwrap());
        let raw = std::fs::read_to_string(&file).unwrap();
        let criterion = env["criterion"].as_str().unwrap();
        let cues: Vec<&str> = env["cues"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        let object = env.get("object").and_then(|o| o.as_str());
        let header: Vec<&str> = raw.lines().next().unwrap().split(',').collect();
        let mut args: Vec<String> = vec!["tournament".into(), "--csv".into(), String::new()];
        args.extend(["--criterion".into(), criterion.into()]);
        if let Some(o) = object {
            args.extend(["--object".into(), o.into()]);
        }
        for h in &header {
            if !cues.contains(h) && *h != criterion && Some(*h) != object {
                args.extend(["--exclude".into(), (*h).into()]);
            }
        }
        args.extend(
            [
                "--binarize",
                "median",
                "--shuffle",
                "--named-only",
                "--format",
                "json",
            ]
            .map(String::from),
        );
        // Three files hold NumPy reprs; the diagnostic says how to clean them.
        let path = if raw.contains("np.float64(") {
            args[2] = file.display().to_string();
            let refs: Vec<&str> = args.iter().map(String::as_str).collect();
            let (exit, _, err) = run(&refs);
            assert_eq!(exit, 1, "{name}");
            assert!(
                err.contains("csv::not-a-number") && err.contains("sed -E"),
                "{name}: {err}"
            );
            let cleaned = dir.join(env["file"].as_str().unwrap());
            let mut text = String::new();
            let mut rest = raw.as_str();
            while let Some(i) = rest.find("np.float64(") {
                text.push_str(&rest[..i]);
                let after = &rest[i + "np.float64(".len()..];
                let close = after.find(')').unwrap();
                text.push_str(&after[..close]);
                rest = &after[close + 1..];
            }
            text.push_str(rest);
            std::fs::write(&cleaned, text).unwrap();
            cleaned
        } else {
            file.clone()
        };
        args[2] = path.display().to_string();
        for extra in [&[][..], &["--cv", "--repeats", "20"][..]] {
            let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
            all.extend_from_slice(extra);
            let (exit, out, err) = run(&all);
            assert_eq!(exit, 0, "{name} {extra:?}: {err}");
            let report: serde_json::Value = serde_json::from_str(&out).unwrap();
            // Rows without a criterion value are left out, each with a warning.
            let objects = report["environment"]["objects"].as_i64().unwrap();
            let declared = env["objects"].as_integer().unwrap();
            let left_out = err.matches("csv::missing-criterion").count() as i64;
            assert_eq!(objects + left_out, declared, "{name}: {err}");
            assert_eq!(
                report["environment"]["cues"].as_array().unwrap().len(),
                cues.len(),
                "{name}"
            );
            for n in report["named"].as_array().unwrap() {
                let accuracy = n["accuracy"].as_f64().unwrap();
                assert!((45.0..=100.0).contains(&accuracy), "{name}: {n}");
            }
            let ttb = report["named"][0]["accuracy"].as_f64().unwrap();
            assert!(ttb > 55.0, "{name}: take-the-best at {ttb}%");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
