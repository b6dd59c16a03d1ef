//! A host component end to end: the warehouse robot's minimax-regret ORDER.
//!
//! Neither shipped library ranks by regret, so the robot implements it in Rust
//! ([`MinimaxRegret`]), declares it in a library of its own (`heuristics/robot.toml`, with
//! `host = true`), uses it in a decision (`heuristics/choose_dock.toml`, which leaves the other
//! slots to the compiler), and registers the implementation with the catalog before compiling
//! ([`catalog`]). The machine runs the host step through one dynamic call and checks what it
//! wrote (one rank per dock, each below their number).
//!
//! Regret on a measure is how far an alternative falls short of the best alternative on it;
//! minimax regret ranks by the largest regret over the measures, smallest first (Savage 1951).
//! With `normalize`, each measure's regrets are divided by its range, so measures in different
//! units weigh alike. For the docks in `data/docks.toml`:
//!
//! | dock   | nearness | queue | conveyor | largest regret |
//! |--------|---------:|------:|---------:|---------------:|
//! | dock_a | 0        | 1     | 1        | 1              |
//! | dock_b | 2/3      | 0     | 1/3      | 2/3            |
//! | dock_c | 1/3      | 1/4   | 1/2      | **1/2**        |
//! | dock_d | 1        | 1/2   | 0        | 1              |
//!
//! so the robot unloads at `dock_c`, never far behind the best dock on any count. Without
//! normalising, metres dominate and `dock_a` (regrets 0, 4 and 6) wins.

use satisfice_compiler::Catalog;
use satisfice_compiler::check::check_texts;
use satisfice_compiler::shipped;
use satisfice_engine::host::{self, Component, ComponentError, Inputs};
use satisfice_engine::{Rng, TableCue};

/// The robot's library, declaring the host component.
pub const LIBRARY: (&str, &str) = (
    "examples/host_component/heuristics/robot.toml",
    include_str!("../heuristics/robot.toml"),
);

/// The decision that uses it.
pub const DECISION: (&str, &str) = (
    "examples/host_component/heuristics/choose_dock.toml",
    include_str!("../heuristics/choose_dock.toml"),
);

/// The docks, by cue, in the gap's order of alternatives (the values of `data/docks.toml`).
pub const DOCKS: [(&str, [f64; 4]); 3] = [
    ("/nearness", [-10.0, -30.0, -20.0, -40.0]),
    ("/queue", [-4.0, 0.0, -1.0, -2.0]),
    ("/conveyor", [6.0, 10.0, 9.0, 12.0]),
];

/// Minimax regret as an ORDER: reads the evaluation E, writes one rank per alternative.
#[derive(Clone, Copy, Debug, Default)]
pub struct MinimaxRegret;

impl host::Order for MinimaxRegret {
    fn order(
        &self,
        inputs: &Inputs<'_>,
        _rng: &mut Rng,
        out: &mut Vec<u32>,
    ) -> Result<(), ComponentError> {
        let normalize = inputs
            .params
            .boolean("normalize")
            .ok_or_else(|| ComponentError::new("the parameter `normalize` is not set"))?;
        let n = inputs.choice_set.len();
        let largest = largest_regrets(inputs.evaluation, n, normalize);
        dense_ranks(&largest, out);
        Ok(())
    }
}

/// Each alternative's largest regret over the columns of the column-major `n`-row matrix `e`.
pub fn largest_regrets(e: &[f64], n: usize, normalize: bool) -> Vec<f64> {
    let mut largest = vec![0.0f64; n];
    if n == 0 {
        return largest;
    }
    for column in e.chunks_exact(n) {
        let best = column.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let worst = column.iter().copied().fold(f64::INFINITY, f64::min);
        let range = best - worst;
        for (l, x) in largest.iter_mut().zip(column) {
            let regret = if !normalize {
                best - x
            } else if range > 0.0 {
                (best - x) / range
            } else {
                0.0
            };
            *l = l.max(regret);
        }
    }
    largest
}

/// Dense ranks, smallest value first (0 is best, equal values tie).
fn dense_ranks(values: &[f64], out: &mut Vec<u32>) {
    let mut distinct: Vec<f64> = values.to_vec();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    out.extend(values.iter().map(|v| {
        distinct
            .iter()
            .position(|d| d.total_cmp(v).is_eq())
            .unwrap_or(0) as u32
    }));
}

/// The shipped libraries, the robot's library and the decision, checked, with the host
/// component registered: ready to compile `choose_dock`.
pub fn catalog() -> Result<Catalog, Box<dyn std::error::Error>> {
    let mut texts: Vec<(&str, &str)> = shipped::LIBRARY.to_vec();
    texts.extend([LIBRARY, DECISION]);
    let mut catalog = check_texts(&texts).into_catalog()?;
    catalog.register("minimax_regret", Component::order(MinimaxRegret))?;
    Ok(catalog)
}

/// The docks' cues in the gap's order.
pub fn dock_cues() -> Vec<TableCue> {
    DOCKS
        .iter()
        .map(|(_, v)| TableCue::new(v.to_vec()))
        .collect()
}
