//! The engine's scores against an independent, straightforward implementation of paired
//! comparison and the named heuristics (`docs/semantics.md` §7, written again from the text with
//! nothing shared but the environment), on synthetic and hand-written environments; and the
//! two structural facts §7.1 builds the synthetic environments for: in a non-compensatory environment take-the-best
//! and the linear rule with non-compensatory weights choose alike on every pair, and in a
//! compensatory one Dawes' rule is at least as accurate as take-the-best.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice_compiler::Catalog;
use satisfice_compiler::source::FileId;
use satisfice_engine::{Machine, TableCue};
use satisfice_tournament::fit::{Coding, Fit, pairs};
use satisfice_tournament::named;
use satisfice_tournament::report::Mode;
use satisfice_tournament::synth::{Structure, Synthetic};
use satisfice_tournament::tournament::{gap_of, iteration_bound};
use satisfice_tournament::{CsvColumns, Environment, Options, Tournament};

/// What the reference computes for one heuristic: accuracy (percent) and cues looked up per
/// pair.
#[derive(Debug, PartialEq)]
struct Expected {
    accuracy: f64,
    frugality: f64,
}

/// The reference: fits, pairs and the three deterministic named heuristics, from the text.
fn reference(env: &Environment, median: bool) -> [Expected; 3] {
    let n = env.objects.len();
    let k = env.cues.len();
    // Coding.
    let coded: Vec<Vec<Option<f64>>> = env
        .cues
        .iter()
        .map(|c| {
            if !median {
                return c.values.clone();
            }
            let mut known: Vec<f64> = c.values.iter().flatten().copied().collect();
            known.sort_by(|a, b| a.partial_cmp(b).unwrap());
            let m = if known.is_empty() {
                0.0
            } else if known.len() % 2 == 1 {
                known[known.len() / 2]
            } else {
                (known[known.len() / 2 - 1] + known[known.len() / 2]) / 2.0
            };
            c.values
                .iter()
                .map(|v| v.map(|x| f64::from(u8::from(x > m))))
                .collect()
        })
        .collect();
    // Pairs: a before b, criteria differ.
    let mut list = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            if env.criterion[a] != env.criterion[b] {
                list.push((a, b, env.criterion[a] > env.criterion[b]));
            }
        }
    }
    // Validity and orientation.
    let mut validity = vec![0.5; k];
    let mut sign = vec![1.0; k];
    for j in 0..k {
        let (mut r, mut w) = (0u32, 0u32);
        for &(a, b, a_larger) in &list {
            if let (Some(x), Some(y)) = (coded[j][a], coded[j][b]) {
                if x != y {
                    if (x > y) == a_larger {
                        r += 1;
                    } else {
                        w += 1;
                    }
                }
            }
        }
        if r + w > 0 {
            validity[j] = f64::from(r) / f64::from(r + w);
        }
        if validity[j] < 0.5 {
            validity[j] = 1.0 - validity[j];
            sign[j] = -1.0;
        }
    }
    let value = |j: usize, a: usize, b: usize| match (coded[j][a], coded[j][b]) {
        (Some(x), Some(y)) => (sign[j] * x, sign[j] * y),
        _ => (0.0, 0.0),
    };
    // Take-the-best: most valid first, ties in column order.
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|x, y| validity[*y].partial_cmp(&validity[*x]).unwrap());
    let mut points = [0.0f64; 3];
    let mut looked = [0.0f64; 3];
    for &(a, b, a_larger) in &list {
        let score = |predicted: Option<bool>| match predicted {
            Some(p) if p == a_larger => 1.0,
            Some(_) => 0.0,
            None => 0.5,
        };
        let mut ttb = None;
        let mut used = 0;
        for &j in &order {
            used += 1;
            let (x, y) = value(j, a, b);
            if x != y {
                ttb = Some(x > y);
                break;
            }
        }
        points[0] += score(ttb);
        looked[0] += f64::from(used);
        for (h, weight) in [(1usize, None), (2, Some(&validity))] {
            let (mut sa, mut sb) = (0.0, 0.0);
            for j in 0..k {
                let (x, y) = value(j, a, b);
                let w = weight.map_or(1.0, |v| v[j]);
                sa += w * x;
                sb += w * y;
            }
            points[h] += score((sa != sb).then_some(sa > sb));
            looked[h] += k as f64;
        }
    }
    let p = list.len() as f64;
    std::array::from_fn(|h| Expected {
        accuracy: 100.0 * points[h] / p,
        frugality: looked[h] / p,
    })
}

fn check(env: &Environment, median: bool, tournament: &Tournament) {
    let options = Options {
        coding: if median { Coding::Median } else { Coding::None },
        field: false,
        ..Options::default()
    };
    let report = tournament.run(env, &options, &|_, _| {}).unwrap().report;
    let expected = reference(env, median);
    for (name, e) in ["take_the_best", "dawes", "franklin"].iter().zip(&expected) {
        let got = report.named.iter().find(|n| n.name == *name).unwrap();
        assert_eq!(
            (got.accuracy, got.frugality),
            (e.accuracy, e.frugality),
            "{name} on {} (median coding {median})",
            env.name
        );
    }
}

#[test]
fn named_heuristics_equal_the_reference_on_synthetic_environments() {
    let tournament = Tournament::paper().unwrap();
    let structures = [
        Structure::NonCompensatory,
        Structure::Compensatory,
        Structure::Noisy {
            noise: 0.3,
            binary: true,
        },
        Structure::Noisy {
            noise: 0.1,
            binary: false,
        },
    ];
    for seed in 0..12 {
        for (s, structure) in structures.iter().enumerate() {
            let env = Synthetic {
                objects: 14 + seed as usize,
                cues: 3 + (seed as usize + s) % 5,
                structure: *structure,
                missing: if seed % 3 == 0 { 0.0 } else { 0.15 },
                seed,
            }
            .generate();
            check(&env, false, &tournament);
            check(&env, true, &tournament);
        }
    }
}

#[test]
fn named_heuristics_equal_the_reference_on_a_hand_written_environment() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/tournament/cities.csv"
    ))
    .unwrap();
    let columns = CsvColumns {
        criterion: "population".into(),
        object: Some("city".into()),
        exclude: Vec::new(),
    };
    let (env, warnings) = Environment::from_csv("cities", &text, FileId(0), &columns).unwrap();
    assert!(warnings.is_empty());
    let tournament = Tournament::paper().unwrap();
    check(&env, false, &tournament);
    check(&env, true, &tournament);
    check(&env.shuffled(3), false, &tournament);
    // Facts checked by hand on the file, so that both sides read it right: 10 cities, 44
    // pairs (Hollin and Ilsby tie at 300), and the capital cue, set for Aberg alone, the
    // largest, decides its 9 pairs all right: validity 1, not reversed.
    assert_eq!(env.objects.len(), 10);
    let all: Vec<u32> = (0..10).collect();
    let (list, ties) = pairs(&env.criterion, &all);
    assert_eq!((list.len(), ties), (44, 1));
    let fit = Fit::new(&env, &all, Coding::None);
    assert_eq!(fit.cues[0].name, "capital");
    assert_eq!((fit.cues[0].validity, fit.cues[0].reversed), (1.0, false));
}

/// Runs `heuristic` of the shipped catalog on every pair of `env`'s fit with `weights`, and
/// returns each pair's choice (`None` for a guess).
fn choices(env: &Environment, fit: &Fit, name: &str, weights: Option<&[f64]>) -> Vec<Option<bool>> {
    let catalog = Catalog::shipped().unwrap();
    let definition = named::definitions()
        .unwrap()
        .into_iter()
        .find(|d| d.name == name)
        .unwrap();
    let mut gap = gap_of(fit);
    if let Some(w) = weights {
        for (c, w) in gap.cues.iter_mut().zip(w) {
            c.weight = Some(*w);
        }
    }
    let mut heuristic = definition.heuristic;
    heuristic.max_iterations = Some(iteration_bound(fit.cues.len()));
    let program = catalog.assemble(name, &gap, &heuristic).unwrap();
    let names: Vec<String> = gap.cues.iter().map(|c| c.id.clone()).collect();
    let binding = program.bind(names.iter().map(String::as_str)).unwrap();
    let all: Vec<u32> = (0..env.objects.len() as u32).collect();
    let (list, _) = pairs(&env.criterion, &all);
    let mut machine = Machine::new();
    list.iter()
        .map(|p| {
            let mut cues: Vec<TableCue> = (0..fit.cues.len())
                .map(|j| {
                    let (a, b) = fit.pair_values(j, p);
                    TableCue::new(vec![a, b])
                })
                .collect();
            let mut dyn_cues: Vec<&mut dyn satisfice_engine::Cue> = cues
                .iter_mut()
                .map(|c| c as &mut dyn satisfice_engine::Cue)
                .collect();
            let d = machine.run(&program, &binding, &mut dyn_cues, 0);
            match (d.accepted, d.choice) {
                (true, [only]) => Some(*only == 0),
                _ => None,
            }
        })
        .collect()
}

#[test]
fn in_non_compensatory_environments_take_the_best_and_the_linear_rule_choose_alike() {
    let mut compared = 0;
    for seed in 0..40 {
        let env = Synthetic {
            objects: 20,
            cues: 2 + (seed as usize) % 6,
            structure: Structure::NonCompensatory,
            missing: if seed % 2 == 0 { 0.0 } else { 0.2 },
            seed,
        }
        .generate();
        let all: Vec<u32> = (0..env.objects.len() as u32).collect();
        let fit = Fit::new(&env, &all, Coding::None);
        // Weights 1, 1/2, 1/4, ... in take-the-best's cue order (validity, ties in gap order).
        let mut order: Vec<usize> = (0..fit.cues.len()).collect();
        order.sort_by(|a, b| fit.cues[*b].validity.total_cmp(&fit.cues[*a].validity));
        let mut weights = vec![0.0; fit.cues.len()];
        for (rank, &j) in order.iter().enumerate() {
            weights[j] = 0.5f64.powi(rank as i32);
        }
        let ttb = choices(&env, &fit, "take_the_best", None);
        let linear = choices(&env, &fit, "franklin", Some(&weights));
        assert_eq!(ttb, linear, "seed {seed}");
        compared += ttb.len();
    }
    assert!(compared > 5000, "{compared} pairs compared");
}

#[test]
fn in_compensatory_environments_dawes_is_at_least_as_accurate_as_take_the_best() {
    // With unit weights Dawes' rule sums to the criterion itself, provided the fit orients
    // every cue the right way; a small sample can reverse a cue, so such seeds are skipped
    // (and counted, so that the test cannot pass by skipping everything).
    let tournament = Tournament::paper().unwrap();
    let mut tested = 0;
    for seed in 0..20 {
        let env = Synthetic {
            objects: 40,
            cues: 3 + (seed as usize) % 5,
            structure: Structure::Compensatory,
            missing: 0.0,
            seed,
        }
        .generate();
        let options = Options {
            field: false,
            ..Options::default()
        };
        let report = tournament.run(&env, &options, &|_, _| {}).unwrap().report;
        if report.environment.cues.iter().any(|c| c.direction < 0) {
            continue;
        }
        tested += 1;
        let acc = |name: &str| {
            report
                .named
                .iter()
                .find(|n| n.name == name)
                .unwrap()
                .accuracy
        };
        assert_eq!(acc("dawes"), 100.0, "seed {seed}: the sum is the criterion");
        assert!(
            acc("dawes") >= acc("take_the_best"),
            "seed {seed}: {} < {}",
            acc("dawes"),
            acc("take_the_best")
        );
    }
    assert!(tested >= 15, "only {tested} seeds oriented every cue right");
}

#[test]
fn results_do_not_depend_on_threads_or_on_mode_internals() {
    let env = Synthetic {
        objects: 10,
        cues: 3,
        structure: Structure::Noisy {
            noise: 0.2,
            binary: true,
        },
        missing: 0.1,
        seed: 5,
    }
    .generate();
    let tournament = Tournament::paper().unwrap();
    let run = |jobs| {
        let options = Options {
            jobs: Some(jobs),
            mode: Mode::Cv,
            repeats: 2,
            seed: 4,
            ..Options::default()
        };
        let mut o = tournament.run(&env, &options, &|_, _| {}).unwrap();
        o.report.seconds = 0.0;
        (o.report, o.field)
    };
    assert_eq!(run(1), run(2));
}
