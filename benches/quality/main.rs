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

use satisfice::compiler::Catalog;
use satisfice::compiler::manifest::{
    Alternatives, CueDecl, Gap, Heuristic, QualityRelation, QualityRequirement, Requirements,
    SizeRelation, SizeRequirement, SlotChoice,
};
use satisfice::compiler::measure::Sample;
use satisfice::engine::Rng;

/// One generated decision: its gap, heuristic and cue values (per cue, per alternative).
struct Case {
    gap: Gap,
    heuristic: Heuristic,
    values: Vec<Vec<f64>>,
}

/// A decision drawn from `rng`; `later` draws the decisions after the first 200, with
/// sizes of two and more and a threshold.
fn case(rng: &mut Rng, later: bool) -> Case {
    let n = 4 + rng.below(9) as usize;
    let k = 2 + rng.below(4) as usize;
    let mut values = Vec::new();
    for j in 0..k {
        let column: Vec<f64> = match rng.below(4) {
            // Few levels: many ties.
            0 => (0..n).map(|_| rng.below(3) as f64).collect(),
            // Skewed: most small, a few large.
            1 => (0..n)
                .map(|_| (rng.next_f64() * 3.0).exp().floor())
                .collect(),
            // Hardly usable: constant but for one alternative.
            2 if j > 0 => {
                let odd = rng.below(n as u64) as usize;
                (0..n).map(|i| f64::from(u8::from(i == odd))).collect()
            }
            _ => (0..n).map(|_| (rng.next_f64() * 10.0).round()).collect(),
        };
        values.push(column);
    }
    let size = if later {
        match rng.below(3) {
            0 => Some((SizeRelation::Eq, 2)),
            1 => Some((SizeRelation::Geq, 2)),
            _ => Some((SizeRelation::Leq, 3)),
        }
    } else {
        match rng.below(5) {
            0 => None,
            1 => Some((SizeRelation::Eq, 1)),
            2 => Some((SizeRelation::Leq, 2 + rng.below(3) as u32)),
            3 => Some((SizeRelation::Leq, 1)),
            _ => Some((SizeRelation::Geq, 1)),
        }
    };
    // A threshold at the median of the first cue (at its lower third for the later
    // decisions, so that two or more alternatives meet it).
    let quality = (later || rng.below(4) == 0).then(|| QualityRequirement {
        cue: "/c1".into(),
        rel: QualityRelation::AtLeast,
        value: {
            let mut sorted = values[0].clone();
            sorted.sort_by(f64::total_cmp);
            sorted[if later { n / 3 } else { n / 2 }]
        },
    });
    let gap = Gap {
        alternatives: Alternatives::List((0..n).map(|i| format!("a{i}")).collect()),
        cues: (0..k)
            .map(|j| CueDecl {
                id: format!("/c{}", j + 1),
                about: None,
                validity: Some(0.55 + 0.4 * rng.next_f64()),
                weight: Some(0.1 + rng.next_f64()),
                meta: None,
            })
            .collect(),
        requirements: Requirements {
            size: size.map(|(rel, n)| SizeRequirement { rel, n }),
            quality: quality.into_iter().collect(),
        },
    };
    let mut heuristic: Heuristic = toml::from_str(
        "update_alternatives = \"?\"\nupdate_cues = \"?\"\nassess = \"all_cues\"\naggregate = \"?\"\norder = \"?\"\ntake = \"?\"\naccept = \"?\"\n",
    )
    .unwrap();
    let mut gap = gap;
    if rng.below(4) == 0 {
        // Elimination by aspects reads aspects, which an alternative has or lacks: each cue
        // becomes 1 above its median and 0 else, and a threshold asks for the aspect.
        heuristic.take = SlotChoice::Name("eliminate_by_aspects".into());
        for column in &mut values {
            let mut sorted = column.clone();
            sorted.sort_by(f64::total_cmp);
            let median = sorted[sorted.len() / 2];
            for v in column.iter_mut() {
                *v = f64::from(u8::from(*v > median));
            }
        }
        for q in &mut gap.requirements.quality {
            q.value = 1.0;
        }
    }
    if rng.below(5) == 0 {
        heuristic.update_cues = SlotChoice::Name("by_validity".into());
    }
    Case {
        gap,
        heuristic,
        values,
    }
}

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
    let mut rng = Rng::new(0x5E1E_C710_2024);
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
        let names: Vec<String> = case.gap.cues.iter().map(|c| c.id.clone()).collect();
        let pairs: Vec<(&str, &[f64])> = names
            .iter()
            .zip(&case.values)
            .map(|(n, v)| (n.as_str(), v.as_slice()))
            .collect();
        let sample = Sample::new(&case.gap, &pairs).unwrap();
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
