//! Runs one of the paper's decisions as the `decisions` bench does, `RUNS` times, for
//! callgrind (which counts instructions, steady where the clock is not):
//! `cargo build --release --example profile_decisions`, then
//! `valgrind --tool=callgrind target/release/examples/profile_decisions objects|room|fixed RUNS`.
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

use common::WorldCues;
use satisfice::engine::Machine;

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "objects".to_owned());
    let runs: u64 = args.next().map_or(100_000, |a| a.parse().unwrap());
    let (objects, room, fixed) = common::programs();
    let mut machine = Machine::new();
    let mut chosen = 0usize;
    if which == "objects" {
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
