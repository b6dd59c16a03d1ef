//! The fuzz targets' oracles (`fuzz/oracles.rs`) on inputs a fresh clone has: they hold on
//! every seed of the manifest corpus and on every decision shipped with data, and each of them
//! fails on an input that breaks its promise, so a fuzz run that reports nothing has checked
//! something.

use std::path::{Path, PathBuf};

use satisfice::compiler::check::check_texts;
use satisfice::compiler::diagnostic::{Code, Diagnostic};
use satisfice::compiler::manifest::{
    QualityRelation, QualityRequirement, Requirements, SizeRelation, SizeRequirement,
};
use satisfice::compiler::source::FileId;

#[path = "../fuzz/oracles.rs"]
mod oracles;

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

fn tomls(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn holds(texts: &[(&str, &str)], seeds: &[u64]) -> Result<(), String> {
    let checked = check_texts(texts);
    oracles::all(texts, &checked, seeds)
}

#[test]
fn the_oracles_hold_on_every_seed_of_the_manifest_corpus() {
    let mut seeds = 0;
    for path in std::fs::read_dir("fuzz/corpus/manifest").unwrap() {
        let path = path.unwrap().path();
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let name = path.display().to_string();
        holds(&[(name.as_str(), text.as_str())], &[7]).unwrap_or_else(|e| panic!("{name}: {e}"));
        seeds += 1;
    }
    assert!(seeds > 100, "{seeds}");
}

#[test]
fn the_oracles_hold_on_every_decision_shipped_with_data() {
    // Each data file with its decision: `x.data.toml` or `x_data.toml` beside `x.toml`.
    let mut pairs: Vec<(PathBuf, PathBuf)> = Vec::new();
    for dir in ["examples/literature", "tests/data/selection"] {
        for data in tomls(dir) {
            let stem = data.file_name().unwrap().to_string_lossy().into_owned();
            let Some(base) = stem
                .strip_suffix(".data.toml")
                .or_else(|| stem.strip_suffix("_data.toml"))
            else {
                continue;
            };
            let decision = data.with_file_name(format!("{base}.toml"));
            if decision.exists() {
                pairs.push((decision, data));
            }
        }
    }
    assert!(pairs.len() >= 10, "{pairs:?}");
    for (decision, data) in &pairs {
        let (d, x) = (read(decision), read(data));
        let (dn, xn) = (decision.display().to_string(), data.display().to_string());
        holds(
            &[(dn.as_str(), d.as_str()), (xn.as_str(), x.as_str())],
            &[0, 1, 2],
        )
        .unwrap_or_else(|e| panic!("{dn} with {xn}: {e}"));
    }
    // The robot's decisions with the example data.
    let decisions: Vec<(String, String)> = tomls("heuristics/decisions")
        .iter()
        .map(|p| (p.display().to_string(), read(p)))
        .collect();
    for data in tomls("examples/data") {
        let mut texts: Vec<(&str, &str)> = decisions
            .iter()
            .map(|(n, t)| (n.as_str(), t.as_str()))
            .collect();
        let (name, text) = (data.display().to_string(), read(&data));
        texts.push((name.as_str(), text.as_str()));
        holds(&texts, &[1]).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn a_span_outside_its_file_is_caught() {
    let checked = check_texts(&[("a.toml", "kind = \"decision\"\nid = 3\n")]);
    assert!(oracles::spans_inside(&checked.diagnostics, &checked.sources).is_ok());
    let file = FileId(0);
    #[allow(
        clippy::reversed_empty_ranges,
        reason = "a backwards span is what is tested"
    )]
    let spans = [0..999, 5..2];
    for span in spans {
        let bad = Diagnostic::error(Code::Internal, "made up").at(file, span.clone(), "here");
        let e = oracles::spans_inside(&[bad], &checked.sources).unwrap_err();
        assert!(e.contains("is not inside `a.toml`"), "{span:?}: {e}");
    }
    // Inside a multi-byte character.
    let checked = check_texts(&[("é.toml", "# é\n")]);
    let bad = Diagnostic::error(Code::Internal, "made up").at(file, 3..4, "here");
    assert!(oracles::spans_inside(&[bad], &checked.sources).is_err());
}

#[test]
fn a_clean_check_that_does_not_compile_is_caught() {
    let text = read(Path::new("tests/data/selection/pair.toml"));
    let mut checked = check_texts(&[("pair.toml", text.as_str())]);
    assert!(oracles::clean_compiles(&checked).is_ok());
    // What a checker bug would look like: a requirement nothing meets, and no diagnostic.
    let d = &mut checked.workspace.decisions[0].item;
    d.gap.requirements.size = Some(SizeRequirement {
        rel: SizeRelation::Geq,
        n: 1000,
    });
    d.gap.requirements.quality.clear();
    let e = oracles::clean_compiles(&checked).unwrap_err();
    assert!(e.contains("checked clean but does not compile"), "{e}");
}

#[test]
fn reordered_keys_check_the_same_and_a_difference_is_caught() {
    let text = read(Path::new("tests/data/selection/pair.toml"));
    let texts = [("pair.toml", text.as_str())];
    let relaid = oracles::relaid(&texts).unwrap();
    assert_ne!(relaid[0].1, text);
    // The reversed text really is another order: its first key is the original's last.
    assert!(!relaid[0].1.starts_with("kind"), "{}", relaid[0].1);
    let a = check_texts(&texts);
    let b = check_texts(&[("pair.toml", relaid[0].1.as_str())]);
    let (pa, pb) = (
        oracles::clean_compiles(&a).unwrap(),
        oracles::clean_compiles(&b).unwrap(),
    );
    assert!(!pa.is_empty());
    oracles::same_outcome(&a, &pa, &b, &pb).unwrap();
    // A check with an error against a clean one, and two different programs.
    let broken = check_texts(&[("pair.toml", "kind = \"decision\"\n")]);
    assert!(oracles::same_outcome(&a, &pa, &broken, &[]).is_err());
    let other = vec![(pa[0].0.clone(), "{}".to_owned())];
    assert!(oracles::same_outcome(&a, &pa, &a, &other).is_err());
    // Text the toml crate does not read is not relaid.
    assert!(oracles::relaid(&[("x.toml", "a = ")]).is_none());
}

#[test]
fn an_accepted_choice_that_breaks_a_requirement_is_caught() {
    let requirements = Requirements {
        size: Some(SizeRequirement {
            rel: SizeRelation::Eq,
            n: 1,
        }),
        quality: vec![QualityRequirement {
            cue: "/a".into(),
            rel: QualityRelation::AtLeast,
            value: 0.5,
        }],
    };
    let values = [1.0, 0.0];
    let value = |cue: &str, a: usize| (cue == "/a").then(|| values[a]);
    assert!(oracles::accepted_choice_holds("d", &requirements, &[0], value).is_ok());
    let e = oracles::accepted_choice_holds("d", &requirements, &[0, 1], value).unwrap_err();
    assert!(e.contains("accepted 2 alternatives"), "{e}");
    let e = oracles::accepted_choice_holds("d", &requirements, &[1], value).unwrap_err();
    assert!(e.contains("which is not ≥ 0.5"), "{e}");
    // A cue without fixed values (drawn afresh, or the engine's) is not checked.
    assert!(oracles::accepted_choice_holds("d", &requirements, &[1], |_, _| None).is_ok());
}
