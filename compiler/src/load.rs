//! Loading: files on disk to typed manifests, collecting every problem on the way.
//!
//! Step one: read the file (it must exist and be UTF-8).
//! Step two: parse the TOML with spans kept (recovering, so several syntax errors show at once)
//! into a [`Node`] tree.
//! Step three: pick the schema by the `kind` key and validate the document against it with
//! jsonschema, mapping each violation's JSON path back to the TOML span of the key or value.
//! Step four: deserialize the document into the manifest types.
//!
//! Cross-file checks (names, slots, domains, cycles) come after, in [`crate::resolve`].

use std::collections::HashMap;
use std::path::{Path as FsPath, PathBuf};

use jsonschema::JsonType;
use jsonschema::error::ValidationErrorKind;
use serde_json::Value;

use crate::diagnostic::{Code, Diagnostic, unknown_name_help};
use crate::manifest::{DataManifest, DecisionManifest, LibraryManifest};
use crate::schema::{self, ManifestKind};
use crate::source::{Entry, FileId, Node, NodeValue, Part, Path, Seg, SourceFile, Sources};

/// A manifest that loaded, with the file it came from.
#[derive(Clone, Debug)]
pub enum Manifest {
    /// A component library.
    Library(FileId, LibraryManifest),
    /// A decision.
    Decision(FileId, Box<DecisionManifest>),
    /// Cue data.
    Data(FileId, DataManifest),
}

/// Compiled validators, one per manifest kind, with the schemas they came from.
pub struct Validators {
    by_kind: HashMap<ManifestKind, (Value, jsonschema::Validator)>,
}

impl Validators {
    /// Builds the validators from the generated schemas.
    pub fn new() -> Result<Validators, String> {
        let mut by_kind = HashMap::new();
        for kind in ManifestKind::ALL {
            let schema = schema::for_kind(kind);
            let validator = jsonschema::validator_for(&schema)
                .map_err(|e| format!("the {} schema does not compile: {e}", kind.as_str()))?;
            by_kind.insert(kind, (schema, validator));
        }
        Ok(Validators { by_kind })
    }
}

/// The result of loading: every file read, every manifest that loaded, every problem found.
#[derive(Debug, Default)]
pub struct Loaded {
    /// The files, for rendering diagnostics.
    pub sources: Sources,
    /// The manifests that passed parsing, schema and deserialization.
    pub manifests: Vec<Manifest>,
    /// The problems.
    pub diagnostics: Vec<Diagnostic>,
    /// Decisions, by id, whose files failed their schema: they exist, but have no types.
    pub unloaded_decisions: Vec<(FileId, String)>,
}

impl Loaded {
    /// Loads every `.toml` file at or below each path (folders are walked in name order).
    /// A file reached twice (named twice, or through overlapping folders, or by two spellings
    /// of its path) is loaded once, under the name it was first reached by.
    pub fn from_paths(paths: &[PathBuf], validators: &Validators) -> Loaded {
        let mut loaded = Loaded::default();
        let mut seen: std::collections::HashSet<PathBuf> = std::collections::HashSet::new();
        for path in paths {
            let mut files = Vec::new();
            match collect_files(path, &mut files) {
                Ok(()) if files.is_empty() => loaded.diagnostics.push(
                    Diagnostic::error(
                        Code::NoManifests,
                        format!("no `.toml` files in `{}`", path.display()),
                    )
                    .help("pass manifest files, or folders that hold them"),
                ),
                Ok(()) => {
                    for file in files {
                        let canonical =
                            std::fs::canonicalize(&file).unwrap_or_else(|_| file.clone());
                        if seen.insert(canonical.clone()) {
                            loaded.load_file(&file, Some(canonical), validators);
                        }
                    }
                }
                Err(diag) => loaded.diagnostics.push(*diag),
            }
        }
        loaded
    }

    /// Reads and loads one file; `canonical` is recorded as the file's path.
    pub fn load_file(
        &mut self,
        path: &FsPath,
        canonical: Option<PathBuf>,
        validators: &Validators,
    ) {
        let name = path.display().to_string();
        match std::fs::read(path) {
            Ok(bytes) => {
                let id = self.load_bytes(&name, bytes, validators);
                if let Some(c) = canonical {
                    self.sources.set_path(id, c);
                }
            }
            Err(e) => self.diagnostics.push(
                Diagnostic::error(Code::ReadFailed, format!("cannot read `{name}`: {e}"))
                    .help("check the file's permissions"),
            ),
        }
    }

    /// Loads one file's contents under a display name.
    pub fn load_bytes(&mut self, name: &str, bytes: Vec<u8>, validators: &Validators) -> FileId {
        let text = match String::from_utf8(bytes) {
            Ok(text) => text,
            Err(e) => {
                let at = e.utf8_error().valid_up_to();
                let lossy = String::from_utf8_lossy(e.as_bytes()).into_owned();
                // The lossy text has the same prefix, so `at` is a valid offset in it.
                let id = self.sources.add(SourceFile::new(name, lossy));
                self.diagnostics.push(
                    Diagnostic::error(Code::NotUtf8, format!("`{name}` is not valid UTF-8"))
                        .at(
                            id,
                            at..at + char::REPLACEMENT_CHARACTER.len_utf8(),
                            "this byte is not UTF-8",
                        )
                        .help("save the file as UTF-8"),
                );
                return id;
            }
        };
        self.load_text(name, text, validators)
    }

    /// Loads one file's text under a display name, returning the file's id.
    pub fn load_text(&mut self, name: &str, text: String, validators: &Validators) -> FileId {
        if name.ends_with(".json") {
            return self.load_json(name, text, validators);
        }
        let (doc, errors) = toml::de::DeTable::parse_recoverable(&text);
        let syntax_ok = errors.is_empty();
        let node = table_node(doc.span(), doc.get_ref());
        let id = self
            .sources
            .add(SourceFile::new(name, text.as_str()).with_doc(node));
        for err in errors {
            let span = err.span().unwrap_or(0..0);
            let message = err.message().trim().to_owned();
            self.diagnostics.push(
                Diagnostic::error(Code::Syntax, "invalid TOML")
                    .at(id, span, message)
                    .help("see https://toml.io for the syntax"),
            );
        }
        if syntax_ok {
            self.check_loaded(id, validators);
        }
        id
    }

    /// Steps three and four for a parsed file: its kind, its schema, its types. A decision
    /// that fails them is still recorded by id, so other files can refer to it without being
    /// told it does not exist.
    fn check_loaded(&mut self, id: FileId, validators: &Validators) {
        let Some(file) = self.sources.get(id) else {
            return;
        };
        let Some(doc) = file.doc() else {
            return;
        };
        let mut diags = Vec::new();
        let manifest = check_document(id, file, doc, validators, &mut diags);
        self.diagnostics.extend(diags);
        match manifest {
            Some(m) => self.manifests.push(m),
            None => {
                let is_decision = doc.get("kind").and_then(Node::as_str) == Some("decision");
                if let (true, Some(decision)) = (is_decision, doc.get("id").and_then(Node::as_str))
                {
                    self.unloaded_decisions.push((id, decision.to_owned()));
                }
            }
        }
    }
}

impl Loaded {
    /// Loads a manifest written as JSON (the same format; cue data is often generated). JSON
    /// keeps no spans here, so problems after parsing point at the start of the file.
    fn load_json(&mut self, name: &str, text: String, validators: &Validators) -> FileId {
        match serde_json::from_str::<Value>(&text) {
            Ok(value) => {
                let node = json_node(&value);
                let id = self
                    .sources
                    .add(SourceFile::new(name, text.as_str()).with_doc(node));
                self.check_loaded(id, validators);
                id
            }
            Err(e) => {
                let offset = offset_of(&text, e.line(), e.column());
                let id = self.sources.add(SourceFile::new(name, text.as_str()));
                self.diagnostics.push(
                    Diagnostic::error(Code::JsonSyntax, format!("invalid JSON: {e}"))
                        .at(id, offset..offset, "here")
                        .help("see https://json.org for the syntax"),
                );
                id
            }
        }
    }
}

/// The byte offset of a 1-based line and column.
fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    (line_start + column.saturating_sub(1)).min(text.len())
}

/// A JSON value as a document tree, without spans.
fn json_node(value: &Value) -> Node {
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

fn collect_files(path: &FsPath, out: &mut Vec<PathBuf>) -> Result<(), Box<Diagnostic>> {
    let meta = std::fs::metadata(path).map_err(|e| {
        let diag = if e.kind() == std::io::ErrorKind::NotFound {
            Diagnostic::error(
                Code::NotFound,
                format!("path `{}` does not exist", path.display()),
            )
            .help("check the spelling; paths are relative to the current folder")
        } else {
            Diagnostic::error(
                Code::ReadFailed,
                format!("cannot read `{}`: {e}", path.display()),
            )
        };
        Box::new(diag)
    })?;
    if meta.is_file() {
        out.push(path.to_path_buf());
        return Ok(());
    }
    if !meta.is_dir() {
        return Err(Box::new(
            Diagnostic::error(
                Code::ReadFailed,
                format!("`{}` is neither a file nor a folder", path.display()),
            )
            .help("pass manifest files, or folders that hold them"),
        ));
    }
    let entries = std::fs::read_dir(path).map_err(|e| {
        Box::new(Diagnostic::error(
            Code::ReadFailed,
            format!("cannot read folder `{}`: {e}", path.display()),
        ))
    })?;
    let mut children: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    children.sort();
    for child in children {
        if child.is_dir() {
            collect_files(&child, out)?;
        } else if child.extension().is_some_and(|e| e == "toml") {
            out.push(child);
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Step two: the spanned document
// ---------------------------------------------------------------------------------------------

fn table_node(span: std::ops::Range<usize>, table: &toml::de::DeTable<'_>) -> Node {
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
/// if no better message exists (the caller drops those duplicates).
fn to_json(
    node: &Node,
    id: FileId,
    path: &Path,
    diags: &mut Vec<Diagnostic>,
    nonfinite: &mut Vec<Path>,
) -> Value {
    match &node.value {
        NodeValue::Table(entries) => Value::Object(
            entries
                .iter()
                .map(|e| {
                    let p = path.key(&e.key);
                    (e.key.clone(), to_json(&e.value, id, &p, diags, nonfinite))
                })
                .collect(),
        ),
        NodeValue::Array(items) => Value::Array(
            items
                .iter()
                .enumerate()
                .map(|(i, v)| to_json(v, id, &path.index(i), diags, nonfinite))
                .collect(),
        ),
        NodeValue::String(s) | NodeValue::Datetime(s) => Value::String(s.clone()),
        NodeValue::Integer(n) => Value::from(*n),
        NodeValue::Float(f) => match serde_json::Number::from_f64(*f) {
            Some(n) => Value::Number(n),
            None => {
                diags.push(
                    Diagnostic::error(Code::NonFinite, format!("`{path}` is not a finite number"))
                        .at(id, node.span.clone(), "infinite or not a number")
                        .help("use a finite number"),
                );
                nonfinite.push(path.clone());
                Value::Null
            }
        },
        NodeValue::Bool(b) => Value::Bool(*b),
    }
}

fn type_name(node: Option<&Node>) -> &'static str {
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

fn node_at<'a>(doc: &'a Node, path: &Path) -> Option<&'a Node> {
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

// ---------------------------------------------------------------------------------------------
// Step three: kind and schema
// ---------------------------------------------------------------------------------------------

fn check_document(
    id: FileId,
    file: &SourceFile,
    doc: &Node,
    validators: &Validators,
    diags: &mut Vec<Diagnostic>,
) -> Option<Manifest> {
    let kinds = ManifestKind::ALL.map(ManifestKind::as_str);
    let kind = match doc.get("kind").map(|n| &n.value) {
        Some(NodeValue::String(k)) => match ManifestKind::ALL.into_iter().find(|m| m.as_str() == k)
        {
            Some(kind) => kind,
            None => {
                diags.push(
                    Diagnostic::error(Code::Kind, format!("unknown manifest kind `{k}`"))
                        .at(
                            id,
                            file.span(&Path::root().key("kind"), Part::Value),
                            "not a manifest kind",
                        )
                        .help(unknown_name_help("kind", k, kinds)),
                );
                return None;
            }
        },
        Some(_) => {
            diags.push(
                Diagnostic::error(Code::Kind, "`kind` must be a string")
                    .at(
                        id,
                        file.span(&Path::root().key("kind"), Part::Value),
                        "expected a string",
                    )
                    .help("write `kind = \"library\"`, `\"decision\"` or `\"data\"`"),
            );
            return None;
        }
        None => {
            diags.push(
                Diagnostic::error(Code::Kind, "missing `kind`: the file is no manifest")
                    .at(id, 0..0, "")
                    .help("start the file with `kind = \"library\"`, `\"decision\"` or `\"data\"`"),
            );
            return None;
        }
    };

    let mut own = Vec::new();
    let mut nonfinite = Vec::new();
    let json = to_json(doc, id, &Path::root(), &mut own, &mut nonfinite);
    let (schema, validator) = validators.by_kind.get(&kind)?;
    for error in validator.iter_errors(&json) {
        schema_diagnostics(&error, schema, id, file, doc, &mut own);
    }
    // A non-finite number is already reported; drop the schema's view of the `null` it became.
    own.retain(|d| {
        d.code == Code::NonFinite
            || !nonfinite.iter().any(|p| {
                d.primary
                    .as_ref()
                    .is_some_and(|l| l.span == file.span(p, Part::Value))
            })
    });
    let clean = own.is_empty();
    diags.extend(own);
    if !clean {
        return None;
    }

    // Step four: deserialize.
    let result = match kind {
        ManifestKind::Library => deserialize(json).map(|m| Manifest::Library(id, m)),
        ManifestKind::Decision => deserialize(json).map(|m| Manifest::Decision(id, Box::new(m))),
        ManifestKind::Data => deserialize(json).map(|m| Manifest::Data(id, m)),
    };
    match result {
        Ok(m) => Some(m),
        Err((path, message)) => {
            diags.push(
                Diagnostic::error(Code::InvalidValue, format!("invalid value at `{path}`"))
                    .at(id, file.span(&path, Part::Value), message)
                    .help("see the schema for the expected form"),
            );
            None
        }
    }
}

fn deserialize<T: serde::de::DeserializeOwned>(json: Value) -> Result<T, (Path, String)> {
    serde_path_to_error::deserialize(json).map_err(|e| {
        let mut path = Path::root();
        for seg in e.path().iter() {
            path = match seg {
                serde_path_to_error::Segment::Seq { index } => path.index(*index),
                serde_path_to_error::Segment::Map { key } => path.key(key),
                serde_path_to_error::Segment::Enum { variant } => path.key(variant),
                serde_path_to_error::Segment::Unknown => path,
            };
        }
        (path, e.inner().to_string())
    })
}

fn json_path(location: &jsonschema::paths::Location) -> Path {
    let mut path = Path::root();
    for seg in location.iter() {
        path = match seg {
            jsonschema::paths::LocationSegment::Property(p) => path.key(&p),
            jsonschema::paths::LocationSegment::Index(i) => path.index(i),
        };
    }
    path
}

fn follow_ref<'a>(root: &'a Value, mut node: &'a Value) -> Option<&'a Value> {
    for _ in 0..32 {
        match node.get("$ref").and_then(Value::as_str) {
            Some(r) => {
                let pointer = r.strip_prefix('#')?;
                node = root.pointer(pointer)?;
            }
            None => return Some(node),
        }
    }
    None
}

/// The object schema an `additionalProperties` or `required` error came from: the parent of
/// the keyword its schema path ends in, with local `$ref`s followed.
fn object_schema<'a>(
    root: &'a Value,
    error: &jsonschema::ValidationError<'_>,
) -> Option<&'a Value> {
    let segs: Vec<String> = error.schema_path().iter().map(|s| s.to_string()).collect();
    let mut node = root;
    for part in segs.iter().take(segs.len().saturating_sub(1)) {
        node = follow_ref(root, node)?;
        if part == "$ref" {
            continue;
        }
        node = if node.is_array() {
            node.get(part.parse::<usize>().ok()?)?
        } else {
            node.get(part.as_str())?
        };
    }
    follow_ref(root, node)
}

fn within(path: &Path) -> String {
    if path.0.is_empty() {
        "at the top level".to_owned()
    } else {
        format!("in `{path}`")
    }
}

fn describe(path: &Path) -> String {
    if path.0.is_empty() {
        "the top level".to_owned()
    } else {
        format!("`{path}`")
    }
}

fn schema_diagnostics(
    error: &jsonschema::ValidationError<'_>,
    schema: &Value,
    id: FileId,
    file: &SourceFile,
    doc: &Node,
    out: &mut Vec<Diagnostic>,
) {
    let path = json_path(error.instance_path());
    let value_span = file.span(&path, Part::Value);
    let node = node_at(doc, &path);
    match error.kind() {
        ValidationErrorKind::AdditionalProperties { unexpected } => {
            let known: Vec<String> = object_schema(schema, error)
                .and_then(|s| s.get("properties"))
                .and_then(Value::as_object)
                .map(|p| p.keys().cloned().collect())
                .unwrap_or_default();
            for key in unexpected {
                let key_path = path.key(key);
                out.push(
                    Diagnostic::error(
                        Code::UnknownKey,
                        format!("unknown key `{key}` {}", within(&path)),
                    )
                    .at(id, file.span(&key_path, Part::Key), "unknown key")
                    .help(unknown_name_help(
                        "key",
                        key,
                        known.iter().map(String::as_str),
                    )),
                );
            }
        }
        ValidationErrorKind::Required { property } => {
            let property = property.as_str().unwrap_or_default();
            let description = object_schema(schema, error)
                .and_then(|s| s.get("properties"))
                .and_then(|p| p.get(property))
                .and_then(|p| {
                    p.get("description")
                        .or_else(|| follow_ref(schema, p).and_then(|r| r.get("description")))
                })
                .and_then(Value::as_str)
                .and_then(|d| d.lines().next())
                .map(|d| format!(": {}", lowercase_first(d.trim_end_matches('.'))))
                .unwrap_or_default();
            let span = if path.0.is_empty() {
                0..0
            } else {
                file.span(&path, Part::Key)
            };
            out.push(
                Diagnostic::error(
                    Code::MissingField,
                    format!("missing key `{property}` {}", within(&path)),
                )
                .at(id, span, format!("`{property}` is required here"))
                .help(format!("add `{property}`{description}")),
            );
        }
        ValidationErrorKind::Type { kind } => {
            let expected = match kind {
                jsonschema::error::TypeKind::Single(t) => article(*t).to_owned(),
                jsonschema::error::TypeKind::Multiple(set) => set
                    .iter()
                    .filter(|t| *t != JsonType::Null)
                    .map(article)
                    .collect::<Vec<_>>()
                    .join(" or "),
            };
            out.push(
                Diagnostic::error(
                    Code::WrongType,
                    format!("{} has the wrong type", describe(&path)),
                )
                .at(
                    id,
                    value_span,
                    format!("expected {expected}, found {}", type_name(node)),
                )
                .help(format!("write {expected} here")),
            );
        }
        ValidationErrorKind::Enum { options } => {
            let names: Vec<String> = options
                .as_array()
                .map(|a| {
                    a.iter()
                        .map(|v| v.as_str().map_or_else(|| v.to_string(), str::to_owned))
                        .collect()
                })
                .unwrap_or_default();
            let found = error
                .instance()
                .as_str()
                .map_or_else(|| error.instance().to_string(), str::to_owned);
            out.push(
                Diagnostic::error(
                    Code::InvalidValue,
                    format!("`{found}` is not a valid value for {}", describe(&path)),
                )
                .at(id, value_span, "not allowed here")
                .help(unknown_name_help(
                    "value",
                    &found,
                    names.iter().map(String::as_str),
                )),
            );
        }
        ValidationErrorKind::Constant { expected_value } => {
            out.push(
                Diagnostic::error(
                    Code::InvalidValue,
                    format!("{} must be {expected_value}", describe(&path)),
                )
                .at(id, value_span, "not allowed here")
                .help(format!("write {expected_value}")),
            );
        }
        ValidationErrorKind::MinItems { limit } if *limit == 1 => {
            out.push(
                Diagnostic::error(
                    Code::Empty,
                    format!("{} must not be empty", describe(&path)),
                )
                .at(id, value_span, "empty list")
                .help("list at least one entry"),
            );
        }
        ValidationErrorKind::AnyOf { context } | ValidationErrorKind::OneOfNotValid { context }
            if constants(context).is_some() =>
        {
            let names = constants(context).unwrap_or_default();
            let found = error
                .instance()
                .as_str()
                .map_or_else(|| error.instance().to_string(), str::to_owned);
            out.push(
                Diagnostic::error(
                    Code::InvalidValue,
                    format!("`{found}` is not a valid value for {}", describe(&path)),
                )
                .at(id, value_span, "not allowed here")
                .help(unknown_name_help(
                    "value",
                    &found,
                    names.iter().map(String::as_str),
                )),
            );
        }
        ValidationErrorKind::AnyOf { context } | ValidationErrorKind::OneOfNotValid { context } => {
            match best_branch(context, path.0.len()) {
                Some(branch) => {
                    for e in branch {
                        schema_diagnostics(e, schema, id, file, doc, out);
                    }
                }
                None => {
                    let expected = alternatives_expected(context);
                    out.push(
                        Diagnostic::error(
                            Code::WrongType,
                            format!("{} has the wrong type", describe(&path)),
                        )
                        .at(
                            id,
                            value_span,
                            format!("expected {expected}, found {}", type_name(node)),
                        )
                        .help(format!("write {expected} here")),
                    );
                }
            }
        }
        _ => {
            out.push(
                Diagnostic::error(
                    Code::InvalidValue,
                    format!("invalid value for {}", describe(&path)),
                )
                .at(id, value_span, error.to_string())
                .help("see the schema for the allowed values"),
            );
        }
    }
}

/// Of the branches of an `anyOf`, the one the value came closest to matching: the one whose
/// errors lie deepest, or whose errors are not just "wrong type here". `None` when every branch
/// fails only on the value's type, so the caller reports the types it could have had.
fn best_branch<'c>(
    context: &'c [Vec<jsonschema::ValidationError<'static>>],
    depth: usize,
) -> Option<&'c Vec<jsonschema::ValidationError<'static>>> {
    let score = |branch: &Vec<jsonschema::ValidationError<'static>>| {
        let deepest = branch
            .iter()
            .map(|e| e.instance_path().iter().count())
            .max()
            .unwrap_or(depth);
        let only_type = branch.iter().all(|e| {
            e.instance_path().iter().count() == depth
                && matches!(e.kind(), ValidationErrorKind::Type { .. })
        });
        (deepest, !only_type, usize::MAX - branch.len())
    };
    let best = context.iter().max_by_key(|b| score(b))?;
    let (deepest, not_only_type, _) = score(best);
    (deepest > depth || not_only_type).then_some(best)
}

/// When every branch of a `oneOf`/`anyOf` is a constant (a documented enum), the constants.
fn constants(context: &[Vec<jsonschema::ValidationError<'static>>]) -> Option<Vec<String>> {
    let mut names = Vec::new();
    for branch in context {
        let [error] = branch.as_slice() else {
            return None;
        };
        let ValidationErrorKind::Constant { expected_value } = error.kind() else {
            return None;
        };
        names.push(
            expected_value
                .as_str()
                .map_or_else(|| expected_value.to_string(), str::to_owned),
        );
    }
    (!names.is_empty()).then_some(names)
}

fn alternatives_expected(context: &[Vec<jsonschema::ValidationError<'static>>]) -> String {
    let mut names: Vec<String> = Vec::new();
    for branch in context {
        for e in branch {
            if let ValidationErrorKind::Type { kind } = e.kind() {
                let list: Vec<JsonType> = match kind {
                    jsonschema::error::TypeKind::Single(t) => vec![*t],
                    jsonschema::error::TypeKind::Multiple(set) => set.iter().collect(),
                };
                for t in list {
                    let t = article(t).to_owned();
                    if !names.contains(&t) {
                        names.push(t);
                    }
                }
            }
        }
    }
    if names.is_empty() {
        "another form".to_owned()
    } else {
        names.join(" or ")
    }
}

/// A JSON type in the words of TOML, with its article.
fn article(json_type: JsonType) -> &'static str {
    match json_type {
        JsonType::Object => "a table",
        JsonType::Array => "an array",
        JsonType::Integer => "an integer",
        JsonType::Number => "a number",
        JsonType::Boolean => "a boolean",
        JsonType::String => "a string",
        JsonType::Null => "nothing",
    }
}

fn lowercase_first(s: &str) -> String {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().collect::<String>() + chars.as_str(),
        None => String::new(),
    }
}
