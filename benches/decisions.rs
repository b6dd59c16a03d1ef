//! The paper's decisions end to end, engine only, on the paper's facts, side by side with the
//! same decisions written by hand (the floor), compiled ahead of time to Rust
//! (`benches/generated/`, `satisfice compile --emit rust`) and run as bonsai-bt trees (tree
//! ticking).
//!
//! `cargo bench --bench decisions`

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "benchmark set-up fails loudly"
)]

mod aot;
mod common;

use std::hint::black_box;

use common::{Hand, WorldCues};
use criterion::{Criterion, criterion_group, criterion_main};
use satisfice::engine::aot::State;
use satisfice::engine::{Machine, Rng};

fn decide_on_objects(c: &mut Criterion) {
    let (objects, _, _) = common::programs();
    let mut g = c.benchmark_group("decide_on_objects");
    let mut machine = Machine::new();
    let mut seed = 0u64;
    g.bench_function("engine", |b| {
        let mut world = WorldCues::objects();
        let mut cues = world.as_dyn();
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(
                machine
                    .run(&objects.program, &objects.cues, &mut cues, seed)
                    .choice
                    .len(),
            )
        })
    });
    let host = common::objects_with_host_order();
    g.bench_function("engine_host_order", |b| {
        let mut world = WorldCues::objects();
        let mut cues = world.as_dyn();
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(
                machine
                    .run(&host.program, &host.cues, &mut cues, seed)
                    .choice
                    .len(),
            )
        })
    });
    let mut hand = Hand::default();
    g.bench_function("hand_written", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(hand.objects(&mut Rng::new(seed)).len())
        })
    });
    let mut state = State::new();
    g.bench_function("aot", |b| {
        let mut world = WorldCues::objects();
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(
                aot::objects::decide(&mut state, &mut world, seed)
                    .choice
                    .len(),
            )
        })
    });
    let mut tree = common::objects_tree();
    g.bench_function("bonsai_bt", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(tree.run(seed, 10))
        })
    });
    g.finish();
}

fn decide_on_room(c: &mut Criterion) {
    let (_, room, fixed) = common::programs();
    let mut g = c.benchmark_group("decide_on_room");
    let mut machine = Machine::new();
    let mut seed = 0u64;
    let mut hand = Hand::default();
    let mut world = WorldCues::rooms();
    let mut cues = world.as_dyn();
    g.bench_function("engine_take_the_best", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(
                machine
                    .run(&room.program, &room.cues, &mut cues, seed)
                    .choice
                    .len(),
            )
        })
    });
    let mut state = State::new();
    let mut aot_world = WorldCues::rooms();
    g.bench_function("aot_take_the_best", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(
                aot::room::decide(&mut state, &mut aot_world, seed)
                    .choice
                    .len(),
            )
        })
    });
    g.bench_function("hand_written_take_the_best", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(hand.room(&mut Rng::new(seed), false))
        })
    });
    g.bench_function("engine_fixed_order", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(
                machine
                    .run(&fixed.program, &fixed.cues, &mut cues, seed)
                    .choice
                    .len(),
            )
        })
    });
    g.bench_function("aot_fixed_order", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(
                aot::fixed_room::decide(&mut state, &mut aot_world, seed)
                    .choice
                    .len(),
            )
        })
    });
    g.bench_function("hand_written_fixed_order", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(hand.room(&mut Rng::new(seed), true))
        })
    });
    let mut tree = common::room_tree();
    g.bench_function("bonsai_bt_fixed_order", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(tree.run(seed, 16))
        })
    });
    g.finish();
}

/// Take-The-Best alone: one meta-decision over the four room cues, as Decide-On-Room's
/// first iteration runs it; measured as the room decision with a one-iteration limit minus
/// nothing else is not possible, so it runs inside a minimal caller: a room decision whose
/// gap has one room (accepted in one iteration).
fn take_the_best(c: &mut Criterion) {
    let (_, room, _) = common::programs();
    let one_room = common::one_room(&room.program);
    let one_room_cues = one_room.bind(common::ROOM_CUES).unwrap();
    let mut g = c.benchmark_group("take_the_best");
    let mut machine = Machine::new();
    let mut seed = 0u64;
    let mut world = WorldCues::rooms();
    let mut cues = world.as_dyn();
    g.bench_function("engine_in_a_one_room_decision", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(
                machine
                    .run(&one_room, &one_room_cues, &mut cues, seed)
                    .nested_runs,
            )
        })
    });
    let mut state = State::new();
    let mut aot_world = WorldCues::rooms();
    g.bench_function("aot_in_a_one_room_decision", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(aot::one_room::decide(&mut state, &mut aot_world, seed).nested_runs)
        })
    });
    let mut hand = Hand::default();
    g.bench_function("hand_written_in_a_one_room_decision", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            black_box(hand.one_room(&mut Rng::new(seed)))
        })
    });
    g.finish();
}

criterion_group!(benches, decide_on_objects, decide_on_room, take_the_best);
criterion_main!(benches);
