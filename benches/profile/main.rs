//! Runs one of the paper's decisions as the `decisions` bench does, `RUNS` times, for
//! callgrind (which counts instructions, steady where the clock is not):
//! `cargo build --release --example profile_decisions`, then
//! `valgrind --tool=callgrind target/release/examples/profile_decisions objects|room|fixed RUNS`
//! (`aot-objects|aot-room|aot-fixed`: the modules compiled ahead of time; `hand-...`: the
//! hand-written baselines).
//! The difference between two run counts, divided by the difference, is the instructions one
//! decision takes.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "a profiling harness fails loudly"
)]

#[path = "../common/mod.rs"]
mod common;

#[path = "../aot.rs"]
mod aot;

use common::WorldCues;
use satisfice::engine::Machine;

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "objects".to_owned());
    let runs: u64 = args.next().map_or(100_000, |a| a.parse().unwrap());
    let (objects, room, fixed) = common::programs();
    let mut machine = Machine::new();
    let mut chosen = 0usize;
    let mut state = satisfice::engine::aot::State::new();
    if let Some(hand) = which.strip_prefix("hand-") {
        // The hand-written baselines (the floor).
        let mut written = common::Hand::default();
        for seed in 0..runs {
            let mut rng = satisfice::engine::Rng::new(seed);
            chosen += match hand {
                "objects" => written.objects(&mut rng).len(),
                "room" => written.room(&mut rng, false).map_or(0, |_| 1),
                _ => written.room(&mut rng, true).map_or(0, |_| 1),
            };
        }
    } else if let Some(aot) = which.strip_prefix("aot-") {
        // The same decisions compiled ahead of time (`benches/generated`).
        let mut world = if aot == "objects" {
            WorldCues::objects()
        } else {
            WorldCues::rooms()
        };
        for seed in 0..runs {
            let d = match aot {
                "objects" => aot::objects::decide(&mut state, &mut world, seed),
                "room" => aot::room::decide(&mut state, &mut world, seed),
                _ => aot::fixed_room::decide(&mut state, &mut world, seed),
            };
            chosen += d.choice.len();
        }
    } else if which == "objects" {
        let mut world = WorldCues::objects();
        let mut cues = world.as_dyn();
        for seed in 0..runs {
            chosen += machine
                .run(&objects.program, &objects.cues, &mut cues, seed)
                .choice
                .len();
        }
    } else {
        let ready = if which == "room" { &room } else { &fixed };
        let mut world = WorldCues::rooms();
        let mut cues = world.as_dyn();
        for seed in 0..runs {
            chosen += machine
                .run(&ready.program, &ready.cues, &mut cues, seed)
                .choice
                .len();
        }
    }
    println!("{which}: {runs} runs, {chosen} alternatives chosen in all");
}
