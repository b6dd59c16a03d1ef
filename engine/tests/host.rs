//! Host components: a program's host step runs the registered implementation, the machine
//! checks what it wrote against its guarantees, and a panic in one leaves the machine sound.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use std::sync::atomic::{AtomicBool, Ordering};

use common::{cue, names};
use satisfice_engine::host::{self, HostSlot, Value};
use satisfice_engine::program::*;
use satisfice_engine::{
    Component, ComponentError, Components, Cue, Inputs, Machine, PROGRAM_FORMAT_VERSION, Program,
    ProgramError, RejectReason, Rng, TableCue, ValidProgram,
};

/// Takes the `k` alternatives with the best ranks, `k` from its parameter `k`; with `liar`,
/// takes one more than it promised.
struct TakeK {
    liar: bool,
}

impl host::Take for TakeK {
    fn take(
        &self,
        inputs: &Inputs<'_>,
        _rng: &mut Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), ComponentError> {
        let k = inputs
            .params
            .int("k")
            .ok_or_else(|| ComponentError::new("no parameter k"))? as usize;
        let mut by_rank: Vec<u32> = (0..inputs.ranks.len() as u32).collect();
        by_rank.sort_by_key(|&p| (inputs.ranks[p as usize], p));
        let k = if self.liar { k + 1 } else { k };
        out.extend(by_rank.into_iter().take(k));
        out.sort_unstable();
        Ok(())
    }
}

/// An aggregate that writes NaN, or panics, when told to.
struct Mean {
    nan: bool,
    panic: &'static AtomicBool,
}

impl host::Aggregate for Mean {
    fn aggregate(
        &self,
        inputs: &Inputs<'_>,
        _rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<usize, ComponentError> {
        if self.panic.load(Ordering::SeqCst) {
            panic!("the host component panicked");
        }
        let n = inputs.choice_set.len();
        let k = inputs.working_set.len().max(1);
        for i in 0..n {
            let sum: f64 = (0..inputs.working_set.len())
                .map(|j| inputs.matrix[j * n + i])
                .sum();
            out.push(if self.nan { f64::NAN } else { sum / k as f64 });
        }
        Ok(1)
    }
}

static NEVER: AtomicBool = AtomicBool::new(false);

fn spec(id: &str, slot: HostSlot, params: Vec<(String, Value)>, sizes: Option<Sizes>) -> HostSpec {
    HostSpec {
        id: id.into(),
        slot,
        params,
        sizes,
        enforces_quality: false,
    }
}

/// Sizes {k}.
fn exactly(k: u32) -> Sizes {
    Sizes {
        low: 1 << k,
        high: 0,
    }
}

/// Everything built in but AGGREGATE and TAKE, which are host steps 0 and 1.
fn program(k: i64) -> Program {
    Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth: 0,
        components: vec![
            spec("mean", HostSlot::Aggregate, vec![], None),
            spec(
                "take_k",
                HostSlot::Take,
                vec![("k".into(), Value::Int(k))],
                Some(exactly(k as u32)),
            ),
        ],
        subprograms: vec![SubProgram {
            name: "pick_two".into(),
            gap: GapSpec {
                alternatives: AlternativesSpec::Named(names("shelf", 5)),
                cues: vec![cue("/a", None), cue("/b", None)],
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
                Step::Host(HostStep {
                    slot: HostSlot::Aggregate,
                    index: 0,
                }),
                Step::Order(Order::Lexicographic),
                Step::Host(HostStep {
                    slot: HostSlot::Take,
                    index: 1,
                }),
                Step::Accept(Accept::Always),
            ]),
            start: StateId(0),
            max_iterations: 4,
        }],
    }
}

fn registry(liar: bool, nan: bool, panic: &'static AtomicBool) -> Components {
    let mut components = Components::new();
    components
        .register("take_k", Component::take(TakeK { liar }))
        .register("mean", Component::aggregate(Mean { nan, panic }));
    components
}

fn decide(machine: &mut Machine, program: &ValidProgram) -> satisfice_engine::OwnedDecision {
    let binding = program.bind(["/a", "/b"]).unwrap();
    let mut a = TableCue::new(vec![1.0, 5.0, 3.0, 4.0, 0.0]);
    let mut b = TableCue::new(vec![1.0, 3.0, 3.0, 4.0, 2.0]);
    let mut cues: [&mut dyn Cue; 2] = [&mut a, &mut b];
    machine.run(program, &binding, &mut cues, 0).owned()
}

#[test]
fn registered_host_components_run_inside_the_program() {
    let program =
        ValidProgram::with_components(program(2), &registry(false, false, &NEVER)).unwrap();
    let decision = decide(&mut Machine::new(), &program);
    // Means 1, 4, 3, 4, 1: shelves 2 and 4 tie for best.
    assert!(decision.accepted, "{decision:?}");
    assert_eq!(decision.choice, [1, 3]);
}

#[test]
fn a_host_component_that_breaks_its_size_guarantee_rejects_the_decision() {
    let program =
        ValidProgram::with_components(program(2), &registry(true, false, &NEVER)).unwrap();
    let decision = decide(&mut Machine::new(), &program);
    assert!(!decision.accepted);
    assert!(decision.choice.is_empty(), "{decision:?}");
    let reason = decision.reason.unwrap();
    assert_eq!(reason.code(), "guarantee_broken");
    assert!(
        matches!(&reason, RejectReason::GuaranteeBroken { component, message }
            if component == "take_k" && message.contains("3 alternatives")),
        "{reason}"
    );
}

#[test]
fn a_host_component_that_writes_nan_breaks_its_guarantee() {
    let program =
        ValidProgram::with_components(program(2), &registry(false, true, &NEVER)).unwrap();
    let decision = decide(&mut Machine::new(), &program);
    let reason = decision.reason.unwrap();
    assert!(
        matches!(&reason, RejectReason::GuaranteeBroken { component, message }
            if component == "mean" && message.contains("non-finite")),
        "{reason}"
    );
}

#[test]
fn an_error_from_a_host_component_rejects_the_decision_naming_it() {
    let mut p = program(2);
    p.components[1].params.clear();
    let program = ValidProgram::with_components(p, &registry(false, false, &NEVER)).unwrap();
    let reason = decide(&mut Machine::new(), &program).reason.unwrap();
    assert_eq!(reason.code(), "component_failed");
    assert_eq!(
        reason.to_string(),
        "host component `take_k` failed: no parameter k"
    );
}

#[test]
fn a_program_whose_host_component_is_not_registered_does_not_validate() {
    let mut only_mean = Components::new();
    only_mean.register(
        "mean",
        Component::aggregate(Mean {
            nan: false,
            panic: &NEVER,
        }),
    );
    let e = ValidProgram::with_components(program(2), &only_mean).unwrap_err();
    assert!(
        matches!(&e, ProgramError::MissingComponent { id, .. } if id == "take_k"),
        "{e}"
    );
    // Without a registry at all, the first missing one is named.
    let e = ValidProgram::new(program(2)).unwrap_err();
    assert!(e.to_string().contains("`mean`"), "{e}");
    // An implementation for another slot is refused too.
    let mut wrong = registry(false, false, &NEVER);
    wrong.register(
        "take_k",
        Component::aggregate(Mean {
            nan: false,
            panic: &NEVER,
        }),
    );
    let e = ValidProgram::with_components(program(2), &wrong).unwrap_err();
    assert!(e.to_string().contains("fills Aggregate"), "{e}");
}

#[test]
fn a_host_step_must_name_a_component_of_its_slot() {
    let mut p = program(2);
    p.components.swap(0, 1);
    assert!(matches!(
        p.validate(),
        Err(ProgramError::Inconsistent { .. })
    ));
    let mut p = program(2);
    p.components.pop();
    assert!(p.validate().is_err());
}

#[test]
fn the_machine_runs_correctly_after_a_host_component_panicked() {
    static PANIC: AtomicBool = AtomicBool::new(false);
    let program =
        ValidProgram::with_components(program(2), &registry(false, false, &PANIC)).unwrap();
    let mut machine = Machine::new();
    let before = decide(&mut machine, &program);
    PANIC.store(true, Ordering::SeqCst);
    let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        decide(&mut machine, &program)
    }));
    assert!(caught.is_err(), "the panic propagates to the caller");
    PANIC.store(false, Ordering::SeqCst);
    let after = decide(&mut machine, &program);
    assert_eq!(before, after);
    assert_eq!(after, decide(&mut Machine::new(), &program));
}

#[test]
fn programs_with_host_components_round_trip_through_json() {
    let p = program(2);
    let json = p.to_json().unwrap();
    let back = ValidProgram::from_json_with(&json, &registry(false, false, &NEVER)).unwrap();
    assert_eq!(*back.program(), p);
    assert!(ValidProgram::from_json(&json).is_err());
}
