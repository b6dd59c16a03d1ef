//! Ahead-of-time compiled programs, for the differential tests in `tests/`: the build script
//! (`build.rs`) samples assemblies of both shipped libraries on random gaps and writes each
//! as a Rust module (`satisfice_compiler::aot`) together with its program artifact, so a
//! test can run the module and the machine on the same problems.
//!
//! A default build writes 100 programs (the steps not drawn among them are added);
//! `SATISFICE_AOT_CASES=N` (read by the build script) changes the number, and `.ci/run` builds
//! and runs 1000.

/// One generated program.
pub struct Case {
    /// What it is: the assembly, in the paper's names.
    pub name: &'static str,
    /// The program artifact (JSON), for the machine.
    pub json: &'static str,
    /// The number of alternatives and of cues of the entry gap.
    pub alternatives: usize,
    /// The number of cues of the entry gap.
    pub cues: usize,
    /// The generated module's `run`, through the cues as a slice of trait objects.
    pub run: for<'s> fn(
        &'s mut satisfice_engine::aot::State,
        &mut [&mut dyn satisfice_engine::Cue],
        satisfice_engine::Options,
    ) -> satisfice_engine::Decision<'s>,
    /// The generated module's `run`, through the cues of [`Problem`] (static calls).
    pub run_static: for<'s> fn(
        &'s mut satisfice_engine::aot::State,
        &mut Problem,
        satisfice_engine::Options,
    ) -> satisfice_engine::Decision<'s>,
}

/// A problem's cues: a table per cue, or (`None`) a cue that draws one of -1, 0, 1 per
/// alternative from the run's generator.
pub struct Problem {
    /// The tables, in gap order.
    pub tables: Vec<Option<Vec<f64>>>,
}

impl satisfice_engine::aot::Cues for Problem {
    fn evaluate(
        &mut self,
        cue: usize,
        choice: &[u32],
        rng: &mut satisfice_engine::Rng,
        out: &mut Vec<f64>,
    ) -> Result<(), satisfice_engine::CueError> {
        match self.tables.get(cue) {
            Some(Some(t)) => {
                for &a in choice {
                    out.push(t.get(a as usize).copied().unwrap_or(f64::NAN));
                }
                Ok(())
            }
            Some(None) => {
                out.extend(choice.iter().map(|_| (rng.below(3) as f64) - 1.0));
                Ok(())
            }
            None => Err(satisfice_engine::CueError::new("no such cue")),
        }
    }

    fn always_finite(&self, cue: usize) -> bool {
        matches!(self.tables.get(cue), Some(Some(t)) if t.iter().all(|v| v.is_finite()))
    }

    // A table gives the same values again, as `TableCue` says it does; a drawing cue does not.
    fn repeatable(&self, cue: usize) -> bool {
        matches!(self.tables.get(cue), Some(Some(_)))
    }
}

include!("step_name.rs");

include!(concat!(env!("OUT_DIR"), "/cases.rs"));
