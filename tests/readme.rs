//! README.md's command-line examples: every `$ satisfice ...` line of a `console` block runs,
//! in-process, and prints exactly the lines under it. (Its Rust examples are doc tests.)

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::run;

/// `(command line, expected output)` for each command of each console block.
fn examples(readme: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut in_block = false;
    let mut current: Option<(String, String)> = None;
    for line in readme.lines() {
        if line.starts_with("```console") {
            in_block = true;
            continue;
        }
        if in_block && line.starts_with("```") {
            in_block = false;
            out.extend(current.take());
            continue;
        }
        if !in_block {
            continue;
        }
        if let Some(command) = line.strip_prefix("$ ") {
            out.extend(current.take());
            current = Some((command.to_owned(), String::new()));
        } else if let Some((_, expected)) = current.as_mut() {
            expected.push_str(line);
            expected.push('\n');
        }
    }
    out
}

#[test]
fn every_console_example_prints_what_the_readme_shows() {
    let readme = std::fs::read_to_string("README.md").unwrap();
    let examples = examples(&readme);
    assert!(examples.len() >= 8, "{} examples", examples.len());
    for (command, expected) in examples {
        let words: Vec<&str> = command.split_whitespace().collect();
        assert_eq!(words[0], "satisfice", "{command}");
        let (code, out, err) = run(&words[1..]);
        assert_eq!(code, 0, "{command}\n{err}");
        assert_eq!(out, expected, "{command}");
    }
}
