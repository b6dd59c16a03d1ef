//! Hosts bind their cues by name: reordering the cues in a decision manifest changes nothing
//! for a host, and a binding that does not fit the program says which cue is wrong.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice::compiler::check::check_texts;
use satisfice::compiler::shipped;
use satisfice::engine::{BindError, Cue, Machine, TableCue, UniformCue};

/// Decide-On-Objects compiled from the shipped manifests, with its gap's cues as written or
/// reversed.
fn objects(reversed: bool) -> satisfice::engine::ValidProgram {
    let mut texts: Vec<(String, String)> = shipped::LIBRARY
        .iter()
        .chain(shipped::DECISIONS)
        .map(|(n, t)| ((*n).to_owned(), (*t).to_owned()))
        .collect();
    if reversed {
        let objects = texts
            .iter_mut()
            .find(|(n, _)| n.ends_with("decide_on_objects.toml"))
            .unwrap();
        let start = objects.1.find("cues = [").unwrap();
        let end = start + objects.1[start..].find("\n]\n").unwrap();
        let lines: Vec<&str> = objects.1[start..end].lines().skip(1).collect();
        let reversed_cues = format!(
            "cues = [\n{}",
            lines.iter().rev().copied().collect::<Vec<_>>().join("\n")
        );
        objects.1.replace_range(start..end, &reversed_cues);
    }
    let refs: Vec<(&str, &str)> = texts
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_str()))
        .collect();
    let catalog = check_texts(&refs).into_catalog().unwrap();
    catalog.compile("decide_on_objects").unwrap().program
}

#[test]
fn reordering_a_manifests_cues_does_not_change_a_hosts_decisions() {
    let (as_written, reversed) = (objects(false), objects(true));
    let written: Vec<&str> = as_written.cue_names().collect();
    let mut backwards: Vec<&str> = reversed.cue_names().collect();
    backwards.reverse();
    assert_eq!(written, backwards, "the manifest's cues were reversed");
    // The host's cues, in the host's own order, bound by name to each program.
    let names = ["/is_book", "/visited", "/distance", "/in_doorway"];
    let (a, b) = (
        as_written.bind(names).unwrap(),
        reversed.bind(names).unwrap(),
    );
    let mut machine = Machine::new();
    for seed in 0..100 {
        let mut run = |program, binding| {
            let mut book = TableCue::new(vec![0.8, -0.8, -2.0, 0.6, 0.6, 0.6]);
            let mut visited = TableCue::new(vec![1.0, 1.0, 0.0, 0.0, 1.0, 1.0]);
            let mut distance = UniformCue::new(-10.0, 0.0);
            let mut doorway = TableCue::new(vec![-1.0, -1.0, 1.0, 1.0, 1.0, 1.0]);
            let mut cues: [&mut dyn Cue; 4] =
                [&mut book, &mut visited, &mut distance, &mut doorway];
            machine.run(program, binding, &mut cues, seed).owned()
        };
        let (x, y) = (run(&as_written, &a), run(&reversed, &b));
        assert_eq!(x, y, "seed {seed}");
        assert!(x.accepted);
        let chosen: Vec<&str> = x
            .choice
            .iter()
            .filter_map(|&i| as_written.alternative(i))
            .collect();
        assert_eq!(chosen, ["object_5", "object_6"]);
    }
}

#[test]
fn a_binding_that_does_not_fit_names_the_cue() {
    let program = objects(false);
    let err = program
        .bind(["/is_book", "/visited", "/distance"])
        .unwrap_err();
    assert_eq!(
        err,
        BindError::MissingCue {
            name: "/in_doorway".into()
        }
    );
    assert!(err.to_string().contains("/in_doorway"));
    let err = program
        .bind([
            "/is_book",
            "/visited",
            "/distance",
            "/in_doorway",
            "/weather",
        ])
        .unwrap_err();
    assert!(
        matches!(&err, BindError::UnknownCue { name, .. } if name == "/weather"),
        "{err}"
    );
    assert!(err.to_string().contains("`/in_doorway`"), "{err}");
    let err = program
        .bind(["/is_book", "/is_book", "/distance", "/in_doorway"])
        .unwrap_err();
    assert!(matches!(&err, BindError::DuplicateCue { name } if name == "/is_book"));
    // A decision that runs take-the-best binds its own cues only: the meta-decision's
    // /validity is the engine's to compute.
    let ttb = check_texts(&[
        shipped::LIBRARY[0],
        shipped::DECISIONS[0],
        shipped::DECISIONS[2],
    ])
    .into_catalog()
    .unwrap()
    .compile("decide_on_room")
    .unwrap()
    .program;
    assert_eq!(
        ttb.cue_names().collect::<Vec<_>>(),
        ["/visited", "/habits", "/doorway_status", "/distance"]
    );
    assert_eq!(ttb.alternative(3), Some("kitchen"));
}
