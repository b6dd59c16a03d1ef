//! The limit on an environment's pair values (pairs of objects times cues) at its edge, for
//! an environment given as data. (`tests/binary.rs` tests the CSV path and the variable
//! that sets another limit; this test assumes `SATISFICE_MAX_PAIR_VALUES` is not set.)

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice_tournament::{CueColumn, EnvError, Environment};

fn environment(n: usize) -> Result<Environment, EnvError> {
    Environment::new(
        "big",
        (0..n).map(|i| format!("o{i}")).collect(),
        (0..n).map(|i| i as f64).collect(),
        vec![CueColumn {
            name: "c".into(),
            values: (0..n).map(|i| Some((i % 2) as f64)).collect(),
        }],
    )
}

#[test]
fn environments_are_refused_past_the_limit_on_pair_values() {
    // One cue: 16384 objects make 134,209,536 pairs, under 2^27; 16385 make 134,225,920.
    assert!(environment(16384).is_ok());
    match environment(16385) {
        Err(e @ EnvError::TooLarge { .. }) => {
            let message = e.to_string();
            assert!(message.contains("134225920 pair values"), "{message}");
            assert!(message.contains("SATISFICE_MAX_PAIR_VALUES"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}
