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

use common::{
    Distance, OBJ_BOOK, OBJ_DOORWAY, OBJ_VISITED, ROOM_DOORWAY, ROOM_HABITS, ROOM_VISITED, Table,
};
use satisfice::engine::{Cue, Machine};

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "objects".to_owned());
    let runs: u64 = args.next().map_or(100_000, |a| a.parse().unwrap());
    let (objects, room, fixed) = common::programs();
    let mut machine = Machine::new();
    let mut chosen = 0usize;
    if which == "objects" {
        let (mut d, mut v, mut w, mut k) = (
            Distance,
            Table(&OBJ_VISITED),
            Table(&OBJ_DOORWAY),
            Table(&OBJ_BOOK),
        );
        let mut cues: [&mut dyn Cue; 4] = [&mut d, &mut v, &mut w, &mut k];
        for seed in 0..runs {
            chosen += machine
                .run(&objects.program, &objects.cues, &mut cues, seed)
                .choice
                .len();
        }
    } else {
        let ready = if which == "room" { &room } else { &fixed };
        let (mut v, mut h, mut d, mut dist) = (
            Table(&ROOM_VISITED),
            Table(&ROOM_HABITS),
            Table(&ROOM_DOORWAY),
            Distance,
        );
        let mut cues: [&mut dyn Cue; 4] = [&mut v, &mut h, &mut d, &mut dist];
        for seed in 0..runs {
            chosen += machine
                .run(&ready.program, &ready.cues, &mut cues, seed)
                .choice
                .len();
        }
    }
    println!("{which}: {runs} runs, {chosen} alternatives chosen in all");
}
