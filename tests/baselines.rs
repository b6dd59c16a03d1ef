//! The benchmarks' baselines decide what the engine decides: on the benches' own inputs
//! (`benches/common`), the hand-written decisions and the bonsai-bt trees reach the same
//! choice as the compiled programs, seed by seed, so the timings compare like with like; so
//! does Decide-On-Objects with its ORDER run as a host component, and so do the programs
//! compiled ahead of time (`benches/generated/`).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::bench_common as common;

use crate::bench_aot as aot;

use common::{
    Distance, Hand, OBJ_BOOK, OBJ_DOORWAY, OBJ_VISITED, ROOM_DOORWAY, ROOM_HABITS, ROOM_VISITED,
    Table,
};
use satisfice::engine::{Cue, Event, Machine, Observer, Options, Rng};

const SEEDS: u64 = 500;

/// The room cues of the benches: /visited, /habits, /doorway_status, /distance.
fn room_cues() -> (Table, Table, Table, Distance) {
    (
        Table(&ROOM_VISITED),
        Table(&ROOM_HABITS),
        Table(&ROOM_DOORWAY),
        Distance,
    )
}

#[test]
fn decide_on_objects_baselines_agree_with_the_engine() {
    let (objects, _, _) = common::programs();
    let host = common::objects_with_host_order();
    let mut machine = Machine::new();
    let mut host_machine = Machine::new();
    let mut hand = Hand::default();
    let mut tree = common::objects_tree();
    let (mut d, mut v, mut w, mut k) = (
        Distance,
        Table(&OBJ_VISITED),
        Table(&OBJ_DOORWAY),
        Table(&OBJ_BOOK),
    );
    let mut cues: [&mut dyn Cue; 4] = [&mut d, &mut v, &mut w, &mut k];
    for seed in 0..SEEDS {
        let engine = machine.run(&objects.program, &objects.cues, &mut cues, seed);
        assert!(engine.accepted);
        let engine = engine.choice.to_vec();
        assert_eq!(
            hand.objects(&mut Rng::new(seed)),
            engine,
            "hand, seed {seed}"
        );
        assert!(tree.run(seed, 10).is_some(), "tree, seed {seed}");
        assert_eq!(tree.choice(), engine, "bonsai-bt, seed {seed}");
        let with_host = host_machine.run(&host.program, &host.cues, &mut cues, seed);
        assert_eq!(with_host.choice, engine, "host ORDER, seed {seed}");
    }
}

#[test]
fn decide_on_room_baselines_agree_with_the_engine() {
    let (_, room, fixed) = common::programs();
    let mut machine = Machine::new();
    let mut hand = Hand::default();
    let mut tree = common::room_tree();
    let (mut v, mut h, mut d, mut dist) = room_cues();
    let mut cues: [&mut dyn Cue; 4] = [&mut v, &mut h, &mut d, &mut dist];
    let mut both_rooms = std::collections::BTreeSet::new();
    for seed in 0..SEEDS {
        let engine = machine.run(&room.program, &room.cues, &mut cues, seed);
        assert!(engine.accepted, "seed {seed}");
        let chosen = engine.choice.to_vec();
        assert_eq!(
            hand.room(&mut Rng::new(seed), false).map(|r| vec![r]),
            Some(chosen.clone()),
            "hand, take-the-best, seed {seed}"
        );
        both_rooms.insert(chosen);

        let engine = machine.run(&fixed.program, &fixed.cues, &mut cues, seed);
        assert!(engine.accepted, "seed {seed}");
        let chosen = engine.choice.to_vec();
        assert_eq!(
            hand.room(&mut Rng::new(seed), true).map(|r| vec![r]),
            Some(chosen.clone()),
            "hand, fixed order, seed {seed}"
        );
        assert_eq!(tree.run(seed, 16), Some(1), "bonsai-bt, seed {seed}");
        assert_eq!(tree.choice(), chosen, "bonsai-bt, seed {seed}");
    }
    // The seeds matter: both rooms the paper's habits point to are chosen.
    assert_eq!(both_rooms.len(), 2, "{both_rooms:?}");
}

/// The cues each iteration of the entry decision added to its working set.
#[derive(Default)]
struct CuesAdded(Vec<u32>);

impl Observer for CuesAdded {
    fn event(&mut self, event: Event<'_>) {
        if let Event::Cues {
            depth: 0,
            working_set,
        } = event
        {
            for &j in working_set {
                if !self.0.contains(&j) {
                    self.0.push(j);
                }
            }
        }
    }
}

/// The hand-written baselines run the whole decision the engine runs, not a part of it: the
/// same choice and the same cues, in the same order, on every seed.
#[test]
fn the_hand_written_room_decisions_look_at_the_cues_the_engine_looks_at() {
    let (_, room, fixed) = common::programs();
    let one_room = common::one_room(&room.program);
    let one_room_cues = one_room.bind(common::ROOM_CUES).unwrap();
    let mut machine = Machine::new();
    let mut hand = Hand::default();
    let (mut v, mut h, mut d, mut dist) = room_cues();
    let mut cues: [&mut dyn Cue; 4] = [&mut v, &mut h, &mut d, &mut dist];
    for seed in 0..SEEDS {
        let runs = [
            (&one_room, &one_room_cues, "one room"),
            (&room.program, &room.cues, "take-the-best"),
            (&fixed.program, &fixed.cues, "fixed order"),
        ];
        for (program, binding, which) in runs {
            let mut added = CuesAdded::default();
            let decision =
                machine.run_with(program, binding, Options::seed(seed), &mut cues, &mut added);
            assert!(decision.accepted, "{which}, seed {seed}");
            let mut rng = Rng::new(seed);
            let hand_choice = match which {
                "one room" => hand.one_room(&mut rng),
                "take-the-best" => hand.room(&mut rng, false),
                _ => hand.room(&mut rng, true),
            };
            assert_eq!(
                hand_choice.map(|r| vec![r]),
                Some(decision.choice.to_vec()),
                "{which}, seed {seed}"
            );
            let hand_cues: Vec<u32> = hand.cues_used.iter().map(|&c| c as u32).collect();
            assert_eq!(hand_cues, added.0, "{which}, seed {seed}");
        }
    }
}

#[test]
fn the_modules_compiled_ahead_of_time_decide_as_the_engine() {
    let (objects, room, fixed) = common::programs();
    let one_room = common::one_room(&room.program);
    let one_room_cues = one_room.bind(common::ROOM_CUES).unwrap();
    let mut machine = Machine::new();
    let mut state = satisfice::engine::aot::State::new();
    for seed in 0..500 {
        let mut world = common::WorldCues::objects();
        let expected = machine
            .run(&objects.program, &objects.cues, &mut world.as_dyn(), seed)
            .owned();
        let got = aot::objects::decide(&mut state, &mut world, seed).owned();
        assert_eq!(got, expected, "objects, seed {seed}");
        let mut world = common::WorldCues::rooms();
        let runs = [
            (&room.program, &room.cues, 0),
            (&fixed.program, &fixed.cues, 1),
            (&one_room, &one_room_cues, 2),
        ];
        for (program, binding, which) in runs {
            let expected = machine
                .run(program, binding, &mut world.as_dyn(), seed)
                .owned();
            let got = match which {
                0 => aot::room::decide(&mut state, &mut world, seed),
                1 => aot::fixed_room::decide(&mut state, &mut world, seed),
                _ => aot::one_room::decide(&mut state, &mut world, seed),
            }
            .owned();
            assert_eq!(got, expected, "room program {which}, seed {seed}");
        }
    }
}
