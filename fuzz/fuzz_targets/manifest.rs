//! Manifest text → check → compile → run: nothing the user writes may panic the compiler,
//! and every promise of `oracles.rs` holds (spans inside the file, a clean check compiles,
//! the outcome does not depend on layout or key order, runs keep the requirements).
#![no_main]

#[path = "../oracles.rs"]
mod oracles;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let texts = [("fuzz.toml", text)];
    let checked = satisfice_compiler::check::check_texts(&texts);
    let _ = satisfice_cli::render::render_human(&checked.diagnostics, &checked.sources, false);
    let seed = data.len() as u64;
    if let Err(broken) = oracles::all(&texts, &checked, &[seed]) {
        panic!("{broken}");
    }
});
