//! Typed decisions → TOML → a few byte edits → check → compile → run.
//!
//! The input is decoded (with `arbitrary`) into a decision over pools of names and the shipped
//! library's own component ids, parameters and values, and often a data file for it; both are
//! rendered as TOML, then the decision's text takes a few byte edits. Most inputs are valid or
//! nearly so, so the fuzzer spends its time in resolution, selection, lowering and the engine
//! rather than in the TOML parser (the `manifest` target covers raw bytes). Nothing may
//! panic, and every promise of `oracles.rs` holds: a clean check compiles, on the data too;
//! the outcome does not depend on layout or key order; a run on the data's own values (or on
//! generated values without data) chooses inside its set and, when it accepts, meets the
//! size and quality requirements.
#![no_main]

#[path = "../oracles.rs"]
mod oracles;

use std::fmt::Write as _;
use std::sync::OnceLock;

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use satisfice_compiler::manifest::{DomainItem, ParamValue, Slot as ManifestSlot};

const DECISIONS: [&str; 4] = ["pick", "take_the_best", "decide_on_room", "other"];
const ALTERNATIVES: [&str; 6] = ["a", "b", "c", "object_1", "room_2", "a b"];
const CUES: [&str; 5] = ["/a", "/b", "/c", "/distance", "/visited"];

#[derive(Debug, Arbitrary)]
struct Input {
    id: u8,
    alternatives: Alternatives,
    cues: Vec<Cue>,
    size: Option<(u8, u8)>,
    quality: Vec<(u8, u8, f64)>,
    slots: [Slot; 7],
    prefer: Vec<(u8, Slot)>,
    max_iterations: Option<u32>,
    data: Option<Data>,
    seed: u64,
    edits: Vec<Edit>,
}

#[derive(Debug, Arbitrary)]
enum Alternatives {
    List(Vec<u8>),
    Host,
    ParentCues,
}

#[derive(Debug, Arbitrary)]
struct Cue {
    id: u8,
    validity: Option<f64>,
    weight: Option<f64>,
    meta: bool,
}

#[derive(Debug, Arbitrary)]
enum Slot {
    Hole,
    Id(u8),
    Table(u8, Vec<(u8, Value)>),
}

#[derive(Debug, Arbitrary)]
enum Value {
    /// One of the parameter's enumerated or domain values.
    Listed(u8),
    Hole,
    Int(i64),
    Bool(bool),
    Symbol(u8),
}

#[derive(Debug, Arbitrary)]
struct Data {
    alternatives: Option<Vec<u8>>,
    cues: Vec<(u8, DataCue)>,
}

#[derive(Debug, Arbitrary)]
enum DataCue {
    Values(Vec<(u8, f64)>),
    Uniform(f64, f64),
}

#[derive(Debug, Arbitrary)]
struct Edit {
    at: u16,
    op: Op,
}

#[derive(Debug, Arbitrary)]
enum Op {
    Delete(u8),
    Insert(u8),
    Replace(u8),
}

/// A component of the shipped library, as the pools see it.
struct Component {
    id: String,
    params: Vec<(String, Vec<String>)>,
}

/// The shipped library's components per slot, with each parameter's values as TOML.
fn library() -> &'static [Vec<Component>; 7] {
    static LIBRARY: OnceLock<[Vec<Component>; 7]> = OnceLock::new();
    LIBRARY.get_or_init(|| {
        let mut slots: [Vec<Component>; 7] = Default::default();
        let Ok(catalog) = satisfice_compiler::Catalog::shipped() else {
            return slots;
        };
        let lib = catalog.library();
        for (s, indices) in lib.by_slot.iter().enumerate() {
            for &i in indices {
                let def = &lib.components[i].def;
                let params = def
                    .params
                    .iter()
                    .map(|p| {
                        let mut values: Vec<String> = p
                            .enumerate
                            .iter()
                            .flatten()
                            .map(ParamValue::to_string)
                            .collect();
                        for item in &p.domain {
                            values.push(match item {
                                DomainItem::Bool(b) => b.to_string(),
                                DomainItem::Symbol(s) => format!("\"{s}\""),
                                DomainItem::Range(r) => r.min.or(r.max).unwrap_or(0).to_string(),
                            });
                        }
                        (p.name.clone(), values)
                    })
                    .collect();
                slots[s].push(Component {
                    id: def.id.clone(),
                    params,
                });
            }
        }
        slots
    })
}

fn pick<T: Copy>(pool: &[T], i: u8) -> T {
    pool[i as usize % pool.len()]
}

fn float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:?}")
    }
}

/// A slot's value as TOML: a hole, a component id, or a table with parameters.
fn slot_value(slot: usize, spec: &Slot) -> String {
    let components = &library()[slot];
    match spec {
        Slot::Hole => "\"?\"".into(),
        Slot::Id(c) | Slot::Table(c, _) if components.is_empty() => format!("\"unknown_{c}\""),
        Slot::Id(c) => format!("\"{}\"", components[*c as usize % components.len()].id),
        Slot::Table(c, params) => {
            let component = &components[*c as usize % components.len()];
            let mut out = format!("{{ component = \"{}\"", component.id);
            let mut seen = Vec::new();
            for (p, value) in params {
                let Some((param, values)) = component
                    .params
                    .get(*p as usize % component.params.len().max(1))
                else {
                    break;
                };
                if seen.contains(param) {
                    continue;
                }
                seen.push(param.clone());
                let v = match value {
                    Value::Listed(k) if !values.is_empty() => {
                        values[*k as usize % values.len()].clone()
                    }
                    Value::Listed(_) | Value::Hole => "\"?\"".into(),
                    Value::Int(i) => i.to_string(),
                    Value::Bool(b) => b.to_string(),
                    Value::Symbol(s) => format!("\"{}\"", pick(&ALTERNATIVES, *s)),
                };
                let _ = write!(out, ", {param} = {v}");
            }
            out.push_str(" }");
            out
        }
    }
}

fn names(list: &[u8]) -> String {
    list.iter()
        .map(|&a| format!("\"{}\"", pick(&ALTERNATIVES, a)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn decision(input: &Input) -> String {
    let mut out = String::new();
    let id = pick(&DECISIONS, input.id);
    let _ = writeln!(out, "kind = \"decision\"\nid = \"{id}\"\n\n[gap]");
    match &input.alternatives {
        Alternatives::List(list) => {
            let _ = writeln!(out, "alternatives = [{}]", names(list));
        }
        Alternatives::Host => out.push_str("alternatives = { from = \"host\" }\n"),
        Alternatives::ParentCues => out.push_str("alternatives = { from = \"parent_cues\" }\n"),
    }
    let mut requirements = Vec::new();
    if let Some((rel, n)) = input.size {
        requirements.push(format!(
            "size = {{ rel = \"{}\", n = {n} }}",
            pick(&["eq", "leq", "geq", "neq"], rel)
        ));
    }
    let quality: Vec<String> = input
        .quality
        .iter()
        .map(|(cue, rel, value)| {
            format!(
                "{{ cue = \"{}\", rel = \"{}\", value = {} }}",
                pick(&CUES, *cue),
                pick(&["at_least", "above", "at_most", "below", "near"], *rel),
                float(*value)
            )
        })
        .collect();
    if !quality.is_empty() {
        requirements.push(format!("quality = [{}]", quality.join(", ")));
    }
    if !requirements.is_empty() {
        let _ = writeln!(out, "requirements = {{ {} }}", requirements.join(", "));
    }
    for cue in &input.cues {
        let _ = writeln!(out, "[[gap.cues]]\nid = \"{}\"", pick(&CUES, cue.id));
        if let Some(v) = cue.validity {
            let _ = writeln!(out, "validity = {}", float(v));
        }
        if let Some(w) = cue.weight {
            let _ = writeln!(out, "weight = {}", float(w));
        }
        if cue.meta {
            out.push_str("meta = \"validity\"\n");
        }
    }
    out.push_str("\n[heuristic]\n");
    for (s, spec) in input.slots.iter().enumerate() {
        let _ = writeln!(
            out,
            "{} = {}",
            ManifestSlot::ALL[s].as_str(),
            slot_value(s, spec)
        );
    }
    if let Some(n) = input.max_iterations {
        let _ = writeln!(out, "max_iterations = {n}");
    }
    if !input.prefer.is_empty() {
        let prefer: Vec<String> = input
            .prefer
            .iter()
            .map(|(s, spec)| slot_value(*s as usize % 7, spec))
            .collect();
        let _ = writeln!(out, "prefer = [{}]", prefer.join(", "));
    }
    out
}

fn data(input: &Input, data: &Data) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "kind = \"data\"\ndecision = \"{}\"",
        pick(&DECISIONS, input.id)
    );
    if let Some(list) = &data.alternatives {
        let _ = writeln!(out, "alternatives = [{}]", names(list));
    }
    for (cue, values) in &data.cues {
        let _ = writeln!(out, "[[cues]]\nid = \"{}\"", pick(&CUES, *cue));
        match values {
            DataCue::Values(values) => {
                let entries: Vec<String> = values
                    .iter()
                    .map(|(a, v)| format!("\"{}\" = {}", pick(&ALTERNATIVES, *a), float(*v)))
                    .collect();
                let _ = writeln!(out, "values = {{ {} }}", entries.join(", "));
            }
            DataCue::Uniform(min, max) => {
                let _ = writeln!(
                    out,
                    "uniform = {{ min = {}, max = {} }}",
                    float(*min),
                    float(*max)
                );
            }
        }
    }
    out
}

/// Applies the edits to the text's bytes; the result is read back as UTF-8, lossily.
fn edit(text: String, edits: &[Edit]) -> String {
    if edits.is_empty() {
        return text;
    }
    let mut bytes = text.into_bytes();
    for e in edits.iter().take(8) {
        let at = e.at as usize % (bytes.len() + 1);
        match e.op {
            Op::Delete(n) => {
                let end = (at + usize::from(n % 16)).min(bytes.len());
                bytes.drain(at..end);
            }
            Op::Insert(b) => bytes.insert(at, b),
            Op::Replace(b) => {
                if let Some(x) = bytes.get_mut(at) {
                    *x = b;
                }
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fuzz_target!(|input: Input| {
    let decision_text = edit(decision(&input), &input.edits);
    let data_text = input.data.as_ref().map(|d| data(&input, d));
    let mut texts = vec![("decision.toml", decision_text.as_str())];
    if let Some(d) = &data_text {
        texts.push(("data.toml", d.as_str()));
    }
    let checked = satisfice_compiler::check::check_texts(&texts);
    let _ = satisfice_cli::render::render_human(&checked.diagnostics, &checked.sources, false);
    if let Err(broken) = oracles::all(&texts, &checked, &[input.seed]) {
        panic!("{broken}");
    }
});
