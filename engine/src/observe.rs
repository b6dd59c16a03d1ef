//! Watching a run: the [`Observer`] hook and the [`Trace`] recorder built on it.
//!
//! The machine reports every step to an observer: the choice set C, the working set W, the
//! matrices M and E, the ranks, the choice A' and the accept verdict, for the entry decision
//! and every nested one. Observers are generic parameters, so [`NoObserver`] compiles to
//! nothing. [`Trace`] copies every event and serialises to JSON.

use serde::{Deserialize, Serialize};

use crate::RejectReason;

/// One step of a run, borrowed from the machine's buffers.
#[derive(Clone, Copy, Debug)]
#[non_exhaustive]
pub enum Event<'a> {
    /// A decision starts (depth 0 is the entry decision, deeper ones are meta-decisions).
    Start {
        /// Nesting depth.
        depth: u32,
        /// The decision's name.
        decision: &'a str,
    },
    /// An iteration starts (the first is 1).
    Iteration {
        /// Nesting depth.
        depth: u32,
        /// The iteration's number.
        iteration: u32,
    },
    /// UPDATE_ALTERNATIVES produced the choice set.
    Alternatives {
        /// Nesting depth.
        depth: u32,
        /// C, as alternative indices.
        choice_set: &'a [u32],
    },
    /// UPDATE_CUES produced the working set.
    Cues {
        /// Nesting depth.
        depth: u32,
        /// W, as gap cue indices.
        working_set: &'a [u32],
    },
    /// ASSESS produced the assessment matrix.
    Assessed {
        /// Nesting depth.
        depth: u32,
        /// Rows (|C|).
        rows: usize,
        /// M, column-major (column j is cue j of W on all of C).
        matrix: &'a [f64],
    },
    /// AGGREGATE produced the evaluation.
    Aggregated {
        /// Nesting depth.
        depth: u32,
        /// Rows (|C|).
        rows: usize,
        /// E, column-major.
        matrix: &'a [f64],
    },
    /// ORDER produced the ranks.
    Ordered {
        /// Nesting depth.
        depth: u32,
        /// One rank per member of C (0 = best).
        ranks: &'a [u32],
    },
    /// TAKE produced the choice.
    Taken {
        /// Nesting depth.
        depth: u32,
        /// A', as alternative indices.
        choice: &'a [u32],
    },
    /// ACCEPT gave its verdict.
    Accept {
        /// Nesting depth.
        depth: u32,
        /// Whether A' was accepted.
        accepted: bool,
    },
    /// A decision ended.
    Finish {
        /// Nesting depth.
        depth: u32,
        /// Whether it was accepted.
        accepted: bool,
        /// Why not, if it was rejected.
        reason: Option<&'a RejectReason>,
        /// Iterations it took.
        iterations: u32,
    },
}

/// Sees every step of a run.
pub trait Observer {
    /// Called for every event.
    fn event(&mut self, event: Event<'_>);

    /// Whether the observer reads the ranks of [`Event::Ordered`]. An observer that does not
    /// lets the machine take the choice straight from a one-column evaluation where TAKE
    /// only needs the best or the worst (no dense ranks are computed); its `Ordered` events
    /// then carry no ranks. Every other event is the same. The default is true.
    fn wants_ranks(&self) -> bool {
        true
    }
}

/// The observer that does nothing; with it, observation costs nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    #[inline(always)]
    fn event(&mut self, _event: Event<'_>) {}

    #[inline(always)]
    fn wants_ranks(&self) -> bool {
        false
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    #[inline(always)]
    fn event(&mut self, event: Event<'_>) {
        (**self).event(event);
    }

    #[inline(always)]
    fn wants_ranks(&self) -> bool {
        (**self).wants_ranks()
    }
}

/// An owned copy of an [`Event`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "event", rename_all = "snake_case")]
#[non_exhaustive]
pub enum TraceEvent {
    /// See [`Event::Start`].
    Start {
        /// Nesting depth.
        depth: u32,
        /// The decision.
        decision: String,
    },
    /// See [`Event::Iteration`].
    Iteration {
        /// Nesting depth.
        depth: u32,
        /// The iteration's number.
        iteration: u32,
    },
    /// See [`Event::Alternatives`].
    Alternatives {
        /// Nesting depth.
        depth: u32,
        /// C.
        choice_set: Vec<u32>,
    },
    /// See [`Event::Cues`].
    Cues {
        /// Nesting depth.
        depth: u32,
        /// W.
        working_set: Vec<u32>,
    },
    /// See [`Event::Assessed`]; the matrix row by row.
    Assessed {
        /// Nesting depth.
        depth: u32,
        /// M, one row per member of C.
        matrix: Vec<Vec<f64>>,
    },
    /// See [`Event::Aggregated`]; the matrix row by row.
    Aggregated {
        /// Nesting depth.
        depth: u32,
        /// E, one row per member of C.
        matrix: Vec<Vec<f64>>,
    },
    /// See [`Event::Ordered`].
    Ordered {
        /// Nesting depth.
        depth: u32,
        /// Ranks.
        ranks: Vec<u32>,
    },
    /// See [`Event::Taken`].
    Taken {
        /// Nesting depth.
        depth: u32,
        /// A'.
        choice: Vec<u32>,
    },
    /// See [`Event::Accept`].
    Accept {
        /// Nesting depth.
        depth: u32,
        /// The verdict.
        accepted: bool,
    },
    /// See [`Event::Finish`].
    Finish {
        /// Nesting depth.
        depth: u32,
        /// Whether it was accepted.
        accepted: bool,
        /// Why not.
        reason: Option<RejectReason>,
        /// Iterations.
        iterations: u32,
    },
}

/// Rows of a column-major matrix.
fn rows_of(rows: usize, matrix: &[f64]) -> Vec<Vec<f64>> {
    if rows == 0 {
        return Vec::new();
    }
    let cols = matrix.len() / rows;
    (0..rows)
        .map(|i| {
            (0..cols)
                .filter_map(|j| matrix.get(j * rows + i).copied())
                .collect()
        })
        .collect()
}

impl From<Event<'_>> for TraceEvent {
    fn from(event: Event<'_>) -> TraceEvent {
        match event {
            Event::Start { depth, decision } => TraceEvent::Start {
                depth,
                decision: decision.to_owned(),
            },
            Event::Iteration { depth, iteration } => TraceEvent::Iteration { depth, iteration },
            Event::Alternatives { depth, choice_set } => TraceEvent::Alternatives {
                depth,
                choice_set: choice_set.to_vec(),
            },
            Event::Cues { depth, working_set } => TraceEvent::Cues {
                depth,
                working_set: working_set.to_vec(),
            },
            Event::Assessed {
                depth,
                rows,
                matrix,
            } => TraceEvent::Assessed {
                depth,
                matrix: rows_of(rows, matrix),
            },
            Event::Aggregated {
                depth,
                rows,
                matrix,
            } => TraceEvent::Aggregated {
                depth,
                matrix: rows_of(rows, matrix),
            },
            Event::Ordered { depth, ranks } => TraceEvent::Ordered {
                depth,
                ranks: ranks.to_vec(),
            },
            Event::Taken { depth, choice } => TraceEvent::Taken {
                depth,
                choice: choice.to_vec(),
            },
            Event::Accept { depth, accepted } => TraceEvent::Accept { depth, accepted },
            Event::Finish {
                depth,
                accepted,
                reason,
                iterations,
            } => TraceEvent::Finish {
                depth,
                accepted,
                reason: reason.cloned(),
                iterations,
            },
        }
    }
}

/// Records the events of a run, for explanation and for reproducibility checks. A trace made
/// by [`Trace::new`] records every event; one made by [`Trace::bounded`] records the events
/// of the entry decision's first iterations only (and the entry decision's `finish`), so its
/// memory does not grow with the iteration count, and counts the iterations it left out.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Trace {
    /// The events, in order.
    pub events: Vec<TraceEvent>,
    /// Iterations of the entry decision whose events were left out (a bounded trace's).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub omitted_iterations: u32,
    /// The most iterations of the entry decision recorded (`None`: every one).
    #[serde(skip)]
    limit: Option<u32>,
    /// Whether events are being left out (past the limit).
    #[serde(skip)]
    omitting: bool,
}

fn is_zero(n: &u32) -> bool {
    *n == 0
}

/// Two traces are equal when they recorded the same events and left out as many iterations,
/// whatever bound they were made with.
impl PartialEq for Trace {
    fn eq(&self, other: &Trace) -> bool {
        self.events == other.events && self.omitted_iterations == other.omitted_iterations
    }
}

impl Trace {
    /// A trace that records every event.
    pub fn new() -> Trace {
        Trace::default()
    }

    /// A trace that records the events of the entry decision's first `iterations` iterations
    /// (with their nested decisions) and its `finish`, and counts the iterations after those.
    pub fn bounded(iterations: u32) -> Trace {
        Trace {
            limit: Some(iterations),
            ..Trace::default()
        }
    }

    /// The trace as JSON (an error only if serde_json fails, which a trace's plain data
    /// never makes it do; callers report it rather than print an empty trace).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }
}

impl Observer for Trace {
    fn event(&mut self, event: Event<'_>) {
        match (&event, self.limit) {
            (
                Event::Iteration {
                    depth: 0,
                    iteration,
                },
                Some(limit),
            ) if *iteration > limit => {
                self.omitting = true;
                self.omitted_iterations += 1;
            }
            (Event::Finish { depth: 0, .. }, _) => self.omitting = false,
            _ => {}
        }
        if !self.omitting {
            self.events.push(event.into());
        }
    }
}
