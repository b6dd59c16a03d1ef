//! Limits at their edges (ERRORS.md, "Limits"): how deep TOML and JSON documents may nest
//! (the parsers' own bounds, reported as syntax errors with the place, never a stack
//! overflow), and how many alternatives, cues, cue values and decisions one check reads. The
//! file-size limit and the environment variables that set the count limits are tested on the
//! binary (`tests/binary.rs`).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice::compiler::check::{check_texts, check_texts_with};
use satisfice::compiler::syntax::limits::Limits;

/// The codes a decision whose `extra` key nests arrays `depth` deep gets, as TOML or JSON.
fn codes(depth: usize, json: bool) -> Vec<String> {
    let nested = format!("{}{}", "[".repeat(depth), "]".repeat(depth));
    let (name, text) = if json {
        (
            "deep.json",
            format!("{{\"kind\": \"decision\", \"id\": \"x\", \"extra\": {nested}}}"),
        )
    } else {
        (
            "deep.toml",
            format!("kind = \"decision\"\nid = \"x\"\nextra = {nested}\n"),
        )
    };
    let checked = check_texts(&[(name, text.as_str())]);
    checked
        .diagnostics
        .iter()
        .map(|d| d.code.as_str().to_owned())
        .collect()
}

/// Whether the document nested `depth` deep gets a syntax error.
fn refused(depth: usize, json: bool) -> bool {
    let code = if json {
        "satisfice::syntax::json"
    } else {
        "satisfice::syntax::toml"
    };
    codes(depth, json).iter().any(|c| c == code)
}

#[test]
fn toml_nests_eighty_deep_and_no_deeper() {
    // At the limit the document parses (and then fails its schema, as it should).
    assert!(!refused(80, false));
    assert!(refused(81, false));
    // Far beyond it: the same diagnostic, no overflow.
    assert!(refused(100_000, false));
}

#[test]
fn json_nests_a_hundred_and_twenty_six_deep_and_no_deeper() {
    assert!(!refused(126, true));
    assert!(refused(127, true));
    assert!(refused(100_000, true));
}

/// Every slot left to the compiler.
const HEURISTIC: &str = "[heuristic]\nupdate_alternatives = \"?\"\nupdate_cues = \"?\"\n\
    assess = \"?\"\naggregate = \"?\"\norder = \"?\"\ntake = \"?\"\naccept = \"?\"\n";

/// A decision over `alternatives` named alternatives and `cues` cues, and its data file.
fn decision_and_data(alternatives: usize, cues: usize) -> (String, String) {
    let names: Vec<String> = (0..alternatives).map(|i| format!("\"a{i}\"")).collect();
    let cue_decls: String = (0..cues)
        .map(|c| format!("[[gap.cues]]\nid = \"/c{c}\"\nvalidity = 0.9\n"))
        .collect();
    let decision = format!(
        "kind = \"decision\"\nid = \"pick\"\n[gap]\nalternatives = [{}]\n{cue_decls}\
         {HEURISTIC}",
        names.join(", ")
    );
    let values: String = (0..alternatives)
        .map(|i| format!("a{i} = {}", i % 3))
        .collect::<Vec<_>>()
        .join(", ");
    let data: String = (0..cues)
        .map(|c| format!("[[cues]]\nid = \"/c{c}\"\nvalues = {{ {values} }}\n"))
        .collect();
    (
        decision,
        format!("kind = \"data\"\ndecision = \"pick\"\n{data}"),
    )
}

/// The codes of a check of `texts` under `limits`.
fn limit_codes(texts: &[(&str, &str)], limits: Limits) -> Vec<String> {
    check_texts_with(texts, limits)
        .diagnostics
        .iter()
        .map(|d| d.code.as_str().to_owned())
        .filter(|c| c.starts_with("satisfice::limit::"))
        .collect()
}

const LOOSE: Limits = Limits {
    alternatives: usize::MAX,
    cues: usize::MAX,
    cue_values: usize::MAX,
    decisions: usize::MAX,
    diagnostics: usize::MAX,
    file_bytes: u64::MAX,
};

#[test]
fn alternatives_cues_and_cue_values_are_read_up_to_their_limits() {
    let (decision, data) = decision_and_data(5, 3);
    let texts = [
        ("pick.toml", decision.as_str()),
        ("data.toml", data.as_str()),
    ];
    // Without limits the pair checks clean.
    let clean = check_texts_with(&texts, LOOSE);
    assert!(clean.diagnostics.is_empty(), "{:?}", clean.diagnostics);
    // At each limit: nothing said.
    let at = Limits {
        alternatives: 5,
        cues: 3,
        cue_values: 15,
        decisions: 1,
        diagnostics: usize::MAX,
        file_bytes: u64::MAX,
    };
    assert!(limit_codes(&texts, at).is_empty());
    // One under: the gap's and the data's alternatives (its `values` tables) are refused.
    let alternatives = limit_codes(
        &texts,
        Limits {
            alternatives: 4,
            ..LOOSE
        },
    );
    assert_eq!(
        alternatives, ["satisfice::limit::alternatives"; 4],
        "the gap's array and the data's three value tables"
    );
    let cues = limit_codes(&texts, Limits { cues: 2, ..LOOSE });
    assert_eq!(
        cues, ["satisfice::limit::cues"; 2],
        "the gap's and the data's"
    );
    let values = limit_codes(
        &texts,
        Limits {
            cue_values: 14,
            ..LOOSE
        },
    );
    assert_eq!(values, ["satisfice::limit::cue-values"]);
}

#[test]
fn a_limit_is_reported_at_the_array_that_is_too_long_with_what_to_set() {
    let (decision, _) = decision_and_data(5, 1);
    let checked = check_texts_with(
        &[("pick.toml", decision.as_str())],
        Limits {
            alternatives: 4,
            ..LOOSE
        },
    );
    let d = checked
        .diagnostics
        .iter()
        .find(|d| d.code.as_str() == "satisfice::limit::alternatives")
        .expect("the limit is reported");
    let span = d.primary.as_ref().expect("at a place").span.clone();
    assert!(decision[span].starts_with("[\"a0\""));
    assert!(
        d.help
            .as_deref()
            .unwrap_or("")
            .contains("SATISFICE_MAX_ALTERNATIVES")
    );
    // Refused before the schema check: nothing else is said about the file.
    assert_eq!(checked.diagnostics.len(), 1, "{:?}", checked.diagnostics);
}

#[test]
fn decisions_are_loaded_up_to_the_limit_and_said_once_beyond_it() {
    let texts: Vec<(String, String)> = (0..4)
        .map(|i| {
            (
                format!("d{i}.toml"),
                format!(
                    "kind = \"decision\"\nid = \"d{i}\"\n[gap]\nalternatives = [\"a\", \"b\"]\n\
                     [[gap.cues]]\nid = \"/c\"\nvalidity = 0.9\n{HEURISTIC}"
                ),
            )
        })
        .collect();
    let texts: Vec<(&str, &str)> = texts
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let at = |decisions| limit_codes(&texts, Limits { decisions, ..LOOSE });
    assert!(at(4).is_empty());
    // The built-in decisions (take_the_best) do not count against it.
    assert!(
        check_texts_with(
            &texts,
            Limits {
                decisions: 4,
                ..LOOSE
            }
        )
        .diagnostics
        .iter()
        .all(|d| !d.code.as_str().starts_with("satisfice::limit"))
    );
    assert_eq!(at(3), ["satisfice::limit::decisions"]);
    assert_eq!(at(1), ["satisfice::limit::decisions"], "said once");
}

#[test]
fn the_default_limits_are_the_documented_ones() {
    let d = Limits::DEFAULT;
    assert_eq!(
        (
            d.alternatives,
            d.cues,
            d.cue_values,
            d.decisions,
            d.diagnostics
        ),
        (1_048_576, 4096, 16_777_216, 65536, 100)
    );
    let errors =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/ERRORS.md")).unwrap();
    for (var, value) in [
        ("SATISFICE_MAX_ALTERNATIVES", "1048576"),
        ("SATISFICE_MAX_CUES", "4096"),
        ("SATISFICE_MAX_CUE_VALUES", "16777216"),
        ("SATISFICE_MAX_DECISIONS", "65536"),
        ("SATISFICE_MAX_DIAGNOSTICS", "100"),
    ] {
        let row = errors
            .lines()
            .find(|l| l.starts_with('|') && l.contains(var))
            .unwrap_or_else(|| panic!("ERRORS.md's limits table has no row for {var}"));
        assert!(row.contains(value), "{row}");
    }
}

#[test]
fn a_file_of_too_many_items_is_refused_before_it_is_parsed() {
    let limits = Limits {
        alternatives: 2,
        cue_values: 3,
        ..LOOSE
    };
    // 2 + 3 + 65536 items at most: `=` and `,` bytes are counted, two in the keys here.
    let limit = 2 + 3 + 65536;
    let text = |k: usize| format!("kind = \"decision\"\nid = \"x\"\n# {}\n", "=".repeat(k));
    let at = text(limit - 2);
    assert!(limit_codes(&[("x.toml", at.as_str())], limits).is_empty());
    let over = text(limit - 1);
    let codes = limit_codes(&[("x.toml", over.as_str())], limits);
    assert_eq!(codes, ["satisfice::limit::items"]);
    // Refused before parsing: nothing else is said about the file.
    let checked = check_texts_with(&[("x.toml", over.as_str())], limits);
    assert_eq!(checked.diagnostics.len(), 1, "{:?}", checked.diagnostics);
}

/// A decision of three alternatives and cue data whose `values` table holds `n` entries, each
/// of them wrong in the same way (`value`).
fn flooded(n: usize, value: &str) -> (String, String) {
    let decision = format!(
        "kind = \"decision\"\nid = \"pick\"\n[gap]\nalternatives = [\"a\", \"b\", \"c\"]\n\
         cues = [{{ id = \"/x\" }}]\n{HEURISTIC}"
    );
    let mut data = String::from(
        "kind = \"data\"\ndecision = \"pick\"\n[[cues]]\nid = \"/x\"\n[cues.values]\n",
    );
    for i in 0..n {
        data.push_str(&format!("v{i} = {value}\n"));
    }
    (decision, data)
}

#[test]
fn a_file_reports_its_first_diagnostics_and_counts_the_rest() {
    // Wrong types (the schema check stops making diagnostics past the limit and counts),
    // non-finite numbers (made, then cut) and syntax errors (the parser's, cut).
    for (value, code) in [
        ("\"high\"", "satisfice::schema::wrong-type"),
        ("nan", "satisfice::schema::non-finite"),
        ("= 1", "satisfice::syntax::toml"),
    ] {
        let (decision, data) = flooded(30, value);
        let texts = [
            ("pick.toml", decision.as_str()),
            ("data.toml", data.as_str()),
        ];
        let limits = Limits {
            diagnostics: 10,
            ..LOOSE
        };
        let checked = check_texts_with(&texts, limits);
        let codes: Vec<&str> = checked
            .diagnostics
            .iter()
            .map(|d| d.code.as_str())
            .collect();
        assert_eq!(codes.len(), 11, "{value}: {codes:?}");
        assert!(codes[..10].iter().all(|c| *c == code), "{value}: {codes:?}");
        let last = checked.diagnostics.last().unwrap();
        assert_eq!(last.code.as_str(), "satisfice::limit::diagnostics");
        // The count is what an uncut check reports beyond the first ten, and the summary
        // stands where the eleventh would.
        let all = check_texts_with(&texts, LOOSE).diagnostics;
        assert!(all.len() >= 30, "{value}: {}", all.len());
        assert_eq!(
            last.message,
            format!(
                "{} more problems in `data.toml` are not shown",
                all.len() - 10
            ),
            "{value}"
        );
        assert_eq!(
            last.primary.as_ref().map(|l| l.span.clone()),
            all[10].primary.as_ref().map(|l| l.span.clone()),
            "{value}"
        );
        assert!(checked.failed(false));
        // At the limit, nothing is cut (a syntax error here is two diagnostics a line).
        let per_line = all.len() / 30;
        let (decision, data) = flooded(10 / per_line, value);
        let texts = [
            ("pick.toml", decision.as_str()),
            ("data.toml", data.as_str()),
        ];
        let checked = check_texts_with(&texts, limits);
        assert_eq!(checked.diagnostics.len(), 10, "{value}");
        assert!(
            checked
                .diagnostics
                .iter()
                .all(|d| d.code.as_str() != "satisfice::limit::diagnostics")
        );
    }
}

#[test]
fn unknown_keys_past_the_limit_are_counted_too() {
    let mut decision = String::from("kind = \"decision\"\nid = \"pick\"\n");
    for i in 0..25 {
        decision.push_str(&format!("extra{i} = 1\n"));
    }
    decision.push_str("[gap]\nalternatives = [\"a\"]\ncues = [{ id = \"/x\" }]\n");
    decision.push_str(HEURISTIC);
    let limits = Limits {
        diagnostics: 5,
        ..LOOSE
    };
    let checked = check_texts_with(&[("pick.toml", decision.as_str())], limits);
    let messages: Vec<&str> = checked
        .diagnostics
        .iter()
        .map(|d| d.message.as_str())
        .collect();
    assert_eq!(messages.len(), 6, "{messages:?}");
    assert_eq!(messages[5], "20 more problems in `pick.toml` are not shown");
}

#[test]
fn a_place_on_a_line_too_long_to_draw_is_given_by_line_and_column() {
    use satisfice_cli::render::render_human;
    let decision = |n: usize| {
        let mut names: Vec<String> = (0..n).map(|i| format!("\"a{i}\"")).collect();
        names.push("\"a0\"".to_owned());
        format!(
            "kind = \"decision\"\nid = \"pick\"\n[gap]\nalternatives = [{}]\n\
             cues = [{{ id = \"/x\" }}]\n{HEURISTIC}",
            names.join(", ")
        )
    };
    // A short line is drawn with the place underlined.
    let short = decision(3);
    let checked = check_texts_with(&[("pick.toml", short.as_str())], LOOSE);
    let drawn = render_human(&checked.diagnostics, &checked.sources, false);
    assert!(drawn.contains("listed again here"), "{drawn}");
    assert!(drawn.contains("alternatives = [\"a0\""), "{drawn}");
    // A line of 20,000 bytes is not: the report names the places and stays short.
    let long = decision(2000);
    let checked = check_texts_with(&[("pick.toml", long.as_str())], LOOSE);
    let drawn = render_human(&checked.diagnostics, &checked.sources, false);
    assert!(drawn.len() < 1000, "{} bytes:\n{drawn}", drawn.len());
    assert!(
        drawn.contains("at pick.toml:4:17: first listed here"),
        "{drawn}"
    );
    assert!(drawn.contains("too long to draw"), "{drawn}");
}
