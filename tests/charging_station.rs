//! Selection that does not give up (issue #12): a warehouse robot's charging station, one
//! station, charge rate at least 3, every slot but assess left to the compiler. With both
//! shipped libraries the compiler assembles a loop that drops a rejected station and ranks the
//! rest again, so the best station that meets the threshold is accepted; with the paper
//! library alone no admissible assembly can, and `check` says so.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::path::PathBuf;

use satisfice::compiler::Catalog;
use satisfice::compiler::check::Checked;
use satisfice::compiler::data::DataCues;
use satisfice::compiler::diagnostic::Code;
use satisfice::compiler::progress::{self, Progress};
use satisfice::engine::{Machine, Options, OwnedDecision, RejectReason, Trace, TraceEvent};

/// The charging decision checked with `library` as the whole library (the shipped libraries
/// are not added beside it).
fn checked(library: &str) -> Checked {
    satisfice::compiler::check::check_paths_as(
        &[PathBuf::from(library), PathBuf::from("tests/data/charging")],
        satisfice::compiler::check::Shipped::OnlyWhenNoneGiven,
    )
}

/// Compiles the decision and runs it on `stations.toml`: the outcome, the alternatives' names,
/// and what the first iteration took.
fn decide(checked: &Checked) -> (OwnedDecision, Vec<String>, Vec<u32>, Progress) {
    let catalog = Catalog::new(&checked.workspace);
    let compiled = catalog.compile("charging_station").unwrap();
    let gap = &catalog.decision("charging_station").unwrap().gap;
    let selection = &compiled.selections[0].1;
    let moves = progress::of_assembly(
        &std::array::from_fn(|s| &selection.slots[s].choice),
        progress::has_validities(gap),
    );
    let data = &checked.workspace.data[0].item;
    let mut cues = DataCues::new(gap, data);
    let binding = cues.bind(&compiled.program).unwrap();
    let names = cues.alternatives.clone();
    let mut trace = Trace::new();
    let outcome = Machine::new()
        .run_with(
            &compiled.program,
            &binding,
            Options::seed(0),
            &mut cues.as_dyn(),
            &mut trace,
        )
        .owned();
    let first = trace
        .events
        .iter()
        .find_map(|e| match e {
            TraceEvent::Taken { depth: 0, choice } => Some(choice.clone()),
            _ => None,
        })
        .unwrap_or_default();
    (outcome, names, first, moves)
}

#[test]
fn both_libraries_accept_the_best_station_that_meets_the_threshold() {
    let checked = checked("heuristics/library");
    assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
    let (outcome, names, first, moves) = decide(&checked);
    assert_eq!(moves, Progress::MovesOn);
    // Station A ranks first and charges at 2: taken, rejected, dropped.
    assert_eq!(names[first[0] as usize], "st_a");
    assert!(outcome.accepted, "{outcome:?}");
    let chosen: Vec<&str> = outcome
        .choice
        .iter()
        .map(|&i| names[i as usize].as_str())
        .collect();
    assert_eq!(
        chosen,
        ["st_b"],
        "the next-ranked station, which charges at 3.5"
    );
    assert_eq!(outcome.iterations, 2);
}

#[test]
fn the_paper_library_alone_gives_up_and_check_warns() {
    let checked = checked("heuristics/library/paper.toml");
    let warnings: Vec<_> = checked
        .diagnostics
        .iter()
        .filter(|d| d.code == Code::GivesUp)
        .collect();
    assert_eq!(warnings.len(), 1, "{:?}", checked.diagnostics);
    assert!(warnings[0].message.contains("charging_station"));
    let (outcome, names, _, moves) = decide(&checked);
    assert_eq!(moves, Progress::GivesUp);
    assert!(!outcome.accepted);
    assert_eq!(outcome.reason, Some(RejectReason::NoCues));
    // The rejection says why in the decision's terms: the last choice, and the threshold it
    // failed.
    let chosen: Vec<&str> = outcome
        .choice
        .iter()
        .map(|&i| names[i as usize].as_str())
        .collect();
    assert_eq!(chosen, ["st_a"], "the last choice made is reported");
    let unmet = outcome.unmet.expect("what the choice failed");
    let text = unmet.describe(|a| names[a as usize].clone(), |_| "/charge_rate".into());
    assert!(
        matches!(
            unmet,
            satisfice::engine::Unmet::Quality { value: Some(_), .. }
        ),
        "{unmet:?}"
    );
    assert!(text.starts_with("`st_a` has /charge_rate = "), "{text}");
    assert!(text.contains("against the threshold ≥ 3"), "{text}");
}
