//! The front end's growth: a decision of n alternatives and 8 cues, with cue data giving a
//! value per alternative for each cue (TOML or JSON), from files on disk to a decision, as
//! `satisfice run` goes: check the files (with the shipped libraries), compile, build the
//! data's cues, bind, run. The files are generated into a temporary folder.
//!
//! Each stage is also measured on its own (check the files, compile, build the cues, run), so
//! the growth of each shows.
//!
//! `cargo bench --bench frontend` (n = 10^3 to 10^5; `SATISFICE_FRONTEND_MAX=1000000` adds
//! 10^6, several minutes of samples). `SATISFICE_FRONTEND_ONCE=1000000 cargo bench --bench
//! frontend` times each stage once at that size instead and prints a table row.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "benchmark set-up fails loudly"
)]

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use satisfice::compiler::Catalog;
use satisfice::compiler::check::check_paths;
use satisfice::compiler::data::DataCues;
use satisfice::engine::Machine;

const CUES: usize = 8;

/// Writes `decision.toml` and the same data three ways for `n` alternatives into `dir`:
/// `data.toml` (a `[cues.values]` table per cue, a line per value), `data_inline.toml`
/// (README's shape: `values = { ... }` on one line per cue) and `data.json`.
fn write_files(dir: &Path, n: usize) {
    std::fs::create_dir_all(dir).unwrap();
    let mut d = String::from("kind = \"decision\"\nid = \"big\"\n\n[gap]\nalternatives = [");
    for i in 0..n {
        write!(d, "{}\"a{i}\"", if i == 0 { "" } else { ", " }).unwrap();
    }
    d.push_str("]\ncues = [");
    for j in 0..CUES {
        write!(d, "{}{{ id = \"/c{j}\" }}", if j == 0 { "" } else { ", " }).unwrap();
    }
    d.push_str(
        "]\n\n[heuristic]\nupdate_alternatives = { component = \"keep\", policy = \"none\" }\n\
         update_cues = { component = \"fetch\", reuse = false, iter_add = \"unlimited\" }\n\
         assess = \"all_cues\"\naggregate = \"sum\"\n\
         order = { component = \"dominating\", policy = \"majority_rule\" }\n\
         take = { component = \"take_best\", n = \"one\" }\naccept = \"always\"\n",
    );
    std::fs::write(dir.join("decision.toml"), d).unwrap();
    let value = |i: usize, j: usize| ((i * 31 + j * 17) % 1000) as f64 / 1000.0;
    let mut t = String::from("kind = \"data\"\ndecision = \"big\"\n");
    let mut inline = t.clone();
    let mut js = String::from("{\"kind\": \"data\", \"decision\": \"big\", \"cues\": [");
    for j in 0..CUES {
        write!(t, "\n[[cues]]\nid = \"/c{j}\"\n[cues.values]\n").unwrap();
        write!(inline, "\n[[cues]]\nid = \"/c{j}\"\nvalues = {{ ").unwrap();
        write!(
            js,
            "{}{{\"id\": \"/c{j}\", \"values\": {{",
            if j == 0 { "" } else { ", " }
        )
        .unwrap();
        for i in 0..n {
            writeln!(t, "a{i} = {}", value(i, j)).unwrap();
            let sep = if i == 0 { "" } else { ", " };
            write!(inline, "{sep}a{i} = {}", value(i, j)).unwrap();
            write!(
                js,
                "{}\"a{i}\": {}",
                if i == 0 { "" } else { ", " },
                value(i, j)
            )
            .unwrap();
        }
        js.push_str("}}");
        inline.push_str(" }\n");
    }
    js.push_str("]}\n");
    std::fs::write(dir.join("data.toml"), t).unwrap();
    std::fs::write(dir.join("data_inline.toml"), inline).unwrap();
    std::fs::write(dir.join("data.json"), js).unwrap();
}

/// Files to a decision, as `satisfice run` goes; the number of alternatives chosen.
fn files_to_decision(decision: &Path, data: &Path) -> usize {
    let checked = check_paths(&[decision.to_path_buf(), data.to_path_buf()]);
    assert!(!checked.failed(false), "{:?}", checked.diagnostics);
    let catalog = Catalog::new(&checked.workspace);
    let program = catalog.compile("big").unwrap().program;
    let gap = &checked.workspace.decision("big").unwrap().item.gap;
    let manifest = &checked.workspace.data.first().unwrap().item;
    let mut cues = DataCues::new(gap, manifest);
    let binding = cues.bind(&program).unwrap();
    let mut machine = Machine::new();
    let d = machine.run(&program, &binding, &mut cues.as_dyn(), 0);
    assert!(d.accepted);
    d.choice.len()
}

/// The stages of `files_to_decision`, each timed once: check TOML, check JSON, compile, build
/// the cues and bind, run.
fn stages_once(n: usize) {
    let dir = std::env::temp_dir().join(format!("satisfice-frontend-once-{}", std::process::id()));
    write_files(&dir, n);
    let time = |f: &mut dyn FnMut()| {
        let t = std::time::Instant::now();
        f();
        t.elapsed()
    };
    let decision = dir.join("decision.toml");
    let json = time(&mut || {
        black_box(check_paths(&[decision.clone(), dir.join("data.json")]));
    });
    let inline = time(&mut || {
        black_box(check_paths(&[
            decision.clone(),
            dir.join("data_inline.toml"),
        ]));
    });
    let mut checked = None;
    let check =
        time(&mut || checked = Some(check_paths(&[decision.clone(), dir.join("data.toml")])));
    let checked = checked.unwrap();
    assert!(!checked.failed(false), "{:?}", checked.diagnostics);
    let mut program = None;
    let compile = time(&mut || {
        program = Some(
            Catalog::new(&checked.workspace)
                .compile("big")
                .unwrap()
                .program,
        );
    });
    let program = program.unwrap();
    let gap = &checked.workspace.decision("big").unwrap().item.gap;
    let manifest = &checked.workspace.data.first().unwrap().item;
    let mut bound = None;
    let cues = time(&mut || {
        let cues = DataCues::new(gap, manifest);
        let binding = cues.bind(&program).unwrap();
        bound = Some((cues, binding));
    });
    let (mut data_cues, binding) = bound.unwrap();
    let mut machine = Machine::new();
    let run = time(&mut || {
        let d = machine.run(&program, &binding, &mut data_cues.as_dyn(), 0);
        assert!(d.accepted);
    });
    println!(
        "| {n} | check (TOML) {check:.2?} | check (TOML inline) {inline:.2?} | check (JSON) \
         {json:.2?} | compile {compile:.2?} | cues {cues:.2?} | run {run:.2?} | total (TOML) \
         {:.2?} | total (TOML inline) {:.2?} | total (JSON) {:.2?} |",
        check + compile + cues + run,
        inline + compile + cues + run,
        json + compile + cues + run
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn frontend(c: &mut Criterion) {
    if let Some(n) = std::env::var("SATISFICE_FRONTEND_ONCE")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        stages_once(n);
        return;
    }
    let max: usize = std::env::var("SATISFICE_FRONTEND_MAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000);
    let root = std::env::temp_dir().join(format!("satisfice-frontend-{}", std::process::id()));
    let mut g = c.benchmark_group("frontend");
    g.sample_size(10);
    let mut n = 1000;
    while n <= max {
        let dir: PathBuf = root.join(n.to_string());
        write_files(&dir, n);
        let decision = dir.join("decision.toml");
        for (format, file) in [
            ("toml", "data.toml"),
            ("toml_inline", "data_inline.toml"),
            ("json", "data.json"),
        ] {
            let data = dir.join(file);
            g.bench_with_input(
                BenchmarkId::new(format!("files_to_decision_{format}"), n),
                &n,
                |b, _| b.iter(|| black_box(files_to_decision(&decision, &data))),
            );
            g.bench_with_input(
                BenchmarkId::new(format!("check_{format}"), n),
                &n,
                |b, _| b.iter(|| black_box(check_paths(&[decision.clone(), data.clone()]))),
            );
        }
        // The later stages, each from the earlier ones' result.
        let checked = check_paths(&[decision.clone(), dir.join("data.toml")]);
        let catalog = Catalog::new(&checked.workspace);
        g.bench_with_input(BenchmarkId::new("compile", n), &n, |b, _| {
            b.iter(|| black_box(Catalog::new(&checked.workspace).compile("big").unwrap()))
        });
        let program = catalog.compile("big").unwrap().program;
        let gap = &checked.workspace.decision("big").unwrap().item.gap;
        let manifest = &checked.workspace.data.first().unwrap().item;
        g.bench_with_input(BenchmarkId::new("cues", n), &n, |b, _| {
            b.iter(|| {
                let cues = DataCues::new(gap, manifest);
                black_box(cues.bind(&program).unwrap());
                cues
            })
        });
        let mut cues = DataCues::new(gap, manifest);
        let binding = cues.bind(&program).unwrap();
        let mut machine = Machine::new();
        g.bench_with_input(BenchmarkId::new("run", n), &n, |b, _| {
            b.iter(|| {
                black_box(
                    machine
                        .run(&program, &binding, &mut cues.as_dyn(), 0)
                        .accepted,
                )
            })
        });
        n *= 10;
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&root);
}

criterion_group!(benches, frontend);
criterion_main!(benches);
