//! The same decision, data and seed give a byte-identical JSON trace across runs and threads.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice::compiler::Catalog;
use satisfice::engine::{Cue, Machine, Options, TableCue, Trace, UniformCue, ValidProgram};

/// The JSON trace of one run of Decide-On-Room with `machine`.
fn trace_with(machine: &mut Machine, program: &ValidProgram, seed: u64) -> String {
    let binding = program
        .bind(["/visited", "/habits", "/doorway_status", "/distance"])
        .unwrap();
    let mut visited = TableCue::new(vec![1.0; 4]);
    let mut habits = TableCue::new(vec![0.0, 1.0, 1.0, 0.0]);
    let mut doorway = TableCue::new(vec![0.5; 4]);
    let mut distance = UniformCue::new(-10.0, 0.0);
    let mut cues: [&mut dyn Cue; 4] = [&mut visited, &mut habits, &mut doorway, &mut distance];
    let mut trace = Trace::new();
    machine.run_with(
        program,
        &binding,
        Options::seed(seed),
        &mut cues,
        &mut trace,
    );
    trace.to_json().unwrap()
}

/// The JSON trace of one run with a fresh machine.
fn trace(program: &ValidProgram, seed: u64) -> String {
    trace_with(&mut Machine::new(), program, seed)
}

#[test]
fn traces_are_byte_identical_across_runs_and_threads() {
    let program = Catalog::shipped()
        .unwrap()
        .compile("decide_on_room")
        .unwrap()
        .program;
    let seeds: Vec<u64> = (0..32).collect();
    let here: Vec<String> = seeds.iter().map(|&s| trace(&program, s)).collect();
    // Again in this thread, in reverse order, with one machine reused for all of them, so
    // each run follows runs of other seeds on the same buffers.
    let mut reused = Machine::new();
    let again: Vec<String> = seeds
        .iter()
        .rev()
        .map(|&s| trace_with(&mut reused, &program, s))
        .rev()
        .collect();
    assert_eq!(here, again);
    // And on four threads at once, each with its own machine.
    let threads: Vec<_> = (0..4)
        .map(|_| {
            let program = program.clone();
            let seeds = seeds.clone();
            std::thread::spawn(move || {
                seeds
                    .iter()
                    .map(|&s| trace(&program, s))
                    .collect::<Vec<_>>()
            })
        })
        .collect();
    for t in threads {
        assert_eq!(t.join().unwrap(), here);
    }
    // Seeds matter: not every trace is the same.
    assert!(here.iter().any(|t| *t != here[0]));
}

#[test]
fn a_reused_machine_gives_the_same_trace_as_a_fresh_one() {
    let program = Catalog::shipped()
        .unwrap()
        .compile("decide_on_room")
        .unwrap()
        .program;
    let mut machine = Machine::new();
    for seed in 0..16 {
        assert_eq!(
            trace_with(&mut machine, &program, seed),
            trace(&program, seed)
        );
    }
}
