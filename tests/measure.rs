//! Selection with data runs one assembly per behaviour class (`measure::behaviour`): the
//! classes must be sound. For random gaps (with and without size requirements and quality
//! thresholds) and random cue values with ties, every admissible assembly of both shipped
//! libraries is put in its class, and members of classes with more than one are run beside
//! their class's first member with the same seeds: they must accept alike, choose alike and
//! take as many iterations. The check can fail: an assembly compared with one of another
//! class differs on these problems (asserted at the end).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::collections::HashMap;

use satisfice::compiler::Catalog;
use satisfice::compiler::manifest::{
    Alternatives, CueDecl, Gap, Heuristic, QualityRelation, QualityRequirement, Requirements,
    SizeRelation, SizeRequirement,
};
use satisfice::compiler::measure::behaviour;
use satisfice::compiler::model::{Candidate, Choice};
use satisfice::compiler::search::{Flow, Requirement, search};
use satisfice::compiler::select::{Plan, Selection, Why};
use satisfice::engine::{Cue, Machine, Rng, TableCue, ValidProgram};

/// A gap over `n` alternatives and three cues, with a size requirement and maybe a threshold.
fn gap(n: usize, size: Option<(SizeRelation, u32)>, threshold: bool) -> Gap {
    Gap {
        alternatives: Alternatives::List((0..n).map(|i| format!("a{i}")).collect()),
        cues: (0..3)
            .map(|j| CueDecl {
                id: format!("/c{j}"),
                about: None,
                validity: Some(0.9 - 0.1 * j as f64),
                weight: Some(1.0 + j as f64),
                meta: None,
            })
            .collect(),
        requirements: Requirements {
            size: size.map(|(rel, n)| SizeRequirement { rel, n }),
            quality: if threshold {
                vec![QualityRequirement {
                    cue: "/c0".into(),
                    rel: QualityRelation::AtLeast,
                    value: 1.0,
                }]
            } else {
                Vec::new()
            },
        },
    }
}

/// What a run decides: accepted, the choice, the iterations.
fn outcome(program: &ValidProgram, values: &[Vec<f64>], seed: u64) -> (bool, Vec<u32>, u32) {
    let binding = program.bind(program.cue_names()).unwrap();
    let mut cues: Vec<TableCue> = values.iter().cloned().map(TableCue::new).collect();
    let mut dyn_cues: Vec<&mut dyn Cue> = cues.iter_mut().map(|c| c as &mut dyn Cue).collect();
    let mut machine = Machine::new();
    let d = machine.run(program, &binding, &mut dyn_cues, seed);
    (d.accepted, d.choice.to_vec(), d.iterations)
}

fn program(catalog: &Catalog, gap: &Gap, assembly: &[&Choice; 7]) -> ValidProgram {
    let lib = catalog.library();
    let selection = Selection {
        slots: std::array::from_fn(|s| Candidate {
            choice: assembly[s].clone(),
            nested: lib.nested_default(assembly[s].component),
        }),
        why: [Why::Default; 7],
        unmatched: Vec::new(),
    };
    catalog
        .assemble_selection("measured", gap, selection, None)
        .unwrap()
}

#[test]
fn members_of_a_behaviour_class_decide_alike() {
    let catalog = Catalog::shipped().unwrap();
    let lib = catalog.library();
    let open: Heuristic = toml::from_str(
        "update_alternatives = \"?\"\nupdate_cues = \"?\"\nassess = \"all_cues\"\naggregate = \"?\"\norder = \"?\"\ntake = \"?\"\naccept = \"?\"\n",
    )
    .unwrap();
    let mut rng = Rng::new(24);
    let (mut compared, mut merged, mut differ) = (0usize, 0usize, 0usize);
    for (size, threshold) in [
        (None, false),
        (Some((SizeRelation::Eq, 1)), false),
        (Some((SizeRelation::Leq, 2)), true),
        (Some((SizeRelation::Geq, 2)), true),
        (Some((SizeRelation::Eq, 2)), false),
    ] {
        let n = 5;
        let gap = gap(n, size, threshold);
        let requirement = Requirement::of(&gap).unwrap();
        let plan = Plan::new(lib, &gap, &open).unwrap();
        let domains: [Vec<&Choice>; 7] =
            std::array::from_fn(|s| plan.slot(s).iter().map(|c| &c.choice).collect());
        // Every admissible assembly by class; then a few classes' members, spread over all.
        // Classes in the order the search first meets them.
        let mut index = HashMap::new();
        let mut classes: Vec<Vec<[&Choice; 7]>> = Vec::new();
        search(lib, &domains, |a| {
            if requirement.admits(a) {
                let key = behaviour(a, requirement.quality).unwrap();
                let i = *index.entry(key).or_insert_with(|| {
                    classes.push(Vec::new());
                    classes.len() - 1
                });
                classes[i].push(*a);
            }
            Flow::Continue
        });
        let mut last: Option<ValidProgram> = None;
        let spread = classes.len().div_ceil(60).max(1);
        for (key, members) in classes.iter().enumerate().step_by(spread) {
            let first = program(&catalog, &gap, &members[0]);
            // Members spread over the class (the first, and up to three more).
            let step = members.len().div_ceil(3).max(1);
            let others: Vec<ValidProgram> = members
                .iter()
                .skip(1)
                .step_by(step)
                .map(|m| program(&catalog, &gap, m))
                .collect();
            merged += members.len() - 1;
            for problem in 0..6 {
                // Few levels, so ties are common; the threshold on /c0 is met by some.
                let values: Vec<Vec<f64>> = (0..3)
                    .map(|_| (0..n).map(|_| rng.below(3) as f64).collect())
                    .collect();
                let seed = problem;
                let expected = outcome(&first, &values, seed);
                for other in &others {
                    assert_eq!(
                        outcome(other, &values, seed),
                        expected,
                        "{size:?} {threshold}: a member of class {key} decides otherwise on {values:?}"
                    );
                    compared += 1;
                }
                if let Some(previous) = &last
                    && outcome(previous, &values, seed) != expected
                {
                    differ += 1;
                }
            }
            last = Some(first);
        }
    }
    assert!(compared > 1000, "only {compared} comparisons");
    assert!(merged > 500, "only {merged} assemblies merged into classes");
    // Different classes do differ on these problems, so equal decisions are not trivial.
    assert!(differ > 50, "only {differ} differences between classes");
}
