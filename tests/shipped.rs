//! The compiler's built-in manifests (`compiler/shipped/`, packaged with the crate) are the
//! shipped `heuristics/` files, byte for byte.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice::compiler::shipped;

#[test]
fn built_in_manifests_are_the_shipped_files() {
    for (name, text) in shipped::LIBRARY
        .iter()
        .chain(shipped::DECISIONS)
        .chain(shipped::FALLBACK_DECISIONS)
    {
        let shipped = std::fs::read_to_string(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let file = std::path::Path::new(name)
            .file_name()
            .unwrap()
            .to_string_lossy();
        assert!(
            shipped == *text,
            "compiler/shipped/{file} differs from {name}; copy it: cp {name} compiler/shipped/"
        );
    }
}
