//! How every component family scales with the choice set (n alternatives) and the cues or
//! measures (k), throughput in matrix cells per second, beside two floors at memory bandwidth
//! over the same matrix: `floor_read` sums it with eight independent accumulators (which the
//! compiler vectorises, so it runs as fast as memory delivers), and `floor_copy` copies it
//! with `copy_from_slice`. Stages that reduce the matrix compare with the first, stages that
//! write a matrix of the same size (assess, identity) with the second.
//!
//! Stated complexity, which the sweep shows:
//! - linear in n·k: assess (table cues), identity / boolean / signed / sum aggregates,
//!   majority-rule `dominating`, sequential `condorcet`, `take_best`, `eliminate_worst`
//!   all tied, `keep`, `fetch`;
//! - n log n: `lexicographic` (a sort), `eliminate_worst` with a count;
//! - quadratic in n: Copeland `condorcet` and Pareto-front `dominating` with two or more
//!   measures (pairwise comparison).
//!
//! `cargo bench --bench scaling`

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "benchmark set-up fails loudly"
)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use satisfice::engine::components::{self, Scratch};
use satisfice::engine::program::{
    Aggregate, BoolOp, CondorcetPolicy, DominatingPolicy, EliminateCount, Order, SignedPolicy,
    Take, TakeCount,
};
use satisfice::engine::{Rng, TableCue};

/// A column-major n x k matrix of values with many ties (a tenth of a unit apart).
fn matrix(n: usize, k: usize, seed: u64) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    (0..n * k)
        .map(|_| (rng.below(41) as f64 - 20.0) / 10.0)
        .collect()
}

/// A sum with eight independent accumulators: no dependent chain of adds, so the loop
/// vectorises and reads as fast as memory delivers.
fn read_floor(m: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let chunks = m.chunks_exact(8);
    let rest: f64 = chunks.remainder().iter().sum();
    for chunk in chunks {
        for (a, v) in acc.iter_mut().zip(chunk) {
            *a += v;
        }
    }
    acc.iter().sum::<f64>() + rest
}

const LINEAR: &[(usize, usize)] = &[
    (4, 1),
    (4, 8),
    (100, 8),
    (10_000, 8),
    (100_000, 1),
    (100_000, 8),
    (100_000, 64),
];
const SORTING: &[(usize, usize)] = &[(4, 2), (100, 2), (10_000, 2), (100_000, 2)];
const QUADRATIC: &[(usize, usize)] = &[(4, 2), (100, 2), (1_000, 2), (4_000, 2), (1_000, 8)];

fn config(c: &mut Criterion) -> criterion::BenchmarkGroup<'_, criterion::measurement::WallTime> {
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(800));
    g
}

fn id(name: &str, n: usize, k: usize) -> BenchmarkId {
    BenchmarkId::new(name, format!("{n}x{k}"))
}

fn linear(c: &mut Criterion) {
    let mut g = config(c);
    for &(n, k) in LINEAR {
        let m = matrix(n, k, 1);
        let weights = vec![1.0; k];
        g.throughput(Throughput::Elements((n * k) as u64));

        // The floors: one read of the matrix at memory bandwidth, and one copy of it.
        g.bench_function(id("floor_read", n, k), |b| {
            b.iter(|| black_box(read_floor(black_box(&m))))
        });
        let mut copy = vec![0.0; m.len()];
        g.bench_function(id("floor_copy", n, k), |b| {
            b.iter(|| {
                copy.copy_from_slice(black_box(&m));
                black_box(copy.len())
            })
        });

        let choice: Vec<u32> = (0..n as u32).collect();
        let mut tables: Vec<TableCue> = (0..k)
            .map(|j| TableCue::new(m[j * n..(j + 1) * n].to_vec()))
            .collect();
        let mut out = Vec::with_capacity(n * k);
        let mut rng = Rng::new(0);
        g.bench_function(id("assess_table_cues", n, k), |b| {
            b.iter(|| {
                out.clear();
                for t in tables.iter_mut() {
                    components::assess_column(t, &choice, &mut rng, &mut out).unwrap();
                }
                black_box(out.len())
            })
        });

        let mut e = Vec::with_capacity(n * k);
        let mut s = Scratch::default();
        for (name, agg) in [
            ("aggregate_identity", Aggregate::Identity),
            ("aggregate_boolean_and", Aggregate::Boolean(BoolOp::And)),
            (
                "aggregate_signed_dawes",
                Aggregate::Signed(SignedPolicy::Dawes),
            ),
            (
                "aggregate_sum_weighted",
                Aggregate::Sum {
                    weighted: true,
                    normalize: false,
                },
            ),
            (
                "aggregate_sum_normalized",
                Aggregate::Sum {
                    weighted: false,
                    normalize: true,
                },
            ),
        ] {
            g.bench_function(id(name, n, k), |b| {
                b.iter(|| black_box(components::aggregate(agg, &m, n, &weights, &mut e, &mut s)))
            });
        }

        let mut ranks = Vec::with_capacity(n);
        for (name, order) in [
            (
                "order_dominating_majority",
                Order::Dominating {
                    strict: false,
                    policy: DominatingPolicy::MajorityRule,
                },
            ),
            (
                "order_condorcet_sequential",
                Order::Condorcet(CondorcetPolicy::SequentialMajority),
            ),
        ] {
            g.bench_function(id(name, n, k), |b| {
                b.iter(|| {
                    components::order(order, &m, n, k, &mut ranks, &mut s);
                    black_box(ranks.len())
                })
            });
        }

        // TAKE reads one rank per alternative.
        let mut scores = Vec::new();
        components::dense_ranks(&m[..n], &mut scores, &mut ranks);
        let mut taken = Vec::with_capacity(n);
        for (name, take) in [
            (
                "take_best_all_tied",
                Take::TakeBest {
                    n: TakeCount::AllTied,
                    random_ties: false,
                },
            ),
            (
                "take_eliminate_worst_all_tied",
                Take::EliminateWorst {
                    n: EliminateCount::AllTied,
                    random_ties: false,
                    force_take: true,
                },
            ),
        ] {
            if k != 1 {
                continue;
            }
            g.throughput(Throughput::Elements(n as u64));
            g.bench_function(id(name, n, 1), |b| {
                b.iter(|| {
                    components::take(take, &ranks, &mut rng, &mut taken, &mut s);
                    black_box(taken.len())
                })
            });
        }
    }
    g.finish();
}

fn sorting(c: &mut Criterion) {
    let mut g = config(c);
    for &(n, k) in SORTING {
        let m = matrix(n, k, 2);
        let mut ranks = Vec::with_capacity(n);
        let mut s = Scratch::default();
        g.throughput(Throughput::Elements((n * k) as u64));
        g.bench_function(id("order_lexicographic", n, k), |b| {
            b.iter(|| {
                components::order(Order::Lexicographic, &m, n, k, &mut ranks, &mut s);
                black_box(ranks.len())
            })
        });
        let mut scores = Vec::new();
        components::dense_ranks(&m[..n], &mut scores, &mut ranks);
        let mut taken = Vec::with_capacity(n);
        let mut rng = Rng::new(0);
        let take = Take::EliminateWorst {
            n: EliminateCount::Worst((n / 2).max(1) as u32),
            random_ties: false,
            force_take: true,
        };
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(id("take_eliminate_worst_half", n, 1), |b| {
            b.iter(|| {
                components::take(take, &ranks, &mut rng, &mut taken, &mut s);
                black_box(taken.len())
            })
        });
    }
    g.finish();
}

fn quadratic(c: &mut Criterion) {
    let mut g = config(c);
    for &(n, k) in QUADRATIC {
        let m = matrix(n, k, 3);
        let mut ranks = Vec::with_capacity(n);
        let mut s = Scratch::default();
        g.throughput(Throughput::Elements((n * k) as u64));
        for (name, order) in [
            (
                "order_condorcet_copeland",
                Order::Condorcet(CondorcetPolicy::Copeland),
            ),
            (
                "order_dominating_pareto",
                Order::Dominating {
                    strict: false,
                    policy: DominatingPolicy::ParetoFronts,
                },
            ),
        ] {
            g.bench_function(id(name, n, k), |b| {
                b.iter(|| {
                    components::order(order, &m, n, k, &mut ranks, &mut s);
                    black_box(ranks.len())
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, linear, sorting, quadratic);
criterion_main!(benches);
