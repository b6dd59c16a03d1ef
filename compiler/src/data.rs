//! Cue data to engine cues, for data-driven runs (`satisfice run`, `explain --data`).
//!
//! A data manifest gives each cue of a decision's gap either a value per alternative (a
//! [`TableCue`]) or a uniform range drawn afresh at each assessment (a [`UniformCue`]). The
//! resolver has already checked that every cue and alternative is covered. The cues bind to
//! a compiled program by name ([`DataCues::bind`]).

use satisfice_engine::{BindError, Binding, Cue, TableCue, UniformCue, ValidProgram};

use std::collections::HashMap;

use crate::manifest::{Alternatives, CueValues, DataManifest, Gap};

/// The engine cues of a data manifest, one per cue of the gap the host supplies (meta cues
/// are the engine's), with their names.
pub struct DataCues {
    /// The alternatives, in the order the cues are indexed by.
    pub alternatives: Vec<String>,
    cues: Vec<(String, Source)>,
}

enum Source {
    Table(TableCue),
    Uniform(UniformCue),
}

impl DataCues {
    /// Builds the cues for `gap` from `data`. Meta cues are left out (the engine computes
    /// them); a cue the data does not give gets an empty table (the resolver has reported it).
    pub fn new(gap: &Gap, data: &DataManifest) -> DataCues {
        let alternatives = match (&data.alternatives, &gap.alternatives) {
            (Some(list), _) | (None, Alternatives::List(list)) => list.clone(),
            (None, Alternatives::From(_)) => Vec::new(),
        };
        let cues = gap
            .cues
            .iter()
            .filter(|decl| decl.meta.is_none())
            .map(|decl| {
                let entry = data.cues.iter().find(|c| c.id == decl.id);
                let source = match entry {
                    Some(c) => match (&c.values, &c.uniform) {
                        (Some(values), _) => {
                            Source::Table(TableCue::new(column(&alternatives, values)))
                        }
                        (None, Some(u)) => Source::Uniform(UniformCue::new(u.min, u.max)),
                        (None, None) => Source::Table(TableCue::new(Vec::new())),
                    },
                    None => Source::Table(TableCue::new(Vec::new())),
                };
                (decl.id.clone(), source)
            })
            .collect();
        DataCues { alternatives, cues }
    }

    /// Binds the cues to a program compiled for the data's decision, by name.
    pub fn bind(&self, program: &ValidProgram) -> Result<Binding, BindError> {
        program.bind(self.cues.iter().map(|(name, _)| name.as_str()))
    }

    /// The cues as the engine takes them, in the order [`DataCues::bind`] named them.
    pub fn as_dyn(&mut self) -> Vec<&mut dyn Cue> {
        self.cues
            .iter_mut()
            .map(|(_, c)| match c {
                Source::Table(t) => t as &mut dyn Cue,
                Source::Uniform(u) => u as &mut dyn Cue,
            })
            .collect()
    }
}

/// A cue's values in the order of `alternatives` (NaN where one has none). Values given in
/// that order (the usual case for generated data) are copied as they are; otherwise they are
/// indexed by name once (the first value of a name given twice, as [`CueValues::get`]).
pub(crate) fn column(alternatives: &[String], values: &CueValues) -> Vec<f64> {
    if values.names_are(alternatives.iter().map(String::as_str)) {
        return values.values().to_vec();
    }
    let mut by_name: HashMap<&str, f64> = HashMap::with_capacity(values.len());
    for (name, value) in values.iter() {
        by_name.entry(name).or_insert(value);
    }
    alternatives
        .iter()
        .map(|a| by_name.get(a.as_str()).copied().unwrap_or(f64::NAN))
        .collect()
}
