//! Cue data to engine cues, for data-driven runs (`satisfice run`, `explain --data`).
//!
//! A data manifest gives each cue of a decision's gap either a value per alternative (a
//! [`TableCue`]) or a uniform range drawn afresh at each assessment (a [`UniformCue`]). The
//! resolver has already checked that every cue and alternative is covered.

use satisfice_engine::{Cue, TableCue, UniformCue};

use crate::manifest::{Alternatives, DataManifest, Gap};

/// The engine cues of a data manifest, one per cue of the gap in gap order.
pub struct DataCues {
    /// The alternatives, in the order the cues are indexed by.
    pub alternatives: Vec<String>,
    cues: Vec<Source>,
}

enum Source {
    Table(TableCue),
    Uniform(UniformCue),
}

impl DataCues {
    /// Builds the cues for `gap` from `data`. A meta cue, or a cue the data does not give, gets
    /// an empty table: the engine computes meta cues itself, and the resolver has reported any
    /// other missing cue.
    pub fn new(gap: &Gap, data: &DataManifest) -> DataCues {
        let alternatives = match (&data.alternatives, &gap.alternatives) {
            (Some(list), _) | (None, Alternatives::List(list)) => list.clone(),
            (None, Alternatives::From(_)) => Vec::new(),
        };
        let cues = gap
            .cues
            .iter()
            .map(|decl| {
                let entry = data.cues.iter().find(|c| c.id == decl.id);
                match entry {
                    Some(c) => match (&c.values, &c.uniform) {
                        (Some(values), _) => Source::Table(TableCue::new(
                            alternatives
                                .iter()
                                .map(|a| values.get(a).copied().unwrap_or(f64::NAN))
                                .collect(),
                        )),
                        (None, Some(u)) => Source::Uniform(UniformCue::new(u.min, u.max)),
                        (None, None) => Source::Table(TableCue::new(Vec::new())),
                    },
                    None => Source::Table(TableCue::new(Vec::new())),
                }
            })
            .collect();
        DataCues { alternatives, cues }
    }

    /// The cues as the engine takes them.
    pub fn as_dyn(&mut self) -> Vec<&mut dyn Cue> {
        self.cues
            .iter_mut()
            .map(|c| match c {
                Source::Table(t) => t as &mut dyn Cue,
                Source::Uniform(u) => u as &mut dyn Cue,
            })
            .collect()
    }
}
