//! Manifest text → check → compile: nothing the user writes may panic the compiler.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let checked = satisfice_compiler::check::check_texts(&[("fuzz.toml", text)]);
    let _ = satisfice_cli::render::render_human(&checked.diagnostics, &checked.sources, false);
    let _ = satisfice_compiler::diagnostic::render_json(&checked.diagnostics, &checked.sources);
    // The input's own decisions (the built-in ones they call are compiled with them); no
    // catalog is built for an input without any.
    let own = |d: &&satisfice_compiler::resolve::Located<_>| d.file.0 < checked.user_files;
    if !checked.workspace.decisions.iter().any(|d| own(&d)) {
        return;
    }
    let catalog = satisfice_compiler::Catalog::new(&checked.workspace);
    for d in checked.workspace.decisions.iter().filter(own) {
        if let Ok(compiled) = catalog.compile(&d.item.id) {
            assert!(compiled.program.validate().is_ok());
        }
    }
});
