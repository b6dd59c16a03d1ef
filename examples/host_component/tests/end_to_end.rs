//! The robot's host component end to end: declared, selected, registered, run, and checked.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice_compiler::check::check_texts;
use satisfice_compiler::manifest::{ParamValue, SlotChoice};
use satisfice_compiler::{AssembleError, Catalog, RegisterError, shipped};
use satisfice_engine::host::{self, Component, ComponentError, Inputs};
use satisfice_engine::{Cue, Machine, OwnedDecision, RejectReason, Rng, ValidProgram};
use satisfice_host_component::{
    DECISION, DOCKS, LIBRARY, MinimaxRegret, catalog, dock_cues, largest_regrets,
};

fn unregistered() -> Catalog {
    let mut texts: Vec<(&str, &str)> = shipped::LIBRARY.to_vec();
    texts.extend([LIBRARY, DECISION]);
    let checked = check_texts(&texts);
    assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
    checked.into_catalog().unwrap()
}

fn run(program: &ValidProgram) -> (OwnedDecision, Vec<String>) {
    let binding = program.bind(DOCKS.map(|(name, _)| name)).unwrap();
    let mut cues = dock_cues();
    let mut cues: Vec<&mut dyn Cue> = cues.iter_mut().map(|c| c as &mut dyn Cue).collect();
    let decision = Machine::new().run(program, &binding, &mut cues, 0).owned();
    let names = decision
        .choice
        .iter()
        .map(|&i| program.alternative(i).unwrap().to_owned())
        .collect();
    (decision, names)
}

#[test]
fn the_regrets_are_the_hand_computed_ones() {
    let e: Vec<f64> = DOCKS.iter().flat_map(|(_, v)| v.iter().copied()).collect();
    let normalized = largest_regrets(&e, 4, true);
    let expected = [1.0, 2.0 / 3.0, 0.5, 1.0];
    for (got, want) in normalized.iter().zip(expected) {
        assert!((got - want).abs() < 1e-12, "{normalized:?}");
    }
    assert_eq!(largest_regrets(&e, 4, false), [6.0, 20.0, 10.0, 30.0]);
}

#[test]
fn the_registered_component_runs_inside_the_compiled_decision() {
    let catalog = catalog().unwrap();
    let compiled = catalog.compile("choose_dock").unwrap();
    // The decision pins the host component's slot; the compiler filled the others.
    let order = &compiled.selections[0].1.slots[4];
    let lib = catalog.library();
    assert_eq!(
        lib.components[order.choice.component].def.id,
        "minimax_regret"
    );
    assert_eq!(compiled.program.components.len(), 1);
    let (decision, names) = run(&compiled.program);
    assert!(decision.accepted, "{decision:?}");
    assert_eq!(names, ["dock_c"]);
}

#[test]
fn its_parameter_comes_from_the_manifest() {
    let catalog = catalog().unwrap();
    let d = catalog.decision("choose_dock").unwrap();
    let mut heuristic = d.heuristic.clone();
    let SlotChoice::Name(id) = heuristic.order.clone() else {
        panic!("the order slot names its component");
    };
    heuristic.order = SlotChoice::Pinned(satisfice_compiler::manifest::PinnedComponent {
        component: id,
        decision: None,
        params: [("normalize".to_owned(), ParamValue::Bool(false))].into(),
    });
    let program = catalog
        .assemble("choose_dock_in_metres", &d.gap, &heuristic)
        .unwrap();
    let (_, names) = run(&program);
    assert_eq!(names, ["dock_a"], "metres dominate without normalising");
}

#[test]
fn compiling_without_the_implementation_names_the_component() {
    let e = unregistered().compile("choose_dock").unwrap_err();
    assert!(
        matches!(&e, AssembleError::MissingComponent { id, .. } if id == "minimax_regret"),
        "{e}"
    );
    assert!(e.to_string().contains("`minimax_regret`"), "{e}");
    // Lowering alone needs no implementation: the program as data.
    let lowered = unregistered().lower("choose_dock").unwrap();
    assert_eq!(lowered.program.components[0].id, "minimax_regret");
    assert!(ValidProgram::new(lowered.program).is_err());
}

#[test]
fn only_declared_host_components_of_the_right_slot_register() {
    let mut catalog = unregistered();
    let order = || Component::order(MinimaxRegret);
    assert!(matches!(
        catalog.register("minimax_regrets", order()),
        Err(RegisterError::Unknown(_))
    ));
    assert!(matches!(
        catalog.register("lexicographic", order()),
        Err(RegisterError::NotHost(_))
    ));
    struct Never;
    impl host::Accept for Never {
        fn accept(&self, _: &Inputs<'_>) -> Result<bool, ComponentError> {
            Ok(false)
        }
    }
    let e = catalog
        .register("minimax_regret", Component::accept(Never))
        .err()
        .unwrap();
    assert!(matches!(e, RegisterError::WrongSlot { .. }), "{e}");
    assert!(catalog.register("minimax_regret", order()).is_ok());
}

/// Ranks one dock too few: the machine catches it.
struct Forgetful;

impl host::Order for Forgetful {
    fn order(
        &self,
        inputs: &Inputs<'_>,
        rng: &mut Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), ComponentError> {
        host::Order::order(&MinimaxRegret, inputs, rng, out)?;
        out.pop();
        Ok(())
    }
}

#[test]
fn a_component_that_breaks_its_contract_is_caught_at_run_time() {
    let mut catalog = unregistered();
    catalog
        .register("minimax_regret", Component::order(Forgetful))
        .unwrap();
    let program = catalog.compile("choose_dock").unwrap().program;
    let (decision, _) = run(&program);
    assert!(!decision.accepted);
    match decision.reason.unwrap() {
        RejectReason::GuaranteeBroken { component, message } => {
            assert_eq!(component, "minimax_regret");
            assert_eq!(message, "it wrote 3 ranks for 4 alternatives");
        }
        other => panic!("{other}"),
    }
}
