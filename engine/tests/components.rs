//! Hand-computed cases for every component and domain value of the paper library.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice_engine::Rng;
use satisfice_engine::components::{self, Scratch};
use satisfice_engine::program::*;

/// A column-major matrix from rows.
fn cols(rows: &[&[f64]]) -> Vec<f64> {
    let k = rows.first().map_or(0, |r| r.len());
    (0..k)
        .flat_map(|j| rows.iter().map(move |r| r[j]))
        .collect()
}

fn order(o: Order, rows: &[&[f64]]) -> Vec<u32> {
    let e = cols(rows);
    let k = rows.first().map_or(0, |r| r.len());
    let mut out = Vec::new();
    components::order(o, &e, rows.len(), k, &mut out, &mut Scratch::default());
    out
}

fn take(t: Take, ranks: &[u32], seed: u64) -> Vec<u32> {
    let mut out = Vec::new();
    components::take(
        t,
        ranks,
        &mut Rng::new(seed),
        &mut out,
        &mut Scratch::default(),
    );
    out
}

fn aggregate(a: Aggregate, rows: &[&[f64]], weights: &[f64]) -> (Vec<f64>, usize) {
    let m = cols(rows);
    let mut out = Vec::new();
    let k = components::aggregate(
        a,
        &m,
        rows.len(),
        weights,
        &mut out,
        &mut Scratch::default(),
    );
    (out, k)
}

// ---- keep ------------------------------------------------------------------------------------

#[test]
fn keep_all_fetches_everything_once_then_keeps_it() {
    let mut cursor = 0;
    let mut c = Vec::new();
    components::keep(
        KeepPolicy::All,
        usize::MAX,
        &[],
        &[],
        &mut cursor,
        4,
        &mut c,
    );
    assert_eq!(c, [0, 1, 2, 3]);
    let prev = c.clone();
    components::keep(
        KeepPolicy::All,
        usize::MAX,
        &prev,
        &[1],
        &mut cursor,
        4,
        &mut c,
    );
    assert_eq!(c, [0, 1, 2, 3]);
}

#[test]
fn keep_taken_keeps_the_previous_choice() {
    let mut cursor = 4;
    let mut c = Vec::new();
    components::keep(
        KeepPolicy::Taken,
        usize::MAX,
        &[0, 1, 2, 3],
        &[1, 2],
        &mut cursor,
        4,
        &mut c,
    );
    assert_eq!(c, [1, 2]);
}

#[test]
fn keep_none_is_empty_once_everything_was_fetched() {
    let mut cursor = 0;
    let mut c = Vec::new();
    components::keep(
        KeepPolicy::None,
        usize::MAX,
        &[],
        &[],
        &mut cursor,
        3,
        &mut c,
    );
    assert_eq!(c, [0, 1, 2]);
    components::keep(
        KeepPolicy::None,
        usize::MAX,
        &[0, 1, 2],
        &[0],
        &mut cursor,
        3,
        &mut c,
    );
    assert!(c.is_empty());
}

#[test]
fn keep_with_capacity_refills_in_gap_order() {
    let mut cursor = 0;
    let mut c = Vec::new();
    components::keep(KeepPolicy::None, 2, &[], &[], &mut cursor, 5, &mut c);
    assert_eq!(c, [0, 1]);
    components::keep(KeepPolicy::None, 2, &[0, 1], &[], &mut cursor, 5, &mut c);
    assert_eq!(c, [2, 3]);
    // Taken part first, then new ones up to the capacity.
    components::keep(KeepPolicy::Taken, 2, &[2, 3], &[3], &mut cursor, 5, &mut c);
    assert_eq!(c, [3, 4]);
    // A kept part larger than the capacity is cut to it.
    components::keep(KeepPolicy::All, 1, &[3, 4], &[], &mut cursor, 5, &mut c);
    assert_eq!(c, [3]);
}

// ---- fetch -----------------------------------------------------------------------------------

#[test]
fn fetch_one_cue_per_iteration_without_reuse() {
    let mut used = vec![false; 3];
    let mut w = Vec::new();
    let mut seen = Vec::new();
    for _ in 0..4 {
        let prev = w.clone();
        components::fetch(false, 1, &prev, &mut used, &mut w);
        seen.push(w.clone());
    }
    assert_eq!(seen, [vec![0], vec![1], vec![2], vec![]]);
}

#[test]
fn fetch_with_reuse_accumulates_and_unlimited_takes_all() {
    let mut used = vec![false; 3];
    let mut w = Vec::new();
    components::fetch(true, 1, &[], &mut used, &mut w);
    assert_eq!(w, [0]);
    let prev = w.clone();
    components::fetch(true, 1, &prev, &mut used, &mut w);
    assert_eq!(w, [0, 1]);
    let mut used = vec![false; 3];
    components::fetch(true, usize::MAX, &[], &mut used, &mut w);
    assert_eq!(w, [0, 1, 2]);
    let prev = w.clone();
    components::fetch(true, usize::MAX, &prev, &mut used, &mut w);
    assert_eq!(w, [0, 1, 2], "reuse keeps the set when nothing is new");
}

// ---- aggregate -------------------------------------------------------------------------------

#[test]
fn identity_copies_the_matrix() {
    let (e, k) = aggregate(
        Aggregate::Identity,
        &[&[1.0, -2.0], &[0.0, 3.0]],
        &[1.0, 1.0],
    );
    assert_eq!(k, 2);
    assert_eq!(e, cols(&[&[1.0, -2.0], &[0.0, 3.0]]));
}

#[test]
fn boolean_and_or_treat_any_non_zero_as_true() {
    let rows: &[&[f64]] = &[&[1.0, -0.5], &[0.0, 2.0], &[0.0, 0.0]];
    assert_eq!(
        aggregate(Aggregate::Boolean(BoolOp::And), rows, &[]).0,
        [1.0, 0.0, 0.0]
    );
    assert_eq!(
        aggregate(Aggregate::Boolean(BoolOp::Or), rows, &[]).0,
        [1.0, 1.0, 0.0]
    );
}

#[test]
fn signed_tallying_and_dawes_count_zero_as_not_positive() {
    let rows: &[&[f64]] = &[&[1.0, 0.0, -1.0], &[2.0, 3.0, 0.5], &[0.0, 0.0, 0.0]];
    let (t, k) = aggregate(Aggregate::Signed(SignedPolicy::Tallying), rows, &[]);
    assert_eq!((t, k), (vec![1.0, 3.0, 0.0], 1));
    let (d, _) = aggregate(Aggregate::Signed(SignedPolicy::Dawes), rows, &[]);
    assert_eq!(d, [-1.0, 3.0, -3.0]);
}

#[test]
fn sum_weighted_and_normalized() {
    let rows: &[&[f64]] = &[&[1.0, 10.0], &[3.0, 10.0], &[2.0, 10.0]];
    let plain = Aggregate::Sum {
        weighted: false,
        normalize: false,
    };
    assert_eq!(aggregate(plain, rows, &[2.0, 0.5]).0, [11.0, 13.0, 12.0]);
    let weighted = Aggregate::Sum {
        weighted: true,
        normalize: false,
    };
    assert_eq!(aggregate(weighted, rows, &[2.0, 0.5]).0, [7.0, 11.0, 9.0]);
    // Normalised: the first column becomes 0, 1, 0.5; the constant second column becomes 0.
    let norm = Aggregate::Sum {
        weighted: false,
        normalize: true,
    };
    assert_eq!(aggregate(norm, rows, &[1.0, 1.0]).0, [0.0, 1.0, 0.5]);
    let both = Aggregate::Sum {
        weighted: true,
        normalize: true,
    };
    assert_eq!(aggregate(both, rows, &[4.0, 1.0]).0, [0.0, 4.0, 2.0]);
}

#[test]
fn aggregates_of_one_alternative() {
    let rows: &[&[f64]] = &[&[-3.0, 0.0]];
    assert_eq!(
        aggregate(Aggregate::Signed(SignedPolicy::Dawes), rows, &[]).0,
        [-2.0]
    );
    let norm = Aggregate::Sum {
        weighted: false,
        normalize: true,
    };
    assert_eq!(aggregate(norm, rows, &[1.0, 1.0]).0, [0.0]);
}

#[test]
fn normalised_sums_of_values_whose_range_overflows_stay_in_the_unit_interval() {
    // The column's range (2 * f64::MAX) is not a finite number; the normalised values are.
    let rows: &[&[f64]] = &[&[-f64::MAX], &[0.0], &[f64::MAX]];
    let norm = Aggregate::Sum {
        weighted: false,
        normalize: true,
    };
    assert_eq!(aggregate(norm, rows, &[1.0]).0, [0.0, 0.5, 1.0]);
}

#[test]
fn sums_beyond_the_finite_range_saturate_instead_of_overflowing() {
    let plain = Aggregate::Sum {
        weighted: false,
        normalize: false,
    };
    // Row 0 overflows on the way but its true sum is f64::MAX; row 1 really is beyond the
    // range and saturates; row 2 overflows downwards.
    let rows: &[&[f64]] = &[
        &[f64::MAX, f64::MAX, -f64::MAX],
        &[f64::MAX, f64::MAX, 0.0],
        &[-f64::MAX, -f64::MAX, 1.0],
    ];
    assert_eq!(
        aggregate(plain, rows, &[1.0; 3]).0,
        [f64::MAX, f64::MAX, -f64::MAX]
    );
    // Weights that push a product past the range saturate as well.
    let weighted = Aggregate::Sum {
        weighted: true,
        normalize: false,
    };
    let rows: &[&[f64]] = &[&[1e300], &[-1e300], &[1.0]];
    assert_eq!(
        aggregate(weighted, rows, &[1e10]).0,
        [f64::MAX, -f64::MAX, 1e10]
    );
}

// ---- order -----------------------------------------------------------------------------------

#[test]
fn dense_ranks_count_distinct_better_scores() {
    let mut idx = Vec::new();
    let mut out = Vec::new();
    components::dense_ranks(&[3.0, 1.0, 3.0, 2.0, -1.0], &mut idx, &mut out);
    assert_eq!(out, [0, 2, 0, 1, 3]);
    // Zero and negative zero are the same score.
    components::dense_ranks(&[0.0, -0.0, 1.0], &mut idx, &mut out);
    assert_eq!(out, [1, 1, 0]);
}

#[test]
fn copeland_scores_pairwise_majorities() {
    // a beats b 2-1, c beats a 2-1, c beats b 2-1: c = +2, a = 0, b = -2.
    let rows: &[&[f64]] = &[&[3.0, 3.0, 1.0], &[2.0, 1.0, 2.0], &[1.0, 4.0, 3.0]];
    let ranks = order(Order::Condorcet(CondorcetPolicy::Copeland), rows);
    assert_eq!(ranks, [1, 2, 0]);
    // A cycle a > b > c > a: every Copeland score is 0, all tied.
    let cycle: &[&[f64]] = &[&[3.0, 1.0, 2.0], &[2.0, 3.0, 1.0], &[1.0, 2.0, 3.0]];
    assert_eq!(
        order(Order::Condorcet(CondorcetPolicy::Copeland), cycle),
        [0, 0, 0]
    );
    // One column: plain ranking, with ties.
    let ranks = order(
        Order::Condorcet(CondorcetPolicy::Copeland),
        &[&[0.0], &[-2.0], &[2.0], &[2.0]],
    );
    assert_eq!(ranks, [1, 2, 0, 0]);
}

#[test]
fn sequential_majority_and_confirming_dimensions_keep_a_running_winner() {
    let rows: &[&[f64]] = &[&[1.0], &[3.0], &[2.0], &[3.0]];
    // The first 3 replaces 1; 2 and the second 3 do not beat it.
    for policy in [
        CondorcetPolicy::SequentialMajority,
        CondorcetPolicy::ConfirmingDimensions,
    ] {
        assert_eq!(order(Order::Condorcet(policy), rows), [1, 0, 1, 1]);
    }
    // Cycle a > b > c > a: b does not beat a, then c does, so the running winner is c.
    let cycle: &[&[f64]] = &[&[3.0, 1.0, 2.0], &[2.0, 3.0, 1.0], &[1.0, 2.0, 3.0]];
    assert_eq!(
        order(Order::Condorcet(CondorcetPolicy::SequentialMajority), cycle),
        [1, 1, 0]
    );
    assert_eq!(
        order(Order::Condorcet(CondorcetPolicy::Copeland), &[&[5.0]]),
        [0]
    );
}

#[test]
fn lexicographic_breaks_ties_with_later_columns() {
    let rows: &[&[f64]] = &[
        &[1.0, 0.0],
        &[2.0, -1.0],
        &[1.0, 5.0],
        &[2.0, -1.0],
        &[0.0, 9.0],
    ];
    assert_eq!(order(Order::Lexicographic, rows), [2, 0, 1, 0, 3]);
}

#[test]
fn dominating_majority_rule_counts_column_maxima() {
    let rows: &[&[f64]] = &[&[3.0, 1.0, 0.0], &[3.0, 2.0, 0.0], &[1.0, 2.0, -1.0]];
    let loose = Order::Dominating {
        strict: false,
        policy: DominatingPolicy::MajorityRule,
    };
    // Maxima: column 0 {a, b}, column 1 {b, c}, column 2 {a, b}: a = 2, b = 3, c = 1.
    assert_eq!(order(loose, rows), [1, 0, 2]);
    // Strict: only columns with a single maximum count, and none has one: all tied.
    let strict = Order::Dominating {
        strict: true,
        policy: DominatingPolicy::MajorityRule,
    };
    assert_eq!(order(strict, rows), [0, 0, 0]);
    let rows: &[&[f64]] = &[&[3.0, 1.0], &[2.0, 2.0], &[1.0, 2.0]];
    assert_eq!(order(strict, rows), [0, 1, 1]);
}

#[test]
fn pareto_fronts_peel_non_dominated_layers() {
    let rows: &[&[f64]] = &[
        &[1.0, 1.0],
        &[2.0, 2.0],
        &[2.0, 0.0],
        &[0.0, 2.0],
        &[1.0, 1.0],
    ];
    let loose = Order::Dominating {
        strict: false,
        policy: DominatingPolicy::ParetoFronts,
    };
    assert_eq!(order(loose, rows), [1, 0, 1, 1, 1]);
    let strict = Order::Dominating {
        strict: true,
        policy: DominatingPolicy::ParetoFronts,
    };
    assert_eq!(order(strict, rows), [1, 0, 0, 0, 1]);
    // A chain gives one front per point; a constant column gives one front.
    assert_eq!(order(loose, &[&[1.0], &[3.0], &[2.0]]), [2, 0, 1]);
    assert_eq!(order(loose, &[&[-1.0], &[-1.0]]), [0, 0]);
}

#[test]
fn signed_zeros_tie_in_every_order() {
    // Minus a zero distance is -0.0: it equals 0.0, so it must tie with it everywhere.
    let orders = [
        Order::Condorcet(CondorcetPolicy::Copeland),
        Order::Condorcet(CondorcetPolicy::SequentialMajority),
        Order::Condorcet(CondorcetPolicy::ConfirmingDimensions),
        Order::Lexicographic,
        Order::Dominating {
            strict: false,
            policy: DominatingPolicy::MajorityRule,
        },
        Order::Dominating {
            strict: true,
            policy: DominatingPolicy::MajorityRule,
        },
        Order::Dominating {
            strict: false,
            policy: DominatingPolicy::ParetoFronts,
        },
        Order::Dominating {
            strict: true,
            policy: DominatingPolicy::ParetoFronts,
        },
    ];
    for o in orders {
        let sequential = matches!(
            o,
            Order::Condorcet(
                CondorcetPolicy::SequentialMajority | CondorcetPolicy::ConfirmingDimensions
            )
        );
        // Sequential rules keep the first of equals as the winner: ranks 0, 1.
        let tied = if sequential { [0, 1] } else { [0, 0] };
        assert_eq!(order(o, &[&[-0.0], &[0.0]]), tied, "{o:?} one measure");
        assert_eq!(order(o, &[&[-0.0, 1.0], &[0.0, 1.0]]), tied, "{o:?}");
        assert_eq!(order(o, &[&[1.0, -0.0], &[1.0, 0.0]]), tied, "{o:?}");
        assert_eq!(order(o, &[&[0.0, 1.0], &[-0.0, 1.0]]), tied, "{o:?}");
    }
}

#[test]
fn every_order_ties_a_constant_column_and_handles_one_alternative() {
    let orders = [
        Order::Condorcet(CondorcetPolicy::Copeland),
        Order::Lexicographic,
        Order::Dominating {
            strict: false,
            policy: DominatingPolicy::MajorityRule,
        },
        Order::Dominating {
            strict: false,
            policy: DominatingPolicy::ParetoFronts,
        },
    ];
    for o in orders {
        assert_eq!(order(o, &[&[0.0], &[0.0], &[0.0]]), [0, 0, 0], "{o:?}");
        assert_eq!(order(o, &[&[-7.0]]), [0], "{o:?}");
    }
}

// ---- take ------------------------------------------------------------------------------------

#[test]
fn take_best_all_tied_and_one() {
    let ranks = [1, 0, 2, 0];
    let all = Take::TakeBest {
        n: TakeCount::AllTied,
        random_ties: false,
    };
    assert_eq!(take(all, &ranks, 0), [1, 3]);
    let one = Take::TakeBest {
        n: TakeCount::One,
        random_ties: false,
    };
    assert_eq!(take(one, &ranks, 0), [1]);
    assert_eq!(take(one, &[0], 0), [0]);
}

#[test]
fn take_best_random_ties_picks_among_the_tied_only() {
    let ranks = [1, 0, 2, 0, 0];
    let one = Take::TakeBest {
        n: TakeCount::One,
        random_ties: true,
    };
    let mut seen = std::collections::BTreeSet::new();
    for seed in 0..200 {
        let t = take(one, &ranks, seed);
        assert_eq!(t.len(), 1);
        seen.insert(t[0]);
    }
    assert_eq!(seen.into_iter().collect::<Vec<_>>(), [1, 3, 4]);
}

#[test]
fn eliminate_worst_all_tied() {
    let ew = |force_take| Take::EliminateWorst {
        n: EliminateCount::AllTied,
        random_ties: false,
        force_take,
    };
    assert_eq!(take(ew(true), &[0, 1, 1, 0], 0), [0, 3]);
    assert_eq!(take(ew(true), &[0, 2, 1], 0), [0, 2]);
    // All tied: force_take keeps everything, otherwise nothing.
    assert_eq!(take(ew(true), &[0, 0, 0], 0), [0, 1, 2]);
    assert!(take(ew(false), &[0, 0, 0], 0).is_empty());
    assert_eq!(take(ew(true), &[0], 0), [0]);
}

#[test]
fn eliminate_the_n_worst() {
    let ew = |n, random_ties, force_take| Take::EliminateWorst {
        n: EliminateCount::Worst(n),
        random_ties,
        force_take,
    };
    // Ties at the boundary: the later position goes first.
    assert_eq!(take(ew(1, false, true), &[0, 2, 1, 2], 0), [0, 1, 2]);
    assert_eq!(take(ew(2, false, true), &[0, 2, 1, 2], 0), [0, 2]);
    assert_eq!(take(ew(3, false, true), &[0, 2, 1, 2], 0), [0]);
    // Removing all: force_take keeps them, otherwise nothing.
    assert_eq!(take(ew(4, false, true), &[0, 2, 1, 2], 0), [0, 1, 2, 3]);
    assert!(take(ew(9, false, false), &[0, 2, 1, 2], 0).is_empty());
    // Random ties: either of the two worst goes, never a better one.
    let mut seen = std::collections::BTreeSet::new();
    for seed in 0..100 {
        let t = take(ew(1, true, true), &[0, 2, 1, 2], seed);
        assert_eq!(t.len(), 3);
        assert!(t.contains(&0) && t.contains(&2));
        seen.insert(t);
    }
    assert_eq!(seen.len(), 2);
}

// ---- accept ----------------------------------------------------------------------------------

#[test]
fn size_relations() {
    let cases = [
        (SizeRel::Eq, [false, true, false]),
        (SizeRel::Neq, [true, false, true]),
        (SizeRel::Lt, [true, false, false]),
        (SizeRel::Leq, [true, true, false]),
        (SizeRel::Gt, [false, false, true]),
        (SizeRel::Geq, [false, true, true]),
    ];
    for (rel, want) in cases {
        for (size, expected) in want.into_iter().enumerate() {
            let taken: Vec<u32> = (0..size as u32).collect();
            let got = components::accept(Accept::Size { rel, n: 1 }, &taken, &[], 0, &[], &[]);
            assert_eq!(got, expected, "{rel:?} with size {size}");
        }
    }
}

#[test]
fn satisficing_needs_every_member_to_meet_every_threshold() {
    // Two alternatives, working set = gap cues [1, 0]; column 0 is cue 1, column 1 is cue 0.
    let m = cols(&[&[0.4, 0.9], &[0.6, 0.7]]);
    let q = |cue, rel, value| QualityBound { cue, rel, value };
    let at_least_half_on_cue_1 = [q(1, QualityRel::AtLeast, 0.5)];
    let sat = |taken: &[u32], quality: &[QualityBound]| {
        components::accept(Accept::Satisficing, taken, &m, 2, &[1, 0], quality)
    };
    assert!(!sat(&[0], &at_least_half_on_cue_1));
    assert!(sat(&[1], &at_least_half_on_cue_1));
    assert!(!sat(&[0, 1], &at_least_half_on_cue_1));
    assert!(!sat(&[], &[]), "an empty choice is never good enough");
    assert!(sat(&[0], &[]), "no thresholds: any non-empty choice");
    assert!(sat(&[1], &[q(0, QualityRel::Above, 0.6)]));
    assert!(!sat(&[1], &[q(0, QualityRel::Above, 0.7)]));
    assert!(sat(&[1], &[q(0, QualityRel::AtLeast, 0.7)]));
    // A threshold on a cue outside the working set cannot be confirmed.
    assert!(!sat(&[1], &[q(5, QualityRel::AtLeast, 0.0)]));
    assert!(components::accept(Accept::Always, &[], &[], 0, &[], &[]));
}
