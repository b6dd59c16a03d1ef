//! The tournament's workload: two-alternative paired-comparison decisions. One named
//! heuristic on every pair of a synthetic 83-object, 9-cue environment (one core), and a
//! 1/32 shard of the paper field on the same pairs with one and with two worker threads.
//! Throughput is in decisions (pairs x assemblies). The whole field (15552 assemblies x
//! 3403 pairs) is timed by `cargo run --release -p satisfice-tournament --example field`.
//!
//! `cargo bench --bench tournament`

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "benchmark set-up fails loudly"
)]

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use satisfice::compiler::Catalog;
use satisfice::tournament::fit::{Coding, Fit, pairs};
use satisfice::tournament::named;
use satisfice::tournament::report::ShardInfo;
use satisfice::tournament::score::{PairTable, Scorer};
use satisfice::tournament::synth::{Structure, Synthetic};
use satisfice::tournament::tournament::{gap_of, iteration_bound};
use satisfice::tournament::{Environment, Options, Tournament};

/// The benchmark environment: the 83 objects and 9 cues, binary, noisy.
fn environment() -> Environment {
    Synthetic {
        objects: 83,
        cues: 9,
        structure: Structure::Noisy {
            noise: 0.3,
            binary: true,
        },
        missing: 0.0,
        seed: 7,
    }
    .generate()
}

fn tournament(c: &mut Criterion) {
    let env = environment();
    let all: Vec<u32> = (0..env.objects.len() as u32).collect();
    let fit = Fit::new(&env, &all, Coding::None);
    let (list, _) = pairs(&env.criterion, &all);
    let table = PairTable::new(&fit, &list);
    let gap = gap_of(&fit);
    let names: Vec<String> = gap.cues.iter().map(|cue| cue.id.clone()).collect();
    let catalog = Catalog::shipped().unwrap();
    let mut group = c.benchmark_group("pairs");
    group.throughput(Throughput::Elements(table.len() as u64));
    for definition in named::definitions().unwrap() {
        if definition.stochastic {
            continue;
        }
        let mut heuristic = definition.heuristic.clone();
        heuristic.max_iterations = Some(iteration_bound(fit.cues.len()));
        let program = catalog
            .assemble(&definition.name, &gap, &heuristic)
            .unwrap();
        let binding = program.bind(names.iter().map(String::as_str)).unwrap();
        let mut scorer = Scorer::new();
        group.bench_function(&definition.name, |b| {
            b.iter(|| black_box(scorer.score(&program, &binding, &table, 0, 0)))
        });
    }
    group.finish();

    let field = Tournament::paper().unwrap();
    let shard = ShardInfo {
        index: 1,
        count: 32,
    };
    let assemblies = field.len().div_ceil(32) as u64;
    let mut group = c.benchmark_group("field_shard_1_of_32");
    group.sample_size(10);
    group.throughput(Throughput::Elements(assemblies * table.len() as u64));
    for jobs in [1usize, 2] {
        let options = Options {
            shard: Some(shard),
            jobs: Some(jobs),
            ..Options::default()
        };
        group.bench_with_input(BenchmarkId::new("threads", jobs), &options, |b, options| {
            b.iter(|| {
                black_box(
                    field
                        .run(&env, options, &|_, _| {})
                        .unwrap()
                        .report
                        .assemblies,
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, tournament);
criterion_main!(benches);
