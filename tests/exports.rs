//! `satisfice export` in its three formats for every shipped decision, the DOT rendered by
//! graphviz (an ignored test: graphviz may be missing; `.ci/run` runs it), the BehaviorTree.CPP XML well-formed,
//! every node declared, and read back by `satisfice import` to the same assembly: the
//! imported heuristic compiles to the same program.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use common::run;

const DECISIONS: [&str; 2] = ["decide_on_objects", "decide_on_room"];

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("satisfice-export-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn dot_and_mermaid_draw_every_shipped_decision() {
    for d in DECISIONS {
        let (code, dot, err) = run(&["export", d, "--to", "dot"]);
        assert_eq!(code, 0, "{err}");
        assert!(
            dot.contains("digraph satisfice") && dot.contains("UPDATE_ALTERNATIVES"),
            "{dot}"
        );
        assert!(dot.contains("not accepted, iteration <"), "{dot}");
        let (code, mermaid, _) = run(&["export", d, "--to", "mermaid"]);
        assert_eq!(code, 0);
        assert!(
            mermaid.contains("flowchart TD") && mermaid.contains("-->|accepted|"),
            "{mermaid}"
        );
    }
    // The nested meta-decision is a cluster of its own, called from update_cues.
    let (_, dot, _) = run(&["export", "decide_on_room", "--to", "dot"]);
    assert!(
        dot.contains("take_the_best (at most") && dot.contains("d0_update_cues -> d1_start"),
        "{dot}"
    );
}

#[test]
#[ignore = "needs graphviz (`dot`), which a fresh clone's machine may lack; .ci/run installs it and runs this"]
fn graphviz_renders_every_dot_export() {
    let dir = scratch("dot");
    for d in DECISIONS {
        let (code, dot, err) = run(&["export", d, "--to", "dot"]);
        assert_eq!(code, 0, "{err}");
        let path = dir.join(format!("{d}.dot"));
        std::fs::write(&path, &dot).unwrap();
        let out = std::process::Command::new("dot")
            .arg("-Tsvg")
            .arg(&path)
            .output()
            .unwrap_or_else(|e| panic!("graphviz (`dot`) is not installed: {e}"));
        assert!(
            out.status.success(),
            "dot failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("<svg"));
    }
}

#[test]
fn btcpp_trees_are_well_formed_declared_and_round_trip() {
    let dir = scratch("btcpp");
    for d in DECISIONS {
        let (code, xml, err) = run(&["export", d, "--to", "btcpp"]);
        assert_eq!(code, 0, "{err}");
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let root = doc.root_element();
        assert_eq!(root.attribute("BTCPP_format"), Some("4"));
        let model = root
            .children()
            .find(|n| n.has_tag_name("TreeNodesModel"))
            .unwrap();
        let declared: Vec<(&str, Vec<&str>)> = model
            .children()
            .filter(|n| n.is_element())
            .map(|n| {
                let ports = n
                    .children()
                    .filter(|p| p.has_tag_name("input_port"))
                    .filter_map(|p| p.attribute("name"))
                    .collect();
                (n.attribute("ID").unwrap(), ports)
            })
            .collect();
        for tree in root.children().filter(|n| n.has_tag_name("BehaviorTree")) {
            let sequence = tree
                .descendants()
                .find(|n| n.has_tag_name("Sequence"))
                .unwrap();
            for node in sequence.children().filter(|n| n.is_element()) {
                let ty = if node.has_tag_name("SubTree") {
                    node.attribute("ID").unwrap()
                } else {
                    node.tag_name().name()
                };
                let (_, ports) = declared
                    .iter()
                    .find(|(id, _)| *id == ty)
                    .unwrap_or_else(|| panic!("{ty} is not declared"));
                for a in node.attributes().filter(|a| a.name() != "ID") {
                    assert!(ports.contains(&a.name()), "{ty} has no port {}", a.name());
                }
            }
        }
        // Import: the heuristic read back compiles to the same program.
        let path = dir.join(format!("{d}.xml"));
        std::fs::write(&path, &xml).unwrap();
        let (code, heuristic, err) = run(&["import", "--from", "btcpp", path.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        let entry = heuristic.split("\n# decision").next().unwrap();
        let original = std::fs::read_to_string(format!("heuristics/decisions/{d}.toml")).unwrap();
        let head = original.split("\n[heuristic]").next().unwrap();
        let rebuilt = format!(
            "{}\n{}",
            head.replace(&format!("id = \"{d}\""), "id = \"rebuilt\""),
            entry.trim_start_matches(|c| c != '[')
        );
        let manifests = dir.join(format!("{d}-rebuilt.toml"));
        std::fs::write(&manifests, &rebuilt).unwrap();
        let a = dir.join(format!("{d}-a.json"));
        let b = dir.join(format!("{d}-b.json"));
        let (code, _, err) = run(&["compile", d, "-o", a.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        let (code, _, err) = run(&[
            "compile",
            "rebuilt",
            "--manifests",
            "heuristics",
            "--manifests",
            manifests.to_str().unwrap(),
            "-o",
            b.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{rebuilt}\n{err}");
        let strip = |p: &std::path::Path| {
            std::fs::read_to_string(p)
                .unwrap()
                .replace("\"rebuilt\"", &format!("\"{d}\""))
        };
        assert_eq!(
            strip(&a),
            strip(&b),
            "{d}: the imported assembly compiles differently"
        );
    }
}

#[test]
fn a_tree_that_is_not_ours_gets_a_diagnostic_with_its_line() {
    let dir = scratch("foreign");
    let foreign = dir.join("foreign.xml");
    std::fs::write(
        &foreign,
        "<?xml version=\"1.0\"?>\n<root BTCPP_format=\"4\">\n  <BehaviorTree ID=\"patrol\">\n    <Sequence>\n      <MoveBase goal=\"kitchen\"/>\n    </Sequence>\n  </BehaviorTree>\n</root>\n",
    )
    .unwrap();
    let (code, _, err) = run(&["import", "--from", "btcpp", foreign.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("satisfice::import::not-our-tree") && err.contains("RetryUntilSuccessful"),
        "{err}"
    );
    assert!(
        err.contains("foreign.xml:3:"),
        "the line of the tree: {err}"
    );
    let broken = dir.join("broken.xml");
    std::fs::write(
        &broken,
        "<root BTCPP_format=\"4\">\n  <BehaviorTree ID=\"x\">\n</root>\n",
    )
    .unwrap();
    let (code, _, err) = run(&["import", "--from", "btcpp", broken.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("not well-formed XML") && err.contains("broken.xml:3:"),
        "{err}"
    );
}

#[test]
fn export_writes_files_and_never_over_files_it_did_not_write() {
    let dir = scratch("files");
    let out = dir.join("room.dot");
    let p = out.to_str().unwrap();
    let (code, _, err) = run(&["export", "decide_on_room", "--to", "dot", "-o", p]);
    assert_eq!(code, 0, "{err}");
    let (code, _, _) = run(&["export", "decide_on_room", "--to", "dot", "-o", p]);
    assert_eq!(code, 0, "it replaces its own file");
    std::fs::write(&out, "my notes").unwrap();
    let (code, _, err) = run(&["export", "decide_on_room", "--to", "dot", "-o", p]);
    assert_eq!(code, 1);
    assert!(err.contains("cli::output-exists"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "my notes");
    let (code, _, err) = run(&["export", "decide_on_kitchen", "--to", "dot"]);
    assert_eq!(code, 1);
    assert!(err.contains("cli::no-such-decision"), "{err}");
}

#[test]
fn the_committed_examples_are_what_export_writes() {
    for (to, ext) in [("dot", "dot"), ("mermaid", "mmd"), ("btcpp", "xml")] {
        let (code, out, _) = run(&["export", "decide_on_room", "--to", to]);
        assert_eq!(code, 0);
        let path = format!("examples/exports/decide_on_room.{ext}");
        let committed = std::fs::read_to_string(&path).unwrap();
        assert!(
            committed == out,
            "{path} is stale: run `cargo run -- export decide_on_room --to {to} -o {path} --force` (and `dot -Tsvg` for the picture)"
        );
    }
}
