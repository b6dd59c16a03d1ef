//! What a tournament reports, as data (`--format json`, with a JSON Schema in `schemas/`), as
//! text for people, as CSV (one row per assembly), and how shard outputs merge.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::fit::Coding;

/// The outcome of a tournament.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Report {
    /// The environment and its cues as fitted on all objects.
    pub environment: EnvironmentReport,
    /// `fit` (train and test on all objects) or `cv` (seeded halves, repeated).
    pub mode: Mode,
    /// Cross-validation repeats, or, when fitting, the runs Minimalist is averaged over.
    pub repeats: u32,
    /// The seed.
    pub seed: u64,
    /// The libraries the field was assembled from.
    pub libraries: Vec<String>,
    /// How many assemblies of the field were run.
    pub assemblies: u64,
    /// Wall-clock seconds the run took (for a merged report: the shards' sum).
    pub seconds: f64,
    /// How many assemblies the leaderboard lists.
    pub top: usize,
    /// The named heuristics and regression.
    pub named: Vec<NamedResult>,
    /// The field's best assemblies, best first.
    pub leaderboard: Vec<FieldResult>,
    /// For one shard of a run: which one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardInfo>,
    /// For one shard of a run: every assembly it ran, so that shards merge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<Vec<FieldResult>>,
}

/// How accuracy was measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Fitted and scored on all objects.
    Fit,
    /// Fitted on a seeded random half, scored on the other half, repeated.
    Cv,
}

/// The environment, as the report describes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentReport {
    /// Its name.
    pub name: String,
    /// How many objects (with a criterion value).
    pub objects: usize,
    /// Pairs of objects whose criterion values differ.
    pub pairs: usize,
    /// Pairs left out because their criterion values tie.
    pub excluded_pairs: usize,
    /// How cue values were coded.
    pub coding: Coding,
    /// Whether the objects were put in a seeded random order before pairing (`--shuffle`).
    #[serde(default)]
    pub shuffled: bool,
    /// The cues, fitted on all objects.
    pub cues: Vec<CueReport>,
}

/// A cue as fitted on all objects.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CueReport {
    /// Its name.
    pub name: String,
    /// Its validity after orientation, in [0.5, 1].
    pub validity: f64,
    /// 1, or -1 when larger values point to the smaller criterion (the cue is reversed).
    pub direction: i8,
}

/// A named heuristic's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NamedResult {
    /// Its name.
    pub name: String,
    /// Its assembly in the paper's names (`ordinary least squares` for regression).
    pub assembly: String,
    /// Accuracy in percent (mean over repeats under cross-validation or for Minimalist).
    pub accuracy: f64,
    /// The standard deviation of accuracy over repeats, where there are repeats.
    pub accuracy_sd: Option<f64>,
    /// Mean cues looked up per pair.
    pub frugality: f64,
    /// Mean cue values read per pair.
    pub values_read: f64,
    /// Its place in the field: 1 + the assemblies strictly more accurate (none for a shard).
    pub rank: Option<u64>,
}

/// One assembly of the field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FieldResult {
    /// Its place: 1 + the assemblies strictly more accurate.
    pub rank: u64,
    /// Its position in the field's enumeration order (from 0).
    pub index: u64,
    /// The assembly in the paper's names, one per slot.
    pub assembly: String,
    /// Accuracy in percent.
    pub accuracy: f64,
    /// The standard deviation of accuracy over cross-validation repeats.
    pub accuracy_sd: Option<f64>,
    /// Mean cues looked up per pair.
    pub frugality: f64,
    /// Mean cue values read per pair.
    pub values_read: f64,
}

/// Which shard a report is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShardInfo {
    /// This shard, from 1.
    pub index: u32,
    /// How many shards.
    pub count: u32,
}

/// Ranks a field (1 + the assemblies strictly more accurate) and returns it best first:
/// accuracy down, then frugality up, then enumeration order.
pub fn rank(mut field: Vec<FieldResult>) -> Vec<FieldResult> {
    field.sort_by(|x, y| {
        y.accuracy
            .total_cmp(&x.accuracy)
            .then(x.frugality.total_cmp(&y.frugality))
            .then(x.index.cmp(&y.index))
    });
    let mut better = 0u64;
    let mut last: Option<f64> = None;
    for (i, r) in field.iter_mut().enumerate() {
        if last != Some(r.accuracy) {
            better = i as u64;
            last = Some(r.accuracy);
        }
        r.rank = better + 1;
    }
    field
}

/// A named heuristic's rank in a ranked field.
pub fn rank_in(field: &[FieldResult], accuracy: f64) -> u64 {
    1 + field.iter().filter(|r| r.accuracy > accuracy).count() as u64
}

/// Why shard outputs do not merge.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum MergeError {
    /// No files.
    Nothing,
    /// A report that is not a shard.
    NotAShard(usize),
    /// Shards of different runs (another environment, mode, seed, library or shard count).
    Mismatch {
        /// The file (0-based) that differs from the first.
        file: usize,
        /// What differs.
        what: String,
    },
    /// A shard given twice.
    Duplicate(u32),
    /// Shards missing.
    Missing(Vec<u32>),
}

impl std::fmt::Display for MergeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MergeError::Nothing => f.write_str("no shard outputs to merge"),
            MergeError::NotAShard(i) => write!(f, "file {} is not a shard's output", i + 1),
            MergeError::Mismatch { file, what } => {
                write!(
                    f,
                    "file {} comes from another run: its {what} differs",
                    file + 1
                )
            }
            MergeError::Duplicate(s) => write!(f, "shard {s} is given twice"),
            MergeError::Missing(s) => {
                let list: Vec<String> = s.iter().map(ToString::to_string).collect();
                write!(f, "shards {} are missing", list.join(", "))
            }
        }
    }
}

impl std::error::Error for MergeError {}

/// Merges the outputs of every shard of one run into the report the unsharded run writes.
pub fn merge(shards: Vec<Report>) -> Result<Report, MergeError> {
    let first = shards.first().ok_or(MergeError::Nothing)?.clone();
    let count = first.shard.ok_or(MergeError::NotAShard(0))?.count;
    let mut seen = vec![false; count as usize];
    let mut field = Vec::new();
    let mut seconds = 0.0;
    for (i, s) in shards.into_iter().enumerate() {
        let info = s.shard.ok_or(MergeError::NotAShard(i))?;
        let differs = |what: &str| MergeError::Mismatch {
            file: i,
            what: what.to_owned(),
        };
        if info.count != count {
            return Err(differs("shard count"));
        }
        if s.environment != first.environment {
            return Err(differs("environment"));
        }
        if (s.mode, s.repeats, s.seed, s.top) != (first.mode, first.repeats, first.seed, first.top)
        {
            return Err(differs("mode, repeats, seed or top"));
        }
        if s.libraries != first.libraries || s.assemblies != first.assemblies {
            return Err(differs("field"));
        }
        if s.named != first.named {
            return Err(differs("named heuristics' results"));
        }
        let slot = seen
            .get_mut(info.index.saturating_sub(1) as usize)
            .ok_or_else(|| differs("shard index"))?;
        if *slot {
            return Err(MergeError::Duplicate(info.index));
        }
        *slot = true;
        seconds += s.seconds;
        field.extend(s.field.unwrap_or_default());
    }
    let missing: Vec<u32> = (1..=count).filter(|i| !seen[*i as usize - 1]).collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing(missing));
    }
    Ok(finish(first, rank(field), seconds, None))
}

/// A report from its parts: the leaderboard is the ranked field's top, each named
/// heuristic's rank is its place in the field; a shard keeps its field for merging.
pub fn finish(
    mut report: Report,
    ranked: Vec<FieldResult>,
    seconds: f64,
    shard: Option<ShardInfo>,
) -> Report {
    for n in &mut report.named {
        n.rank = match shard {
            Some(_) => None,
            None if ranked.is_empty() => None,
            None => Some(rank_in(&ranked, n.accuracy)),
        };
    }
    report.seconds = seconds;
    report.shard = shard;
    report.leaderboard = ranked.iter().take(report.top).cloned().collect();
    report.field = shard.map(|_| ranked);
    report
}

/// The report as pretty-printed JSON with a final newline (`--format json`); an error only if
/// serde_json fails, which the report's plain data never makes it do.
pub fn to_json(r: &Report) -> Result<String, serde_json::Error> {
    let mut text = serde_json::to_string_pretty(r)?;
    text.push('\n');
    Ok(text)
}

/// The report as text: the environment, the named heuristics, the leaderboard.
pub fn render_text(r: &Report) -> String {
    let mut out = String::new();
    let e = &r.environment;
    out.push_str(&format!(
        "{}: {} objects, {} pairs ({} with equal criteria left out), cues coded {}\n",
        e.name,
        e.objects,
        e.pairs,
        e.excluded_pairs,
        match e.coding {
            Coding::None => "as given",
            Coding::Median => "at the median",
        }
    ));
    out.push_str("  cue                      validity  direction\n");
    for c in &e.cues {
        out.push_str(&format!(
            "  {:<24} {:>8.3}  {}\n",
            c.name,
            c.validity,
            if c.direction < 0 { "reversed" } else { "+" }
        ));
    }
    let mode = match r.mode {
        Mode::Fit => "fitting (train and test on all objects)".to_owned(),
        Mode::Cv => format!(
            "cross-validation ({} repeats of a random half training, the other half testing)",
            r.repeats
        ),
    };
    // The run's seconds are left out, so that the text is the same on every run (the
    // command prints them on stderr; the JSON report has them).
    out.push_str(&format!(
        "\n{mode}, seed {}; field: {} assemblies of {}\n\n",
        r.seed,
        r.assemblies,
        r.libraries.join(" + "),
    ));
    let sd = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |s| format!("{s:.2}"));
    out.push_str(&format!(
        "  {:<14} {:>8} {:>6} {:>9} {:>7}  assembly\n",
        "heuristic", "accuracy", "sd", "frugality", "rank"
    ));
    for n in &r.named {
        out.push_str(&format!(
            "  {:<14} {:>7.2}% {:>6} {:>9.2} {:>7}  {}\n",
            n.name,
            n.accuracy,
            sd(n.accuracy_sd),
            n.frugality,
            n.rank.map_or_else(|| "-".to_owned(), |k| k.to_string()),
            n.assembly
        ));
    }
    if !r.leaderboard.is_empty() {
        out.push_str(&format!("\nthe field's top {}:\n", r.leaderboard.len()));
        out.push_str(&format!(
            "  {:>6} {:>8} {:>6} {:>9}  assembly\n",
            "rank", "accuracy", "sd", "frugality"
        ));
        for f in &r.leaderboard {
            out.push_str(&format!(
                "  {:>6} {:>7.2}% {:>6} {:>9.2}  {}\n",
                f.rank,
                f.accuracy,
                sd(f.accuracy_sd),
                f.frugality,
                f.assembly
            ));
        }
    }
    out
}

/// The field as CSV: one row per assembly, in enumeration order.
pub fn render_csv(field: &[FieldResult]) -> String {
    let mut rows: Vec<&FieldResult> = field.iter().collect();
    rows.sort_by_key(|r| r.index);
    let mut out = String::from("index,rank,accuracy,accuracy_sd,frugality,values_read,assembly\n");
    for r in rows {
        out.push_str(&format!(
            "{},{},{},{},{},{},\"{}\"\n",
            r.index,
            r.rank,
            r.accuracy,
            r.accuracy_sd.map_or_else(String::new, |s| s.to_string()),
            r.frugality,
            r.values_read,
            r.assembly.replace('"', "\"\"")
        ));
    }
    out
}
