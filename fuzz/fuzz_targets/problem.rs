//! Random problems → run: any assembly of the built-in components (the paper and literature
//! libraries) on any alternatives and cue values (NaN and infinities included, huge and empty
//! sets) ends, never panics, and keeps its choice inside the choice set.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use satisfice_engine::program::*;
use satisfice_engine::{Cue, Machine, Options, PROGRAM_FORMAT_VERSION, Program, TableCue};

#[derive(Debug, Arbitrary)]
struct Problem {
    alternatives: u16,
    cues: u8,
    values: Vec<f64>,
    seed: u64,
    keep: u8,
    capacity: u8,
    reuse: bool,
    iter_add: u8,
    cue_order: u8,
    aggregate: u8,
    order: u8,
    take: u8,
    take_n: u8,
    accept: u8,
    accept_n: u8,
    iterations: u8,
}

fn pick<T: Copy>(options: &[T], i: u8) -> T {
    options[i as usize % options.len()]
}

fn limit(n: u8) -> Limit {
    if n == 0 {
        Limit::Unlimited
    } else {
        Limit::AtMost(u32::from(n))
    }
}

fuzz_target!(|p: Problem| {
    let n = usize::from(p.alternatives % 2000);
    let k = usize::from(p.cues % 9);
    let steps = [
        if p.keep % 4 == 3 {
            Step::UpdateAlternatives(UpdateAlternatives::KeepUntaken {
                capacity: limit(p.capacity),
            })
        } else {
            Step::UpdateAlternatives(UpdateAlternatives::Keep {
                policy: pick(
                    &[KeepPolicy::All, KeepPolicy::Taken, KeepPolicy::None],
                    p.keep % 4,
                ),
                capacity: limit(p.capacity),
            })
        },
        match p.cue_order % 4 {
            0 => Step::UpdateCues(UpdateCues::Fetch {
                reuse: p.reuse,
                iter_add: limit(p.iter_add),
            }),
            o => Step::UpdateCues(UpdateCues::FetchOrdered {
                order: pick(
                    &[CueOrder::Validity, CueOrder::Random, CueOrder::Last],
                    o - 1,
                ),
                reuse: p.reuse,
                iter_add: limit(p.iter_add),
            }),
        },
        Step::Assess(Assess::AllCues),
        Step::Aggregate(pick(
            &[
                Aggregate::Identity,
                Aggregate::Boolean(BoolOp::And),
                Aggregate::Boolean(BoolOp::Or),
                Aggregate::Signed(SignedPolicy::Tallying),
                Aggregate::Signed(SignedPolicy::Dawes),
                Aggregate::Sum {
                    weighted: true,
                    normalize: true,
                },
                Aggregate::Sum {
                    weighted: false,
                    normalize: false,
                },
                Aggregate::Franklin,
                Aggregate::LogOdds,
                Aggregate::Topsis,
            ],
            p.aggregate,
        )),
        Step::Order(pick(
            &[
                Order::Condorcet(CondorcetPolicy::Copeland),
                Order::Condorcet(CondorcetPolicy::SequentialMajority),
                Order::Condorcet(CondorcetPolicy::ConfirmingDimensions),
                Order::Lexicographic,
                Order::Dominating {
                    strict: false,
                    policy: DominatingPolicy::MajorityRule,
                },
                Order::Dominating {
                    strict: true,
                    policy: DominatingPolicy::ParetoFronts,
                },
            ],
            p.order,
        )),
        Step::Take(pick(
            &[
                Take::TakeBest {
                    n: TakeCount::One,
                    random_ties: true,
                },
                Take::TakeBest {
                    n: TakeCount::AllTied,
                    random_ties: false,
                },
                Take::EliminateWorst {
                    n: EliminateCount::AllTied,
                    random_ties: false,
                    force_take: false,
                },
                Take::EliminateWorst {
                    n: EliminateCount::Worst(u32::from(p.take_n % 7) + 1),
                    random_ties: true,
                    force_take: true,
                },
                Take::EliminateByAspects,
            ],
            p.take,
        )),
        Step::Accept(pick(
            &[
                Accept::Always,
                Accept::Satisficing,
                Accept::Size {
                    rel: SizeRel::Eq,
                    n: u32::from(p.accept_n % 4),
                },
                Accept::Size {
                    rel: SizeRel::Gt,
                    n: u32::from(p.accept_n % 4),
                },
            ],
            p.accept,
        )),
    ];
    let program = Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth: 1,
        components: vec![],
        subprograms: vec![SubProgram {
            name: "fuzz".into(),
            gap: GapSpec {
                alternatives: AlternativesSpec::Host,
                cues: (0..k)
                    .map(|j| CueSpec {
                        name: format!("/c{j}"),
                        // Every other cue has a validity (0 and 1 included), for the
                        // orders and aggregates that read them.
                        validity: (j % 2 == 0).then_some(j as f64 / 8.0),
                        weight: 1.0,
                        meta: None,
                    })
                    .collect(),
                quality: if k > 0 {
                    vec![QualityBound {
                        cue: 0,
                        rel: QualityRel::AtLeast,
                        value: 0.0,
                    }]
                } else {
                    vec![]
                },
            },
            states: SubProgram::loop_of(steps),
            start: StateId(0),
            max_iterations: u32::from(p.iterations % 20) + 1,
        }],
    };
    let Ok(program) = satisfice_engine::ValidProgram::new(program) else {
        return;
    };
    let Ok(binding) = program.bind(program.cue_names()) else {
        return;
    };
    let value = |i: usize| {
        p.values
            .get(i % p.values.len().max(1))
            .copied()
            .unwrap_or(0.0)
    };
    let mut tables: Vec<TableCue> = (0..k)
        .map(|j| TableCue::new((0..n).map(|i| value(i * 31 + j)).collect()))
        .collect();
    let mut cues: Vec<&mut dyn Cue> = tables.iter_mut().map(|t| t as &mut dyn Cue).collect();
    let mut machine = Machine::new();
    let d = machine.run_with(
        &program,
        &binding,
        Options {
            seed: p.seed,
            alternatives: Some(n),
        },
        &mut cues,
        &mut satisfice_engine::NoObserver,
    );
    assert!(d.iterations <= program.subprograms[0].max_iterations);
    assert!(d.choice.iter().all(|&a| (a as usize) < n));
    if d.accepted
        && let Step::Accept(Accept::Size { rel, n: bound }) = program.subprograms[0].states[6].step
    {
        assert!(rel.holds(d.choice.len(), bound));
    }
});
