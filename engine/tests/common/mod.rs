//! The paper's heuristics as hand-built programs, shared by the engine's tests.

#![allow(dead_code, reason = "each test binary uses some of these")]

use satisfice_engine::program::*;
use satisfice_engine::{Binding, PROGRAM_FORMAT_VERSION, Program, ValidProgram};

/// A hand-built program, validated, with its host cues bound in gap order: the tests pass
/// their cues in that order.
pub fn ready(program: Program) -> (ValidProgram, Binding) {
    let program = ValidProgram::new(program).expect("a valid program");
    let binding = program.bind(program.cue_names()).expect("the cues bind");
    (program, binding)
}

pub fn cue(name: &str, validity: Option<f64>) -> CueSpec {
    CueSpec {
        name: name.into(),
        validity,
        weight: 1.0,
        meta: None,
    }
}

pub fn names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}_{i}")).collect()
}

pub fn objects_program() -> Program {
    Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth: 4,
        components: vec![],
        subprograms: vec![SubProgram {
            name: "decide_on_objects".into(),
            gap: GapSpec {
                alternatives: AlternativesSpec::Named(names("object", 6)),
                cues: vec![
                    cue("/distance", None),
                    cue("/visited", None),
                    cue("/in_doorway", None),
                    cue("/is_book", None),
                ],
                quality: vec![],
            },
            states: SubProgram::loop_of([
                Step::UpdateAlternatives(UpdateAlternatives::Keep {
                    policy: KeepPolicy::None,
                    capacity: Limit::Unlimited,
                }),
                Step::UpdateCues(UpdateCues::Fetch {
                    reuse: false,
                    iter_add: Limit::Unlimited,
                }),
                Step::Assess(Assess::AllCues),
                Step::Aggregate(Aggregate::Signed(SignedPolicy::Dawes)),
                Step::Order(Order::Condorcet(CondorcetPolicy::Copeland)),
                Step::Take(Take::TakeBest {
                    n: TakeCount::AllTied,
                    random_ties: false,
                }),
                Step::Accept(Accept::Always),
            ]),
            start: StateId(0),
            max_iterations: 10,
        }],
    }
}

pub fn take_the_best() -> SubProgram {
    SubProgram {
        name: "take_the_best".into(),
        gap: GapSpec {
            alternatives: AlternativesSpec::ParentCues,
            cues: vec![CueSpec {
                name: "/validity".into(),
                validity: None,
                weight: 1.0,
                meta: Some(MetaCueKind::Validity),
            }],
            quality: vec![QualityBound {
                cue: 0,
                rel: QualityRel::AtLeast,
                value: 0.5,
            }],
        },
        states: SubProgram::loop_of([
            Step::UpdateAlternatives(UpdateAlternatives::Keep {
                policy: KeepPolicy::None,
                capacity: Limit::Unlimited,
            }),
            Step::UpdateCues(UpdateCues::Fetch {
                reuse: true,
                iter_add: Limit::Unlimited,
            }),
            Step::Assess(Assess::AllCues),
            Step::Aggregate(Aggregate::Identity),
            Step::Order(Order::Lexicographic),
            Step::Take(Take::TakeBest {
                n: TakeCount::One,
                random_ties: true,
            }),
            Step::Accept(Accept::Satisficing),
        ]),
        start: StateId(0),
        max_iterations: 10,
    }
}

pub fn room_program() -> Program {
    Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth: 4,
        components: vec![],
        subprograms: vec![
            SubProgram {
                name: "decide_on_room".into(),
                gap: GapSpec {
                    alternatives: AlternativesSpec::Named(vec![
                        "office".into(),
                        "bedroom".into(),
                        "living_room".into(),
                        "kitchen".into(),
                    ]),
                    cues: vec![
                        cue("/visited", Some(0.8)),
                        cue("/habits", Some(0.7)),
                        cue("/doorway_status", Some(0.6)),
                        cue("/distance", Some(0.6)),
                    ],
                    quality: vec![],
                },
                states: SubProgram::loop_of([
                    Step::UpdateAlternatives(UpdateAlternatives::Keep {
                        policy: KeepPolicy::Taken,
                        capacity: Limit::Unlimited,
                    }),
                    Step::UpdateCues(UpdateCues::TakeTheBest {
                        decision: SubProgramId(1),
                    }),
                    Step::Assess(Assess::AllCues),
                    Step::Aggregate(Aggregate::Identity),
                    Step::Order(Order::Dominating {
                        strict: false,
                        policy: DominatingPolicy::MajorityRule,
                    }),
                    Step::Take(Take::EliminateWorst {
                        n: EliminateCount::AllTied,
                        random_ties: false,
                        force_take: true,
                    }),
                    Step::Accept(Accept::Size {
                        rel: SizeRel::Eq,
                        n: 1,
                    }),
                ]),
                start: StateId(0),
                max_iterations: 16,
            },
            take_the_best(),
        ],
    }
}
