//! The compiler's costs: enumerating the library, building a `Catalog`, assembling a decision
//! at run time, and compiling the shipped manifests from TOML text.
//!
//! `cargo bench --bench compiler`

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "benchmark set-up fails loudly"
)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use satisfice::compiler::Catalog;
use satisfice::compiler::check::check_texts;
use satisfice::compiler::model::Library;
use satisfice::compiler::search::{Requirement, census, full_domains};
use satisfice::compiler::shipped::{DECISIONS, LIBRARY};

fn texts() -> Vec<(&'static str, &'static str)> {
    LIBRARY.iter().chain(DECISIONS).copied().collect()
}

fn compiler(c: &mut Criterion) {
    let checked = check_texts(&texts());
    assert!(checked.diagnostics.is_empty());
    let lib = Library::new(&checked.workspace);
    let paper = check_texts(&[LIBRARY[0]]);
    let paper = Library::new(&paper.workspace);

    c.bench_function("enumerate_library_15552", |b| {
        b.iter(|| {
            let options = paper.options(None).unwrap();
            let all = census(&paper, &full_domains(&options), &Requirement::NONE);
            assert_eq!(all.total, 15552);
            black_box(all.max_active_params)
        })
    });

    c.bench_function("enumerate_both_shipped_libraries", |b| {
        b.iter(|| {
            let options = lib.options(None).unwrap();
            let all = census(&lib, &full_domains(&options), &Requirement::NONE);
            assert!(all.total > 15552);
            black_box(all.max_active_params)
        })
    });

    let catalog = Catalog::new(&checked.workspace);
    let room = catalog.decision("decide_on_room").unwrap().clone();
    c.bench_function("assemble_decide_on_room", |b| {
        b.iter(|| {
            black_box(
                catalog
                    .assemble("decide_on_room", &room.gap, &room.heuristic)
                    .unwrap(),
            )
        })
    });

    // Every slot but assess open over both libraries, with a quality threshold: the search
    // ranks by progress before it can prune.
    let open = check_texts(&[
        LIBRARY[0],
        LIBRARY[1],
        (
            "charging_station.toml",
            include_str!("../tests/data/charging/charging_station.toml"),
        ),
    ]);
    assert!(open.diagnostics.is_empty());
    let open_catalog = Catalog::new(&open.workspace);
    let station = open_catalog.decision("charging_station").unwrap().clone();
    c.bench_function("assemble_open_charging_station", |b| {
        b.iter(|| {
            black_box(
                open_catalog
                    .assemble("charging_station", &station.gap, &station.heuristic)
                    .unwrap(),
            )
        })
    });

    c.bench_function("catalog_from_workspace", |b| {
        b.iter(|| black_box(Catalog::new(&checked.workspace)))
    });

    c.bench_function("compile_shipped_manifests_from_toml", |b| {
        let texts = texts();
        b.iter(|| {
            let checked = check_texts(&texts);
            let catalog = Catalog::new(&checked.workspace);
            for id in ["decide_on_objects", "decide_on_room", "take_the_best"] {
                if id != "take_the_best" {
                    black_box(catalog.compile(id).unwrap());
                }
            }
        })
    });
}

criterion_group!(benches, compiler);
criterion_main!(benches);
