//! Cue data takes a fast path (straight into its manifest type, its document built only when a
//! diagnostic needs a span; `compiler/src/syntax/load.rs`). It must accept what the general
//! path accepts, give the same manifest, and leave every diagnostic as it was: the same code
//! at the same place.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice::compiler::check::check_texts;

const DECISION: &str = r#"kind = "decision"
id = "pick"
[gap]
alternatives = ["a", "b", "c"]
cues = [{ id = "/x" }, { id = "/y" }]
[heuristic]
update_alternatives = "?"
update_cues = "?"
assess = "?"
aggregate = "?"
order = "?"
take = "?"
accept = "?"
"#;

/// Cue data; `kind_line` decides the path: `kind = "data"` is recognised as data and read
/// directly, `kind="data"` (the same TOML) is not, and takes the general path.
fn data(kind_line: &str, x: &str) -> String {
    format!(
        "{kind_line}\ndecision = \"pick\"\n[[cues]]\nid = \"/x\"\nvalues = {{ {x} }}\n\
         [[cues]]\nid = \"/y\"\nuniform = {{ min = 0.0, max = 2 }}\n"
    )
}

/// What a check of the decision and the data says (each code with the text it underlines) and
/// the data manifests it loaded.
fn outcome(data_text: &str, name: &str) -> (Vec<String>, String) {
    let checked = check_texts(&[("pick.toml", DECISION), (name, data_text)]);
    let diagnostics = checked
        .diagnostics
        .iter()
        .map(|d| {
            let span = d.primary.as_ref().map(|l| l.span.clone());
            let underlined = span
                .clone()
                .and_then(|s| data_text.get(s).map(str::to_owned))
                .unwrap_or_default();
            // The two paths' texts differ in their first line, so the place is compared by
            // what it underlines.
            format!("{} {underlined:?}", d.code.as_str())
        })
        .collect();
    let manifests = format!(
        "{:?}",
        checked
            .workspace
            .data
            .iter()
            .map(|d| &d.item)
            .collect::<Vec<_>>()
    );
    (diagnostics, manifests)
}

#[test]
fn clean_data_loads_the_same_on_both_paths() {
    let x = "a = 1, b = 0.5, c = -2";
    let fast = outcome(&data("kind = \"data\"", x), "data.toml");
    let general = outcome(&data("kind=\"data\"", x), "data.toml");
    assert_eq!(fast, general);
    assert!(fast.0.is_empty(), "{:?}", fast.0);
    assert!(fast.1.contains("\"b\": 0.5"), "{}", fast.1);
}

#[test]
fn diagnostics_point_at_the_same_place_on_both_paths() {
    for (x, code) in [
        // Valid for the schema, wrong for the gap: found after the fast path, at a span of
        // the document built on demand.
        (
            "a = 1, b = 0.5, zz = 3",
            "satisfice::resolve::unknown-alternative",
        ),
        ("a = 1, b = 0.5", "satisfice::resolve::bad-cue-data"),
        // Invalid: the fast path declines and the general path reports.
        ("a = 1, b = nan, c = 2", "satisfice::schema::non-finite"),
        (
            "a = 1, b = \"high\", c = 2",
            "satisfice::schema::wrong-type",
        ),
    ] {
        let fast = outcome(&data("kind = \"data\"", x), "data.toml");
        let general = outcome(&data("kind=\"data\"", x), "data.toml");
        assert_eq!(fast, general, "{x}");
        assert!(
            fast.0.iter().any(|d| d.starts_with(code)),
            "{x}: {:?}",
            fast.0
        );
        // Every diagnostic about the data underlines something in it.
        for d in &fast.0 {
            assert!(!d.ends_with(" \"\""), "{x}: {d}");
        }
    }
}

#[test]
fn json_data_loads_the_same_on_both_paths() {
    let body = r#""decision": "pick", "cues": [
        {"id": "/x", "values": {"a": 1, "b": 0.5, "c": -2}},
        {"id": "/y", "uniform": {"min": 0, "max": 2}}]}"#;
    let fast = outcome(&format!("{{\"kind\": \"data\", {body}"), "data.json");
    let general = outcome(&format!("{{\"kind\" : \"data\", {body}"), "data.json");
    assert_eq!(fast, general);
    assert!(fast.0.is_empty(), "{:?}", fast.0);
    // A JSON value of the wrong type: the general path's diagnostic either way.
    let bad = r#""decision": "pick", "cues": [{"id": "/x", "values": {"a": "high"}}]}"#;
    let fast = outcome(&format!("{{\"kind\": \"data\", {bad}"), "data.json");
    let general = outcome(&format!("{{\"kind\" : \"data\", {bad}"), "data.json");
    assert_eq!(fast, general);
    assert!(!fast.0.is_empty());
}

#[test]
fn json_names_given_twice_keep_the_last_value_on_both_paths() {
    // The fast path leaves a repeated name to the general path, which reads a JSON object
    // as JSON does: the last value wins.
    let body = r#""decision": "pick", "cues": [
        {"id": "/x", "values": {"a": 1, "b": 0.5, "c": -2, "a": 7}},
        {"id": "/y", "uniform": {"min": 0, "max": 2}}]}"#;
    let fast = outcome(&format!("{{\"kind\": \"data\", {body}"), "data.json");
    let general = outcome(&format!("{{\"kind\" : \"data\", {body}"), "data.json");
    assert_eq!(fast, general);
    assert!(fast.0.is_empty(), "{:?}", fast.0);
    assert!(fast.1.contains("\"a\": 7.0"), "{}", fast.1);
}

#[test]
fn data_far_off_its_decision_names_ten_and_counts_the_rest() {
    // Data for another decision: every name unknown, every alternative missing. Ten unknown
    // names are reported one by one (each with its "did you mean" search over the
    // alternatives), the rest counted in one diagnostic, and the missing list is cut the same
    // way, so the report and the time to make it stay linear in the file.
    let names: Vec<String> = (0..25).map(|i| format!("other{i} = {i}")).collect();
    let text = data("kind = \"data\"", &names.join(", "));
    let (diagnostics, _) = outcome(&text, "data.toml");
    let unknown: Vec<&String> = diagnostics
        .iter()
        .filter(|d| d.starts_with("satisfice::resolve::unknown-alternative"))
        .collect();
    assert_eq!(unknown.len(), 11, "{diagnostics:?}");
    let checked = check_texts(&[("pick.toml", DECISION), ("data.toml", &text)]);
    let messages: Vec<&str> = checked
        .diagnostics
        .iter()
        .map(|d| d.message.as_str())
        .collect();
    assert!(
        messages
            .iter()
            .any(|m| m.starts_with("15 more names in cue `/x` are not alternatives")),
        "{messages:?}"
    );
    assert!(
        messages.contains(&"cue `/x` has no value for `a`, `b`, `c`"),
        "{messages:?}"
    );
    // A long missing list is cut after ten names.
    let decision = DECISION.replace(
        "alternatives = [\"a\", \"b\", \"c\"]",
        &format!(
            "alternatives = [{}]",
            (0..14)
                .map(|i| format!("\"m{i}\""))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    );
    let checked = check_texts(&[("pick.toml", &decision), ("data.toml", &text)]);
    let missing: Vec<&str> = checked
        .diagnostics
        .iter()
        .map(|d| d.message.as_str())
        .filter(|m| m.starts_with("cue `/x` has no value for"))
        .collect();
    assert_eq!(
        missing,
        [
            "cue `/x` has no value for `m0`, `m1`, `m2`, `m3`, `m4`, `m5`, `m6`, `m7`, `m8`, `m9`, 4 more"
        ]
    );
}

#[test]
fn a_name_given_twice_through_the_api_is_reported() {
    use satisfice::compiler::manifest::CueValues;
    use satisfice::compiler::resolve::{Input, resolve};
    use satisfice::compiler::syntax::load::{Loaded, Manifest, Validators};

    let validators = Validators::new().unwrap();
    let mut loaded = Loaded::default();
    for (name, text) in satisfice::compiler::shipped::LIBRARY {
        loaded.load_text(name, (*text).to_owned(), &validators);
    }
    loaded.load_text("pick.toml", DECISION.to_owned(), &validators);
    loaded.load_text(
        "data.toml",
        data("kind = \"data\"", "a = 1, b = 0.5, c = -2"),
        &validators,
    );
    assert!(loaded.diagnostics.is_empty(), "{:?}", loaded.diagnostics);
    // A host builds the values itself and gives `a` twice.
    for m in &mut loaded.manifests {
        if let Manifest::Data(_, data) = m {
            data.cues[0].values = Some(CueValues::from_iter([
                ("a", 1.0),
                ("b", 0.5),
                ("a", 2.0),
                ("c", -2.0),
            ]));
        }
    }
    let mut diagnostics = Vec::new();
    let ws = resolve(
        Input {
            manifests: &loaded.manifests,
            ..Input::default()
        },
        &loaded.sources,
        &mut diagnostics,
    );
    let codes: Vec<(&str, &str)> = diagnostics
        .iter()
        .map(|d| (d.code.as_str(), d.message.as_str()))
        .collect();
    assert_eq!(
        codes,
        [(
            "satisfice::resolve::duplicate-id",
            "alternative `a` is given two values"
        )]
    );
    assert!(ws.data.is_empty());
}
