//! Property tests over random inputs: TAKE's indicator property, dense and faithful ranks,
//! `size` acceptance, reproducible runs, and the literature components' contracts
//! (`keep_untaken`, the ordered fetches, TOPSIS, elimination by aspects).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use proptest::prelude::*;
use satisfice_engine::components::{self, Scratch};
use satisfice_engine::program::*;
use satisfice_engine::{
    Cue, Machine, Options, PROGRAM_FORMAT_VERSION, Program, Rng, TableCue, Trace, UniformCue,
};

/// Values from a small set, so ties, zeros and negatives are common.
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(-1.0),
        Just(0.0),
        Just(-0.0),
        Just(0.5),
        Just(1.0),
        Just(2.0),
        -3.0..3.0f64
    ]
}

/// A column-major `n x k` matrix.
fn matrix() -> impl Strategy<Value = (usize, usize, Vec<f64>)> {
    (1usize..10, 1usize..4).prop_flat_map(|(n, k)| {
        proptest::collection::vec(value(), n * k).prop_map(move |m| (n, k, m))
    })
}

/// Any finite value, with the edges of the range (the largest and smallest magnitudes, signed
/// zeros) drawn often.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(-f64::MIN_POSITIVE),
        Just(5e-324),
        Just(-5e-324),
        Just(0.0),
        Just(-0.0),
        Just(1.0),
        prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
    ]
}

fn at(e: &[f64], n: usize, i: usize, a: usize) -> f64 {
    e[a * n + i]
}

fn all_takes() -> Vec<Take> {
    let mut takes = Vec::new();
    for n in [TakeCount::One, TakeCount::AllTied] {
        for random_ties in [false, true] {
            takes.push(Take::TakeBest { n, random_ties });
        }
    }
    for n in [
        EliminateCount::AllTied,
        EliminateCount::Worst(1),
        EliminateCount::Worst(2),
        EliminateCount::Worst(5),
    ] {
        for random_ties in [false, true] {
            for force_take in [false, true] {
                takes.push(Take::EliminateWorst {
                    n,
                    random_ties,
                    force_take,
                });
            }
        }
    }
    takes
}

fn all_orders() -> Vec<Order> {
    let mut orders = vec![
        Order::Condorcet(CondorcetPolicy::Copeland),
        Order::Condorcet(CondorcetPolicy::SequentialMajority),
        Order::Condorcet(CondorcetPolicy::ConfirmingDimensions),
        Order::Lexicographic,
    ];
    for strict in [false, true] {
        for policy in [
            DominatingPolicy::MajorityRule,
            DominatingPolicy::ParetoFronts,
        ] {
            orders.push(Order::Dominating { strict, policy });
        }
    }
    orders
}

fn dense(ranks: &[u32]) -> bool {
    let max = ranks.iter().copied().max().unwrap_or(0);
    (0..=max).all(|r| ranks.contains(&r))
}

/// Ranks agree with scores: better score, better rank; equal score (as reals: `-0.0` equals
/// `0.0`), equal rank.
fn agrees(ranks: &[u32], scores: &[f64]) -> bool {
    (0..ranks.len()).all(|i| {
        (0..ranks.len()).all(|j| match scores[i].partial_cmp(&scores[j]).unwrap() {
            std::cmp::Ordering::Greater => ranks[i] < ranks[j],
            std::cmp::Ordering::Equal => ranks[i] == ranks[j],
            std::cmp::Ordering::Less => ranks[i] > ranks[j],
        })
    })
}

fn sign(x: f64) -> i64 {
    (x > 0.0) as i64 - (x < 0.0) as i64
}

fn dominates(e: &[f64], n: usize, k: usize, i: usize, j: usize, strict: bool) -> bool {
    if strict {
        (0..k).all(|a| at(e, n, i, a) > at(e, n, j, a))
    } else {
        (0..k).all(|a| at(e, n, i, a) >= at(e, n, j, a))
            && (0..k).any(|a| at(e, n, i, a) > at(e, n, j, a))
    }
}

fn all_aggregates() -> Vec<Aggregate> {
    let mut aggregates = vec![
        Aggregate::Identity,
        Aggregate::Boolean(BoolOp::And),
        Aggregate::Boolean(BoolOp::Or),
        Aggregate::Signed(SignedPolicy::Tallying),
        Aggregate::Signed(SignedPolicy::Dawes),
        Aggregate::Franklin,
        Aggregate::LogOdds,
        Aggregate::Topsis,
    ];
    for weighted in [false, true] {
        for normalize in [false, true] {
            aggregates.push(Aggregate::Sum {
                weighted,
                normalize,
            });
        }
    }
    aggregates
}

proptest! {
    #[test]
    fn every_aggregate_of_finite_values_is_finite(
        (n, k, m) in (1usize..8, 1usize..5).prop_flat_map(|(n, k)| {
            proptest::collection::vec(finite(), n * k).prop_map(move |m| (n, k, m))
        }),
        weights in proptest::collection::vec(finite(), 4),
        validities in proptest::collection::vec(prop_oneof![Just(f64::NAN), Just(0.0), Just(1.0), 0.0..=1.0f64], 4),
    ) {
        for agg in all_aggregates() {
            let mut e = Vec::new();
            // One weight (or validity) per column, as the machine passes them.
            let per_column = if matches!(agg, Aggregate::Franklin | Aggregate::LogOdds) { &validities[..k] } else { &weights[..k] };
            let cols = components::aggregate(agg, &m, n, per_column, &mut e, &mut Scratch::default());
            prop_assert_eq!(e.len(), n * cols, "{:?}", agg);
            prop_assert!(e.iter().all(|v| v.is_finite()), "{:?}: {:?} from {:?}", agg, e, m);
            if let Aggregate::Sum { weighted: false, normalize: true } = agg {
                // Each column maps into [0, 1], so the sum lies in [0, k].
                prop_assert!(e.iter().all(|v| (0.0..=k as f64).contains(v)), "{:?}", e);
            }
            if agg == Aggregate::Topsis {
                prop_assert!(e.iter().all(|v| (0.0..=1.0).contains(v)), "{:?}", e);
            }
            if k == 1 {
                if let Aggregate::Sum { weighted: false, normalize: true } = agg {
                    // One column: its minimum maps to 0 and, unless constant, its maximum to 1.
                    let (lo, hi) = m.iter().fold((f64::MAX, -f64::MAX), |(a, b), v| (a.min(*v), b.max(*v)));
                    for (v, x) in e.iter().zip(&m) {
                        if *x == lo { prop_assert_eq!(*v, 0.0); }
                        if *x == hi && hi > lo { prop_assert_eq!(*v, 1.0); }
                    }
                }
            }
        }
    }

    #[test]
    fn uniform_cues_draw_finite_values_within_their_range(
        a in finite(),
        b in finite(),
        seed in any::<u64>(),
    ) {
        let (min, max) = if a < b { (a, b) } else { (b, a) };
        prop_assume!(min < max);
        let mut cue = UniformCue::new(min, max);
        let mut out = Vec::new();
        cue.evaluate(&[0, 1, 2, 3], &mut Rng::new(seed), &mut out).unwrap();
        prop_assert!(out.iter().all(|v| v.is_finite() && (min..=max).contains(v)), "{:?} in [{}, {}]", out, min, max);
    }

    #[test]
    fn every_take_has_the_indicator_property(
        scores in proptest::collection::vec(value(), 1..12),
        seed in any::<u64>(),
    ) {
        let mut ranks = Vec::new();
        components::dense_ranks(&scores, &mut Vec::new(), &mut ranks);
        for t in all_takes() {
            let mut out = Vec::new();
            components::take(t, &ranks, &mut Rng::new(seed), &mut out, &mut Scratch::default());
            // In C order, without repeats.
            prop_assert!(out.windows(2).all(|w| w[0] < w[1]), "{t:?}: {out:?}");
            for &p in &out {
                for q in 0..ranks.len() as u32 {
                    if !out.contains(&q) {
                        prop_assert!(
                            ranks[q as usize] >= ranks[p as usize],
                            "{t:?}: left out {q} (rank {}) but took {p} (rank {})",
                            ranks[q as usize], ranks[p as usize]
                        );
                    }
                }
            }
            if let Take::TakeBest { n: TakeCount::One, .. } = t {
                prop_assert_eq!(out.len(), 1);
            }
            if let Take::EliminateWorst { force_take: true, .. } = t {
                prop_assert!(!out.is_empty());
            }
        }
    }

    #[test]
    fn ranks_are_dense_and_agree_with_their_scores((n, k, e) in matrix()) {
        for o in all_orders() {
            let mut ranks = Vec::new();
            components::order(o, &e, n, k, &mut ranks, &mut Scratch::default());
            prop_assert_eq!(ranks.len(), n);
            prop_assert!(dense(&ranks), "{o:?}: {ranks:?}");
            match o {
                Order::Condorcet(CondorcetPolicy::Copeland) => {
                    let net = |i: usize, j: usize| (0..k).map(|a| sign(at(&e, n, i, a) - at(&e, n, j, a))).sum::<i64>();
                    let scores: Vec<f64> = (0..n)
                        .map(|i| (0..n).filter(|&j| j != i).map(|j| sign(net(i, j) as f64) as f64).sum())
                        .collect();
                    prop_assert!(agrees(&ranks, &scores), "{ranks:?} vs {scores:?}");
                }
                Order::Condorcet(_) => {
                    prop_assert_eq!(ranks.iter().filter(|r| **r == 0).count(), 1);
                }
                Order::Lexicographic => {
                    for i in 0..n {
                        for j in 0..n {
                            let ri: Vec<f64> = (0..k).map(|a| at(&e, n, i, a)).collect();
                            let rj: Vec<f64> = (0..k).map(|a| at(&e, n, j, a)).collect();
                            let cmp = rj.partial_cmp(&ri).unwrap();
                            prop_assert_eq!(ranks[i].cmp(&ranks[j]), cmp);
                        }
                    }
                }
                Order::Dominating { strict, policy: DominatingPolicy::MajorityRule } => {
                    let scores: Vec<f64> = (0..n)
                        .map(|i| {
                            (0..k)
                                .filter(|&a| {
                                    let max = (0..n).map(|j| at(&e, n, j, a)).fold(f64::MIN, f64::max);
                                    let count = (0..n).filter(|&j| at(&e, n, j, a) == max).count();
                                    at(&e, n, i, a) == max && (!strict || count == 1)
                                })
                                .count() as f64
                        })
                        .collect();
                    prop_assert!(agrees(&ranks, &scores));
                }
                Order::Dominating { strict, policy: DominatingPolicy::ParetoFronts } => {
                    for i in 0..n {
                        // Nobody in the same or a later front dominates i ...
                        for j in 0..n {
                            if ranks[j] >= ranks[i] {
                                prop_assert!(!dominates(&e, n, k, j, i, strict));
                            }
                        }
                        // ... and someone in the front just before does.
                        if ranks[i] > 0 {
                            prop_assert!((0..n).any(|j| ranks[j] == ranks[i] - 1 && dominates(&e, n, k, j, i, strict)));
                        }
                    }
                }
                other => panic!("an order this test does not know: {other:?}"),
            }
        }
    }

    #[test]
    fn size_accepts_exactly_when_the_relation_holds(size in 0usize..6, n in 0u32..6) {
        let taken: Vec<u32> = (0..size as u32).collect();
        let (s, b) = (size as i64, i64::from(n));
        let cases = [
            (SizeRel::Eq, s == b),
            (SizeRel::Neq, s != b),
            (SizeRel::Lt, s < b),
            (SizeRel::Leq, s <= b),
            (SizeRel::Gt, s > b),
            (SizeRel::Geq, s >= b),
        ];
        for (rel, holds) in cases {
            prop_assert_eq!(components::accept(Accept::Size { rel, n }, &taken, &[], 0, &[], &[]), holds);
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_trace(
        values in proptest::collection::vec(value(), 5),
        seed in any::<u64>(),
        take_index in 0usize..20,
        order_index in 0usize..8,
    ) {
        let takes = all_takes();
        let orders = all_orders();
        let program = Program {
            format_version: PROGRAM_FORMAT_VERSION,
            entry: SubProgramId(0),
            max_depth: 2,
            components: vec![],
            subprograms: vec![SubProgram {
                name: "random".into(),
                gap: GapSpec {
                    alternatives: AlternativesSpec::Named((0..5).map(|i| format!("a{i}")).collect()),
                    cues: ["/table", "/noise"].iter().map(|n| CueSpec { name: (*n).into(), validity: None, weight: 1.0, meta: None }).collect(),
                    quality: vec![],
                },
                states: SubProgram::loop_of([
                    Step::UpdateAlternatives(UpdateAlternatives::Keep { policy: KeepPolicy::Taken, capacity: Limit::Unlimited }),
                    Step::UpdateCues(UpdateCues::Fetch { reuse: true, iter_add: Limit::AtMost(1) }),
                    Step::Assess(Assess::AllCues),
                    Step::Aggregate(Aggregate::Identity),
                    Step::Order(orders[order_index % orders.len()]),
                    Step::Take(takes[take_index % takes.len()]),
                    Step::Accept(Accept::Size { rel: SizeRel::Eq, n: 1 }),
                ]),
                start: StateId(0),
                max_iterations: 6,
            }],
        };
        prop_assert!(program.validate().is_ok());
        let program = satisfice_engine::ValidProgram::new(program).unwrap();
        let binding = program.bind(["/table", "/noise"]).unwrap();
        let run = || {
            let mut table = TableCue::new(values.clone());
            let mut noise = UniformCue::new(-1.0, 1.0);
            let mut cues: [&mut dyn Cue; 2] = [&mut table, &mut noise];
            let mut trace = Trace::new();
            let d = Machine::new().run_with(&program, &binding, Options::seed(seed), &mut cues, &mut trace).owned();
            (d, trace.to_json().unwrap())
        };
        let (a, b) = (run(), run());
        prop_assert_eq!(a, b);
    }
}

proptest! {
    #[test]
    fn keep_untaken_keeps_exactly_the_untaken_within_capacity(
        alternatives in 1usize..12,
        capacity in prop_oneof![Just(usize::MAX), 1usize..6],
        picks in proptest::collection::vec(any::<bool>(), 12),
        rounds in 1usize..5,
    ) {
        let (mut c, mut cursor, mut s) = (Vec::new(), 0, Scratch::default());
        components::keep_untaken(capacity, &[], &[], &mut cursor, alternatives, &mut c, &mut s);
        prop_assert_eq!(c.len(), alternatives.min(capacity));
        for round in 0..rounds {
            let taken: Vec<u32> = c.iter().copied().enumerate()
                .filter(|(i, _)| picks[(i + round) % picks.len()]).map(|(_, a)| a).collect();
            let prev = c.clone();
            let before = cursor;
            components::keep_untaken(capacity, &prev, &taken, &mut cursor, alternatives, &mut c, &mut s);
            // Nothing taken comes back, nothing repeats, and the untaken are kept in order.
            prop_assert!(c.iter().all(|a| !taken.contains(a) && (*a as usize) < alternatives));
            let untaken: Vec<u32> = prev.iter().copied().filter(|a| !taken.contains(a)).collect();
            let kept = untaken.len().min(capacity);
            prop_assert_eq!(&c[..kept], &untaken[..kept]);
            // The rest are fetched for the first time, in gap order.
            let fetched: Vec<u32> = (before as u32..cursor as u32).collect();
            prop_assert_eq!(&c[kept..], fetched.as_slice());
            prop_assert!(c.len() <= capacity);
        }
    }

    #[test]
    fn ordered_fetches_add_unused_cues_once_in_their_order(
        used0 in proptest::collection::vec(any::<bool>(), 1..8),
        validities in proptest::collection::vec(prop_oneof![Just(f64::NAN), 0.0..=1.0f64], 8),
        memory in proptest::collection::vec(0u32..8, 0..8),
        iter_add in prop_oneof![Just(usize::MAX), 1usize..4],
        reuse in any::<bool>(),
        seed in any::<u64>(),
    ) {
        let k = used0.len();
        let validities = &validities[..k];
        let memory: Vec<u32> = memory.into_iter().filter(|j| (*j as usize) < k).fold(Vec::new(), |mut m, j| {
            if !m.contains(&j) { m.push(j); }
            m
        });
        let prev = [0u32];
        for order in [CueOrder::Validity, CueOrder::Random, CueOrder::Last] {
            let mut used = used0.clone();
            let mut out = Vec::new();
            components::fetch_ordered(order, reuse, iter_add, &prev, &mut used, validities, &memory,
                &mut Rng::new(seed), &mut out, &mut Scratch::default());
            let fresh = if reuse { &out[1..] } else { &out[..] };
            let unused = used0.iter().filter(|u| !**u).count();
            prop_assert_eq!(fresh.len(), unused.min(iter_add), "{:?}", order);
            for &j in fresh {
                prop_assert!(!used0[j as usize], "{:?} took used cue {}", order, j);
                prop_assert!(used[j as usize]);
            }
            let mut sorted = fresh.to_vec();
            sorted.sort_unstable();
            sorted.dedup();
            prop_assert_eq!(sorted.len(), fresh.len(), "{:?} repeats a cue", order);
            if order == CueOrder::Validity {
                let key = |j: u32| { let v = validities[j as usize]; if v.is_nan() { -1.0 } else { v } };
                prop_assert!(fresh.windows(2).all(|w| key(w[0]) >= key(w[1])), "{:?}", fresh);
            }
        }
    }

    #[test]
    fn elimination_by_aspects_keeps_those_with_a_discriminating_aspect(
        (n, k, m) in matrix(),
        weights in proptest::collection::vec(prop_oneof![Just(0.0), Just(-1.0), 0.0..5.0f64], 4),
        seed in any::<u64>(),
    ) {
        let mut out = Vec::new();
        // One weight per column, as the machine passes them.
        components::eliminate_by_aspects(&m, n, &weights[..k], &mut Rng::new(seed), &mut out);
        prop_assert!(!out.is_empty());
        prop_assert!(out.windows(2).all(|w| w[0] < w[1]));
        let has = |j: usize, i: usize| at(&m, n, i, j) > 0.0;
        let discriminating: Vec<usize> = (0..k)
            .filter(|&j| { let c = (0..n).filter(|&i| has(j, i)).count(); c > 0 && c < n })
            .collect();
        if discriminating.is_empty() {
            prop_assert_eq!(out.len(), n);
        } else {
            // Exactly the alternatives having one of the discriminating aspects.
            let matches = discriminating.iter().any(|&j| {
                (0..n).filter(|&i| has(j, i)).map(|i| i as u32).collect::<Vec<_>>() == out
            });
            prop_assert!(matches, "{:?} from {:?}", out, m);
            prop_assert!(out.len() < n);
        }
    }
}
