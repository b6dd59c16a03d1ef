//! The one-pass TOML cue-data reader (`compiler/src/syntax/data_reader.rs`) against the
//! general TOML parser: whatever the reader accepts, the parser accepts too, to the same
//! manifest with the same bits in every number. Checked on generated files that mix the
//! shapes the reader reads with the ones it must leave to the parser, and on byte edits of a
//! plain file; the `data_reader` fuzz target does the same on arbitrary input.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use satisfice::compiler::manifest::DataManifest;
use satisfice::compiler::syntax::data_reader::read_toml;

/// The engine's seeded generator, so every run checks the same files.
struct Rng(satisfice::engine::Rng);

impl Rng {
    fn seeded(seed: u64) -> Rng {
        Rng(satisfice::engine::Rng::new(seed))
    }

    fn below(&mut self, n: usize) -> usize {
        self.0.below(n as u64) as usize
    }

    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }

    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
}

/// A manifest written out with every number's bits, so `0.0` and `-0.0` differ.
fn exact(m: &DataManifest) -> String {
    let mut out = format!("{} {:?}", m.decision, m.alternatives);
    for c in &m.cues {
        out.push_str(&format!("\n{} {:?}", c.id, c.uniform));
        if let Some(values) = &c.values {
            for (name, v) in values.iter() {
                out.push_str(&format!(" {name:?}={:x}", v.to_bits()));
            }
        }
    }
    out
}

/// Reader and parser on one text: if the reader reads it, the parser reads the same.
/// Returns whether the reader read it.
fn agree(text: &str) -> bool {
    let Some(fast) = read_toml(text) else {
        return false;
    };
    if repeats_a_name(&fast) {
        // The reader leaves repeated names to the loader, which sends the file to the
        // parser; TOML refuses a key given twice.
        assert!(toml::from_str::<DataManifest>(text).is_err(), "{text}");
        return false;
    }
    let general: DataManifest = match toml::from_str(text) {
        Ok(m) => m,
        Err(e) => panic!("the reader accepted what the parser refuses ({e}):\n{text}"),
    };
    assert_eq!(exact(&fast), exact(&general), "read differently:\n{text}");
    true
}

fn repeats_a_name(m: &DataManifest) -> bool {
    m.cues
        .iter()
        .filter_map(|c| c.values.as_ref())
        .any(|v| v.repeats_a_name())
}

/// Numbers the reader reads and numbers it must leave to the parser.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "+0",
    "1",
    "-17",
    "+3",
    "0.5",
    "-0.0",
    "+1.25",
    "1e5",
    "1E-05",
    "1.5e+3",
    "6.02e23",
    "0.1",
    "0.30000000000000004",
    "2.2250738585072014e-308",
    "4.9e-324",
    "9223372036854775807",
    "-9223372036854775808",
    "9223372036854775808",
    "1e400",
    "00",
    "01",
    "01.5",
    "1.",
    ".5",
    "1e",
    "1e+",
    "1_000",
    "1__0",
    "0x10",
    "0o7",
    "0b1",
    "inf",
    "-inf",
    "nan",
    "+nan",
    "\"1\"",
    "true",
    "1979-05-27",
    "[1]",
    "{ x = 1 }",
    "1 2",
    "1,",
];

const NAMES: &[&str] = &[
    "a",
    "b",
    "alt-1",
    "under_score",
    "42",
    "true",
    "\"quoted\"",
    "\"with space\"",
    "\"é\"",
    "\"\"",
    "\"a\"",
    "\"esc\\\"aped\"",
    "'literal'",
    "dotted.key",
    "a b",
    "\"\"\"multi\"\"\"",
];

const GAPS: &[&str] = &["", " ", "\t", "  \t "];

/// Comments, the last one refused (a control character).
const COMMENTS: &[&str] = &["", "", "", " # note", "# x", " #\tnote é", " # bell\u{7}"];

/// Line ends, the last one refused (a lone carriage return).
const ENDS: &[&str] = &["\n", "\n", "\n", "\r\n", "\n\n", "\n# line\n", "\r"];

/// How often, in percent, the generator takes a refused variant at each choice.
const ODD: usize = 2;

/// The first item of `plain` most of the time, any of `plain` often, and one of `odd` (the
/// variants the reader must leave to the parser) at the rate [`ODD`].
fn choose<'a>(rng: &mut Rng, plain: &[&'a str], odd: &[&'a str]) -> &'a str {
    if !odd.is_empty() && rng.chance(ODD) {
        rng.pick(odd)
    } else {
        rng.pick(plain)
    }
}

/// One line: indentation, the body, a comment, a line end.
fn line(rng: &mut Rng, t: &mut String, body: &str) {
    t.push_str(rng.pick(GAPS));
    t.push_str(body);
    t.push_str(choose(
        rng,
        &COMMENTS[..COMMENTS.len() - 1],
        &COMMENTS[COMMENTS.len() - 1..],
    ));
    t.push_str(choose(
        rng,
        &ENDS[..ENDS.len() - 1],
        &ENDS[ENDS.len() - 1..],
    ));
}

/// `=` with spaces or tabs around it.
fn eq(rng: &mut Rng) -> String {
    format!("{}={}", rng.pick(GAPS), rng.pick(GAPS))
}

/// A data file built from the pools above: mostly the plain shape, with the odd part the
/// reader must refuse.
fn generate(rng: &mut Rng) -> String {
    let mut t = String::new();
    let kind = choose(rng, &["data"], &["dat", "decision"]);
    let decision = choose(rng, &["pick", "é", ""], &[]);
    let mut top = vec![
        format!("kind{}\"{kind}\"", eq(rng)),
        format!("decision{}\"{decision}\"", eq(rng)),
    ];
    if rng.chance(40) {
        let n = rng.below(4);
        let sep = choose(rng, &[", ", ",", ",\n  ", " ,\n", ", # c\n"], &[" ", ",,"]);
        let items: Vec<String> = (0..n).map(|i| format!("\"a{i}\"")).collect();
        let trailing = if rng.chance(30) { "," } else { "" };
        let open = choose(rng, &["", " ", "\n"], &["'x', "]);
        let close = choose(rng, &["", " ", "\n"], &[", 1"]);
        top.push(format!(
            "alternatives{}[{open}{}{trailing}{close}]",
            eq(rng),
            items.join(sep)
        ));
    }
    if rng.chance(ODD) {
        top.push(
            rng.pick(&["kind = \"data\"", "extra = 1", "decision = 'pick'"])
                .to_owned(),
        );
    }
    if rng.chance(10) {
        top.swap(0, 1);
    }
    for kv in &top {
        line(rng, &mut t, kv);
    }
    let cues = choose(rng, &["1", "2", "3"], &["0"]).parse().unwrap_or(0);
    for c in 0..cues {
        let header = choose(rng, &["[[cues]]"], &["[[ cues ]]", "[cues]", "[[cues]] x"]);
        line(rng, &mut t, header);
        if !rng.chance(ODD) {
            let id = format!("id{}\"/c{c}\"", eq(rng));
            line(rng, &mut t, &id);
        }
        if rng.chance(ODD) {
            let extra = rng.pick(&["id = \"/again\"", "uniform = { min = 0, max = 1 }"]);
            line(rng, &mut t, extra);
        }
        if rng.chance(30) {
            // README's shape: the values as an inline table on one line.
            let items: Vec<String> = (0..rng.below(6))
                .map(|i| {
                    let own = format!("n{i}");
                    let name = if rng.chance(70) {
                        own
                    } else {
                        choose(rng, &NAMES[..9], &NAMES[9..]).to_owned()
                    };
                    let number = choose(rng, &NUMBERS[..19], &NUMBERS[19..]);
                    format!("{name}{}{number}", eq(rng))
                })
                .collect();
            let sep = choose(rng, &[", ", ",", " , ", ",\t"], &[",\n", ",,", " "]);
            let open = choose(rng, &["{ ", "{"], &["{\n"]);
            let close = choose(rng, &[" }", "}"], &[", }", "\n}"]);
            let body = format!("values{}{open}{}{close}", eq(rng), items.join(sep));
            line(rng, &mut t, &body);
            if rng.chance(ODD) {
                line(rng, &mut t, "[cues.values]");
            }
        } else if rng.chance(90) {
            let header = choose(
                rng,
                &["[cues.values]"],
                &["[cues . values]", "[cues.uniform]"],
            );
            line(rng, &mut t, header);
            for i in 0..rng.below(6) {
                // Names of their own mostly (a name given twice is refused), now and then
                // one from the pool, which may repeat.
                let own = format!("n{i}");
                let name = if rng.chance(70) {
                    own.as_str()
                } else {
                    choose(rng, &NAMES[..9], &NAMES[9..])
                };
                let number = choose(rng, &NUMBERS[..19], &NUMBERS[19..]);
                let value = format!("{name}{}{number}", eq(rng));
                line(rng, &mut t, &value);
            }
        }
        if rng.chance(ODD) {
            line(rng, &mut t, "[cues.values]");
        }
    }
    if rng.chance(10) {
        t.pop();
    }
    t
}

#[test]
fn the_reader_reads_what_the_parser_reads_the_same_way() {
    let mut rng = Rng::seeded(1);
    let (mut read, mut total) = (0, 0);
    for _ in 0..20_000 {
        let text = generate(&mut rng);
        total += 1;
        if agree(&text) {
            read += 1;
        }
    }
    eprintln!("the reader read {read} of {total} generated files");
    // The generator is mostly the plain shape, so the reader must read a good share; far
    // fewer would mean the comparison checks little.
    assert!(read * 5 > total, "the reader read {read} of {total} files");
    assert!(
        read * 10 < total * 9,
        "the reader read {read} of {total}: too few odd files"
    );
}

#[test]
fn byte_edits_of_a_plain_file_never_make_the_reader_and_parser_differ() {
    let plain = "kind = \"data\"\ndecision = \"pick\"\nalternatives = [\"a\", \"b\"]\n\n\
                 [[cues]]\nid = \"/x\"\n[cues.values]\na = 1.5\n\"b\" = -2 # two\n\n\
                 [[cues]]\nid = \"/y\"\n[cues.values]\na = 0\nb = 1e-3\n\n\
                 [[cues]]\nid = \"/z\"\nvalues = { a = 3, \"b\" = 0.25 }\n";
    assert!(agree(plain), "the plain file must be read");
    let bytes: &[u8] = b" \t\n\r#=\"'[].,-+_0123456789eE.abxyz\\{}\x07\x7f\xc3\xa9";
    let mut rng = Rng::seeded(7);
    let mut read = 0;
    for _ in 0..20_000 {
        let mut text = plain.as_bytes().to_vec();
        for _ in 0..1 + rng.below(3) {
            let at = rng.below(text.len() + 1);
            match rng.below(3) {
                0 if at < text.len() => {
                    text.remove(at);
                }
                1 if at < text.len() => text[at] = bytes[rng.below(bytes.len())],
                _ => text.insert(at, bytes[rng.below(bytes.len())]),
            }
        }
        if let Ok(text) = String::from_utf8(text) {
            if agree(&text) {
                read += 1;
            }
        }
    }
    assert!(read > 1000, "only {read} edited files were read");
}

#[test]
fn the_reader_reads_the_benchmark_shape_and_a_large_file() {
    let mut t = String::from("kind = \"data\"\ndecision = \"big\"\n");
    for j in 0..3 {
        t.push_str(&format!("\n[[cues]]\nid = \"/c{j}\"\n[cues.values]\n"));
        for i in 0..10_000 {
            t.push_str(&format!(
                "a{i} = {}\n",
                ((i * 31 + j * 17) % 1000) as f64 / 1000.0
            ));
        }
    }
    assert!(agree(&t));
    // The same values in README's shape, as `benches/frontend.rs` writes `data_inline.toml`.
    let mut inline = String::from("kind = \"data\"\ndecision = \"big\"\n");
    for j in 0..3 {
        inline.push_str(&format!("\n[[cues]]\nid = \"/c{j}\"\nvalues = {{ "));
        for i in 0..10_000 {
            let sep = if i == 0 { "" } else { ", " };
            let v = ((i * 31 + j * 17) % 1000) as f64 / 1000.0;
            inline.push_str(&format!("{sep}a{i} = {v}"));
        }
        inline.push_str(" }\n");
    }
    assert!(agree(&inline));
    assert_eq!(
        exact(&read_toml(&inline).unwrap()),
        exact(&read_toml(&t).unwrap())
    );
    let m = read_toml(&t).unwrap();
    assert_eq!(m.cues.len(), 3);
    let values = m.cues[2].values.as_ref().unwrap();
    assert_eq!(values.len(), 10_000);
    assert_eq!(values.name(9_999), Some("a9999"));
    assert_eq!(values.get("a3"), Some(0.127));
}

#[test]
fn the_reader_reads_readmes_data_format_in_every_shipped_example() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["examples/data", "examples/literature"] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml")
                && path.to_string_lossy().ends_with(".data.toml") == (dir == "examples/literature")
            {
                files.push(path);
            }
        }
    }
    assert!(files.len() >= 10, "{files:?}");
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            agree(&text),
            "the reader left {} to the parser",
            path.display()
        );
    }
}
