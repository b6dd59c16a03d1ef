//! Cue data manifests, checked against their decision's gap.

use super::*;

impl Cx<'_> {
    /// Checks cue data against its decision; true when it is usable. Data for a decision that
    /// failed its own checks is still checked against that decision's gap; data for a decision
    /// whose file failed its schema is left alone (that file's errors say what is wrong).
    pub(super) fn check_data(
        &mut self,
        ws: &Workspace,
        failed: &[Located<DecisionManifest>],
        unloaded: &HashSet<&str>,
        file: FileId,
        data: &DataManifest,
    ) -> bool {
        let before = self.diags.len();
        let (decision, usable) = match ws.decision(&data.decision) {
            Some(d) => (d, true),
            None => match failed.iter().find(|d| d.item.id == data.decision) {
                Some(d) => (d, false),
                None if unloaded.contains(data.decision.as_str()) => return false,
                None => {
                    let diag = Diagnostic::error(
                        Code::UnknownDecision,
                        format!("unknown decision `{}`", data.decision),
                    )
                    .at(
                        file,
                        self.value_span(file, &Path::root().key("decision")),
                        "no such decision",
                    )
                    .help(unknown_name_help(
                        "decision",
                        &data.decision,
                        ws.decisions
                            .iter()
                            .chain(failed)
                            .map(|d| d.item.id.as_str())
                            .chain(unloaded.iter().copied()),
                    ));
                    self.push(diag);
                    return false;
                }
            },
        };
        let gap = &decision.item.gap;
        let alternatives: Vec<&str> = match (&data.alternatives, &gap.alternatives) {
            (Some(list), _) => {
                self.check_unique(
                    file,
                    &Path::root().key("alternatives"),
                    list.iter().map(String::as_str),
                    None,
                    "alternative",
                );
                list.iter().map(String::as_str).collect()
            }
            (None, Alternatives::List(list)) => list.iter().map(String::as_str).collect(),
            (None, Alternatives::From(_)) => {
                let diag = Diagnostic::error(
                    Code::BadCueData,
                    format!(
                        "decision `{}` takes its alternatives at run time",
                        data.decision
                    ),
                )
                .at(
                    file,
                    self.value_span(file, &Path::root().key("decision")),
                    "its gap lists no alternatives",
                )
                .help("list them here with `alternatives = [...]`");
                self.push(diag);
                return false;
            }
        };
        if data.alternatives.as_ref().is_some_and(Vec::is_empty) {
            let diag = Diagnostic::error(Code::Empty, "`alternatives` must not be empty")
                .at(
                    file,
                    self.value_span(file, &Path::root().key("alternatives")),
                    "empty list",
                )
                .help("list at least one alternative, or drop the key to use the gap's");
            self.push(diag);
        }
        self.check_unique(
            file,
            &Path::root().key("cues"),
            data.cues.iter().map(|c| c.id.as_str()),
            Some("id"),
            "cue",
        );
        let gap_cues: Vec<&str> = gap.cues.iter().map(|c| c.id.as_str()).collect();
        // Looked up once per value: a set, so checking n values is linear, not quadratic. With
        // `alternatives` overriding the gap's, values for the gap's own alternatives may stay
        // (a table kept for several runs): they are known names, left out of this run.
        let mut known: HashSet<&str> = alternatives.iter().copied().collect();
        if let (Some(_), Alternatives::List(list)) = (&data.alternatives, &gap.alternatives) {
            known.extend(list.iter().map(String::as_str));
        }
        for (i, cue) in data.cues.iter().enumerate() {
            let path = Path::root().key("cues").index(i);
            if !gap_cues.contains(&cue.id.as_str()) {
                let diag = Diagnostic::error(
                    Code::UnknownCue,
                    format!(
                        "cue `{}` is not a cue of decision `{}`",
                        cue.id, data.decision
                    ),
                )
                .at(
                    file,
                    self.value_span(file, &path.key("id")),
                    "not in the gap",
                )
                .help(unknown_name_help("cue", &cue.id, gap_cues.iter().copied()));
                self.push(diag);
                continue;
            }
            match (&cue.values, &cue.uniform) {
                (Some(values), None) => {
                    self.check_values(file, &path, data, &alternatives, &known, (&cue.id, values));
                }
                (None, Some(u)) => {
                    if u.min >= u.max {
                        let diag = Diagnostic::error(
                            Code::BadCueData,
                            format!("cue `{}` draws from an empty range", cue.id),
                        )
                        .at(
                            file,
                            self.value_span(file, &path.key("uniform")),
                            "`min` must be below `max`",
                        )
                        .help("swap the bounds, or give fixed `values`");
                        self.push(diag);
                    }
                }
                (Some(_), Some(_)) | (None, None) => {
                    let diag = Diagnostic::error(
                        Code::BadCueData,
                        format!("cue `{}` needs exactly one of `values` and `uniform`", cue.id),
                    )
                    .at(file, self.value_span(file, &path.key("id")), "this cue")
                    .help("write `values = { alt = 1.0, ... }` or `uniform = { min = 0.0, max = 1.0 }`");
                    self.push(diag);
                }
            }
        }
        for (ci, c) in gap.cues.iter().enumerate() {
            if c.meta.is_none() && !data.cues.iter().any(|d| d.id == c.id) {
                let diag = Diagnostic::error(
                    Code::BadCueData,
                    format!("no data for cue `{}` of decision `{}`", c.id, data.decision),
                )
                .at(
                    file,
                    self.key_span(file, &Path::root().key("cues")),
                    "cue missing here",
                )
                .also(
                    decision.file,
                    self.value_span(
                        decision.file,
                        &Path::root().key("gap").key("cues").index(ci).key("id"),
                    ),
                    format!("`{}` is declared here", c.id),
                )
                .help(format!("add a `[[cues]]` entry with `id = \"{}\"`", c.id));
                self.push(diag);
            }
        }
        usable && !self.errors_since(before)
    }

    /// Checks one cue's values against the alternatives: every name is an alternative, given
    /// once, and every alternative has a value. Values given in the alternatives' order (the
    /// usual case for generated data) are checked with one comparison each. A file far off
    /// (data for another decision) gets [`NAMED`] names listed and a count of the rest, so the
    /// report stays short and its "did you mean" search stays linear.
    fn check_values(
        &mut self,
        file: FileId,
        path: &Path,
        data: &DataManifest,
        alternatives: &[&str],
        known: &HashSet<&str>,
        (cue, values): (&str, &CueValues),
    ) {
        if values.names_are(alternatives.iter().copied()) {
            return;
        }
        let mut given: HashSet<&str> = HashSet::with_capacity(values.len());
        let mut unknown = 0usize;
        for name in values.names() {
            if !given.insert(name) {
                let diag = Diagnostic::error(
                    Code::DuplicateId,
                    format!("alternative `{name}` is given two values"),
                )
                .at(
                    file,
                    self.key_span(file, &path.key("values").key(name)),
                    "given again",
                )
                .help("give each alternative one value");
                self.push(diag);
                continue;
            }
            if known.contains(name) {
                continue;
            }
            unknown += 1;
            if unknown > NAMED {
                continue;
            }
            let diag = Diagnostic::error(
                Code::UnknownAlternative,
                format!(
                    "`{name}` is not an alternative of decision `{}`",
                    data.decision
                ),
            )
            .at(
                file,
                self.key_span(file, &path.key("values").key(name)),
                "unknown alternative",
            )
            .help(unknown_name_help(
                "alternative",
                name,
                alternatives.iter().copied(),
            ));
            self.push(diag);
        }
        if unknown > NAMED {
            let diag = Diagnostic::error(
                Code::UnknownAlternative,
                format!(
                    "{} more names in cue `{}` are not alternatives of decision `{}`",
                    unknown - NAMED,
                    cue,
                    data.decision
                ),
            )
            .at(
                file,
                self.key_span(file, &path.key("values")),
                "in these values",
            )
            .help("is this data for another decision?");
            self.push(diag);
        }
        let missing: Vec<&str> = alternatives
            .iter()
            .copied()
            .filter(|a| !given.contains(a))
            .collect();
        if !missing.is_empty() {
            let mut list: Vec<String> = missing
                .iter()
                .take(NAMED)
                .map(|a| format!("`{a}`"))
                .collect();
            if missing.len() > NAMED {
                list.push(format!("{} more", missing.len() - NAMED));
            }
            let diag = Diagnostic::error(
                Code::BadCueData,
                format!("cue `{}` has no value for {}", cue, list.join(", ")),
            )
            .at(file, self.key_span(file, &path.key("values")), "incomplete")
            .help("give a value for every alternative");
            self.push(diag);
        }
    }
}

/// How many unknown or missing alternatives a cue's diagnostics name before they count the rest.
const NAMED: usize = 10;
