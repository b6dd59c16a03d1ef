//! The committed schemas must be what the manifest types generate, and every shipped manifest
//! must point its editor at the right one with a `#:schema` line.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::path::{Path, PathBuf};

#[test]
fn committed_schemas_are_fresh() {
    for file in satisfice_cli::schema_files() {
        let path = Path::new("schemas").join(file.file_name);
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == file.text,
            "{} is stale: the manifest types changed. Run `cargo run -- schema` to regenerate it.",
            path.display()
        );
    }
}

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("folder") {
        let path = e.expect("entry").path();
        if path.is_dir() {
            toml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") {
            out.push(path);
        }
    }
}

#[test]
fn shipped_manifests_start_with_a_schema_line_for_their_kind() {
    let mut files = Vec::new();
    toml_files(Path::new("heuristics"), &mut files);
    assert!(!files.is_empty());
    for file in files {
        let text = std::fs::read_to_string(&file).expect("manifest");
        let first = text.lines().next().unwrap_or_default();
        let target = first
            .strip_prefix("#:schema ")
            .unwrap_or_else(|| panic!("{} does not start with `#:schema`", file.display()));
        let resolved = file.parent().expect("parent").join(target);
        assert!(
            resolved.exists(),
            "{}: `{target}` does not exist",
            file.display()
        );
        let kind = text
            .lines()
            .find_map(|l| l.strip_prefix("kind = "))
            .map(|k| k.trim_matches('"'))
            .unwrap_or_else(|| panic!("{} has no kind", file.display()));
        assert!(
            target.ends_with(&format!("/{kind}.schema.json")),
            "{}: kind `{kind}` but schema `{target}`",
            file.display()
        );
    }
}
