//! The quality of selection (issue #24, item 9): a seeded generator of decisions with open
//! slots, size caps, thresholds and data (ties, skewed cues, few usable cues), and, for each,
//! the relative accuracy against the weighted additive rule (Payne, Bettman and Johnson
//! 1988: 1 = WADD's choice of the size the gap asks for, 0 = a random pick; a rejected run
//! counts 0) of the compiler's pick without data (the static order) and with the decision's
//! data (`Catalog::assemble_measured`), beside the best admissible assembly (the measurement's
//! best, which runs every behaviour class). Effort is the elementary information operations
//! per run (`measure::Effort`: values read, values compared, iterations).
//!
//! The first 200 decisions are the corpus RESULTS.md's "before" row was measured on; decisions
//! 201 to 250 add sizes of two and more with thresholds (`eq 2`, `geq 2`, `leq 3`), which the
//! libraries could not meet before `take_k_best` and `thresholds`.
//!
//! `cargo run --release --example selection_quality [DECISIONS]` (default 250) prints the
//! per-decision rows to stderr and the summary RESULTS.md quotes to stdout.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a measuring harness"
)]

mod corpus;

use corpus::{SEED, case};
use satisfice::compiler::Catalog;
use satisfice::engine::Rng;

/// One row of the summary.
#[derive(Default)]
struct Column {
    accuracy: Vec<f64>,
    effort: Vec<f64>,
}

impl Column {
    fn summary(&self, best: &[f64]) -> String {
        let m = self.accuracy.len() as f64;
        let mean = self.accuracy.iter().sum::<f64>() / m;
        let mut sorted = self.accuracy.clone();
        sorted.sort_by(f64::total_cmp);
        let p5 = sorted[(sorted.len() as f64 * 0.05) as usize];
        let below = self.accuracy.iter().filter(|&&a| a < 0.5).count() as f64 / m;
        let poor = self
            .accuracy
            .iter()
            .zip(best)
            .filter(|(a, b)| **a < 0.5 && **b >= 0.8)
            .count();
        let effort = self.effort.iter().sum::<f64>() / m;
        format!(
            "mean {mean:.3}  p5 {p5:.3}  below 0.5 {:.1}%  below 0.5 where the best reaches 0.8: {poor}  effort {effort:.1}",
            100.0 * below
        )
    }
}

fn main() {
    let decisions: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(250);
    let catalog = Catalog::shipped().unwrap();
    let mut rng = Rng::new(SEED);
    // Per part of the corpus (the first 200, the later ones): static, measured, best.
    let mut parts: [[Column; 3]; 2] = Default::default();
    let mut bests: [Vec<f64>; 2] = Default::default();
    let mut left_out = [0usize; 2];
    let mut time = std::time::Duration::ZERO;
    for i in 0..decisions {
        let later = i >= 200;
        let case = case(&mut rng, later);
        let Ok(program) = catalog.assemble("generated", &case.gap, &case.heuristic) else {
            eprintln!("{i}: no admissible assembly");
            left_out[usize::from(later)] += 1;
            continue;
        };
        let sample = case.sample();
        let start = std::time::Instant::now();
        let (_, measured) = catalog
            .assemble_measured("generated", &case.gap, &case.heuristic, &sample)
            .unwrap();
        time += start.elapsed();
        // Every figure is the measurement's own: each assembly on the data and its resampled
        // copies, one seed per run. The static pick must be the one `assemble` makes.
        let (static_selection, fixed) = measured.static_pick.clone().unwrap();
        let static_program = catalog
            .assemble_selection("generated", &case.gap, static_selection, None)
            .unwrap();
        assert_eq!(
            static_program.program().subprograms[0].states,
            program.program().subprograms[0].states,
            "{i}: the measured static pick is not the static selection"
        );
        let picked = measured.score;
        let best = measured.best.as_ref().map_or(picked, |(_, b)| *b);
        let (fixed, fixed_effort, picked, picked_effort, best) = (
            fixed.accuracy,
            fixed.effort,
            picked.accuracy,
            picked.effort,
            best.accuracy,
        );
        if std::env::var("QDEBUG").is_ok() {
            eprintln!(
                "  cues {:?} size {:?} quality {:?} take {:?} uc {:?} values {:?}",
                case.gap
                    .cues
                    .iter()
                    .map(|c| (c.validity, c.weight))
                    .collect::<Vec<_>>(),
                case.gap.requirements.size,
                case.gap.requirements.quality,
                case.heuristic.take,
                case.heuristic.update_cues,
                case.values
            );
            eprintln!(
                "  picked {:?}",
                measured
                    .selection
                    .slots
                    .iter()
                    .map(|c| catalog.library().describe(&c.choice))
                    .collect::<Vec<_>>()
            );
        }
        eprintln!(
            "{i}: static {fixed:.3} (effort {fixed_effort:.1}), measured {picked:.3} (effort {picked_effort:.1}), best {best:.3}; {} admissible, {} classes",
            measured.admissible, measured.evaluated
        );
        let part = &mut parts[usize::from(later)];
        part[0].accuracy.push(fixed);
        part[0].effort.push(fixed_effort);
        part[1].accuracy.push(picked);
        part[1].effort.push(picked_effort);
        part[2].accuracy.push(best);
        bests[usize::from(later)].push(best);
    }
    let all: [Column; 3] = std::array::from_fn(|c| Column {
        accuracy: parts.iter().flat_map(|p| p[c].accuracy.clone()).collect(),
        effort: parts.iter().flat_map(|p| p[c].effort.clone()).collect(),
    });
    let all_best: Vec<f64> = bests.concat();
    let labelled = [
        ("decisions 1-200", &parts[0], &bests[0], left_out[0]),
        ("decisions 201-", &parts[1], &bests[1], left_out[1]),
        ("all", &all, &all_best, left_out[0] + left_out[1]),
    ];
    for (label, columns, best, out) in labelled {
        if columns[0].accuracy.is_empty() {
            continue;
        }
        println!(
            "{label}: {} decisions ({out} without an admissible assembly)",
            columns[0].accuracy.len()
        );
        println!("  static order:  {}", columns[0].summary(best));
        println!("  with data:     {}", columns[1].summary(best));
        let best_mean = best.iter().sum::<f64>() / best.len() as f64;
        println!("  best admissible, mean {best_mean:.3}");
    }
    println!(
        "selection with data: {:.1} ms per decision on average",
        time.as_secs_f64() * 1000.0 / all_best.len().max(1) as f64
    );
}
