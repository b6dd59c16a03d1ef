//! The modules the benches run ahead of time (`benches/generated/`) are what the compiler
//! writes for the benches' programs today (`SATISFICE_BLESS=1 cargo test --test integration generated::`
//! writes them again; `tests/baselines.rs` checks they decide as the machine does), and the
//! build-script helper writes what `compile --emit rust` does.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::bench_common as common;

use satisfice::compiler::aot::{RustOptions, rust_module};

#[test]
fn the_generated_bench_modules_are_fresh() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/generated");
    for (name, program) in common::generated_programs() {
        let options = RustOptions {
            engine: "::satisfice_engine".into(),
            command: "SATISFICE_BLESS=1 cargo test --test integration generated::".into(),
        };
        let text = rust_module(&program, &options).unwrap();
        let path = dir.join(format!("{name}.rs"));
        if std::env::var_os("SATISFICE_BLESS").is_some() {
            std::fs::write(&path, &text).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == text,
            "{} is stale: run `SATISFICE_BLESS=1 cargo test --test integration generated::`",
            path.display()
        );
    }
}

#[test]
fn the_build_script_helper_writes_what_compile_emits() {
    use satisfice::compiler::aot::generate;
    let dir = std::env::temp_dir().join(format!("satisfice-generate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("room.rs");
    let paths = [std::path::PathBuf::from("heuristics")];
    generate(&paths, "decide_on_room", &out, &RustOptions::default()).unwrap();
    let catalog = satisfice::compiler::Catalog::from_paths(&paths).unwrap();
    let program = catalog.compile("decide_on_room").unwrap().program;
    let expected = rust_module(&program, &RustOptions::default()).unwrap();
    assert_eq!(std::fs::read_to_string(&out).unwrap(), expected);
    // A decision the manifests do not declare: the diagnostic, in words, and no file.
    let missing = dir.join("missing.rs");
    let e = generate(&paths, "decide_on_rooms", &missing, &RustOptions::default()).unwrap_err();
    assert!(e.to_string().contains("decide_on_rooms"), "{e}");
    assert!(!missing.exists());
    // Manifests with errors: their diagnostics.
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "kind = \"decision\"\nid = 3\n").unwrap();
    let e = generate(&[bad], "x", &missing, &RustOptions::default()).unwrap_err();
    assert!(e.to_string().contains("satisfice::schema"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
