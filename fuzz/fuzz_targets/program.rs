//! Program artifact bytes → load → validate → run: a loaded program never panics the engine.
#![no_main]

use libfuzzer_sys::fuzz_target;
use satisfice_engine::program::AlternativesSpec;
use satisfice_engine::{Cue, Machine, Options, TableCue, ValidProgram};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(program) = ValidProgram::from_json(text) else {
        return;
    };
    let Some(entry) = program.entry() else {
        return;
    };
    let n = match &entry.gap.alternatives {
        AlternativesSpec::Named(names) => names.len(),
        _ => 3,
    };
    let Ok(binding) = program.bind(program.cue_names()) else {
        return;
    };
    let mut tables: Vec<TableCue> = (0..binding.len())
        .map(|j| TableCue::new((0..n).map(|i| ((i + j) % 3) as f64 - 1.0).collect()))
        .collect();
    let mut cues: Vec<&mut dyn Cue> = tables.iter_mut().map(|t| t as &mut dyn Cue).collect();
    let options = Options {
        seed: 1,
        alternatives: matches!(entry.gap.alternatives, AlternativesSpec::Host).then_some(n),
    };
    let mut machine = Machine::new();
    let d = machine.run_with(
        &program,
        &binding,
        options,
        &mut cues,
        &mut satisfice_engine::NoObserver,
    );
    assert!(d.choice.iter().all(|&a| (a as usize) < n));
});
