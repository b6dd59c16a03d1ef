//! Step three: a document against the schema of its kind (jsonschema), each violation mapped
//! to the span of the key or value it is about, with a message in the manifest's own words.

use std::collections::HashMap;

use jsonschema::JsonType;
use jsonschema::error::ValidationErrorKind;
use serde_json::Value;

use super::document::{node_at, type_name};
use crate::diagnostic::{Code, Diagnostic, unknown_name_help};
use crate::schema::{self, ManifestKind};
use crate::source::{FileId, Node, Part, Path, SourceFile};

/// Compiled validators, one per manifest kind, with the schemas they came from.
pub struct Validators {
    by_kind: HashMap<ManifestKind, (Value, jsonschema::Validator)>,
}

impl Validators {
    /// Checks the JSON form of a document of `kind`, appending a diagnostic per violation.
    /// Once more than `limit` diagnostics are made (more than a file reports, see
    /// [`super::limits::cap_per_file`]), further violations are only counted, without looking
    /// up their places, so a file with a million wrong values is refused in linear time.
    /// Returns how many were counted.
    pub(super) fn check(
        &self,
        kind: ManifestKind,
        json: &Value,
        (id, file, doc): (FileId, &SourceFile, &Node),
        limit: usize,
        out: &mut Vec<Diagnostic>,
    ) -> usize {
        let Some((schema, validator)) = self.by_kind.get(&kind) else {
            return 0;
        };
        let start = out.len();
        let mut counted = 0;
        for error in validator.iter_errors(json) {
            if out.len() - start > limit {
                // A `null` is a non-finite number, already reported (documents hold no other).
                counted += usize::from(!error.instance().is_null());
            } else {
                counted += schema_diagnostics(&error, schema, id, file, doc, limit, out);
            }
        }
        counted
    }

    /// Builds the validators from the generated schemas.
    pub fn new() -> Result<Validators, SchemaError> {
        let mut by_kind = HashMap::new();
        for kind in ManifestKind::ALL {
            let schema = schema::for_kind(kind);
            let validator = jsonschema::validator_for(&schema).map_err(|e| SchemaError {
                kind: kind.as_str(),
                message: e.to_string(),
            })?;
            by_kind.insert(kind, (schema, validator));
        }
        Ok(Validators { by_kind })
    }
}

/// A generated schema that jsonschema cannot compile: a bug in satisfice.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SchemaError {
    /// The manifest kind whose schema it is.
    pub kind: &'static str,
    /// What jsonschema said.
    pub message: String,
}

impl std::fmt::Display for SchemaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the {} schema does not compile: {}",
            self.kind, self.message
        )
    }
}

impl std::error::Error for SchemaError {}

pub(super) fn deserialize<T: serde::de::DeserializeOwned>(
    json: Value,
) -> Result<T, (Path, String)> {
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

/// The diagnostics of one violation, appended to `out`; at most `limit + 1` unknown keys of
/// one table are made into diagnostics, the rest only counted. Returns how many were counted.
fn schema_diagnostics(
    error: &jsonschema::ValidationError<'_>,
    schema: &Value,
    id: FileId,
    file: &SourceFile,
    doc: &Node,
    limit: usize,
    out: &mut Vec<Diagnostic>,
) -> usize {
    let mut counted = 0;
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
            counted += unexpected.len().saturating_sub(limit.saturating_add(1));
            for key in unexpected.iter().take(limit.saturating_add(1)) {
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
                        counted += schema_diagnostics(e, schema, id, file, doc, limit, out);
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
    counted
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
