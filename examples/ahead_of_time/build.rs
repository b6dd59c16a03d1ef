//! Compiles the book-search robot's two decisions to Rust modules in `OUT_DIR`, from the
//! manifests in `heuristics/` (cargo runs this again when they change).

use std::path::PathBuf;

use satisfice_compiler::aot::{RustOptions, generate};

fn main() {
    let manifests = [PathBuf::from("../../heuristics")];
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    for (decision, file) in [
        ("decide_on_objects", "objects.rs"),
        ("decide_on_room", "room.rs"),
    ] {
        if let Err(e) = generate(
            &manifests,
            decision,
            &out.join(file),
            &RustOptions::default(),
        ) {
            // A build script reports by failing; the diagnostics say what is wrong and where.
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
