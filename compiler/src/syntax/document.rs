//! TOML and JSON to the spanned document ([`Node`]), and the document to JSON for the schema
//! check.

use std::collections::HashSet;
use std::ops::Range;

use serde_json::Value;

use crate::diagnostic::{Code, Diagnostic};
use crate::source::{Entry, FileId, Node, NodeValue, Path, Seg};

/// The byte offset of a 1-based line and column.
pub(super) fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    (line_start + column.saturating_sub(1)).min(text.len())
}

/// A JSON value as a document tree, without spans.
pub(super) fn json_node(value: &Value) -> Node {
    let value = match value {
        Value::Null => NodeValue::String(String::new()),
        Value::Bool(b) => NodeValue::Bool(*b),
        Value::Number(n) => match n.as_i64() {
            Some(i) => NodeValue::Integer(i),
            None => NodeValue::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        Value::String(s) => NodeValue::String(s.clone()),
        Value::Array(items) => NodeValue::Array(items.iter().map(json_node).collect()),
        Value::Object(map) => NodeValue::Table(
            map.iter()
                .map(|(k, v)| Entry {
                    key: k.clone(),
                    key_span: 0..0,
                    value: json_node(v),
                })
                .collect(),
        ),
    };
    Node { span: 0..0, value }
}

/// The document of a TOML text that parses without errors (for a file whose document was not
/// built when it was loaded).
pub(super) fn toml_doc(text: &str) -> Option<Node> {
    let (doc, errors) = toml::de::DeTable::parse_recoverable(text);
    errors
        .is_empty()
        .then(|| table_node(doc.span(), doc.get_ref()))
}

/// The document of a JSON text that parses, with the span of every key and value.
pub(super) fn json_doc(text: &str) -> Option<Node> {
    let value = serde_json::from_str::<Value>(text).ok()?;
    Some(json_spanned(text).unwrap_or_else(|| json_node(&value)))
}

/// The spanned document of a JSON text that `serde_json` has parsed (so it is valid JSON, at
/// most 128 levels deep): every key and value with its byte range, values as [`json_node`]
/// makes them (a repeated key keeps its last value, as `serde_json` does). `None` if the
/// text is not what it should be, which the caller answers with the unspanned document.
pub(super) fn json_spanned(text: &str) -> Option<Node> {
    let mut s = Spanner {
        text,
        bytes: text.as_bytes(),
        at: 0,
    };
    let node = s.value()?;
    s.space();
    (s.at == s.bytes.len()).then_some(node)
}

/// A cursor over a valid JSON text.
struct Spanner<'t> {
    text: &'t str,
    bytes: &'t [u8],
    at: usize,
}

impl Spanner<'_> {
    fn space(&mut self) {
        while matches!(self.bytes.get(self.at), Some(b' ' | b'\n' | b'\r' | b'\t')) {
            self.at += 1;
        }
    }

    fn eat(&mut self, byte: u8) -> Option<()> {
        self.space();
        (self.bytes.get(self.at) == Some(&byte)).then(|| self.at += 1)
    }

    fn peek(&mut self) -> Option<u8> {
        self.space();
        self.bytes.get(self.at).copied()
    }

    /// A string token from its opening quote, decoded by `serde_json`.
    fn string(&mut self) -> Option<String> {
        let start = self.at;
        self.at += 1;
        loop {
            match self.bytes.get(self.at)? {
                b'\\' => self.at += 2,
                b'"' => {
                    self.at += 1;
                    break;
                }
                _ => self.at += 1,
            }
        }
        serde_json::from_str(self.text.get(start..self.at)?).ok()
    }

    fn value(&mut self) -> Option<Node> {
        let first = self.peek()?;
        let start = self.at;
        let value = match first {
            b'{' => {
                self.at += 1;
                let mut entries: Vec<Entry> = Vec::new();
                if self.peek()? == b'}' {
                    self.at += 1;
                } else {
                    loop {
                        self.space();
                        let key_start = self.at;
                        let key = self.string()?;
                        let key_span = key_start..self.at;
                        self.eat(b':')?;
                        let value = self.value()?;
                        let entry = Entry {
                            key,
                            key_span,
                            value,
                        };
                        match entries.iter_mut().find(|e| e.key == entry.key) {
                            Some(old) => *old = entry,
                            None => entries.push(entry),
                        }
                        if self.eat(b',').is_none() {
                            self.eat(b'}')?;
                            break;
                        }
                    }
                }
                NodeValue::Table(entries)
            }
            b'[' => {
                self.at += 1;
                let mut items = Vec::new();
                if self.peek()? == b']' {
                    self.at += 1;
                } else {
                    loop {
                        items.push(self.value()?);
                        if self.eat(b',').is_none() {
                            self.eat(b']')?;
                            break;
                        }
                    }
                }
                NodeValue::Array(items)
            }
            b'"' => NodeValue::String(self.string()?),
            _ => {
                while matches!(
                    self.bytes.get(self.at),
                    Some(b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9' | b'a'..=b'z')
                ) {
                    self.at += 1;
                }
                let token: Value = serde_json::from_str(self.text.get(start..self.at)?).ok()?;
                json_node(&token).value
            }
        };
        Some(Node {
            span: start..self.at,
            value,
        })
    }
}

pub(super) fn table_node(span: std::ops::Range<usize>, table: &toml::de::DeTable<'_>) -> Node {
    let mut entries: Vec<Entry> = table
        .iter()
        .map(|(k, v)| Entry {
            key: k.get_ref().to_string(),
            key_span: k.span(),
            value: value_node(v.span(), v.get_ref()),
        })
        .collect();
    entries.sort_by_key(|e| e.key_span.start);
    Node {
        span,
        value: NodeValue::Table(entries),
    }
}

fn value_node(span: std::ops::Range<usize>, value: &toml::de::DeValue<'_>) -> Node {
    use toml::de::DeValue;
    let value = match value {
        DeValue::String(s) => NodeValue::String(s.to_string()),
        DeValue::Integer(i) => match i64::from_str_radix(i.as_str(), i.radix()) {
            Ok(n) => NodeValue::Integer(n),
            // Too large for i64: kept as a float so that range checks report it.
            Err(_) => NodeValue::Float(i.as_str().parse().unwrap_or(f64::INFINITY)),
        },
        DeValue::Float(f) => {
            NodeValue::Float(f.as_str().replace('_', "").parse().unwrap_or(f64::NAN))
        }
        DeValue::Boolean(b) => NodeValue::Bool(*b),
        DeValue::Datetime(d) => NodeValue::Datetime(d.to_string()),
        DeValue::Array(items) => NodeValue::Array(
            items
                .iter()
                .map(|v| value_node(v.span(), v.get_ref()))
                .collect(),
        ),
        DeValue::Table(t) => return table_node(span, t),
    };
    Node { span, value }
}

/// The document as JSON for the schema check. Non-finite floats have no JSON form: they are
/// reported here and replaced by `null`, which the schema then reports as the wrong type only
/// if no better message exists (the caller drops those duplicates). The path so far is kept
/// as borrowed segments and made a [`Path`] only for a value that needs one, so converting
/// allocates nothing per node beyond the JSON itself.
pub(super) fn to_json(
    node: &Node,
    id: FileId,
    path: &Path,
    diags: &mut Vec<Diagnostic>,
    nonfinite: &mut HashSet<Range<usize>>,
) -> Value {
    let mut at: Vec<SegRef<'_>> = path
        .0
        .iter()
        .map(|s| match s {
            Seg::Key(k) => SegRef::Key(k),
            Seg::Index(i) => SegRef::Index(*i),
        })
        .collect();
    json_of(node, id, &mut at, diags, nonfinite)
}

/// A path segment that borrows its key.
#[derive(Clone, Copy)]
enum SegRef<'a> {
    Key(&'a str),
    Index(usize),
}

fn owned_path(at: &[SegRef<'_>]) -> Path {
    Path(
        at.iter()
            .map(|s| match s {
                SegRef::Key(k) => Seg::Key((*k).to_owned()),
                SegRef::Index(i) => Seg::Index(*i),
            })
            .collect(),
    )
}

fn json_of<'a>(
    node: &'a Node,
    id: FileId,
    at: &mut Vec<SegRef<'a>>,
    diags: &mut Vec<Diagnostic>,
    nonfinite: &mut HashSet<Range<usize>>,
) -> Value {
    match &node.value {
        NodeValue::Table(entries) => {
            let mut map = serde_json::Map::with_capacity(entries.len());
            for e in entries {
                at.push(SegRef::Key(&e.key));
                let v = json_of(&e.value, id, at, diags, nonfinite);
                at.pop();
                map.insert(e.key.clone(), v);
            }
            Value::Object(map)
        }
        NodeValue::Array(items) => {
            let mut out = Vec::with_capacity(items.len());
            for (i, v) in items.iter().enumerate() {
                at.push(SegRef::Index(i));
                out.push(json_of(v, id, at, diags, nonfinite));
                at.pop();
            }
            Value::Array(out)
        }
        NodeValue::String(s) | NodeValue::Datetime(s) => Value::String(s.clone()),
        NodeValue::Integer(n) => Value::from(*n),
        NodeValue::Float(f) => match serde_json::Number::from_f64(*f) {
            Some(n) => Value::Number(n),
            None => {
                let path = owned_path(at);
                diags.push(
                    Diagnostic::error(Code::NonFinite, format!("`{path}` is not a finite number"))
                        .at(id, node.span.clone(), "infinite or not a number")
                        .help("use a finite number"),
                );
                nonfinite.insert(node.span.clone());
                Value::Null
            }
        },
        NodeValue::Bool(b) => Value::Bool(*b),
    }
}

pub(super) fn type_name(node: Option<&Node>) -> &'static str {
    match node.map(|n| &n.value) {
        Some(NodeValue::Table(_)) => "a table",
        Some(NodeValue::Array(_)) => "an array",
        Some(NodeValue::String(_)) => "a string",
        Some(NodeValue::Integer(_)) => "an integer",
        Some(NodeValue::Float(_)) => "a float",
        Some(NodeValue::Bool(_)) => "a boolean",
        Some(NodeValue::Datetime(_)) => "a date-time",
        None => "nothing",
    }
}

pub(super) fn node_at<'a>(doc: &'a Node, path: &Path) -> Option<&'a Node> {
    let mut node = doc;
    for seg in &path.0 {
        node = match (seg, &node.value) {
            (Seg::Key(k), NodeValue::Table(entries)) => {
                &entries.iter().find(|e| e.key == *k)?.value
            }
            (Seg::Index(i), NodeValue::Array(items)) => items.get(*i)?,
            _ => return None,
        };
    }
    Some(node)
}
