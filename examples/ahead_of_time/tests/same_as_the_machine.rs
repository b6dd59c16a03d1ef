//! The modules the build script wrote decide as the machine does with the same manifests.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice_ahead_of_time::{World, objects, objects_world, room, rooms_world};
use satisfice_compiler::Catalog;
use satisfice_engine::aot::State;
use satisfice_engine::{Cue, CueError, Machine, Rng, TableCue};

/// The distance as a machine cue: minus a uniform draw from 0 to 10, as [`World`] measures it.
struct Distance;

impl Cue for Distance {
    fn evaluate(
        &mut self,
        choice: &[u32],
        rng: &mut Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), CueError> {
        out.extend(choice.iter().map(|_| -10.0 * rng.next_f64()));
        Ok(())
    }
}

/// A world's cues as the machine takes them, in gap order.
fn machine_cues(world: &World) -> Vec<Box<dyn Cue>> {
    world
        .facts
        .iter()
        .map(|f| match f {
            Some(values) => Box::new(TableCue::new(values.clone())) as Box<dyn Cue>,
            None => Box::new(Distance),
        })
        .collect()
}

#[test]
fn both_decisions_decide_as_the_machine() {
    let catalog = Catalog::from_paths(&["../../heuristics"]).unwrap();
    let mut machine = Machine::new();
    let mut state = State::new();
    for seed in 0..200 {
        for (decision, cues) in [
            ("decide_on_objects", objects::CUES),
            ("decide_on_room", room::CUES),
        ] {
            let program = catalog.compile(decision).unwrap().program;
            let binding = program.bind(cues).unwrap();
            let mut world = if decision == "decide_on_room" {
                rooms_world()
            } else {
                objects_world()
            };
            let mut owned = machine_cues(&world);
            let mut dyns: Vec<&mut dyn Cue> = owned
                .iter_mut()
                .map(|c| c.as_mut() as &mut dyn Cue)
                .collect();
            let expected = machine.run(&program, &binding, &mut dyns, seed).owned();
            let got = if decision == "decide_on_room" {
                room::decide(&mut state, &mut world, seed).owned()
            } else {
                objects::decide(&mut state, &mut world, seed).owned()
            };
            assert!(expected.accepted, "{decision}, seed {seed}");
            assert_eq!(got, expected, "{decision}, seed {seed}");
        }
    }
}
