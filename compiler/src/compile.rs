//! The compiler's back end and its run-time API: [`Catalog`].
//!
//! A catalog is built once from a resolved workspace (or from the shipped manifests, with
//! [`Catalog::shipped`]); it holds the library model and the decisions that meta-decision
//! components may call. [`Catalog::assemble`] selects an assembly for a gap and heuristic given
//! as Rust values and lowers it, with its meta-decisions, to an engine [`Program`], without
//! parsing any TOML: this is how a host assembles new heuristics at run time.
//!
//! ```
//! use satisfice_compiler::Catalog;
//! use satisfice_compiler::manifest::{Alternatives, Heuristic};
//!
//! let catalog = Catalog::shipped()?;
//! // A new gap: Decide-On-Room's, over three other rooms.
//! let room = catalog.decision("decide_on_room").expect("shipped");
//! let mut gap = room.gap.clone();
//! gap.alternatives = Alternatives::List(vec!["attic".into(), "cellar".into(), "garage".into()]);
//! let program = catalog.assemble("search_upstairs", &gap, &room.heuristic)?;
//! assert_eq!(program.subprograms.len(), 2); // the decision and its take-the-best
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::collections::BTreeMap;

use satisfice_engine::{Program, ProgramError};

use crate::lower::{self, LowerError, Lowerable};
use crate::manifest::{DecisionManifest, Gap, Heuristic};
use crate::model::Library;
use crate::resolve::Workspace;
use crate::select::{Plan, SelectError, Selection, select};

/// Why a decision could not be assembled.
#[derive(Clone, Debug, PartialEq)]
pub enum AssembleError {
    /// A nested decision that the catalog does not hold.
    UnknownDecision(String),
    /// Selection failed for a decision.
    Select {
        /// The decision.
        decision: String,
        /// Why.
        error: SelectError,
    },
    /// The assembly cannot be lowered.
    Lower(LowerError),
    /// The lowered program does not validate (a meta-decision cycle, say).
    Invalid(ProgramError),
}

impl std::fmt::Display for AssembleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AssembleError::UnknownDecision(d) => write!(f, "unknown decision `{d}`"),
            AssembleError::Select { decision, error } => write!(f, "`{decision}`: {error}"),
            AssembleError::Lower(e) => e.fmt(f),
            AssembleError::Invalid(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for AssembleError {}

/// A compiled decision: the program, and the selection of each of its decisions (the entry
/// first), for explanations.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The program.
    pub program: Program,
    /// `(decision id, selection)` for the entry and each nested decision, in sub-program order.
    pub selections: Vec<(String, Selection)>,
}

/// The library model and the decisions, ready to assemble heuristics.
#[derive(Clone, Debug)]
pub struct Catalog {
    library: Library,
    decisions: BTreeMap<String, DecisionManifest>,
}

impl Catalog {
    /// A catalog of a resolved workspace's library and decisions.
    pub fn new(ws: &Workspace) -> Catalog {
        Catalog {
            library: Library::new(ws),
            decisions: ws
                .decisions
                .iter()
                .map(|d| (d.item.id.clone(), d.item.clone()))
                .collect(),
        }
    }

    /// A catalog of the shipped paper library and decisions, built into the binary.
    pub fn shipped() -> Result<Catalog, String> {
        let texts: Vec<(&str, &str)> = crate::builtin::LIBRARY
            .iter()
            .chain(crate::builtin::DECISIONS)
            .copied()
            .collect();
        let checked = crate::check::check_texts(&texts);
        if checked.failed(false) {
            return Err(format!(
                "the shipped manifests do not check:\n{}",
                crate::diagnostic::render_human(&checked.diagnostics, &checked.sources, false)
            ));
        }
        Ok(Catalog::new(&checked.workspace))
    }

    /// The library model.
    pub fn library(&self) -> &Library {
        &self.library
    }

    /// A decision by id.
    pub fn decision(&self, id: &str) -> Option<&DecisionManifest> {
        self.decisions.get(id)
    }

    /// Selects the assembly of a heuristic for a gap.
    pub fn select(&self, gap: &Gap, heuristic: &Heuristic) -> Result<Selection, SelectError> {
        let plan = Plan::new(&self.library, gap, heuristic)?;
        select(&self.library, &plan, heuristic)
    }

    /// Assembles a program for a new gap and heuristic: selection for it and for every
    /// meta-decision it calls, then lowering. `name` names the entry sub-program.
    pub fn assemble(
        &self,
        name: &str,
        gap: &Gap,
        heuristic: &Heuristic,
    ) -> Result<Program, AssembleError> {
        self.assemble_all(name, gap, heuristic).map(|c| c.program)
    }

    /// Compiles a decision of the catalog.
    pub fn compile(&self, id: &str) -> Result<Compiled, AssembleError> {
        let d = self
            .decisions
            .get(id)
            .ok_or_else(|| AssembleError::UnknownDecision(id.to_owned()))?;
        self.assemble_all(id, &d.gap, &d.heuristic)
    }

    /// Compiles a decision of the catalog with its gap's alternatives replaced.
    pub fn compile_with_alternatives(
        &self,
        id: &str,
        alternatives: Vec<String>,
    ) -> Result<Compiled, AssembleError> {
        let d = self
            .decisions
            .get(id)
            .ok_or_else(|| AssembleError::UnknownDecision(id.to_owned()))?;
        let mut gap = d.gap.clone();
        gap.alternatives = crate::manifest::Alternatives::List(alternatives);
        self.assemble_all(id, &gap, &d.heuristic)
    }

    fn assemble_all(
        &self,
        name: &str,
        gap: &Gap,
        heuristic: &Heuristic,
    ) -> Result<Compiled, AssembleError> {
        let entry = self
            .select(gap, heuristic)
            .map_err(|error| AssembleError::Select {
                decision: name.to_owned(),
                error,
            })?;
        // Breadth-first over nested decisions, each compiled once.
        let mut order: Vec<(String, Selection)> = vec![(name.to_owned(), entry)];
        let mut next = 0;
        while next < order.len() {
            let nested: Vec<String> = order[next]
                .1
                .slots
                .iter()
                .filter_map(|c| c.nested.clone())
                .collect();
            next += 1;
            for id in nested {
                if order.iter().any(|(n, _)| *n == id) {
                    continue;
                }
                let d = self
                    .decisions
                    .get(&id)
                    .ok_or_else(|| AssembleError::UnknownDecision(id.clone()))?;
                let selection =
                    self.select(&d.gap, &d.heuristic)
                        .map_err(|error| AssembleError::Select {
                            decision: id.clone(),
                            error,
                        })?;
                order.push((id, selection));
            }
        }
        let mut gaps: Vec<(&Gap, Option<u32>)> = vec![(gap, heuristic.max_iterations)];
        for (id, _) in order.iter().skip(1) {
            let d = self
                .decisions
                .get(id)
                .ok_or_else(|| AssembleError::UnknownDecision(id.clone()))?;
            gaps.push((&d.gap, d.heuristic.max_iterations));
        }
        let lowerable: Vec<Lowerable<'_>> = order
            .iter()
            .zip(&gaps)
            .map(|((id, selection), (gap, max_iterations))| Lowerable {
                name: id,
                gap,
                selection,
                max_iterations: *max_iterations,
            })
            .collect();
        let program = lower::program(&self.library, &lowerable, |id| {
            order.iter().position(|(n, _)| n == id)
        })
        .map_err(AssembleError::Lower)?;
        program.validate().map_err(AssembleError::Invalid)?;
        Ok(Compiled {
            program,
            selections: order,
        })
    }
}
