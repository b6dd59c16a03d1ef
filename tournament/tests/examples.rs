//! The README's example environment is what the generator makes, so that it is computed, not
//! typed, and stays readable by the CSV reader.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice_compiler::source::FileId;
use satisfice_tournament::synth::{Structure, Synthetic};
use satisfice_tournament::{CsvColumns, Environment};

#[test]
fn the_example_environment_is_the_generators_and_reads_back() {
    let env = Synthetic {
        objects: 40,
        cues: 6,
        structure: Structure::Noisy {
            noise: 0.3,
            binary: true,
        },
        missing: 0.0,
        seed: 7,
    }
    .generate();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/tournament/synthetic.csv"
    );
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == env.to_csv(),
        "examples/tournament/synthetic.csv is stale: run `cargo run -p satisfice-tournament --example synthetic_csv > examples/tournament/synthetic.csv`"
    );
    let columns = CsvColumns {
        criterion: "criterion".into(),
        object: Some("object".into()),
        exclude: Vec::new(),
    };
    let (read, warnings) =
        Environment::from_csv("synthetic", &committed, FileId(0), &columns).unwrap();
    assert!(warnings.is_empty());
    assert_eq!(read, env);
}

#[test]
fn missing_values_and_awkward_names_survive_a_round_trip() {
    let mut env = Synthetic {
        objects: 12,
        cues: 3,
        structure: Structure::Noisy {
            noise: 0.5,
            binary: false,
        },
        missing: 0.3,
        seed: 2,
    }
    .generate();
    env.objects[0] = "Smith, \"Jr\"".into();
    let columns = CsvColumns {
        criterion: "criterion".into(),
        object: Some("object".into()),
        exclude: Vec::new(),
    };
    let (read, _) = Environment::from_csv("synthetic", &env.to_csv(), FileId(0), &columns).unwrap();
    assert_eq!(read, env);
}
