//! The compiler's costs: enumerating the library, building a `Catalog`, assembling a decision
//! at run time, compiling the shipped manifests from TOML text, and selection measured on
//! data (a 12-alternative, 5-cue gap with every slot but assess open, the paper library and
//! both shipped libraries).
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

/// The paper library alone (given under its name, a shipped library stands in for itself, and
/// the other shipped one would be added).
fn paper_only() -> satisfice::compiler::check::Checked {
    satisfice::compiler::check::check_texts_as(
        &[LIBRARY[0]],
        satisfice::compiler::syntax::limits::Limits::default(),
        satisfice::compiler::check::Shipped::OnlyWhenNoneGiven,
    )
}

fn compiler(c: &mut Criterion) {
    let checked = check_texts(&texts());
    assert!(checked.diagnostics.is_empty());
    let lib = Library::new(&checked.workspace);
    let paper = paper_only();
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

/// A 12-alternative, 5-cue gap asking for one alternative, every slot but assess open, and
/// seeded cue values with ties.
fn measured_case() -> (
    satisfice::compiler::manifest::Gap,
    satisfice::compiler::manifest::Heuristic,
    satisfice::compiler::measure::Sample,
) {
    use satisfice::compiler::manifest::{
        Alternatives, CueDecl, Gap, Heuristic, Requirements, SizeRelation, SizeRequirement,
    };
    let mut rng = satisfice::engine::Rng::new(7);
    let values: Vec<Vec<f64>> = (0..5)
        .map(|_| (0..12).map(|_| (rng.next_f64() * 10.0).round()).collect())
        .collect();
    let gap = Gap {
        alternatives: Alternatives::List((0..12).map(|i| format!("a{i}")).collect()),
        cues: (0..5)
            .map(|j| CueDecl {
                id: format!("/c{j}"),
                about: None,
                validity: Some(0.6 + 0.05 * j as f64),
                weight: Some(1.0 + j as f64),
                meta: None,
            })
            .collect(),
        requirements: Requirements {
            size: Some(SizeRequirement {
                rel: SizeRelation::Eq,
                n: 1,
            }),
            quality: Vec::new(),
        },
    };
    let heuristic: Heuristic = toml::from_str(
        "update_alternatives = \"?\"\nupdate_cues = \"?\"\nassess = \"all_cues\"\naggregate = \"?\"\norder = \"?\"\ntake = \"?\"\naccept = \"?\"\n",
    )
    .unwrap();
    let names: Vec<String> = (0..5).map(|j| format!("/c{j}")).collect();
    let pairs: Vec<(&str, &[f64])> = names
        .iter()
        .zip(&values)
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    let sample = satisfice::compiler::measure::Sample::new(&gap, &pairs).unwrap();
    (gap, heuristic, sample)
}

/// Selection with data on [`measured_case`]: targets 50 ms with the paper library and 500 ms
/// with both shipped libraries (RESULTS.md).
fn measured(c: &mut Criterion) {
    let (gap, heuristic, sample) = measured_case();
    let paper = paper_only().into_catalog().unwrap();
    let both = Catalog::shipped().unwrap();
    let mut group = c.benchmark_group("select_measured");
    group.sample_size(10);
    group.bench_function("paper_12x5", |b| {
        b.iter(|| black_box(paper.select_measured(&gap, &heuristic, &sample).unwrap()))
    });
    group.bench_function("both_libraries_12x5", |b| {
        b.iter(|| black_box(both.select_measured(&gap, &heuristic, &sample).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, compiler, measured);
criterion_main!(benches);
