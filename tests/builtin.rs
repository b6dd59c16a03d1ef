//! The compiler's built-in manifests (`compiler/builtin/`, packaged with the crate) are the
//! shipped `heuristics/` files, byte for byte.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice::compiler::builtin;

#[test]
fn built_in_manifests_are_the_shipped_files() {
    for (name, text) in builtin::LIBRARY
        .iter()
        .chain(builtin::DECISIONS)
        .chain(builtin::FALLBACK_DECISIONS)
    {
        let shipped = std::fs::read_to_string(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let file = std::path::Path::new(name)
            .file_name()
            .unwrap()
            .to_string_lossy();
        assert!(
            shipped == *text,
            "compiler/builtin/{file} differs from {name}; copy it: cp {name} compiler/builtin/"
        );
    }
}
