//! A one-pass reader for TOML cue data in the shape generated files take.
//!
//! Cue data can hold millions of values, and a general TOML parser spends most of a large
//! check on them (about 650 ns a value). [`read_toml`] reads the plain shape in one pass over
//! the bytes, writing each value straight into its cue's columns:
//!
//! ```toml
//! kind = "data"
//! decision = "pick"
//! alternatives = ["a", "b"]   # optional, on one line or several
//!
//! [[cues]]
//! id = "/price"
//! [cues.values]
//! a = 1.5
//! "b" = 2        # bare or double-quoted names without escapes
//!
//! [[cues]]
//! id = "/weight"
//! values = { a = 3, "b" = 0.5 }   # README's shape: an inline table on one line
//! ```
//!
//! Comments, blank lines, spaces, tabs and CRLF line ends may stand where TOML allows them.
//! Anything else (escapes, literal strings, an inline table over several lines or with a
//! trailing comma, `uniform`, dotted keys, numbers with underscores, hex, `inf`, a key given
//! twice outside `values`, unknown keys) makes it
//! give up and return `None`, and the loader parses the file with the general parser, which
//! accepts or refuses it as before. So the reader never accepts what the general parser would
//! not, and reads what it accepts to the same values (the `data_reader` tests and fuzz target
//! compare the two). A value name given twice is not refused here: the loader's
//! `repeats_a_name` sends such a file to the general parser.

use crate::manifest::{CueData, CueValues, DataKind, DataManifest};

/// The data manifest in `text`, when it has the plain shape this module reads; `None` when the
/// general parser must decide.
pub fn read_toml(text: &str) -> Option<DataManifest> {
    Reader {
        bytes: text.as_bytes(),
        text,
        at: 0,
    }
    .manifest()
}

/// Which table the lines belong to.
enum Table {
    Top,
    Cue,
    Values,
}

struct Reader<'a> {
    text: &'a str,
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn manifest(mut self) -> Option<DataManifest> {
        let mut kind = None;
        let mut decision = None;
        let mut alternatives = None;
        let mut cues: Vec<(Option<String>, Option<CueValues>)> = Vec::new();
        let mut table = Table::Top;
        loop {
            self.spaces();
            let Some(&b) = self.bytes.get(self.at) else {
                break;
            };
            match b {
                b'\n' | b'\r' | b'#' => self.end_of_line()?,
                b'[' => {
                    if self.header("[[cues]]") {
                        cues.push((None, None));
                        table = Table::Cue;
                    } else if self.header("[cues.values]") {
                        let (_, values) = cues.last_mut()?;
                        if values.is_some() {
                            return None;
                        }
                        *values = Some(CueValues::new());
                        table = Table::Values;
                    } else {
                        return None;
                    }
                    self.end_of_line()?;
                }
                _ => {
                    match table {
                        Table::Values => {
                            let values = cues.last_mut()?.1.as_mut()?;
                            let name = self.key()?;
                            self.equals()?;
                            let value = self.number()?;
                            values.push(name, value);
                        }
                        Table::Cue => {
                            let key = self.key()?;
                            self.equals()?;
                            let cue = cues.last_mut()?;
                            match key {
                                "id" => {
                                    let id = self.string()?;
                                    if cue.0.replace(id.to_owned()).is_some() {
                                        return None;
                                    }
                                }
                                "values" => {
                                    let values = self.inline_values()?;
                                    if cue.1.replace(values).is_some() {
                                        return None;
                                    }
                                }
                                _ => return None,
                            }
                        }
                        Table::Top => {
                            let key = self.key()?;
                            self.equals()?;
                            let fresh = match key {
                                "kind" => {
                                    if self.string()? != "data" {
                                        return None;
                                    }
                                    kind.replace(DataKind::Data).is_none()
                                }
                                "decision" => decision.replace(self.string()?.to_owned()).is_none(),
                                "alternatives" => {
                                    alternatives.replace(self.string_array()?).is_none()
                                }
                                _ => return None,
                            };
                            if !fresh {
                                return None;
                            }
                        }
                    }
                    self.end_of_line()?;
                }
            }
        }
        let cues = cues
            .into_iter()
            .map(|(id, values)| {
                Some(CueData {
                    id: id?,
                    values,
                    uniform: None,
                })
            })
            .collect::<Option<Vec<_>>>()?;
        if cues.is_empty() {
            return None;
        }
        Some(DataManifest {
            kind: kind?,
            decision: decision?,
            alternatives,
            sample: false,
            cues,
        })
    }

    /// Skips spaces and tabs.
    fn spaces(&mut self) {
        while matches!(self.bytes.get(self.at), Some(b' ' | b'\t')) {
            self.at += 1;
        }
    }

    /// Skips spaces, an optional comment and the line end (or the end of the text).
    fn end_of_line(&mut self) -> Option<()> {
        self.spaces();
        if self.bytes.get(self.at) == Some(&b'#') {
            self.at += 1;
            while let Some(&b) = self.bytes.get(self.at) {
                if b == b'\n' || b == b'\r' {
                    break;
                }
                if is_control(b) {
                    return None;
                }
                self.at += 1;
            }
        }
        match self.bytes.get(self.at) {
            None => Some(()),
            Some(b'\n') => {
                self.at += 1;
                Some(())
            }
            Some(b'\r') if self.bytes.get(self.at + 1) == Some(&b'\n') => {
                self.at += 2;
                Some(())
            }
            Some(_) => None,
        }
    }

    /// Skips spaces, newlines and comments (between the items of an array).
    fn blank(&mut self) -> Option<()> {
        loop {
            self.spaces();
            match self.bytes.get(self.at) {
                Some(b'\n' | b'\r' | b'#') => self.end_of_line()?,
                _ => return Some(()),
            }
        }
    }

    /// Whether the text goes on with exactly `header`; moves past it if so.
    fn header(&mut self, header: &str) -> bool {
        let found = self
            .bytes
            .get(self.at..)
            .is_some_and(|rest| rest.starts_with(header.as_bytes()));
        if found {
            self.at += header.len();
        }
        found
    }

    /// A bare key or a double-quoted one without escapes.
    fn key(&mut self) -> Option<&'a str> {
        if self.bytes.get(self.at) == Some(&b'"') {
            return self.string();
        }
        let start = self.at;
        while self
            .bytes
            .get(self.at)
            .is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_' || *b == b'-')
        {
            self.at += 1;
        }
        self.text.get(start..self.at).filter(|k| !k.is_empty())
    }

    /// Spaces, `=`, spaces.
    fn equals(&mut self) -> Option<()> {
        self.spaces();
        if self.bytes.get(self.at) != Some(&b'=') {
            return None;
        }
        self.at += 1;
        self.spaces();
        Some(())
    }

    /// A double-quoted string without escapes or control characters (not `"""`).
    fn string(&mut self) -> Option<&'a str> {
        if self.bytes.get(self.at) != Some(&b'"') {
            return None;
        }
        let start = self.at + 1;
        let mut end = start;
        loop {
            match *self.bytes.get(end)? {
                b'"' => break,
                b'\\' => return None,
                b if is_control(b) => return None,
                _ => end += 1,
            }
        }
        // `""` followed by a quote opens a multi-line string.
        if end == start && self.bytes.get(end + 1) == Some(&b'"') {
            return None;
        }
        self.at = end + 1;
        // The quotes are ASCII, so both ends fall on character boundaries.
        self.text.get(start..end)
    }

    /// `{ a = 1, "b" = 2.5 }` on one line, without a trailing comma (TOML 1.0's inline
    /// table, which TOML 1.1 parsers read the same way).
    fn inline_values(&mut self) -> Option<CueValues> {
        if self.bytes.get(self.at) != Some(&b'{') {
            return None;
        }
        self.at += 1;
        let mut values = CueValues::new();
        self.spaces();
        if self.bytes.get(self.at) == Some(&b'}') {
            self.at += 1;
            return Some(values);
        }
        loop {
            self.spaces();
            let name = self.key()?;
            self.equals()?;
            let value = self.number()?;
            values.push(name, value);
            self.spaces();
            match self.bytes.get(self.at) {
                Some(b',') => self.at += 1,
                Some(b'}') => {
                    self.at += 1;
                    return Some(values);
                }
                _ => return None,
            }
        }
    }

    /// `[ "a", "b", ]`, over one line or several.
    fn string_array(&mut self) -> Option<Vec<String>> {
        if self.bytes.get(self.at) != Some(&b'[') {
            return None;
        }
        self.at += 1;
        let mut items = Vec::new();
        loop {
            self.blank()?;
            if self.bytes.get(self.at) == Some(&b']') {
                self.at += 1;
                return Some(items);
            }
            items.push(self.string()?.to_owned());
            self.blank()?;
            match self.bytes.get(self.at) {
                Some(b',') => self.at += 1,
                Some(b']') => {
                    self.at += 1;
                    return Some(items);
                }
                _ => return None,
            }
        }
    }

    /// A decimal TOML integer or float without underscores, read as `f64` the way the general
    /// parser reads it: a float by the standard library's correctly rounded parse, an integer
    /// as an `i64` converted to `f64`. The number must end where a value may end (the caller
    /// checks that what follows may follow), and be finite.
    fn number(&mut self) -> Option<f64> {
        let start = self.at;
        let digits = |r: &mut Self| {
            let from = r.at;
            while r.bytes.get(r.at).is_some_and(u8::is_ascii_digit) {
                r.at += 1;
            }
            r.at - from
        };
        if matches!(self.bytes.get(self.at), Some(b'+' | b'-')) {
            self.at += 1;
        }
        let int_start = self.at;
        let int_digits = digits(self);
        if int_digits == 0 || (int_digits > 1 && self.bytes.get(int_start) == Some(&b'0')) {
            return None;
        }
        let mut float = false;
        if self.bytes.get(self.at) == Some(&b'.') {
            self.at += 1;
            if digits(self) == 0 {
                return None;
            }
            float = true;
        }
        if matches!(self.bytes.get(self.at), Some(b'e' | b'E')) {
            self.at += 1;
            if matches!(self.bytes.get(self.at), Some(b'+' | b'-')) {
                self.at += 1;
            }
            if digits(self) == 0 {
                return None;
            }
            float = true;
        }
        if !matches!(
            self.bytes.get(self.at),
            None | Some(b' ' | b'\t' | b'\n' | b'\r' | b'#' | b',' | b'}')
        ) {
            return None;
        }
        let text = self.text.get(start..self.at)?;
        if float {
            // A float too large for `f64` parses to infinity; TOML refuses it.
            text.parse::<f64>().ok().filter(|v| v.is_finite())
        } else {
            #[allow(clippy::cast_precision_loss, reason = "as the general parser reads it")]
            text.parse::<i64>().ok().map(|i| i as f64)
        }
    }
}

/// A control character TOML refuses in strings and comments (tab is allowed).
fn is_control(b: u8) -> bool {
    (b < 0x20 && b != b'\t') || b == 0x7f
}
