//! A second run of the same decision performs no heap allocation: the machine reuses its
//! buffers. Counted with a global allocator that counts this thread's allocations.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]
#![allow(unsafe_code, reason = "a counting global allocator needs unsafe")]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

mod common;

use satisfice_engine::program::*;
use satisfice_engine::{Cue, Machine, PROGRAM_FORMAT_VERSION, Program, TableCue};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    static BYTES: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded to the system allocator unchanged; the counter is a
// thread-local `Cell` that allocates nothing itself.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        BYTES.with(|c| c.set(c.get() + layout.size() as u64));
        // SAFETY: same layout contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        BYTES.with(|c| c.set(c.get() + new_size as u64));
        // SAFETY: forwarded unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// Decide-On-Room with its Take-The-Best meta-decision, ordering by Pareto fronts.
fn room() -> Program {
    let mut program = common::room_program();
    program.subprograms[0].states[4].step = Step::Order(Order::Dominating {
        strict: false,
        policy: DominatingPolicy::ParetoFronts,
    });
    program
}

#[test]
fn a_second_run_allocates_nothing() {
    let (program, binding) = common::ready(room());
    let mut visited = TableCue::new(vec![1.0; 4]);
    let mut habits = TableCue::new(vec![0.0, 1.0, 1.0, 0.0]);
    let mut doorway = TableCue::new(vec![0.5; 4]);
    let mut distance = TableCue::new(vec![-3.0, -7.5, -1.25, -9.0]);
    let mut cues: [&mut dyn Cue; 4] = [&mut visited, &mut habits, &mut doorway, &mut distance];
    let mut machine = Machine::new();

    // Warm up over several seeds, so both the 3- and the 4-iteration paths have grown buffers.
    for seed in 0..8 {
        assert!(machine.run(&program, &binding, &mut cues, seed).accepted);
    }
    for seed in 0..32 {
        let before = allocations();
        let d = machine.run(&program, &binding, &mut cues, seed);
        let after = allocations();
        assert!(d.accepted);
        assert_eq!(d.choice, &[2], "living room is nearest by the table");
        assert_eq!(after - before, 0, "seed {seed}: the run allocated");
    }
    // The counter does count: a fresh machine allocates on its first run.
    let before = allocations();
    let _ = Machine::new()
        .run(&program, &binding, &mut cues, 0)
        .accepted;
    assert!(allocations() > before);
}

#[test]
fn a_hundred_thousand_alternatives_by_sixty_four_cues_runs_in_bounded_memory() {
    let (n, k) = (100_000usize, 64usize);
    let program = Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth: 1,
        components: vec![],
        subprograms: vec![SubProgram {
            name: "large".into(),
            gap: GapSpec {
                alternatives: AlternativesSpec::Host,
                cues: (0..k)
                    .map(|j| CueSpec {
                        name: format!("/c{j}"),
                        validity: None,
                        weight: 1.0,
                        meta: None,
                    })
                    .collect(),
                quality: vec![],
            },
            states: SubProgram::loop_of([
                Step::UpdateAlternatives(UpdateAlternatives::Keep {
                    policy: KeepPolicy::All,
                    capacity: Limit::Unlimited,
                }),
                Step::UpdateCues(UpdateCues::Fetch {
                    reuse: false,
                    iter_add: Limit::Unlimited,
                }),
                Step::Assess(Assess::AllCues),
                Step::Aggregate(Aggregate::Sum {
                    weighted: true,
                    normalize: true,
                }),
                Step::Order(Order::Lexicographic),
                Step::Take(Take::TakeBest {
                    n: TakeCount::AllTied,
                    random_ties: false,
                }),
                Step::Accept(Accept::Always),
            ]),
            start: StateId(0),
            max_iterations: 3,
        }],
    };
    let (program, binding) = common::ready(program);
    let mut tables: Vec<TableCue> = (0..k)
        .map(|j| {
            TableCue::new(
                (0..n)
                    .map(|i| ((i * 7 + j * 13) % 101) as f64 - 50.0)
                    .collect(),
            )
        })
        .collect();
    let mut cues: Vec<&mut dyn Cue> = tables.iter_mut().map(|t| t as &mut dyn Cue).collect();
    let options = satisfice_engine::Options {
        seed: 1,
        alternatives: Some(n),
    };
    let mut machine = Machine::new();
    let before = BYTES.with(Cell::get);
    let d = machine
        .run_with(
            &program,
            &binding,
            options,
            &mut cues,
            &mut satisfice_engine::NoObserver,
        )
        .owned();
    let allocated = BYTES.with(Cell::get) - before;
    assert!(d.accepted && !d.choice.is_empty());
    // The matrix is n x k values; the machine needs it, a one-column evaluation and a few
    // per-alternative buffers. Growth by doubling at most doubles each buffer.
    let matrix = (n * k * 8) as u64;
    assert!(
        allocated < 3 * matrix,
        "allocated {allocated} bytes for a {matrix}-byte matrix"
    );
    // A second run reuses it all.
    let before = BYTES.with(Cell::get);
    let _ = machine
        .run_with(
            &program,
            &binding,
            options,
            &mut cues,
            &mut satisfice_engine::NoObserver,
        )
        .accepted;
    assert_eq!(BYTES.with(Cell::get) - before, 0);
}

/// A program of literature steps: `keep_untaken`, an ordered fetch, an aggregate and a take
/// of the literature library, with satisficing, so runs take several iterations.
fn literature(fetch: CueOrder, aggregate: Aggregate, take: Take) -> Program {
    Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth: 0,
        components: vec![],
        subprograms: vec![SubProgram {
            name: "stations".into(),
            gap: GapSpec {
                alternatives: AlternativesSpec::Named(common::names("st", 5)),
                cues: vec![
                    common::cue("/nearness", Some(0.7)),
                    common::cue("/free", Some(0.6)),
                    common::cue("/rate", Some(0.9)),
                ],
                quality: vec![QualityBound {
                    cue: 2,
                    rel: QualityRel::AtLeast,
                    value: 3.0,
                }],
            },
            states: SubProgram::loop_of([
                Step::UpdateAlternatives(UpdateAlternatives::KeepUntaken {
                    capacity: Limit::Unlimited,
                }),
                Step::UpdateCues(UpdateCues::FetchOrdered {
                    order: fetch,
                    reuse: true,
                    iter_add: Limit::Unlimited,
                }),
                Step::Assess(Assess::AllCues),
                Step::Aggregate(aggregate),
                Step::Order(Order::Lexicographic),
                Step::Take(take),
                Step::Accept(Accept::Satisficing),
            ]),
            start: StateId(0),
            max_iterations: 10,
        }],
    }
}

#[test]
fn the_literature_steps_allocate_nothing_on_a_second_run() {
    let cases = [
        (
            CueOrder::Validity,
            Aggregate::Franklin,
            Take::TakeBest {
                n: TakeCount::One,
                random_ties: false,
            },
        ),
        (
            CueOrder::Random,
            Aggregate::LogOdds,
            Take::TakeBest {
                n: TakeCount::One,
                random_ties: true,
            },
        ),
        (CueOrder::Last, Aggregate::Topsis, Take::EliminateByAspects),
    ];
    for (fetch, aggregate, take) in cases {
        let (program, binding) = common::ready(literature(fetch, aggregate, take));
        let mut nearness = TableCue::new(vec![9.0, 8.0, 7.0, 2.0, 1.0]);
        let mut free = TableCue::new(vec![3.0, 2.0, 0.0, 1.0, 0.0]);
        let mut rate = TableCue::new(vec![1.0, 2.0, 3.5, 4.0, 5.0]);
        let mut cues: [&mut dyn Cue; 3] = [&mut nearness, &mut free, &mut rate];
        let mut machine = Machine::new();
        for seed in 0..8 {
            machine.run(&program, &binding, &mut cues, seed);
        }
        for seed in 0..32 {
            let before = allocations();
            let d = machine.run(&program, &binding, &mut cues, seed);
            let after = allocations();
            assert!(
                d.accepted,
                "{fetch:?} {aggregate:?} {take:?}: {:?}",
                d.reason
            );
            if fetch == CueOrder::Validity {
                // Stations 1 and 2 rank first and charge too slowly: dropped, then 3 taken.
                assert_eq!((d.choice, d.iterations), (&[2u32][..], 3));
            }
            assert_eq!(
                after - before,
                0,
                "{fetch:?} {aggregate:?} {take:?}, seed {seed}"
            );
        }
    }
}
