//! Hand-computed cases for the literature library's components (`heuristics/library/
//! literature.toml`): `keep_untaken`, the ordered fetches, Franklin's rule, log-odds weights,
//! TOPSIS and elimination by aspects, one by one and inside runs.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::{cue, names, ready};
use satisfice_engine::components::{self, Scratch};
use satisfice_engine::program::*;
use satisfice_engine::{Cue, Machine, PROGRAM_FORMAT_VERSION, Program, Rng, TableCue};

/// A column-major matrix from rows.
fn cols(rows: &[&[f64]]) -> Vec<f64> {
    let k = rows.first().map_or(0, |r| r.len());
    (0..k)
        .flat_map(|j| rows.iter().map(move |r| r[j]))
        .collect()
}

/// Aggregates rows; Franklin's rule and log-odds take the cues' validities, the others their
/// weights.
fn aggregate(a: Aggregate, rows: &[&[f64]], weights: &[f64], validities: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    let per_column = if matches!(a, Aggregate::Franklin | Aggregate::LogOdds) {
        validities
    } else {
        weights
    };
    let k = components::aggregate(
        a,
        &cols(rows),
        rows.len(),
        per_column,
        &mut out,
        &mut Scratch::default(),
    );
    assert_eq!(k, 1, "{a:?} yields one measure");
    out
}

fn close(a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() < 1e-9, "{a:?} vs {b:?}");
    }
}

// ---- keep_untaken --------------------------------------------------------------------------

#[test]
fn keep_untaken_drops_the_rejected_choice_and_keeps_the_rest() {
    let mut s = Scratch::default();
    let mut c = Vec::new();
    let mut cursor = 0;
    // First iteration: nothing before, so every alternative is fetched.
    components::keep_untaken(usize::MAX, &[], &[], &mut cursor, 4, &mut c, &mut s);
    assert_eq!(c, [0, 1, 2, 3]);
    // Alternative 1 was taken and rejected: the rest stay, in their order.
    let prev = c.clone();
    components::keep_untaken(usize::MAX, &prev, &[1], &mut cursor, 4, &mut c, &mut s);
    assert_eq!(c, [0, 2, 3]);
    let prev = c.clone();
    components::keep_untaken(usize::MAX, &prev, &[0, 3], &mut cursor, 4, &mut c, &mut s);
    assert_eq!(c, [2]);
    let prev = c.clone();
    components::keep_untaken(usize::MAX, &prev, &[2], &mut cursor, 4, &mut c, &mut s);
    assert!(c.is_empty(), "every alternative was rejected: {c:?}");
}

#[test]
fn keep_untaken_refills_up_to_its_capacity_in_gap_order() {
    let mut s = Scratch::default();
    let mut c = Vec::new();
    let mut cursor = 0;
    components::keep_untaken(2, &[], &[], &mut cursor, 5, &mut c, &mut s);
    assert_eq!(c, [0, 1]);
    let prev = c.clone();
    components::keep_untaken(2, &prev, &[0], &mut cursor, 5, &mut c, &mut s);
    assert_eq!(c, [1, 2], "1 kept, 2 fetched");
    let prev = c.clone();
    components::keep_untaken(2, &prev, &[1, 2], &mut cursor, 5, &mut c, &mut s);
    assert_eq!(c, [3, 4]);
    let prev = c.clone();
    components::keep_untaken(2, &prev, &[4], &mut cursor, 5, &mut c, &mut s);
    assert_eq!(c, [3], "nothing left to fetch");
}

// ---- ordered fetches -----------------------------------------------------------------------

#[allow(clippy::too_many_arguments)]
fn fetch(
    order: CueOrder,
    reuse: bool,
    iter_add: usize,
    prev: &[u32],
    used: &mut [bool],
    validities: &[f64],
    memory: &[u32],
    seed: u64,
) -> Vec<u32> {
    let mut out = Vec::new();
    components::fetch_ordered(
        order,
        reuse,
        iter_add,
        prev,
        used,
        validities,
        memory,
        &mut Rng::new(seed),
        &mut out,
        &mut Scratch::default(),
    );
    out
}

#[test]
fn by_validity_takes_the_most_valid_unused_cues_first() {
    let v = [0.6, f64::NAN, 0.9, 0.6];
    let mut used = [false; 4];
    // Most valid first; equal validities in gap order; no validity last.
    let w = fetch(CueOrder::Validity, false, 2, &[], &mut used, &v, &[], 0);
    assert_eq!(w, [2, 0]);
    assert_eq!(used, [true, false, true, false]);
    let w = fetch(CueOrder::Validity, true, 1, &w, &mut used, &v, &[], 0);
    assert_eq!(w, [2, 0, 3], "reuse keeps the previous cues");
    let w = fetch(CueOrder::Validity, false, 5, &w, &mut used, &v, &[], 0);
    assert_eq!(w, [1]);
    let w = fetch(CueOrder::Validity, false, 5, &w, &mut used, &v, &[], 0);
    assert!(w.is_empty());
}

#[test]
fn random_order_is_a_seeded_permutation_of_the_unused_cues() {
    let mut seen = std::collections::BTreeSet::new();
    for seed in 0..64 {
        let mut used = [false, true, false, false];
        let w = fetch(CueOrder::Random, false, 9, &[], &mut used, &[], &[], seed);
        let mut sorted = w.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, [0, 2, 3], "seed {seed}: {w:?}");
        assert_eq!(used, [true; 4]);
        // The same seed gives the same order.
        let mut again = [false, true, false, false];
        assert_eq!(
            fetch(CueOrder::Random, false, 9, &[], &mut again, &[], &[], seed),
            w
        );
        seen.insert(w);
    }
    assert_eq!(
        seen.len(),
        6,
        "every order of three cues turns up: {seen:?}"
    );
    // One at a time: one cue, and it is one not used before.
    let mut used = [true, false, true];
    assert_eq!(
        fetch(CueOrder::Random, false, 1, &[], &mut used, &[], &[], 7),
        [1]
    );
}

#[test]
fn take_the_last_starts_from_the_remembered_order() {
    let mut used = [false; 4];
    // Remembered: cue 2 decided last time, then 0; the rest follow in gap order.
    let w = fetch(CueOrder::Last, false, 1, &[], &mut used, &[], &[2, 0], 0);
    assert_eq!(w, [2]);
    let w = fetch(CueOrder::Last, false, 2, &w, &mut used, &[], &[2, 0], 0);
    assert_eq!(w, [0, 1]);
    // No memory: gap order.
    let mut used = [false; 3];
    assert_eq!(
        fetch(CueOrder::Last, false, 3, &[], &mut used, &[], &[], 0),
        [0, 1, 2]
    );
}

// ---- aggregates ----------------------------------------------------------------------------

#[test]
fn franklin_weights_each_cue_by_its_validity() {
    // Two alternatives, two cues with validities 0.9 and 0.6.
    let e = aggregate(
        Aggregate::Franklin,
        &[&[1.0, 0.0], &[0.0, 1.0], &[1.0, 1.0]],
        &[1.0, 1.0],
        &[0.9, 0.6],
    );
    close(&e, &[0.9, 0.6, 1.5]);
    // A cue without a validity counts as chance (0.5).
    let e = aggregate(
        Aggregate::Franklin,
        &[&[2.0, 1.0]],
        &[1.0, 1.0],
        &[0.9, f64::NAN],
    );
    close(&e, &[2.0 * 0.9 + 0.5]);
}

#[test]
fn log_odds_weights_are_ln_v_over_one_minus_v() {
    let e = aggregate(
        Aggregate::LogOdds,
        &[&[1.0, 0.0], &[0.0, 1.0], &[1.0, 1.0]],
        &[1.0, 1.0],
        &[0.9, 0.6],
    );
    let (a, b) = (9f64.ln(), 1.5f64.ln());
    close(&e, &[a, b, a + b]);
    // Chance validity weighs nothing; below chance the cue counts against.
    let e = aggregate(
        Aggregate::LogOdds,
        &[&[1.0, 1.0]],
        &[1.0, 1.0],
        &[0.5, 0.25],
    );
    close(&e, &[(0.25f64 / 0.75).ln()]);
    // Certainty is clamped to a large finite weight.
    assert!((components::log_odds(1.0) - (999_999.0f64).ln()).abs() < 1e-6);
    assert!(components::log_odds(0.0).is_finite());
}

#[test]
fn topsis_closeness_matches_the_hand_computation() {
    // Columns (1, 2, 3) and (2, 1, 3), both with norm sqrt(14). For the first alternative
    // d+ = sqrt(5/14) and d- = sqrt(1/14), so its closeness is 1 / (1 + sqrt 5); the third
    // is the ideal.
    let e = aggregate(
        Aggregate::Topsis,
        &[&[1.0, 2.0], &[2.0, 1.0], &[3.0, 3.0]],
        &[1.0, 1.0],
        &[],
    );
    let a = 1.0 / (1.0 + 5f64.sqrt());
    close(&e, &[a, a, 1.0]);
    // Weights: only the first cue counts, so closeness is its position between worst and best.
    let e = aggregate(
        Aggregate::Topsis,
        &[&[1.0, 9.0], &[2.0, 0.0], &[3.0, 5.0]],
        &[2.0, 0.0],
        &[],
    );
    close(&e, &[0.0, 0.5, 1.0]);
    // Every alternative alike: no distance to either, closeness 0.
    let e = aggregate(Aggregate::Topsis, &[&[1.0], &[1.0]], &[1.0], &[]);
    close(&e, &[0.0, 0.0]);
}

#[test]
fn topsis_is_finite_and_within_zero_and_one_at_the_edges_of_the_range() {
    let e = aggregate(
        Aggregate::Topsis,
        &[
            &[f64::MAX, -f64::MAX],
            &[-f64::MAX, f64::MAX],
            &[0.0, 5e-324],
        ],
        &[f64::MAX, 1e-300],
        &[],
    );
    assert!(e.iter().all(|v| (0.0..=1.0).contains(v)), "{e:?}");
    assert_eq!(e[0], 1.0, "the first cue's weight dwarfs the second's");
}

// ---- elimination by aspects ----------------------------------------------------------------

fn eba(rows: &[&[f64]], weights: &[f64], seed: u64) -> Vec<u32> {
    let m = cols(rows);
    let mut out = Vec::new();
    components::eliminate_by_aspects(&m, rows.len(), weights, &mut Rng::new(seed), &mut out);
    out
}

#[test]
fn eliminate_by_aspects_drops_the_alternatives_lacking_the_drawn_aspect() {
    // Aspect 1 alone has weight: alternatives 1 and 2 lack it.
    let rows: &[&[f64]] = &[&[1.0, 1.0], &[1.0, 0.0], &[0.0, -1.0]];
    for seed in 0..16 {
        assert_eq!(eba(rows, &[0.0, 1.0], seed), [0]);
    }
    // Aspect 0 is drawn three times in four: it keeps alternatives 0 and 1.
    let draws = 4000;
    let zero = (0..draws)
        .filter(|&seed| eba(rows, &[3.0, 1.0], seed) == [0, 1])
        .count();
    let share = zero as f64 / draws as f64;
    assert!((share - 0.75).abs() < 0.03, "aspect 0 drawn {share}");
    // The other draw keeps only alternative 0.
    assert!((0..64).all(|seed| matches!(eba(rows, &[3.0, 1.0], seed).as_slice(), [0, 1] | [0])));
}

#[test]
fn eliminate_by_aspects_only_draws_aspects_that_discriminate() {
    // Aspect 0 is shared by all and aspect 1 by none; only aspect 2 tells them apart, and
    // it is drawn though its weight is 0 (uniformly among the discriminating when no weight is
    // positive).
    let rows: &[&[f64]] = &[&[1.0, 0.0, 0.0], &[1.0, 0.0, 2.0], &[1.0, 0.0, 0.0]];
    for seed in 0..16 {
        assert_eq!(eba(rows, &[5.0, 5.0, 0.0], seed), [1]);
    }
    // No aspect discriminates: everything is taken.
    let rows: &[&[f64]] = &[&[1.0, 0.0], &[1.0, 0.0]];
    assert_eq!(eba(rows, &[1.0, 1.0], 3), [0, 1]);
}

// ---- inside runs ---------------------------------------------------------------------------

fn program(cues: Vec<CueSpec>, quality: Vec<QualityBound>, steps: [Step; 7]) -> Program {
    Program {
        format_version: PROGRAM_FORMAT_VERSION,
        entry: SubProgramId(0),
        max_depth: 0,
        components: vec![],
        subprograms: vec![SubProgram {
            name: "pick".into(),
            gap: GapSpec {
                alternatives: AlternativesSpec::Named(names("station", 4)),
                cues,
                quality,
            },
            states: SubProgram::loop_of(steps),
            start: StateId(0),
            max_iterations: 10,
        }],
    }
}

#[test]
fn keep_untaken_with_satisficing_accepts_the_best_alternative_that_meets_the_threshold() {
    let steps = [
        Step::UpdateAlternatives(UpdateAlternatives::KeepUntaken {
            capacity: Limit::Unlimited,
        }),
        Step::UpdateCues(UpdateCues::Fetch {
            reuse: true,
            iter_add: Limit::Unlimited,
        }),
        Step::Assess(Assess::AllCues),
        Step::Aggregate(Aggregate::Sum {
            weighted: false,
            normalize: false,
        }),
        Step::Order(Order::Lexicographic),
        Step::Take(Take::TakeBest {
            n: TakeCount::One,
            random_ties: false,
        }),
        Step::Accept(Accept::Satisficing),
    ];
    let quality = vec![QualityBound {
        cue: 1,
        rel: QualityRel::AtLeast,
        value: 3.0,
    }];
    let (program, binding) = ready(program(
        vec![cue("/nearness", None), cue("/charge_rate", None)],
        quality,
        steps,
    ));
    // Sums 10, 6, 7.5, 5: station 1 ranks first but charges at 1; station 3 (7.5) is next
    // and charges at 3.5.
    let mut nearness = TableCue::new(vec![9.0, 2.0, 4.0, 1.0]);
    let mut rate = TableCue::new(vec![1.0, 4.0, 3.5, 4.0]);
    let mut cues: [&mut dyn Cue; 2] = [&mut nearness, &mut rate];
    let decision = Machine::new().run(&program, &binding, &mut cues, 1).owned();
    assert!(decision.accepted, "{decision:?}");
    assert_eq!(decision.choice, [2]);
    assert_eq!(decision.iterations, 2);
}

#[test]
fn take_the_last_remembers_the_deciding_cue_until_forgotten() {
    let steps = [
        Step::UpdateAlternatives(UpdateAlternatives::Keep {
            policy: KeepPolicy::All,
            capacity: Limit::Unlimited,
        }),
        Step::UpdateCues(UpdateCues::FetchOrdered {
            order: CueOrder::Last,
            reuse: false,
            iter_add: Limit::AtMost(1),
        }),
        Step::Assess(Assess::AllCues),
        Step::Aggregate(Aggregate::Identity),
        Step::Order(Order::Lexicographic),
        Step::Take(Take::TakeBest {
            n: TakeCount::AllTied,
            random_ties: false,
        }),
        Step::Accept(Accept::Size {
            rel: SizeRel::Eq,
            n: 1,
        }),
    ];
    let (program, binding) = ready(program(
        vec![cue("/a", None), cue("/b", None), cue("/c", None)],
        vec![],
        steps,
    ));
    // Cues a and b tie every station; c tells them apart.
    let mut a = TableCue::new(vec![1.0; 4]);
    let mut b = TableCue::new(vec![0.0; 4]);
    let mut c = TableCue::new(vec![0.0, 2.0, 1.0, 0.0]);
    let mut machine = Machine::new();
    let mut run = |machine: &mut Machine| {
        let mut cues: [&mut dyn Cue; 3] = [&mut a, &mut b, &mut c];
        machine.run(&program, &binding, &mut cues, 0).owned()
    };
    let first = run(&mut machine);
    assert_eq!(
        (first.choice.as_slice(), first.iterations),
        (&[1u32][..], 3)
    );
    // Cue c decided, so the next decision asks it first.
    let second = run(&mut machine);
    assert_eq!(
        (second.choice.as_slice(), second.iterations),
        (&[1u32][..], 1)
    );
    machine.forget();
    let third = run(&mut machine);
    assert_eq!(third.iterations, 3, "forgotten: gap order again");
}

#[test]
fn franklin_in_a_run_reads_the_gaps_validities() {
    let steps = [
        Step::UpdateAlternatives(UpdateAlternatives::Keep {
            policy: KeepPolicy::None,
            capacity: Limit::Unlimited,
        }),
        Step::UpdateCues(UpdateCues::Fetch {
            reuse: false,
            iter_add: Limit::Unlimited,
        }),
        Step::Assess(Assess::AllCues),
        Step::Aggregate(Aggregate::Franklin),
        Step::Order(Order::Lexicographic),
        Step::Take(Take::TakeBest {
            n: TakeCount::One,
            random_ties: false,
        }),
        Step::Accept(Accept::Always),
    ];
    let (program, binding) = ready(program(
        vec![cue("/strong", Some(0.9)), cue("/weak", Some(0.55))],
        vec![],
        steps,
    ));
    // Unweighted, station 2 (1.5 on the weak cue) beats station 1 (1 on the strong one);
    // Franklin's rule gives 0.9 against 0.825.
    let mut strong = TableCue::new(vec![1.0, 0.0, 0.0, 0.0]);
    let mut weak = TableCue::new(vec![0.0, 1.5, 0.0, 0.0]);
    let mut cues: [&mut dyn Cue; 2] = [&mut strong, &mut weak];
    let decision = Machine::new().run(&program, &binding, &mut cues, 0).owned();
    assert_eq!(decision.choice, [0]);
}
