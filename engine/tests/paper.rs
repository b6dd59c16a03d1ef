//! The paper's three heuristics as hand-built programs, on the facts of the paper's test world
//! (`shared/design/scenario.md`): Decide-On-Objects, and Decide-On-Room with its Take-The-Best
//! meta-decision.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::{objects_program, ready, room_program};
use satisfice_engine::{
    Cue, Event, Machine, Observer, Options, TableCue, Trace, TraceEvent, UniformCue, ValidProgram,
};

/// The paper's test world as cue values (scenario.md): object_1 and object_2 in a doorway,
/// object_3 and object_4 visited, book confidences 0.8, 0.2, 0.0, 0.6, 0.6, 0.6.
fn is_book(confidence: f64) -> f64 {
    if confidence == 0.0 {
        -2.0
    } else if confidence < 0.5 {
        -1.0 + confidence
    } else {
        confidence
    }
}

#[test]
fn decide_on_objects_chooses_objects_5_and_6() {
    let (program, binding) = ready(objects_program());
    let mut distance = UniformCue::new(-10.0, 0.0);
    let mut visited = TableCue::new(vec![1.0, 1.0, 0.0, 0.0, 1.0, 1.0]);
    let mut in_doorway = TableCue::new(vec![-1.0, -1.0, 1.0, 1.0, 1.0, 1.0]);
    let mut book = TableCue::new([0.8, 0.2, 0.0, 0.6, 0.6, 0.6].map(is_book).to_vec());
    let mut machine = Machine::new();
    for seed in 0..50 {
        let mut trace = Trace::new();
        let mut cues: [&mut dyn Cue; 4] = [&mut distance, &mut visited, &mut in_doorway, &mut book];
        let d = machine.run_with(
            &program,
            &binding,
            Options::seed(seed),
            &mut cues,
            &mut trace,
        );
        assert!(d.accepted);
        assert_eq!(d.choice, &[4, 5], "seed {seed}");
        assert_eq!(d.iterations, 1);
        // Dawes scores 0, -2, -2, 0, 2, 2 (scenario.md).
        let scores = trace.events.iter().find_map(|e| match e {
            TraceEvent::Aggregated { matrix, .. } => Some(matrix.clone()),
            _ => None,
        });
        let scores: Vec<f64> = scores.unwrap().into_iter().map(|row| row[0]).collect();
        assert_eq!(scores, [0.0, -2.0, -2.0, 0.0, 2.0, 2.0]);
    }
}

/// Counts the cues each room iteration used, from the events.
#[derive(Default)]
struct CueLog {
    room_cues: Vec<Vec<u32>>,
    nested_starts: u32,
}

impl Observer for CueLog {
    fn event(&mut self, event: Event<'_>) {
        match event {
            Event::Cues {
                depth: 0,
                working_set,
            } => self.room_cues.push(working_set.to_vec()),
            Event::Start { depth: 1, .. } => self.nested_starts += 1,
            _ => {}
        }
    }
}

#[test]
fn decide_on_room_takes_three_or_four_iterations_with_take_the_best_each_time() {
    let (program, binding) = ready(room_program());
    let mut visited = TableCue::new(vec![1.0; 4]);
    // Clean and dirty tableware found: bedroom and living room 1, office and kitchen 0.
    let mut habits = TableCue::new(vec![0.0, 1.0, 1.0, 0.0]);
    let mut doorway = TableCue::new(vec![0.5; 4]);
    let mut distance = UniformCue::new(-10.0, 0.0);
    let mut machine = Machine::new();
    let mut counts = [0u32; 5];
    let mut total = 0u64;
    let seeds = 1000u64;
    for seed in 0..seeds {
        let mut log = CueLog::default();
        let mut cues: [&mut dyn Cue; 4] = [&mut visited, &mut habits, &mut doorway, &mut distance];
        let d = machine.run_with(&program, &binding, Options::seed(seed), &mut cues, &mut log);
        assert!(d.accepted, "seed {seed}: {:?}", d.reason);
        assert_eq!(d.choice.len(), 1);
        // The book is in the bedroom or the living room by habits.
        assert!(
            d.choice[0] == 1 || d.choice[0] == 2,
            "seed {seed}: {:?}",
            d.choice
        );
        assert!(
            d.iterations == 3 || d.iterations == 4,
            "seed {seed}: {}",
            d.iterations
        );
        // Take-The-Best runs once per iteration, and picks one cue each time.
        assert_eq!(d.nested_runs, d.iterations);
        assert_eq!(log.nested_starts, d.iterations);
        assert!(log.room_cues.iter().all(|w| w.len() == 1));
        // /visited first, then /habits, then the two 0.6 cues.
        assert_eq!(log.room_cues[0], [0]);
        assert_eq!(log.room_cues[1], [1]);
        let last = log.room_cues.last().unwrap();
        assert_eq!(last, &[3], "/distance always settles it");
        if d.iterations == 4 {
            assert_eq!(log.room_cues[2], [2], "/doorway_status ties first");
        }
        counts[d.iterations as usize] += 1;
        total += u64::from(d.iterations);
    }
    let mean = total as f64 / seeds as f64;
    assert!(
        (3.4..=3.6).contains(&mean),
        "mean {mean}, counts {counts:?}"
    );
    assert!(counts[3] > 0 && counts[4] > 0);
}

#[test]
fn take_the_best_rejects_when_no_cue_is_valid_enough() {
    let mut program = room_program();
    for c in &mut program.subprograms[0].gap.cues {
        c.validity = Some(0.4);
    }
    let (program, binding) = ready(program);
    let mut visited = TableCue::new(vec![1.0; 4]);
    let mut habits = TableCue::new(vec![0.0, 1.0, 1.0, 0.0]);
    let mut doorway = TableCue::new(vec![0.5; 4]);
    let mut distance = UniformCue::new(-10.0, 0.0);
    let mut cues: [&mut dyn Cue; 4] = [&mut visited, &mut habits, &mut doorway, &mut distance];
    let mut machine = Machine::new();
    let d = machine.run(&program, &binding, &mut cues, 1);
    assert!(!d.accepted);
    assert_eq!(d.reason, Some(&satisfice_engine::RejectReason::NoCues));
    assert!(d.choice.is_empty());
    assert_eq!(d.iterations, 1);
}

#[test]
fn a_cue_without_validity_fails_the_meta_decision_with_its_name() {
    let mut program = room_program();
    program.subprograms[0].gap.cues[0].validity = None;
    let (program, binding) = ready(program);
    let mut visited = TableCue::new(vec![1.0; 4]);
    let mut habits = TableCue::new(vec![0.0, 1.0, 1.0, 0.0]);
    let mut doorway = TableCue::new(vec![0.5; 4]);
    let mut distance = UniformCue::new(-10.0, 0.0);
    let mut cues: [&mut dyn Cue; 4] = [&mut visited, &mut habits, &mut doorway, &mut distance];
    let d = Machine::new().run(&program, &binding, &mut cues, 1).owned();
    assert!(!d.accepted);
    let reason = d.reason.unwrap().to_string();
    assert!(
        reason.contains("/validity") && reason.contains("/visited"),
        "{reason}"
    );
}

#[test]
fn same_seed_gives_the_same_trace() {
    let (program, binding) = ready(room_program());
    let run = |seed| {
        let mut visited = TableCue::new(vec![1.0; 4]);
        let mut habits = TableCue::new(vec![0.0, 1.0, 1.0, 0.0]);
        let mut doorway = TableCue::new(vec![0.5; 4]);
        let mut distance = UniformCue::new(-10.0, 0.0);
        let mut cues: [&mut dyn Cue; 4] = [&mut visited, &mut habits, &mut doorway, &mut distance];
        let mut trace = Trace::new();
        Machine::new().run_with(
            &program,
            &binding,
            Options::seed(seed),
            &mut cues,
            &mut trace,
        );
        trace.to_json().unwrap()
    };
    assert_eq!(run(11), run(11));
    let distinct: std::collections::HashSet<String> = (0..20).map(run).collect();
    assert!(
        distinct.len() > 1,
        "different seeds should give different traces"
    );
}

#[test]
fn programs_survive_a_json_round_trip() {
    for program in [objects_program(), room_program()] {
        let text = program.to_json().unwrap();
        let back = ValidProgram::from_json(&text).unwrap();
        assert_eq!(back.program(), &program);
    }
}

/// The engine checks for an empty choice set before UPDATE_CUES (ARCHITECTURE.md): once `keep
/// none` has fetched every room, the next iteration is rejected without running take-the-best,
/// so `nested_runs` counts one meta-decision, where Algorithm 1 taken literally would run two.
#[test]
fn an_empty_choice_set_is_rejected_before_the_meta_decision_runs() {
    use satisfice_engine::RejectReason;
    use satisfice_engine::program::{Accept, KeepPolicy, Limit, SizeRel, Step, UpdateAlternatives};
    let mut program = room_program();
    let room = &mut program.subprograms[0];
    room.states[0].step = Step::UpdateAlternatives(UpdateAlternatives::Keep {
        policy: KeepPolicy::None,
        capacity: Limit::Unlimited,
    });
    // Never accepts a non-empty choice, so a second iteration starts.
    room.states[6].step = Step::Accept(Accept::Size {
        rel: SizeRel::Eq,
        n: 0,
    });
    let (program, binding) = ready(program);
    let mut visited = TableCue::new(vec![1.0; 4]);
    let mut habits = TableCue::new(vec![0.0, 1.0, 1.0, 0.0]);
    let mut doorway = TableCue::new(vec![0.5; 4]);
    let mut distance = TableCue::new(vec![-1.0, -2.0, -3.0, -4.0]);
    let mut cues: [&mut dyn Cue; 4] = [&mut visited, &mut habits, &mut doorway, &mut distance];
    let mut machine = Machine::new();
    let d = machine.run(&program, &binding, &mut cues, 0);
    assert!(!d.accepted);
    assert_eq!(d.reason, Some(&RejectReason::NoAlternatives));
    assert_eq!(d.iterations, 2);
    assert_eq!(d.nested_runs, 1);
}
