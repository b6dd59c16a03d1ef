//! One catalog and one program shared by four threads, a machine (and an ahead-of-time
//! state) per thread: every decision equals the one a single thread makes, byte for byte
//! (the decisions as JSON). The threads also assemble programs for new gaps from the shared
//! catalog while the others run, which exercises its cache of candidates under contention.
//! That the handles may be shared at all is asserted at compile time in the engine and
//! compiler crates (`Catalog`, `ValidProgram`, `Binding`: `Send + Sync`; `Machine`,
//! `aot::State`: `Send`).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::bench_common as common;

use crate::bench_aot as aot;

use common::WorldCues;
use satisfice::compiler::Catalog;
use satisfice::compiler::manifest::{Alternatives, CueDecl, Gap, Heuristic, Requirements};
use satisfice::engine::aot::State;
use satisfice::engine::{Cue, Machine, TableCue, ValidProgram};

const THREADS: u64 = 4;
const SEEDS: u64 = 2000;

/// A small gap of `n` alternatives and two cues, for assembling at run time.
fn gap(n: usize) -> Gap {
    Gap {
        alternatives: Alternatives::List((0..n).map(|i| format!("a{i}")).collect()),
        cues: ["/x", "/y"]
            .iter()
            .map(|id| CueDecl {
                id: (*id).into(),
                about: None,
                validity: Some(0.7),
                weight: None,
                meta: None,
            })
            .collect(),
        requirements: Requirements::default(),
    }
}

/// A heuristic with every slot left to the compiler.
fn open_heuristic() -> &'static Heuristic {
    static OPEN: std::sync::OnceLock<Heuristic> = std::sync::OnceLock::new();
    OPEN.get_or_init(|| {
        let slots = [
            "update_alternatives",
            "update_cues",
            "assess",
            "aggregate",
            "order",
            "take",
            "accept",
        ];
        let text: String = slots.iter().map(|s| format!("{s} = \"?\"\n")).collect();
        toml::from_str(&text).unwrap()
    })
}

/// Everything one seed decides, as JSON: the room decision by the machine and ahead of
/// time, the objects decision, and a decision assembled for a fresh gap of the seed's size.
fn decide(
    catalog: &Catalog,
    room: &ValidProgram,
    objects: &ValidProgram,
    machine: &mut Machine,
    state: &mut State,
    seed: u64,
) -> String {
    let mut world = WorldCues::rooms();
    let room_binding = room.bind(common::ROOM_CUES).unwrap();
    let a = machine
        .run(room, &room_binding, &mut world.as_dyn(), seed)
        .owned();
    let b = aot::room::decide(state, &mut world, seed).owned();
    let mut world = WorldCues::objects();
    let objects_binding = objects.bind(common::OBJECT_CUES).unwrap();
    let c = machine
        .run(objects, &objects_binding, &mut world.as_dyn(), seed)
        .owned();
    let n = 2 + (seed % 5) as usize;
    let fresh = catalog
        .assemble("fresh", &gap(n), open_heuristic())
        .unwrap();
    let binding = fresh.bind(["/x", "/y"]).unwrap();
    let mut x = TableCue::new(
        (0..n)
            .map(|i| ((i * 7 + seed as usize) % 3) as f64)
            .collect(),
    );
    let mut y = TableCue::new((0..n).map(|i| ((i + seed as usize) % 2) as f64).collect());
    let mut cues: [&mut dyn Cue; 2] = [&mut x, &mut y];
    let d = machine.run(&fresh, &binding, &mut cues, seed).owned();
    serde_json::to_string(&(seed, a, b, c, d)).unwrap()
}

#[test]
fn four_threads_decide_as_one() {
    let catalog = Catalog::shipped().unwrap();
    let room = catalog.compile("decide_on_room").unwrap().program;
    let objects = catalog.compile("decide_on_objects").unwrap().program;
    let alone: Vec<String> = {
        let (mut machine, mut state) = (Machine::new(), State::new());
        (0..SEEDS)
            .map(|s| decide(&catalog, &room, &objects, &mut machine, &mut state, s))
            .collect()
    };
    let together: Vec<String> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|t| {
                let (catalog, room, objects) = (&catalog, &room, &objects);
                scope.spawn(move || {
                    let (mut machine, mut state) = (Machine::new(), State::new());
                    // Interleaved seeds, so every thread runs every kind of decision.
                    (0..SEEDS)
                        .filter(|s| s % THREADS == t)
                        .map(|s| {
                            (
                                s,
                                decide(catalog, room, objects, &mut machine, &mut state, s),
                            )
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let mut all: Vec<(u64, String)> = handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect();
        all.sort_by_key(|(s, _)| *s);
        all.into_iter().map(|(_, d)| d).collect()
    });
    assert_eq!(together.len(), alone.len());
    for (a, b) in alone.iter().zip(&together) {
        assert_eq!(a, b);
    }
}
