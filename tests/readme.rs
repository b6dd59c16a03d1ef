//! The manifest examples in README.md must be valid: the library example checks clean alone,
//! and the decision and data examples check clean against the built-in library.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice::compiler::check::check_texts;
use satisfice_cli::render::render_human;

fn toml_blocks(markdown: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in markdown.lines() {
        match (&mut current, line.trim_end()) {
            (None, "```toml") => current = Some(String::new()),
            (Some(block), "```") => {
                blocks.push(std::mem::take(block));
                current = None;
            }
            (Some(block), text) => {
                block.push_str(text);
                block.push('\n');
            }
            (None, _) => {}
        }
    }
    blocks
}

#[test]
fn readme_examples_check_clean() {
    let readme = std::fs::read_to_string("README.md").expect("README.md");
    let blocks = toml_blocks(&readme);
    let of_kind = |kind: &str| -> Vec<&String> {
        blocks
            .iter()
            .filter(|b| b.contains(&format!("kind = \"{kind}\"")))
            .collect()
    };
    let library = of_kind("library");
    let decision = of_kind("decision");
    let data = of_kind("data");
    assert_eq!((library.len(), decision.len(), data.len()), (1, 1, 1));

    let checked = check_texts(&[("README library", library[0])]);
    assert!(
        checked.diagnostics.is_empty(),
        "{}",
        render_human(&checked.diagnostics, &checked.sources, false)
    );

    let ttb = std::fs::read_to_string("heuristics/decisions/take_the_best.toml").expect("ttb");
    let checked = check_texts(&[
        ("README decision", decision[0]),
        ("README data", data[0]),
        ("take_the_best.toml", &ttb),
    ]);
    assert!(
        checked.diagnostics.is_empty(),
        "{}",
        render_human(&checked.diagnostics, &checked.sources, false)
    );
}
