//! Environments: objects with a numeric criterion and cues, from CSV text or given as data.
//!
//! An environment is what the tournament compares: one row per object, one criterion column,
//! an optional column naming the objects, and cue columns (every other numeric column unless
//! excluded). An empty cell is a missing value. [`Environment::from_csv`] reports every problem
//! of a file as a [`Diagnostic`] pointing at the cell (row and column), in the compiler's
//! format, so bad data reads like a bad manifest; [`Environment::new`] checks data a program
//! built itself.

use std::ops::Range;

use satisfice_compiler::diagnostic::{Code, Diagnostic, unknown_name_help};
use satisfice_compiler::source::FileId;

/// A cue column: its name and one value per object (`None` where the cell was empty).
#[derive(Clone, Debug, PartialEq)]
pub struct CueColumn {
    /// The column's name.
    pub name: String,
    /// One value per object, in object order.
    pub values: Vec<Option<f64>>,
}

/// Objects, their criterion values and their cues.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The environment's name (the file name without its extension, for a CSV).
    pub name: String,
    /// The objects' names, in data order.
    pub objects: Vec<String>,
    /// The criterion value of each object.
    pub criterion: Vec<f64>,
    /// The cues.
    pub cues: Vec<CueColumn>,
}

/// Why an environment given as data cannot be used.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum EnvError {
    /// Fewer than two objects.
    TooFewObjects(usize),
    /// Every object has the same criterion value, so no pair can be compared.
    ConstantCriterion,
    /// No cues.
    NoCues,
    /// A column whose length differs from the number of objects.
    Length {
        /// The column.
        column: String,
        /// Its length.
        len: usize,
        /// The number of objects.
        objects: usize,
    },
    /// More pair values (pairs of objects times cues) than the limit, [`MAX_PAIR_VALUES`]
    /// unless the caller gave another.
    TooLarge {
        /// The objects.
        objects: usize,
        /// The cues.
        cues: usize,
        /// The limit in force.
        limit: u64,
    },
    /// A value that is not finite.
    NonFinite {
        /// The column.
        column: String,
        /// The object's position.
        object: usize,
    },
}

impl std::fmt::Display for EnvError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EnvError::TooFewObjects(n) => write!(f, "{n} objects; paired comparison needs two"),
            EnvError::ConstantCriterion => {
                f.write_str("every object has the same criterion value: no pair to compare")
            }
            EnvError::TooLarge {
                objects,
                cues,
                limit,
            } => write!(
                f,
                "{objects} objects and {cues} cues make {} pair values, more than the {limit} \
                 the tournament holds (SATISFICE_MAX_PAIR_VALUES sets another limit)",
                pair_values(*objects, *cues)
            ),
            EnvError::NoCues => f.write_str("no cues"),
            EnvError::Length {
                column,
                len,
                objects,
            } => write!(
                f,
                "column `{column}` has {len} values for {objects} objects"
            ),
            EnvError::NonFinite { column, object } => {
                write!(
                    f,
                    "column `{column}` has a non-finite value for object {object}"
                )
            }
        }
    }
}

impl std::error::Error for EnvError {}

/// The most pair values (pairs of objects times cues, about 16 bytes each in the tournament's
/// pair table) an environment may have: 2^27 (2 GiB of pair table; 4096 objects with 16 cues
/// is 2^27). [`Environment::from_csv_limited`] takes another; the command line reads it from
/// `SATISFICE_MAX_PAIR_VALUES`.
pub const MAX_PAIR_VALUES: u64 = 1 << 27;

/// Pairs of `objects` objects times `cues` cues.
fn pair_values(objects: usize, cues: usize) -> u64 {
    let n = objects as u64;
    (n.saturating_mul(n.saturating_sub(1)) / 2).saturating_mul(cues as u64)
}

/// Which columns of a CSV are what.
#[derive(Clone, Debug, Default)]
pub struct CsvColumns {
    /// The criterion column.
    pub criterion: String,
    /// The column naming the objects, if any (objects are numbered from 1 otherwise).
    pub object: Option<String>,
    /// Columns that are neither criterion, object nor cue.
    pub exclude: Vec<String>,
}

impl Environment {
    /// An environment from data, checked: at least two objects, a criterion that is not
    /// constant, at least one cue, one finite value (or `None`) per object in every column.
    pub fn new(
        name: impl Into<String>,
        objects: Vec<String>,
        criterion: Vec<f64>,
        cues: Vec<CueColumn>,
    ) -> Result<Environment, EnvError> {
        let n = objects.len();
        if criterion.len() != n {
            return Err(EnvError::Length {
                column: "criterion".into(),
                len: criterion.len(),
                objects: n,
            });
        }
        if let Some(i) = criterion.iter().position(|v| !v.is_finite()) {
            return Err(EnvError::NonFinite {
                column: "criterion".into(),
                object: i,
            });
        }
        for c in &cues {
            if c.values.len() != n {
                return Err(EnvError::Length {
                    column: c.name.clone(),
                    len: c.values.len(),
                    objects: n,
                });
            }
            if let Some(i) = c
                .values
                .iter()
                .position(|v| v.is_some_and(|x| !x.is_finite()))
            {
                return Err(EnvError::NonFinite {
                    column: c.name.clone(),
                    object: i,
                });
            }
        }
        if n < 2 {
            return Err(EnvError::TooFewObjects(n));
        }
        if cues.is_empty() {
            return Err(EnvError::NoCues);
        }
        if criterion.iter().all(|v| *v == criterion[0]) {
            return Err(EnvError::ConstantCriterion);
        }
        let limit = MAX_PAIR_VALUES;
        if pair_values(n, cues.len()) > limit {
            return Err(EnvError::TooLarge {
                objects: n,
                cues: cues.len(),
                limit,
            });
        }
        Ok(Environment {
            name: name.into(),
            objects,
            criterion,
            cues,
        })
    }

    /// The environment as CSV: a header `object,criterion,<cues>`, then one row per object,
    /// numbers in their shortest exact form, missing values as empty cells. Reading it back
    /// with `--object object --criterion criterion` gives the same environment.
    pub fn to_csv(&self) -> String {
        let quote = |s: &str| {
            if s.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", s.replace('"', "\"\""))
            } else {
                s.to_owned()
            }
        };
        let mut out = String::from("object,criterion");
        for c in &self.cues {
            out.push(',');
            out.push_str(&quote(&c.name));
        }
        out.push('\n');
        for (i, name) in self.objects.iter().enumerate() {
            out.push_str(&quote(name));
            out.push(',');
            out.push_str(
                &self
                    .criterion
                    .get(i)
                    .map_or_else(String::new, |v| v.to_string()),
            );
            for c in &self.cues {
                out.push(',');
                if let Some(Some(v)) = c.values.get(i) {
                    out.push_str(&v.to_string());
                }
            }
            out.push('\n');
        }
        out
    }

    /// The environment with its objects in a seeded random order (the same for the same
    /// seed), so that "alternatives in data order" carries no information about the criterion.
    pub fn shuffled(&self, seed: u64) -> Environment {
        let mut order: Vec<usize> = (0..self.objects.len()).collect();
        satisfice_engine::Rng::new(seed ^ 0x5348_5546_464C_4531).shuffle(&mut order);
        Environment {
            name: self.name.clone(),
            objects: order
                .iter()
                .filter_map(|&i| self.objects.get(i).cloned())
                .collect(),
            criterion: order
                .iter()
                .filter_map(|&i| self.criterion.get(i).copied())
                .collect(),
            cues: self
                .cues
                .iter()
                .map(|c| CueColumn {
                    name: c.name.clone(),
                    values: order
                        .iter()
                        .filter_map(|&i| c.values.get(i).copied())
                        .collect(),
                })
                .collect(),
        }
    }

    /// The share of pairs (with different criteria) whose earlier object has the larger
    /// criterion: near 1 or 0 when the rows are sorted by the criterion, where an assembly
    /// that always takes the first alternative looks perfect (or hopeless).
    pub fn first_larger_share(&self) -> f64 {
        let all: Vec<u32> = (0..self.objects.len() as u32).collect();
        let (pairs, _) = crate::fit::pairs(&self.criterion, &all);
        if pairs.is_empty() {
            return 0.5;
        }
        pairs.iter().filter(|p| p.a_larger).count() as f64 / pairs.len() as f64
    }

    /// Reads an environment from CSV text (a header row, then one row per object). `file` is
    /// the text's id in the caller's `Sources`, for the diagnostics' spans. Rows without a
    /// criterion value are left out with a warning, returned with the environment.
    pub fn from_csv(
        name: impl Into<String>,
        text: &str,
        file: FileId,
        columns: &CsvColumns,
    ) -> Result<(Environment, Vec<Diagnostic>), Vec<Diagnostic>> {
        Environment::from_csv_limited(name, text, file, columns, MAX_PAIR_VALUES)
    }

    /// [`Environment::from_csv`] under another limit on pair values than [`MAX_PAIR_VALUES`].
    pub fn from_csv_limited(
        name: impl Into<String>,
        text: &str,
        file: FileId,
        columns: &CsvColumns,
        max_pair_values: u64,
    ) -> Result<(Environment, Vec<Diagnostic>), Vec<Diagnostic>> {
        Reader {
            text,
            file,
            max_pair_values,
        }
        .read(name.into(), columns)
    }
}

/// The parts of a reading that point into the text.
struct Reader<'t> {
    text: &'t str,
    file: FileId,
    /// The most pair values the environment may have.
    max_pair_values: u64,
}

/// One data row: its cells' text and byte spans, and its line number.
struct Row {
    line: u64,
    cells: Vec<(String, Range<usize>)>,
}

/// At most this many bad cells are reported one by one per column; the rest are counted.
const CELLS_PER_COLUMN: usize = 3;

impl Reader<'_> {
    fn read(
        &self,
        name: String,
        columns: &CsvColumns,
    ) -> Result<(Environment, Vec<Diagnostic>), Vec<Diagnostic>> {
        let (header, rows) = self.records().map_err(|d| vec![*d])?;
        let Some((header, header_line)) = header else {
            return Err(vec![
                Diagnostic::error(Code::CsvEmpty, "the CSV file is empty")
                    .at(self.file, 0..0, "no header row")
                    .help("write a header row naming the columns, then one row per object"),
            ]);
        };
        let mut errors = Vec::new();
        // Duplicate column names make "the column `x`" ambiguous.
        for (i, (h, span)) in header.iter().enumerate() {
            if let Some((_, first)) = header[..i].iter().find(|(g, _)| g == h) {
                errors.push(
                    Diagnostic::error(
                        Code::DuplicateColumn,
                        format!("column `{h}` is named twice"),
                    )
                    .at(self.file, span.clone(), "named again here")
                    .also(self.file, first.clone(), "first named here")
                    .help("give every column a name of its own"),
                );
            }
        }
        let find = |wanted: &str, role: &str, errors: &mut Vec<Diagnostic>| -> Option<usize> {
            let found = header.iter().position(|(h, _)| h == wanted);
            if found.is_none() {
                errors.push(
                    Diagnostic::error(
                        Code::UnknownColumn,
                        format!("the {role} column `{wanted}` is not in the header"),
                    )
                    .at(self.file, header_line.clone(), "the header")
                    .help(unknown_name_help(
                        "column",
                        wanted,
                        header.iter().map(|(h, _)| h.as_str()),
                    )),
                );
            }
            found
        };
        let criterion = find(&columns.criterion, "criterion", &mut errors);
        let object = columns
            .object
            .as_deref()
            .and_then(|o| find(o, "object", &mut errors));
        let mut excluded = Vec::new();
        for e in &columns.exclude {
            if let Some(i) = find(e, "excluded", &mut errors) {
                excluded.push(i);
            }
        }
        let (Some(criterion), true) = (criterion, errors.is_empty()) else {
            return Err(errors);
        };
        if rows.is_empty() {
            return Err(vec![
                Diagnostic::error(Code::CsvEmpty, "the CSV file has a header but no rows")
                    .at(self.file, header_line, "only the header")
                    .help("write one row per object under the header"),
            ]);
        }
        let cue_columns: Vec<usize> = (0..header.len())
            .filter(|i| Some(*i) != object && *i != criterion && !excluded.contains(i))
            .collect();
        if cue_columns.is_empty() {
            return Err(vec![
                Diagnostic::error(Code::NoCues, "no column is left to be a cue")
                    .at(
                        self.file,
                        header_line,
                        "every column is criterion, object or excluded",
                    )
                    .help("leave at least one numeric column as a cue (drop it from --exclude)"),
            ]);
        }
        // Parse every cell of the criterion and cue columns, collecting the bad ones.
        let mut warnings = Vec::new();
        let mut bad: Vec<Vec<(u64, Range<usize>, String)>> = vec![Vec::new(); header.len()];
        let mut objects = Vec::new();
        let mut criterion_values = Vec::new();
        let mut cue_values: Vec<Vec<Option<f64>>> = vec![Vec::new(); cue_columns.len()];
        for (r, row) in rows.iter().enumerate() {
            let cell = |i: usize| &row.cells[i];
            let value = |i: usize, bad: &mut Vec<Vec<(u64, Range<usize>, String)>>| {
                let (text, span) = cell(i);
                match parse(text) {
                    Ok(v) => v,
                    Err(()) => {
                        bad[i].push((row.line, span.clone(), text.clone()));
                        None
                    }
                }
            };
            let Some(c) = value(criterion, &mut bad) else {
                if bad[criterion]
                    .last()
                    .is_none_or(|(line, _, _)| *line != row.line)
                {
                    let (_, span) = cell(criterion);
                    warnings.push(
                        Diagnostic::warning(
                            Code::MissingCriterion,
                            format!("row {} has no criterion value; it is left out", r + 1),
                        )
                        .at(self.file, span.clone(), "empty")
                        .help("give the object a criterion value, or delete the row"),
                    );
                }
                continue;
            };
            criterion_values.push(c);
            objects.push(match object {
                Some(o) => cell(o).0.clone(),
                None => format!("{}", r + 1),
            });
            for (values, &j) in cue_values.iter_mut().zip(&cue_columns) {
                values.push(value(j, &mut bad));
            }
        }
        for (i, cells) in bad.iter().enumerate() {
            let Some((line, span, text)) = cells.first() else {
                continue;
            };
            let column = &header[i].0;
            let mut diag = Diagnostic::error(
                Code::NotANumber,
                format!("`{text}` in column `{column}` (line {line}) is not a number"),
            )
            .at(self.file, span.clone(), "not a number");
            for (line, span, _) in cells.iter().skip(1).take(CELLS_PER_COLUMN - 1) {
                diag = diag.also(self.file, span.clone(), format!("line {line} too"));
            }
            let more = cells.len().saturating_sub(CELLS_PER_COLUMN);
            let mut help = if text.starts_with("np.") && text.ends_with(')') {
                "this is NumPy's repr of a number, written by `str()` of a NumPy scalar; write plain numbers (pandas `to_csv` does), or clean the file with `sed -E 's/np\\.float64\\(([^)]*)\\)/\\1/g'`".to_owned()
            } else {
                "write a number, or leave the cell empty for a missing value".to_owned()
            };
            if more > 0 {
                help = format!("{more} more cells of this column are not numbers either; {help}");
            }
            if cells.len() == rows.len() && i != criterion {
                help = format!(
                    "no cell of `{column}` is a number: if it names the objects, pass `--object {column}`; if it is no cue, `--exclude {column}`"
                );
            }
            errors.push(diag.help(help));
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        // From here on a failure reports the rows left out too: they may be why.
        let mut errors = warnings.clone();
        let n = objects.len();
        if n < 2 {
            errors.push(
                Diagnostic::error(
                    Code::TooFewObjects,
                    format!(
                        "{n} object{} with a criterion value; paired comparison needs two",
                        if n == 1 { "" } else { "s" }
                    ),
                )
                .at(self.file, header_line, "the header")
                .help("give at least two objects a criterion value"),
            );
            return Err(errors);
        }
        if criterion_values.iter().all(|v| *v == criterion_values[0]) {
            errors.push(
                Diagnostic::error(
                    Code::ConstantCriterion,
                    format!(
                        "every object has the criterion value {}: no pair to compare",
                        satisfice_compiler::diagnostic::number(criterion_values[0])
                    ),
                )
                .at(
                    self.file,
                    header[criterion].1.clone(),
                    "this column is constant",
                )
                .help("name the column to predict with --criterion"),
            );
            return Err(errors);
        }
        let limit = self.max_pair_values;
        if pair_values(n, cue_columns.len()) > limit {
            errors.push(
                Diagnostic::error(
                    Code::TooManyPairValues,
                    format!(
                        "{n} objects and {} cues make {} pair values, more than the {limit} the \
                         tournament holds",
                        cue_columns.len(),
                        pair_values(n, cue_columns.len())
                    ),
                )
                .at(self.file, header_line, "the header")
                .help(
                    "run the tournament on a sample of the objects, or set \
                     SATISFICE_MAX_PAIR_VALUES to a larger number (each pair value takes about \
                     16 bytes)",
                ),
            );
            return Err(errors);
        }
        let cues = cue_columns
            .iter()
            .zip(cue_values)
            .map(|(&j, values)| CueColumn {
                name: header[j].0.clone(),
                values,
            })
            .collect();
        Ok((
            Environment {
                name,
                objects,
                criterion: criterion_values,
                cues,
            },
            warnings,
        ))
    }

    /// The header (names, spans, and the header line's span) and the data rows, with the
    /// CSV's own syntax errors (rows of the wrong length, bad quoting, not UTF-8).
    #[allow(clippy::type_complexity)]
    fn records(
        &self,
    ) -> Result<
        (
            Option<(Vec<(String, Range<usize>)>, Range<usize>)>,
            Vec<Row>,
        ),
        Box<Diagnostic>,
    > {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(false)
            .from_reader(self.text.as_bytes());
        let mut header = None;
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| self.syntax(&e))?;
            let start = record.position().map_or(0, |p| p.byte() as usize);
            let line = record.position().map_or(0, |p| p.line());
            let spans = field_spans(self.text, start, record.len());
            let cells: Vec<(String, Range<usize>)> = record
                .iter()
                .zip(spans)
                .map(|(t, s)| (t.trim().to_owned(), s))
                .collect();
            // A line with nothing on it is not an object.
            if cells.len() == 1 && cells[0].0.is_empty() {
                continue;
            }
            if header.is_none() {
                let end = self.text[start..]
                    .find('\n')
                    .map_or(self.text.len(), |e| start + e);
                header = Some((cells, start..end.max(start)));
            } else {
                rows.push(Row { line, cells });
            }
        }
        Ok((header, rows))
    }

    fn syntax(&self, e: &csv::Error) -> Box<Diagnostic> {
        let (span, message) = match e.kind() {
            csv::ErrorKind::UnequalLengths {
                pos,
                expected_len,
                len,
            } => {
                let start = pos.as_ref().map_or(0, |p| p.byte() as usize);
                let end = self.text[start.min(self.text.len())..]
                    .find('\n')
                    .map_or(self.text.len(), |e| start + e);
                (
                    start..end,
                    format!(
                        "line {} has {len} cells, the header {expected_len}",
                        pos.as_ref().map_or(0, |p| p.line())
                    ),
                )
            }
            csv::ErrorKind::Utf8 { pos, .. } => {
                let start = pos.as_ref().map_or(0, |p| p.byte() as usize);
                (start..start, "the file is not valid UTF-8".to_owned())
            }
            _ => (0..0, format!("the CSV cannot be read: {e}")),
        };
        Box::new(
            Diagnostic::error(Code::CsvSyntax, message)
                .at(self.file, span, "here")
                .help("give every row as many cells as the header, separated by commas; quote cells that contain commas"),
        )
    }
}

/// A cell's value: `Ok(None)` for an empty cell, `Err` when it is not a finite number.
fn parse(text: &str) -> Result<Option<f64>, ()> {
    if text.is_empty() {
        return Ok(None);
    }
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(()),
    }
}

/// The byte spans of the `count` cells of the record that starts at `start`, found by
/// scanning the text with the CSV's quoting rules (the parser gives values, not positions).
fn field_spans(text: &str, start: usize, count: usize) -> Vec<Range<usize>> {
    let bytes = text.as_bytes();
    let mut spans = Vec::with_capacity(count);
    let mut i = start.min(bytes.len());
    let mut cell_start = i;
    let mut quoted = false;
    while i < bytes.len() && spans.len() < count {
        match bytes[i] {
            b'"' => quoted = !quoted,
            b',' if !quoted => {
                spans.push(trimmed(text, cell_start, i));
                cell_start = i + 1;
            }
            b'\n' | b'\r' if !quoted => break,
            _ => {}
        }
        i += 1;
    }
    if spans.len() < count {
        spans.push(trimmed(text, cell_start, i));
    }
    while spans.len() < count {
        spans.push(i..i);
    }
    spans
}

/// `start..end` without surrounding blanks (an all-blank cell keeps its place).
fn trimmed(text: &str, start: usize, end: usize) -> Range<usize> {
    let cell = &text[start..end];
    let lead = cell.len() - cell.trim_start().len();
    let trail = cell.len() - cell.trim_end().len();
    if lead + trail >= cell.len() {
        return start..start;
    }
    (start + lead)..(end - trail)
}
