//! JSON Schemas generated from the manifest types.
//!
//! `satisfice schema` writes these files into `schemas/`, where the shipped manifests' `#:schema`
//! lines point, so editors (taplo, Even Better TOML) complete and check manifests as they are
//! typed. The loader validates every document against the same schemas before deserializing.
//! A test fails when the committed files differ from what the types generate.

use schemars::JsonSchema;

use crate::manifest::{DataManifest, DecisionManifest, LibraryManifest};

/// One generated schema: its file name in `schemas/` and its JSON text.
#[derive(Clone, Debug)]
pub struct SchemaFile {
    /// The file name, such as `library.schema.json`.
    pub file_name: &'static str,
    /// The schema as pretty-printed JSON with a final newline.
    pub text: String,
}

fn generate<T: JsonSchema>(file_name: &'static str) -> SchemaFile {
    let schema = schemars::schema_for!(T);
    let mut text = serde_json::to_string_pretty(&schema).unwrap_or_default();
    text.push('\n');
    SchemaFile { file_name, text }
}

/// Every schema the project generates, in a fixed order.
pub fn all() -> Vec<SchemaFile> {
    vec![
        generate::<LibraryManifest>("library.schema.json"),
        generate::<DecisionManifest>("decision.schema.json"),
        generate::<DataManifest>("data.schema.json"),
        generate::<satisfice_engine::Program>("program.schema.json"),
    ]
}

/// The schema of a manifest kind as a JSON value.
pub fn for_kind(kind: ManifestKind) -> serde_json::Value {
    let schema = match kind {
        ManifestKind::Library => schemars::schema_for!(LibraryManifest),
        ManifestKind::Decision => schemars::schema_for!(DecisionManifest),
        ManifestKind::Data => schemars::schema_for!(DataManifest),
    };
    schema.to_value()
}

/// The three kinds of manifest.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ManifestKind {
    /// `kind = "library"`.
    Library,
    /// `kind = "decision"`.
    Decision,
    /// `kind = "data"`.
    Data,
}

impl ManifestKind {
    /// Every kind.
    pub const ALL: [ManifestKind; 3] = [
        ManifestKind::Library,
        ManifestKind::Decision,
        ManifestKind::Data,
    ];

    /// The value of the `kind` key.
    pub fn as_str(self) -> &'static str {
        match self {
            ManifestKind::Library => "library",
            ManifestKind::Decision => "decision",
            ManifestKind::Data => "data",
        }
    }

    /// The schema file for this kind.
    pub fn schema_file(self) -> &'static str {
        match self {
            ManifestKind::Library => "library.schema.json",
            ManifestKind::Decision => "decision.schema.json",
            ManifestKind::Data => "data.schema.json",
        }
    }
}
