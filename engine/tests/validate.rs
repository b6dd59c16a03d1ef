//! Malformed programs and problems are rejected with error values, never a panic.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use satisfice_engine::program::*;
use satisfice_engine::{
    Binding, Cue, CueError, Machine, NoObserver, Options, PROGRAM_FORMAT_VERSION, Program,
    ProgramError, RejectReason, Rng, RunError, TableCue, ValidProgram,
};

fn steps() -> [Step; 7] {
    [
        Step::UpdateAlternatives(UpdateAlternatives::Keep {
            policy: KeepPolicy::None,
            capacity: Limit::Unlimited,
        }),
        Step::UpdateCues(UpdateCues::Fetch {
            reuse: false,
            iter_add: Limit::Unlimited,
        }),
        Step::Assess(Assess::AllCues),
        Step::Aggregate(Aggregate::Identity),
        Step::Order(Order::Lexicographic),
        Step::Take(Take::TakeBest {
            n: TakeCount::AllTied,
            random_ties: false,
        }),
        Step::Accept(Accept::Always),
    ]
}

fn sub(name: &str, steps: [Step; 7]) -> SubProgram {
    SubProgram {
        name: name.into(),
        gap: GapSpec {
            alternatives: AlternativesSpec::Named(vec!["a".into(), "b".into(), "c".into()]),
            cues: vec![CueSpec {
                name: "/score".into(),
                validity: Some(0.9),
                weight: 1.0,
                meta: None,
            }],
            quality: vec![],
        },
        states: SubProgram::loop_of(steps),
        start: StateId(0),
        max_iterations: 5,
    }
}

fn program() -> Program {
    Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth: 4,
        components: vec![],
        subprograms: vec![sub("pick", steps())],
    }
}

fn meta() -> SubProgram {
    let mut m = sub("choose", steps());
    m.gap.alternatives = AlternativesSpec::ParentCues;
    m.gap.cues = vec![CueSpec {
        name: "/validity".into(),
        validity: None,
        weight: 1.0,
        meta: Some(MetaCueKind::Validity),
    }];
    m
}

#[test]
fn a_good_program_validates() {
    program().validate().unwrap();
}

/// A malformed program, what is wrong with it, and a check of the error it must get.
type Case = (&'static str, Program, fn(&ProgramError) -> bool);

#[test]
fn malformed_programs_are_rejected() {
    let mut cases: Vec<Case> = Vec::new();

    let mut p = program();
    p.format_version = 99;
    cases.push(("unknown version", p, |e| {
        matches!(e, ProgramError::UnknownVersion { found: 99 })
    }));

    let mut p = program();
    p.entry = SubProgramId(3);
    cases.push(("entry out of range", p, |e| {
        matches!(e, ProgramError::MissingSubProgram { .. })
    }));

    let mut p = program();
    p.subprograms[0].states[2].next = Transition::Continue(StateId(40));
    cases.push(("state out of range", p, |e| {
        matches!(e, ProgramError::StateOutOfRange { id: 40, .. })
    }));

    let mut p = program();
    p.subprograms[0].start = StateId(7);
    cases.push(("start out of range", p, |e| {
        matches!(e, ProgramError::StateOutOfRange { .. })
    }));

    let mut p = program();
    p.subprograms[0].max_iterations = 0;
    cases.push(("no iteration bound", p, |e| {
        matches!(e, ProgramError::NoIterationBound { .. })
    }));

    let mut p = program();
    p.subprograms[0].states.swap(2, 3);
    cases.push(("steps out of order", p, |e| {
        matches!(e, ProgramError::NotALoop { .. })
    }));

    let mut p = program();
    p.subprograms[0].states[6].next = Transition::AcceptOrLoop {
        loop_to: StateId(2),
    };
    cases.push(("accept loops elsewhere", p, |e| {
        matches!(e, ProgramError::NotALoop { .. })
    }));

    let mut p = program();
    p.subprograms[0].states[3].next = Transition::Continue(StateId(0));
    cases.push(("a cycle that skips accept", p, |e| {
        matches!(e, ProgramError::NotALoop { .. })
    }));

    let mut p = program();
    p.subprograms[0].states[0].next = Transition::Continue(StateId(1));
    cases.push(("update without an emptiness check", p, |e| {
        matches!(e, ProgramError::NotALoop { .. })
    }));

    let mut p = program();
    p.subprograms[0].states[1].step = Step::UpdateCues(UpdateCues::TakeTheBest {
        decision: SubProgramId(9),
    });
    cases.push(("missing meta-decision", p, |e| {
        matches!(e, ProgramError::MissingSubProgram { id: 9, .. })
    }));

    let mut p = program();
    p.subprograms[0].states[1].step = Step::UpdateCues(UpdateCues::TakeTheBest {
        decision: SubProgramId(1),
    });
    p.subprograms.push(sub("not_meta", steps()));
    cases.push(("meta-decision with its own alternatives", p, |e| {
        matches!(e, ProgramError::Inconsistent { .. })
    }));

    let mut p = program();
    p.subprograms[0].states[1].step = Step::UpdateCues(UpdateCues::TakeTheBest {
        decision: SubProgramId(1),
    });
    let mut m = meta();
    m.states[1].step = Step::UpdateCues(UpdateCues::TakeTheBest {
        decision: SubProgramId(1),
    });
    p.subprograms.push(m);
    cases.push(("meta-decision cycle", p, |e| {
        matches!(e, ProgramError::Inconsistent { .. })
    }));

    let mut p = program();
    p.subprograms[0] = meta();
    cases.push(("meta-decision as entry", p, |e| {
        matches!(e, ProgramError::Inconsistent { .. })
    }));

    let mut p = program();
    p.subprograms[0].gap.quality.push(QualityBound {
        cue: 4,
        rel: QualityRel::Above,
        value: 0.0,
    });
    cases.push(("quality on a missing cue", p, |e| {
        matches!(e, ProgramError::Inconsistent { .. })
    }));

    let mut p = program();
    p.subprograms[0].states[0].step = Step::UpdateAlternatives(UpdateAlternatives::Keep {
        policy: KeepPolicy::All,
        capacity: Limit::AtMost(0),
    });
    cases.push(("zero capacity", p, |e| {
        matches!(e, ProgramError::Inconsistent { .. })
    }));

    let mut p = program();
    p.subprograms[0].gap.cues[0].weight = f64::NAN;
    cases.push(("non-finite weight", p, |e| {
        matches!(e, ProgramError::Inconsistent { .. })
    }));

    for (what, p, expected) in cases {
        let err = p.validate().expect_err(what);
        assert!(expected(&err), "{what}: {err:?}");
        assert!(!err.to_string().is_empty());
        // The machine runs only validated programs, and this one cannot become one.
        assert_eq!(ValidProgram::new(p).unwrap_err(), err, "{what}");
    }
}

#[test]
fn program_files_that_are_not_programs_are_rejected() {
    let good = program().to_json().unwrap();
    assert_eq!(
        ValidProgram::from_json(&good).unwrap().program(),
        &program()
    );
    assert!(matches!(
        ValidProgram::from_json(&good[..good.len() / 2]),
        Err(ProgramError::Malformed(_))
    ));
    assert!(matches!(
        ValidProgram::from_json("[]"),
        Err(ProgramError::Malformed(_))
    ));
    assert!(matches!(
        ValidProgram::from_json(""),
        Err(ProgramError::Malformed(_))
    ));
    let other = good.replacen(
        &format!("\"format_version\": {PROGRAM_FORMAT_VERSION}"),
        "\"format_version\": 2",
        1,
    );
    assert!(matches!(
        ValidProgram::from_json(&other),
        Err(ProgramError::UnknownVersion { found: 2 })
    ));
    let edited = good.replacen("\"lexicographic\"", "\"alphabetical\"", 1);
    assert!(matches!(
        ValidProgram::from_json(&edited),
        Err(ProgramError::Malformed(_))
    ));
    // JSON of another schema (a cue data manifest) is no program either.
    let other_schema =
        r#"{"kind": "data", "decision": "pick", "cues": [{"id": "/score", "values": {"a": 1.0}}]}"#;
    let err = ValidProgram::from_json(other_schema).unwrap_err();
    assert!(matches!(err, ProgramError::Malformed(_)), "{err:?}");
    // The errors say what is wrong.
    assert!(err.to_string().starts_with("not a program: "), "{err}");
    let err = ValidProgram::from_json(&other).unwrap_err().to_string();
    assert!(
        err.contains("version 2") && err.contains("version 1"),
        "{err}"
    );
    // A program that parses but does not validate is rejected too.
    let unbounded = good.replacen("\"max_iterations\": 5", "\"max_iterations\": 0", 1);
    assert!(matches!(
        ValidProgram::from_json(&unbounded),
        Err(ProgramError::NoIterationBound { .. })
    ));
}

fn run_one(p: &Program, cue: &mut dyn Cue, options: Options) -> satisfice_engine::OwnedDecision {
    let (p, binding) = common::ready(p.clone());
    let mut cues: [&mut dyn Cue; 1] = [cue];
    Machine::new()
        .run_with(
            &p,
            &binding,
            options,
            &mut cues,
            &mut satisfice_engine::NoObserver,
        )
        .owned()
}

fn failure(p: &Program, cue: &mut dyn Cue) -> String {
    let d = run_one(p, cue, Options::seed(0));
    assert!(!d.accepted);
    assert!(d.choice.is_empty());
    match d.reason {
        Some(RejectReason::CueFailed { cue, message }) => format!("{cue}: {message}"),
        other => panic!("expected a cue failure, got {other:?}"),
    }
}

#[test]
fn bad_cue_answers_reject_the_decision_with_the_cues_name() {
    let p = program();
    let mut short = |_: &[u32], _: &mut Rng, out: &mut Vec<f64>| -> Result<(), CueError> {
        out.push(1.0);
        Ok(())
    };
    assert_eq!(
        failure(&p, &mut short),
        "/score: returned 1 values for 3 alternatives"
    );
    let mut nan = |c: &[u32], _: &mut Rng, out: &mut Vec<f64>| -> Result<(), CueError> {
        out.extend(c.iter().map(|&a| if a == 1 { f64::NAN } else { 0.0 }));
        Ok(())
    };
    assert_eq!(
        failure(&p, &mut nan),
        "/score: returned NaN for alternative 1"
    );
    let mut inf = TableCue::new(vec![0.0, 1.0, f64::INFINITY]);
    assert_eq!(
        failure(&p, &mut inf),
        "/score: returned inf for alternative 2"
    );
    let mut broken = |_: &[u32], _: &mut Rng, _: &mut Vec<f64>| -> Result<(), CueError> {
        Err(CueError::new("sensor offline"))
    };
    assert_eq!(failure(&p, &mut broken), "/score: sensor offline");
    let mut small_table = TableCue::new(vec![1.0]);
    assert!(failure(&p, &mut small_table).starts_with("/score: the table has 1 values"));
    // No cue passed at all, though the binding names one: rejected, not a panic.
    let (valid, binding) = common::ready(p.clone());
    let d = Machine::new().run(&valid, &binding, &mut [], 0).owned();
    assert!(
        matches!(d.reason, Some(RejectReason::Malformed { .. })),
        "{d:?}"
    );
    // Cues bound to another program are rejected too.
    let (other, other_binding) = common::ready(p.clone());
    let mut score = TableCue::new(vec![1.0, 2.0, 3.0]);
    let mut cues: [&mut dyn Cue; 1] = [&mut score];
    let d = Machine::new()
        .run(&valid, &other_binding, &mut cues, 0)
        .owned();
    assert!(
        matches!(d.reason, Some(RejectReason::Malformed { .. })),
        "{d:?}"
    );
    assert!(
        Machine::new()
            .run(&other, &other_binding, &mut cues, 0)
            .accepted
    );
}

/// `check_run` names, before a run, every mistake of the caller's that the machine would
/// reject as `malformed`, and passes the runs that decide.
#[test]
fn check_run_names_the_callers_mistakes_the_machine_rejects_as_malformed() {
    let (valid, binding) = common::ready(program());
    let (_, foreign) = common::ready(program());
    let mut host = program();
    host.subprograms[0].gap.alternatives = AlternativesSpec::Host;
    let (host, host_binding) = common::ready(host);
    let named = Options::seed(0);
    let given = |n| Options {
        seed: 0,
        alternatives: Some(n),
    };
    let cases: [(&ValidProgram, &Binding, usize, Options, Option<&str>); 7] = [
        (&valid, &binding, 1, named, None),
        (&valid, &binding, 1, given(3), None),
        (&valid, &foreign, 1, named, Some("foreign-binding")),
        (&valid, &binding, 0, named, Some("cue-count")),
        (&valid, &binding, 1, given(7), Some("alternative-count")),
        (&host, &host_binding, 1, named, Some("alternatives-needed")),
        (
            &host,
            &host_binding,
            1,
            given(0),
            Some("alternatives-needed"),
        ),
    ];
    for (i, (program, binding, n, options, expected)) in cases.into_iter().enumerate() {
        let checked = program.check_run(binding, n, options.alternatives);
        assert_eq!(
            checked.as_ref().err().map(RunError::code),
            expected,
            "case {i}"
        );
        let mut score = TableCue::new(vec![1.0, 2.0, 3.0]);
        let mut one: [&mut dyn Cue; 1] = [&mut score];
        let cues: &mut [&mut dyn Cue] = if n == 1 { &mut one } else { &mut [] };
        let d = Machine::new()
            .run_with(program, binding, options, cues, &mut NoObserver)
            .owned();
        // Every case check_run refuses the machine rejects as malformed (a host gap given no
        // alternatives decides on none: refused here, so that a host sees its mistake).
        if expected.is_some() && expected != Some("alternatives-needed") {
            assert!(
                matches!(d.reason, Some(RejectReason::Malformed { .. })),
                "case {i}: {d:?}"
            );
        }
        if expected.is_none() {
            assert!(d.accepted, "case {i}: {d:?}");
        }
    }
}

#[test]
fn a_loop_that_makes_no_progress_is_rejected_as_repeating_in_its_second_iteration() {
    let mut s = steps();
    s[0] = Step::UpdateAlternatives(UpdateAlternatives::Keep {
        policy: KeepPolicy::All,
        capacity: Limit::Unlimited,
    });
    s[1] = Step::UpdateCues(UpdateCues::Fetch {
        reuse: true,
        iter_add: Limit::Unlimited,
    });
    s[6] = Step::Accept(Accept::Size {
        rel: SizeRel::Eq,
        n: 2,
    });
    let mut p = program();
    p.subprograms[0] = sub("stuck", s);
    let mut score = TableCue::new(vec![1.0, 2.0, 3.0]);
    let d = run_one(&p, &mut score, Options::seed(0));
    assert!(!d.accepted);
    assert_eq!(d.reason, Some(RejectReason::Repeats));
    assert_eq!(d.iterations, 2);
    assert_eq!(d.choice, [2], "the last choice is returned");
    // A cue that may give other values when asked again (it draws, or the world changes)
    // is not repeatable, so the same loop runs to its limit.
    let mut drawn = NotRepeatable(TableCue::new(vec![1.0, 2.0, 3.0]));
    let d = run_one(&p, &mut drawn, Options::seed(0));
    assert_eq!(d.reason, Some(RejectReason::IterationLimit));
    assert_eq!(d.iterations, 5);
    assert_eq!(d.choice, [2], "the last choice is returned");
}

/// A table cue that does not say it is repeatable.
struct NotRepeatable(TableCue);

impl satisfice_engine::Cue for NotRepeatable {
    fn evaluate(
        &mut self,
        choice: &[u32],
        rng: &mut satisfice_engine::Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), satisfice_engine::CueError> {
        self.0.evaluate(choice, rng, out)
    }
}

#[test]
fn running_out_of_cues_or_alternatives_rejects() {
    // One cue per iteration without reuse, and a size requirement it never meets.
    let mut s = steps();
    s[0] = Step::UpdateAlternatives(UpdateAlternatives::Keep {
        policy: KeepPolicy::All,
        capacity: Limit::Unlimited,
    });
    s[1] = Step::UpdateCues(UpdateCues::Fetch {
        reuse: false,
        iter_add: Limit::AtMost(1),
    });
    s[6] = Step::Accept(Accept::Size {
        rel: SizeRel::Eq,
        n: 2,
    });
    let mut p = program();
    p.subprograms[0] = sub("no_cues", s);
    let mut score = TableCue::new(vec![1.0, 2.0, 3.0]);
    let d = run_one(&p, &mut score, Options::seed(0));
    assert_eq!(
        (d.accepted, d.reason, d.iterations),
        (false, Some(RejectReason::NoCues), 2)
    );
    // The last choice made, and what it failed, in the decision's terms.
    assert_eq!(
        d.choice,
        [2],
        "the first iteration's choice is the last one made"
    );
    assert_eq!(
        d.unmet,
        Some(satisfice_engine::Unmet::Size {
            size: 1,
            relation: SizeRel::Eq,
            bound: 2
        })
    );
    assert_eq!(
        d.unmet
            .unwrap()
            .describe(|a| format!("#{a}"), |j| format!("cue {j}")),
        "a choice of 1 against the size requirement = 2"
    );

    let mut s = steps();
    s[6] = Step::Accept(Accept::Size {
        rel: SizeRel::Eq,
        n: 2,
    });
    let mut p = program();
    p.subprograms[0] = sub("no_alternatives", s);
    let d = run_one(&p, &mut score, Options::seed(0));
    assert_eq!(
        (d.reason, d.iterations),
        (Some(RejectReason::NoAlternatives), 2)
    );
}

#[test]
fn host_alternatives_must_be_given_and_named_ones_must_match() {
    let mut p = program();
    p.subprograms[0].gap.alternatives = AlternativesSpec::Host;
    let mut score = TableCue::new(vec![1.0, 5.0, 3.0, 4.0]);
    let d = run_one(&p, &mut score, Options::seed(0));
    assert!(matches!(d.reason, Some(RejectReason::Malformed { .. })));
    let d = run_one(
        &p,
        &mut score,
        Options {
            seed: 0,
            alternatives: Some(4),
        },
    );
    assert_eq!((d.accepted, d.choice), (true, vec![1]));
    let d = run_one(
        &program(),
        &mut score,
        Options {
            seed: 0,
            alternatives: Some(4),
        },
    );
    assert!(matches!(d.reason, Some(RejectReason::Malformed { .. })));
}

#[test]
fn meta_decisions_nest_only_as_deep_as_allowed() {
    let mut p = program();
    p.subprograms[0].states[1].step = Step::UpdateCues(UpdateCues::TakeTheBest {
        decision: SubProgramId(1),
    });
    let mut m = meta();
    m.states[6].step = Step::Accept(Accept::Size {
        rel: SizeRel::Eq,
        n: 1,
    });
    m.states[5].step = Step::Take(Take::TakeBest {
        n: TakeCount::One,
        random_ties: false,
    });
    p.subprograms.push(m);
    p.validate().unwrap();
    let mut score = TableCue::new(vec![1.0, 2.0, 3.0]);
    let d = run_one(&p, &mut score, Options::seed(0));
    assert_eq!((d.accepted, d.nested_runs), (true, 1));
    p.max_depth = 0;
    let d = run_one(&p, &mut score, Options::seed(0));
    assert_eq!(d.reason, Some(RejectReason::NestingTooDeep));
}
