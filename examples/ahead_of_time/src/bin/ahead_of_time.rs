//! Runs the book-search robot's two decisions, compiled ahead of time, on the paper's test
//! world: `cargo run -p satisfice-ahead-of-time [SEED]`.

use satisfice_ahead_of_time::{objects, objects_world, room, rooms_world};
use satisfice_engine::aot::State;

fn main() {
    let seed = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    // One state per thread, reused: a warm run allocates nothing.
    let mut state = State::new();
    let names = |choice: &[u32], all: &[&'static str]| -> Vec<&'static str> {
        choice
            .iter()
            .filter_map(|&i| all.get(i as usize).copied())
            .collect()
    };
    let d = room::decide(&mut state, &mut rooms_world(), seed);
    println!(
        "{}: {:?} after {} iterations ({} take-the-best runs)",
        room::DECISION,
        names(d.choice, room::ALTERNATIVES),
        d.iterations,
        d.nested_runs
    );
    let d = objects::decide(&mut state, &mut objects_world(), seed);
    println!(
        "{}: {:?}",
        objects::DECISION,
        names(d.choice, objects::ALTERNATIVES)
    );
}
