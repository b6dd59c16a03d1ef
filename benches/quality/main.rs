//! The quality of selection (issue #24, item 9): a seeded generator of decisions with open
//! slots, size caps, thresholds and data (ties, skewed cues, few usable cues), and, for each,
//! the relative accuracy of the compiler's pick against the weighted additive rule (Payne,
//! Bettman and Johnson 1988: 1 = WADD's choice, 0 = a random pick; a rejected run counts 0)
//! beside the best of a sample of the decision's admissible assemblies. Effort is the cue
//! values read per run (elementary information operations of reading).
//!
//! `cargo run --release --example selection_quality [DECISIONS] [SAMPLE]` (defaults 200 and
//! 200) prints the per-decision rows to stderr and the summary RESULTS.md quotes to stdout.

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
use satisfice::compiler::model::Candidate;
use satisfice::compiler::quality::{relative_accuracy, wadd_scores};
use satisfice::compiler::search::{Flow, Requirement, search};
use satisfice::compiler::select::{Selection, Why};
use satisfice::engine::{Cue, Event, Machine, Observer, Options, Rng, TableCue, ValidProgram};

/// One generated decision: its gap, heuristic and cue values (per cue, per alternative).
struct Case {
    gap: Gap,
    heuristic: Heuristic,
    values: Vec<Vec<f64>>,
}

/// A decision drawn from `rng`.
fn case(rng: &mut Rng) -> Case {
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
    let size = match rng.below(5) {
        0 => None,
        1 => Some((SizeRelation::Eq, 1)),
        2 => Some((SizeRelation::Leq, 2 + rng.below(3) as u32)),
        3 => Some((SizeRelation::Leq, 1)),
        _ => Some((SizeRelation::Geq, 1)),
    };
    let quality = (rng.below(4) == 0).then(|| QualityRequirement {
        cue: "/c1".into(),
        rel: QualityRelation::AtLeast,
        value: {
            let mut sorted = values[0].clone();
            sorted.sort_by(f64::total_cmp);
            sorted[n / 2]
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
    if rng.below(4) == 0 {
        heuristic.take = SlotChoice::Name("eliminate_by_aspects".into());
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

/// Counts the cue values the entry decision's assessments read.
#[derive(Default)]
struct Reads(u64);

impl Observer for Reads {
    fn event(&mut self, event: Event<'_>) {
        if let Event::Assessed {
            depth: 0, matrix, ..
        } = event
        {
            self.0 += matrix.len() as u64;
        }
    }
}

/// WADD's score per alternative, with the gap's cue weights.
fn wadd(case: &Case) -> Vec<f64> {
    let weights: Vec<f64> = case
        .gap
        .cues
        .iter()
        .map(|c| c.weight.unwrap_or(1.0))
        .collect();
    wadd_scores(&case.values, &weights)
}

/// Mean relative accuracy and values read of `program` on the case over `seeds` seeds.
fn score(program: &ValidProgram, case: &Case, wadd: &[f64], seeds: u64) -> (f64, f64) {
    let binding = program.bind(program.cue_names()).unwrap();
    let mut machine = Machine::new();
    let (mut total, mut reads) = (0.0, 0u64);
    for seed in 0..seeds {
        let mut cues: Vec<TableCue> = case.values.iter().cloned().map(TableCue::new).collect();
        let mut dyn_cues: Vec<&mut dyn Cue> = cues.iter_mut().map(|c| c as &mut dyn Cue).collect();
        let mut r = Reads::default();
        let d = machine.run_with(
            program,
            &binding,
            Options::seed(seed),
            &mut dyn_cues,
            &mut r,
        );
        reads += r.0;
        // A rejected run chooses nothing, which scores 0.
        let choice: Vec<usize> = if d.accepted {
            d.choice.iter().map(|&a| a as usize).collect()
        } else {
            Vec::new()
        };
        total += relative_accuracy(wadd, &choice);
    }
    (total / seeds as f64, reads as f64 / seeds as f64)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let decisions: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(200);
    let sample: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(200);
    let catalog = Catalog::shipped().unwrap();
    let lib = catalog.library();
    let mut rng = Rng::new(0x5E1E_C710_2024);
    let mut picks = Vec::new();
    let mut poor_where_good = 0;
    let mut efforts = Vec::new();
    let mut bests = Vec::new();
    for i in 0..decisions {
        let case = case(&mut rng);
        let w = wadd(&case);
        let Ok(program) = catalog.assemble("generated", &case.gap, &case.heuristic) else {
            eprintln!("{i}: no admissible assembly");
            continue;
        };
        let (accuracy, effort) = score(&program, &case, &w, 5);
        // A sample of the admissible assemblies under the decision's pins, evenly spaced.
        let requirement = Requirement::of(&case.gap).unwrap();
        let plan = satisfice::compiler::select::Plan::new(lib, &case.gap, &case.heuristic).unwrap();
        let domains: [Vec<&satisfice::compiler::model::Choice>; 7] =
            std::array::from_fn(|s| plan.slot(s).iter().map(|c| &c.choice).collect());
        let mut admissible = Vec::new();
        search(lib, &domains, |a| {
            if requirement.admits(a) {
                admissible.push(a.map(Clone::clone));
            }
            Flow::Continue
        });
        let step = admissible.len().div_ceil(sample).max(1);
        let mut best = accuracy;
        for a in admissible.iter().step_by(step) {
            let selection = Selection {
                slots: std::array::from_fn(|s| Candidate {
                    choice: a[s].clone(),
                    nested: lib.nested_default(a[s].component),
                }),
                why: [Why::Default; 7],
                unmatched: Vec::new(),
            };
            if let Ok(p) = catalog.assemble_selection("sample", &case.gap, selection, None) {
                best = best.max(score(&p, &case, &w, 3).0);
            }
        }
        eprintln!(
            "{i}: pick {accuracy:.3} (reads {effort:.1}), best of {} sampled {best:.3}",
            admissible.len().div_ceil(step)
        );
        if accuracy < 0.5 && best >= 0.8 {
            poor_where_good += 1;
        }
        picks.push(accuracy);
        efforts.push(effort);
        bests.push(best);
    }
    let m = picks.len() as f64;
    let mean = picks.iter().sum::<f64>() / m;
    let mut sorted = picks.clone();
    sorted.sort_by(f64::total_cmp);
    let p5 = sorted[(sorted.len() as f64 * 0.05) as usize];
    let below = picks.iter().filter(|&&a| a < 0.5).count() as f64 / m;
    let best_mean = bests.iter().sum::<f64>() / m;
    let effort = efforts.iter().sum::<f64>() / m;
    println!(
        "decisions {}  mean {mean:.3}  p5 {p5:.3}  below 0.5 {:.1}%  below 0.5 where a sampled admissible reaches 0.8: {poor_where_good}  best sampled mean {best_mean:.3}  values read {effort:.1}",
        picks.len(),
        100.0 * below
    );
}
